//! A bag's commands and equilibria, read with [`crate::record::BagReader`] and decoded with the
//! node's own message types: topics are matched by type and base name (`<ns>/drag_length_cmd`,
//! `<ns>/state`, `<ns>/tension/<segment>`, ...) so a namespaced bag is read as well as the
//! default `/dragline` one; topics the node's interface does not know are listed as warnings.

use std::collections::BTreeSet;
use std::path::Path;

use serde::Serialize;

use crate::node::interface;
use crate::node::msgs::{
    from_cdr, Command as CommandMsg, EquilibriumState, Float64, PoseStamped, RosType,
};
use crate::record::rosbag2;
use crate::record::{BagDamage, BagInfo, BagMetadata, BagReader, RecordError, TopicFilter};
use crate::replay::compare::{RecordedSegment, RecordedValues};
use crate::replay::plan::CommandEvent;
use crate::settle::Command;
use crate::settle::CommandUpdate;

/// What a topic is to the replay.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Role {
    /// A command input (`hoist_length_cmd`, `drag_length_cmd`, `boom_azimuth_cmd`, `command`).
    Command(CommandKind),
    /// `state`: the node's answer to a command.
    State,
    /// `bucket_pose`.
    BucketPose,
    /// `carry_angle`.
    CarryAngle,
    /// `tension/<segment>` (the ROS segment name).
    Tension(String),
    /// Another topic of the node's interface (`/tf`, markers, transients, diagnostics,
    /// `/rosout`, parameter events, service topics): known, not needed.
    Other,
}

/// Which command topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandKind {
    /// `hoist_length_cmd`, m.
    Hoist,
    /// `drag_length_cmd`, m.
    Drag,
    /// `boom_azimuth_cmd`, rad.
    Azimuth,
    /// `command`: all three.
    Full,
}

/// A topic's namespace and role, if it belongs to the node's interface.
fn classify(topic: &str, type_name: &str) -> Option<(String, Role)> {
    let float = Float64::TYPE_NAME;
    let (ns, base) = split_last(topic);
    let role = match (base, type_name) {
        (interface::HOIST_LENGTH_CMD, t) if t == float => Role::Command(CommandKind::Hoist),
        (interface::DRAG_LENGTH_CMD, t) if t == float => Role::Command(CommandKind::Drag),
        (interface::BOOM_AZIMUTH_CMD, t) if t == float => Role::Command(CommandKind::Azimuth),
        (interface::COMMAND, t) if t == CommandMsg::TYPE_NAME => Role::Command(CommandKind::Full),
        (interface::STATE, t) if t == EquilibriumState::TYPE_NAME => Role::State,
        (interface::BUCKET_POSE, t) if t == PoseStamped::TYPE_NAME => Role::BucketPose,
        (interface::CARRY_ANGLE, t) if t == float => Role::CarryAngle,
        (segment, t) if t == float => {
            let (ns2, dir) = split_last(ns);
            if format!("{dir}/") == interface::TENSION_PREFIX {
                return Some((ns2.to_owned(), Role::Tension(segment.to_owned())));
            }
            return None;
        }
        _ => {
            let known = [
                "/tf",
                "/tf_static",
                "/diagnostics",
                "/rosout",
                "/parameter_events",
            ];
            let node_types = [
                "visualization_msgs/msg/MarkerArray",
                "dragline_msgs/msg/EquilibriumState",
                "dragline_msgs/srv/Settle_Request",
                "dragline_msgs/srv/Settle_Response",
                "dragline_msgs/srv/Settle_Event",
                "rcl_interfaces/msg/ParameterEvent",
            ];
            if known.contains(&topic) || node_types.contains(&type_name) {
                return Some((String::new(), Role::Other));
            }
            return None;
        }
    };
    Some((ns.to_owned(), role))
}

/// True for one of the node's command inputs (any namespace).
pub fn is_command_topic(topic: &str, type_name: &str) -> bool {
    matches!(classify(topic, type_name), Some((_, Role::Command(_))))
}

/// `/a/b/c` → (`/a/b`, `c`); `/c` → (``, `c`).
fn split_last(topic: &str) -> (&str, &str) {
    match topic.rfind('/') {
        Some(i) => (&topic[..i], &topic[i + 1..]),
        None => ("", topic),
    }
}

/// A recorded equilibrium: the node's `state` answer with the values of `bucket_pose`,
/// `carry_angle` and `tension/<segment>` published with it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordedAnswer {
    /// Its topic.
    pub topic: String,
    /// Bag log time of the `state` message, ns.
    pub log_time_ns: u64,
    /// The command it answers.
    pub command: Command,
    /// That command's stamp (`state.command.header.stamp`), ns.
    pub command_stamp_ns: i64,
    /// The node's verdict (`report.converged`).
    pub converged: bool,
    /// The node's report text.
    pub message: String,
    /// The values to compare.
    pub values: RecordedValues,
}

/// Everything the replay takes from a bag.
#[derive(Debug, Clone)]
pub struct BagContent {
    /// The bag's description (topics, counts, metadata, warnings of opening it).
    pub info: BagInfo,
    /// The node namespace whose topics were read (`/dragline`; empty for the root).
    pub namespace: String,
    /// Command messages, in log-time order.
    pub commands: Vec<CommandEvent>,
    /// `state` answers, in log-time order.
    pub answers: Vec<RecordedAnswer>,
    /// Topics read, sorted.
    pub topics_used: Vec<String>,
    /// Topics the node's interface does not have (a warning each, not an error).
    pub unknown_topics: Vec<String>,
    /// Everything noticed while reading (truncation, undecodable messages, ...), deduplicated.
    pub warnings: Vec<String>,
    /// What damaged chunks and records cost (empty for an intact file).
    pub damage: BagDamage,
}

impl BagContent {
    /// `part`, the next file of the same recording, added after this one.
    fn append(&mut self, part: BagContent) {
        self.commands.extend(part.commands);
        self.answers.extend(part.answers);
        for (mine, theirs) in [
            (&mut self.topics_used, part.topics_used),
            (&mut self.unknown_topics, part.unknown_topics),
        ] {
            mine.extend(theirs);
            mine.sort();
            mine.dedup();
        }
        self.warnings.extend(part.warnings);
        self.damage.absorb(part.damage);
    }

    /// `; <topic> lists N messages, lost in the bag's damage (...)` when `topic` is in the bag
    /// but damage took (some of) its messages; empty otherwise. For an error message.
    pub fn damage_note(&self, topic: &str) -> String {
        let lost = self.info.topic(topic).map_or(0, |t| t.lost_message_count);
        if self.damage.is_empty() {
            String::new()
        } else if lost > 0 {
            format!(
                "; the bag lists {lost} messages on {topic} that were lost in its damage ({})",
                self.damage
            )
        } else {
            format!("; the bag is damaged ({})", self.damage)
        }
    }
}

/// Why a bag cannot be replayed.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// Unreadable, not MCAP, ...
    #[error(transparent)]
    Record(#[from] RecordError),
    /// Several namespaces carry the node's command topics.
    #[error(
        "{path}: the node's command topics are there under several namespaces ({found}): choose one with --namespace NS"
    )]
    AmbiguousNamespace {
        /// The file.
        path: String,
        /// The namespaces found.
        found: String,
    },
    /// The node's topics are in the bag but damage took every message of theirs.
    #[error("{path}: the bag lists the node's topics ({topics}) but none of their messages could be read: {damage}; nothing to replay (`dragline bag-info` says what is damaged)")]
    LostInDamage {
        /// The file.
        path: String,
        /// The node's topics listed, with the messages the summary counts.
        topics: String,
        /// The damage.
        damage: BagDamage,
    },
    /// Neither command messages nor recorded equilibria.
    #[error("{path}: no command and no state messages in the bag{detail}: nothing to replay (the node's command topics are <ns>/hoist_length_cmd, drag_length_cmd, boom_azimuth_cmd (std_msgs/msg/Float64) and <ns>/command (dragline_msgs/msg/Command); its answers <ns>/state (dragline_msgs/msg/EquilibriumState))")]
    NothingToReplay {
        /// The file.
        path: String,
        /// What the bag has instead.
        detail: String,
    },
}

/// How long a `carry_angle` or `tension/<segment>` message may be published before or after
/// its `state` and still belong to it, ns. The node publishes them within microseconds of each
/// other; two equilibria are seconds apart.
const GROUP_WINDOW_NS: u64 = 500_000_000;

/// [`read`] of a bag file or a bag directory: a directory's files are read in roll-over order
/// as one recording (the namespace chosen in the first file that has the node's topics).
pub fn read_run(path: &Path, namespace: Option<&str>) -> Result<BagContent, BagError> {
    let mut run: Option<BagContent> = None;
    let mut nothing = None;
    for f in &rosbag2::run_files(path)? {
        let ns = run.as_ref().map(|r| r.namespace.clone());
        match (read(f, ns.as_deref().or(namespace)), run.as_mut()) {
            (Ok(part), Some(r)) => r.append(part),
            (Ok(part), None) => run = Some(part),
            // A file may hold only other topics (the startup's transient before any answer,
            // or the last seconds after it).
            (Err(e @ BagError::NothingToReplay { .. }), _) => {
                nothing.get_or_insert(e);
            }
            (Err(e), _) => return Err(e),
        }
    }
    match (run, nothing) {
        (Some(run), _) => Ok(run),
        (None, Some(e)) => Err(e),
        // Not reached: `run_files` gives at least one file, read or with nothing to replay.
        (None, None) => Err(RecordError::NoBagFiles {
            path: path.to_path_buf(),
        }
        .into()),
    }
}

/// Reads the commands and answers of the node in `namespace` (`None`: the one namespace whose
/// command topics the bag has).
pub fn read(path: &Path, namespace: Option<&str>) -> Result<BagContent, BagError> {
    let reader = BagReader::open(path)?;
    let info = reader.info()?;
    let mut warnings: Vec<String> = info.warnings.iter().map(|w| w.to_string()).collect();

    let mut unknown = Vec::new();
    let mut roles = Vec::new();
    for t in &info.topics {
        match classify(&t.topic.topic, &t.topic.type_name) {
            Some((ns, role)) => {
                roles.push((t.topic.topic.clone(), t.topic.type_name.clone(), ns, role))
            }
            None => unknown.push(format!("{} ({})", t.topic.topic, t.topic.type_name)),
        }
    }
    let ns = match namespace {
        Some(n) => n.trim_end_matches('/').to_owned(),
        None => choose_namespace(path, &roles, &info)?,
    };
    let mut filter = TopicFilter::all();
    let mut used = Vec::new();
    for (topic, ty, topic_ns, role) in &roles {
        if role != &Role::Other && *topic_ns == ns {
            filter = filter.topic_with_type(topic.clone(), ty.clone());
            used.push(topic.clone());
        }
    }
    let node_messages: u64 = info
        .topics
        .iter()
        .filter(|t| {
            roles
                .iter()
                .any(|r| r.0 == t.topic.topic && r.2 == ns && r.3 != Role::Other)
        })
        .map(|t| t.message_count)
        .sum();
    let damage_of_info = BagDamage::from_warnings(&info.warnings);
    if node_messages == 0 && info.complete {
        return Err(nothing_read(path, &info, &ns, &roles, damage_of_info));
    }

    let mut commands = Vec::new();
    let mut answers: Vec<RecordedAnswer> = Vec::new();
    let mut extras: Vec<(u64, Extra)> = Vec::new();
    let mut read_warnings = Vec::new();
    if !used.is_empty() {
        let mut messages = reader.messages(&filter)?;
        for m in messages.by_ref() {
            let Some((_, role)) = roles
                .iter()
                .find(|r| r.0 == m.topic.topic)
                .map(|r| (r.2.clone(), r.3.clone()))
            else {
                continue;
            };
            let topic = &m.topic.topic;
            let bad = |e: crate::node::msgs::CdrError| {
                format!(
                    "message {} on {topic} does not decode as {}: {e}; skipped",
                    m.sequence, m.topic.type_name
                )
            };
            match role {
                Role::Command(kind) => {
                    let update = match kind {
                        CommandKind::Full => from_cdr::<CommandMsg>(&m.data).map(|c| {
                            let stamp = c.header.stamp.to_nanos();
                            (
                                CommandUpdate::Full {
                                    hoist_length_m: c.hoist_length,
                                    drag_length_m: c.drag_length,
                                    boom_azimuth_rad: c.boom_azimuth,
                                },
                                (stamp != 0).then_some(stamp),
                            )
                        }),
                        _ => from_cdr::<Float64>(&m.data).map(|f| {
                            let u = match kind {
                                CommandKind::Hoist => CommandUpdate::Hoist(f.data),
                                CommandKind::Drag => CommandUpdate::Drag(f.data),
                                _ => CommandUpdate::Azimuth(f.data),
                            };
                            (u, None)
                        }),
                    };
                    match update {
                        Ok((update, stamp)) => commands.push(CommandEvent {
                            log_time_ns: m.log_time_ns,
                            stamp_ns: stamp.unwrap_or(m.publish_time_ns as i64),
                            topic: topic.clone(),
                            update,
                        }),
                        Err(e) => warnings.push(bad(e)),
                    }
                }
                Role::State => match from_cdr::<EquilibriumState>(&m.data) {
                    Ok(s) => answers.push(answer_of(topic, m.log_time_ns, &s)),
                    Err(e) => warnings.push(bad(e)),
                },
                Role::BucketPose => match from_cdr::<PoseStamped>(&m.data) {
                    Ok(p) => {
                        let q = &p.pose.position;
                        extras.push((m.log_time_ns, Extra::Position([q.x, q.y, q.z])));
                    }
                    Err(e) => warnings.push(bad(e)),
                },
                Role::CarryAngle => match from_cdr::<Float64>(&m.data) {
                    Ok(f) => extras.push((m.log_time_ns, Extra::Carry(f.data))),
                    Err(e) => warnings.push(bad(e)),
                },
                Role::Tension(seg) => match from_cdr::<Float64>(&m.data) {
                    Ok(f) => extras.push((m.log_time_ns, Extra::Tension(seg, f.data))),
                    Err(e) => warnings.push(bad(e)),
                },
                Role::Other => {}
            }
        }
        warnings.extend(messages.warnings().iter().map(|w| w.to_string()));
        read_warnings.extend(messages.warnings().iter().cloned());
    }
    let damage = BagDamage::from_warnings(info.warnings.iter().chain(&read_warnings));
    if commands.is_empty() && answers.is_empty() {
        return Err(nothing_read(path, &info, &ns, &roles, damage));
    }
    if commands.is_empty() && !damage.is_empty() {
        let listed: Vec<&str> = node_topics(&roles, &ns, |r| matches!(r, Role::Command(_)));
        if !listed.is_empty() {
            warnings.push(format!(
                "no command message could be read though the bag lists {}: lost in its damage \
                 ({damage}); each answer is settled at its own command",
                listed.join(", ")
            ));
        }
    }
    commands.sort_by_key(|c| c.log_time_ns);
    answers.sort_by_key(|a| a.log_time_ns);
    attach(&mut answers, extras, &mut warnings);
    let mut seen = BTreeSet::new();
    warnings.retain(|w| seen.insert(w.clone()));
    used.sort();
    Ok(BagContent {
        info,
        namespace: ns,
        commands,
        answers,
        topics_used: used,
        unknown_topics: unknown,
        warnings,
        damage,
    })
}

/// The node namespace to read when none is named: the one whose command topics the bag has
/// (several: ambiguous); with no commands, the namespace the node's own metadata record names,
/// else the one namespace whose `state` the bag has; else the root.
fn choose_namespace(
    path: &Path,
    roles: &[(String, String, String, Role)],
    info: &BagInfo,
) -> Result<String, BagError> {
    let with = |pick: fn(&Role) -> bool| -> BTreeSet<String> {
        roles
            .iter()
            .filter(|r| pick(&r.3))
            .map(|r| r.2.clone())
            .collect()
    };
    let command_namespaces = with(|r| matches!(r, Role::Command(_)));
    if command_namespaces.len() > 1 {
        return Err(BagError::AmbiguousNamespace {
            path: path.display().to_string(),
            found: command_namespaces
                .iter()
                .map(|n| shown_namespace(n).to_owned())
                .collect::<Vec<_>>()
                .join(", "),
        });
    }
    if let Some(ns) = command_namespaces.into_iter().next() {
        return Ok(ns);
    }
    let recorded = node_metadata(info)
        .first()
        .and_then(|m| m.entries.get("namespace"))
        .map(|n| n.trim_end_matches('/').to_owned());
    if let Some(ns) = recorded {
        return Ok(ns);
    }
    let state_namespaces = with(|r| *r == Role::State);
    Ok(if state_namespaces.len() == 1 {
        state_namespaces.into_iter().next().unwrap_or_default()
    } else {
        String::new()
    })
}

/// A namespace as ROS writes it (`/` for the root).
fn shown_namespace(ns: &str) -> &str {
    if ns.is_empty() {
        "/"
    } else {
        ns
    }
}

/// The node's topics under `ns` whose role `pick` accepts, sorted.
fn node_topics<'a>(
    roles: &'a [(String, String, String, Role)],
    ns: &str,
    pick: fn(&Role) -> bool,
) -> Vec<&'a str> {
    let mut topics: Vec<&str> = roles
        .iter()
        .filter(|r| r.2 == ns && pick(&r.3))
        .map(|r| r.0.as_str())
        .collect();
    topics.sort_unstable();
    topics
}

/// No command and no answer could be read: because damage took them (the topics are listed),
/// or because the bag has none.
fn nothing_read(
    path: &Path,
    info: &BagInfo,
    ns: &str,
    roles: &[(String, String, String, Role)],
    damage: BagDamage,
) -> BagError {
    let listed = node_topics(roles, ns, |r| matches!(r, Role::Command(_) | Role::State));
    if damage.is_empty() {
        return nothing_to_replay(path, info, ns, "");
    }
    if listed.is_empty() {
        // Without a summary, a topic whose channel record was in a damaged chunk is unknown.
        let note = format!(
            "; the bag is damaged ({damage}): the damaged part may have held them \
             (`dragline bag-info` says what is damaged)"
        );
        return nothing_to_replay(path, info, ns, &note);
    }
    let topics: Vec<String> = listed
        .iter()
        .map(|t| match info.topic(t) {
            Some(s) if s.lost_message_count > 0 => {
                format!("{t}: {} messages lost", s.lost_message_count)
            }
            _ => (*t).to_owned(),
        })
        .collect();
    BagError::LostInDamage {
        path: path.display().to_string(),
        topics: topics.join(", "),
        damage,
    }
}

/// The bag has no command and no `state` message; `note` is appended to what it has instead.
fn nothing_to_replay(path: &Path, info: &BagInfo, ns: &str, note: &str) -> BagError {
    let topics: Vec<String> = info
        .topics
        .iter()
        .take(8)
        .map(|t| format!("{} ({})", t.topic.topic, t.topic.type_name))
        .collect();
    let detail = if topics.is_empty() {
        " (it has no topics)".to_owned()
    } else {
        format!(
            " under namespace '{}' (its topics: {}{})",
            shown_namespace(ns),
            topics.join(", "),
            if info.topics.len() > 8 { ", ..." } else { "" }
        )
    };
    BagError::NothingToReplay {
        path: path.display().to_string(),
        detail: format!("{detail}{note}"),
    }
}

/// A value published with a `state`.
enum Extra {
    Position([f64; 3]),
    Carry(f64),
    Tension(String, f64),
}

fn answer_of(topic: &str, log_time_ns: u64, s: &EquilibriumState) -> RecordedAnswer {
    let p = &s.bucket_pose.position;
    RecordedAnswer {
        topic: topic.to_owned(),
        log_time_ns,
        command: Command {
            hoist_length_m: s.command.hoist_length,
            drag_length_m: s.command.drag_length,
            boom_azimuth_rad: s.command.boom_azimuth,
            payload: None,
        },
        command_stamp_ns: s.command.header.stamp.to_nanos(),
        converged: s.report.converged,
        message: s.report.message.clone(),
        values: RecordedValues {
            state_position_m: Some([p.x, p.y, p.z]),
            state_carry_angle_rad: Some(s.carry_angle),
            state_segments: s
                .segments
                .iter()
                .map(|g| RecordedSegment {
                    name: g.name.clone(),
                    tension_start_n: g.tension_start,
                    tension_end_n: g.tension_end,
                    tension_max_n: g.tension_max,
                })
                .collect(),
            ..RecordedValues::default()
        },
    }
}

/// Gives each `bucket_pose`, `carry_angle` and `tension/<segment>` value to the converged
/// `state` nearest in log time (within [`GROUP_WINDOW_NS`]): the node publishes them together,
/// and only for a converged settle.
fn attach(answers: &mut [RecordedAnswer], extras: Vec<(u64, Extra)>, warnings: &mut Vec<String>) {
    let converged: Vec<usize> = (0..answers.len())
        .filter(|&i| answers[i].converged)
        .collect();
    let mut orphans = 0usize;
    for (t, extra) in extras {
        // `converged` is in log-time order: the nearest is at the insertion point or before it.
        let at = converged.partition_point(|&i| answers[i].log_time_ns < t);
        let nearest = [at.checked_sub(1), Some(at)]
            .into_iter()
            .flatten()
            .filter_map(|k| converged.get(k).copied())
            .min_by_key(|&i| answers[i].log_time_ns.abs_diff(t))
            .filter(|&i| answers[i].log_time_ns.abs_diff(t) <= GROUP_WINDOW_NS);
        let Some(i) = nearest else {
            orphans += 1;
            continue;
        };
        let v = &mut answers[i].values;
        match extra {
            Extra::Position(p) => v.pose_position_m = Some(p),
            Extra::Carry(a) => v.topic_carry_angle_rad = Some(a),
            Extra::Tension(name, x) => {
                match v.topic_tensions.iter_mut().find(|(n, _)| *n == name) {
                    Some(slot) => slot.1 = x,
                    None => v.topic_tensions.push((name, x)),
                }
            }
        }
    }
    if orphans > 0 {
        warnings.push(format!(
            "{orphans} bucket_pose/carry_angle/tension messages have no converged state within {} s of them: not compared",
            GROUP_WINDOW_NS as f64 * 1e-9
        ));
    }
}

/// The node's `dragline` metadata record (rig YAML, parameters, namespace), if the bag has it.
pub fn node_metadata(info: &BagInfo) -> Vec<&BagMetadata> {
    info.metadata
        .iter()
        .filter(|m| m.name == crate::node::recording::METADATA_NAME)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topics_are_matched_by_type_and_base_name_in_any_namespace() {
        let f = Float64::TYPE_NAME;
        assert_eq!(
            classify("/dragline/drag_length_cmd", f),
            Some(("/dragline".into(), Role::Command(CommandKind::Drag)))
        );
        assert_eq!(
            classify("/site3/crane/state", EquilibriumState::TYPE_NAME),
            Some(("/site3/crane".into(), Role::State))
        );
        assert_eq!(
            classify("/command", CommandMsg::TYPE_NAME),
            Some(("".into(), Role::Command(CommandKind::Full)))
        );
        assert_eq!(
            classify("/x/tension/left_drag_chain", f),
            Some(("/x".into(), Role::Tension("left_drag_chain".into())))
        );
        assert_eq!(
            classify(
                "/dragline/dragline_equilibrium/transient",
                EquilibriumState::TYPE_NAME
            ),
            Some(("".into(), Role::Other))
        );
        assert_eq!(
            classify("/tf", "tf2_msgs/msg/TFMessage"),
            Some(("".into(), Role::Other))
        );
        assert_eq!(classify("/dragline/state", "std_msgs/msg/String"), None);
        assert_eq!(classify("/camera/image", "sensor_msgs/msg/Image"), None);
        assert_eq!(classify("/dragline/speed", f), None);
    }
}
