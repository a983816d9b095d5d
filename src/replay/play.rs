//! `dragline replay --publish`: a bag's recorded outputs (every topic but the node's command
//! inputs and service requests) played back onto DDS at the recorded timing scaled by a rate
//! factor, as `ros2 bag play` does, each topic with the QoS its recording offered (latched topics
//! transient local, so a late subscriber still gets the last sample while the player runs).
//!
//! The recorded CDR bytes go on the wire unchanged: [`RawCdr`] serializes the payload after its
//! encapsulation header as a run of bytes, and RustDDS writes the same little-endian header in
//! front. A big-endian payload of a type the node knows is re-encoded little-endian; other
//! encapsulations are skipped with a warning.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use serde::ser::SerializeTuple;
use serde::Serialize;

use crate::node::context::RosEnvironment;
use crate::node::interface::Qos;
use crate::node::msgs::{all_types, CdrError};
use crate::node::names::to_ros2_client_name;
use crate::record::{BagReader, BagTopic, TopicFilter};
use crate::replay::bag;

/// A serialized message body (the CDR after the 4-byte encapsulation header), written as is.
#[derive(Debug, Clone)]
pub struct RawCdr(pub Arc<[u8]>);

impl Serialize for RawCdr {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // A tuple has no length prefix in CDR, and bytes need no alignment.
        let mut t = s.serialize_tuple(self.0.len())?;
        for b in self.0.iter() {
            t.serialize_element(b)?;
        }
        t.end()
    }
}

/// How to play.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOptions {
    /// Speed factor: 2 plays twice as fast, 0.5 at half speed.
    pub rate: f64,
    /// Wait this long after creating the publishers before the first message (discovery), s.
    pub delay_s: f64,
    /// Keep the publishers (and their latched samples) this long after the last message, s.
    pub linger_s: f64,
}

/// One played topic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlayedTopic {
    /// Topic name.
    pub topic: String,
    /// Type.
    pub type_name: String,
    /// Reliable (else best effort).
    pub reliable: bool,
    /// Transient local (else volatile).
    pub transient_local: bool,
    /// Keep-last depth.
    pub depth: u32,
    /// Messages published.
    pub published: u64,
}

/// What was played.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlayReport {
    /// The topics.
    pub topics: Vec<PlayedTopic>,
    /// Messages published.
    pub published: u64,
    /// Recorded time span of the played messages, s.
    pub recorded_span_s: f64,
    /// Wall time from the first to the last message, s.
    pub wall_span_s: f64,
    /// Largest lateness of a message behind its scaled recorded time, s.
    pub max_late_s: f64,
    /// Skipped topics and messages, read warnings.
    pub warnings: Vec<String>,
}

/// Why playing failed.
#[derive(Debug, thiserror::Error)]
pub enum PlayError {
    /// The bag.
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// DDS.
    #[error("DDS: {0}")]
    Dds(String),
    /// Nothing to play.
    #[error("{0}: no output topics to play (only command inputs, or no topics)")]
    Nothing(String),
    /// A bad option.
    #[error("{0}")]
    Option(String),
}

/// The QoS a topic's recording offered (its first `offered_qos_profiles` entry); what
/// `ros2 bag play` would use, reliable volatile keep-last 10 when the bag does not say.
pub fn recorded_qos(topic: &BagTopic) -> Qos {
    let mut q = Qos {
        reliable: true,
        transient_local: false,
        depth: 10,
        lifespan: None,
    };
    let Some(yaml) = &topic.offered_qos_profiles else {
        return q;
    };
    let Ok(v) = serde_yaml_ng::from_str::<serde_yaml_ng::Value>(yaml) else {
        return q;
    };
    let Some(p) = v.as_sequence().and_then(|s| s.first()) else {
        return q;
    };
    let word = |k: &str| -> Option<String> {
        let x = p.get(k)?;
        x.as_str()
            .map(str::to_owned)
            .or_else(|| x.as_u64().map(|n| n.to_string()))
    };
    if let Some(r) = word("reliability") {
        q.reliable = !(r == "best_effort" || r == "2");
    }
    if let Some(d) = word("durability") {
        q.transient_local = d == "transient_local" || d == "1";
    }
    if let Some(depth) = p.get("depth").and_then(|d| d.as_u64()) {
        if depth > 0 {
            q.depth = u32::try_from(depth).unwrap_or(u32::MAX);
        }
    }
    let lifespan = p.get("lifespan").and_then(|l| {
        let sec = l.get("sec")?.as_u64()?;
        let nsec = l.get("nsec")?.as_u64()?;
        Some((sec, nsec))
    });
    if let Some((sec, nsec)) = lifespan {
        let infinite = sec >= 9_223_372_036;
        if !infinite && (sec, nsec) != (0, 0) {
            q.lifespan = Some(Duration::new(sec, nsec.min(999_999_999) as u32));
        }
    }
    q
}

/// True for a topic the node took in (a command, a service request): not played.
fn is_input(t: &BagTopic) -> bool {
    t.type_name.ends_with("_Request") || bag::is_command_topic(&t.topic, &t.type_name)
}

/// Why a recorded payload is not played (the text goes into the player's warnings).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BodyError {
    /// Big-endian CDR of a type this build cannot re-encode.
    #[error("big-endian CDR of {type_name}, a type this build does not know")]
    UnknownBigEndian {
        /// The recorded type name, e.g. `std_msgs/msg/Float64`.
        type_name: String,
    },
    /// Re-encoding a big-endian payload failed.
    #[error(transparent)]
    Cdr(#[from] CdrError),
    /// An encapsulation other than plain CDR.
    #[error("encapsulation {0:02x} {1:02x} is not plain CDR")]
    Encapsulation(u8, u8),
    /// Shorter than the 4-byte encapsulation header (the length in bytes).
    #[error("{0} bytes, shorter than a CDR header")]
    TooShort(usize),
}

/// The payload as RustDDS will frame it (little-endian CDR body), or why not.
fn body(type_name: &str, data: &[u8]) -> Result<Arc<[u8]>, BodyError> {
    match data {
        [0x00, 0x01, _, _, rest @ ..] => Ok(Arc::from(rest)),
        [0x00, 0x00, _, _, ..] => {
            let t = all_types()
                .into_iter()
                .find(|t| t.type_name == type_name)
                .ok_or_else(|| BodyError::UnknownBigEndian {
                    type_name: type_name.to_string(),
                })?;
            let v = (t.cdr_to_json)(data)?;
            let le = (t.json_to_cdr)(&v)?;
            Ok(Arc::from(&le[4..]))
        }
        [a, b, ..] => Err(BodyError::Encapsulation(*a, *b)),
        _ => Err(BodyError::TooShort(data.len())),
    }
}

/// Plays the bag's outputs; `on_start` is told once the publishers exist.
impl PlayOptions {
    /// Each option against its range (`crate::ranges`), the error naming the flag.
    pub fn check(&self) -> Result<(), String> {
        use crate::ranges::{PLAY_RATE, PLAY_WAIT};
        PLAY_RATE
            .check(self.rate)
            .map_err(|e| format!("--rate {e}"))?;
        PLAY_WAIT
            .check(self.delay_s)
            .map_err(|e| format!("--delay {e}"))?;
        PLAY_WAIT
            .check(self.linger_s)
            .map_err(|e| format!("--linger {e}"))?;
        Ok(())
    }
}

pub fn play(
    path: &Path,
    opts: &PlayOptions,
    on_start: impl FnOnce(&[PlayedTopic]),
) -> Result<PlayReport, PlayError> {
    opts.check().map_err(PlayError::Option)?;
    let reader = BagReader::open(path)?;
    let info = reader.info()?;
    let mut warnings: Vec<String> = info.warnings.iter().map(|w| w.to_string()).collect();
    let mut filter = TopicFilter::all();
    let mut chosen = Vec::new();
    for t in &info.topics {
        let topic = &t.topic;
        if is_input(topic) {
            continue;
        }
        if !topic.is_ros2() || topic.type_name.split('/').nth(1) != Some("msg") {
            warnings.push(format!(
                "{} ({}): not a ROS 2 message topic (a service reply, or not CDR), not played",
                topic.topic, topic.type_name
            ));
            continue;
        }
        filter = filter.topic_with_type(topic.topic.clone(), topic.type_name.clone());
        chosen.push(Arc::clone(&t.topic));
    }
    if chosen.is_empty() {
        return Err(PlayError::Nothing(path.display().to_string()));
    }
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| PlayError::Dds(format!("cannot start the runtime: {e}")))?;
    rt.block_on(play_async(reader, filter, chosen, opts, warnings, on_start))
}

async fn play_async(
    reader: BagReader,
    filter: TopicFilter,
    chosen: Vec<Arc<BagTopic>>,
    opts: &PlayOptions,
    mut warnings: Vec<String>,
    on_start: impl FnOnce(&[PlayedTopic]),
) -> Result<PlayReport, PlayError> {
    let dds = |e: &dyn std::fmt::Display| PlayError::Dds(e.to_string());
    let env = RosEnvironment::from_env().map_err(|e| dds(&e))?;
    let context = env.create_context().map_err(|e| dds(&e))?;
    let name = ros2_client::NodeName::new("/", "dragline_replay").map_err(|e| dds(&e))?;
    let mut node = context
        .new_node(name, ros2_client::NodeOptions::new().enable_rosout(false))
        .map_err(|e| dds(&e))?;
    let spinner = node.spinner().map_err(|e| dds(&e))?;
    let spin = tokio::spawn(async move {
        let _ = spinner.spin().await;
    });
    let mut publishers = HashMap::new();
    let mut played = Vec::new();
    for t in &chosen {
        let qos = recorded_qos(t);
        let mut parts = t.type_name.split('/');
        let (pkg, ty) = (
            parts.next().unwrap_or_default(),
            parts.nth(1).unwrap_or_default(),
        );
        let ros_name = match to_ros2_client_name(&t.topic) {
            Ok(n) => n,
            Err(e) => {
                warnings.push(format!("{}: {e}; not played", t.topic));
                continue;
            }
        };
        let profile = qos.ros2_client();
        let topic = node
            .create_topic(
                &ros_name,
                ros2_client::MessageTypeName::new(pkg, ty),
                &profile,
            )
            .map_err(|e| dds(&format!("{}: {e:?}", t.topic)))?;
        let publisher = node
            .create_publisher::<RawCdr>(&topic, Some(profile))
            .map_err(|e| dds(&format!("{}: {e:?}", t.topic)))?;
        publishers.insert(t.topic.clone(), (publisher, played.len()));
        played.push(PlayedTopic {
            topic: t.topic.clone(),
            type_name: t.type_name.clone(),
            reliable: qos.reliable,
            transient_local: qos.transient_local,
            depth: qos.depth,
            published: 0,
        });
    }
    on_start(&played);
    tokio::time::sleep(Duration::from_secs_f64(opts.delay_s.max(0.0))).await;

    let mut messages = reader.messages(&filter)?;
    let mut first: Option<(u64, tokio::time::Instant)> = None;
    let mut last_log = 0u64;
    let mut last_wall = None;
    let mut max_late = 0.0f64;
    let mut published = 0u64;
    let mut skipped: HashMap<String, (u64, BodyError)> = HashMap::new();
    for m in messages.by_ref() {
        let Some((publisher, index)) = publishers.get(&m.topic.topic) else {
            continue;
        };
        let body = match body(&m.topic.type_name, &m.data) {
            Ok(b) => b,
            Err(why) => {
                let e = skipped.entry(m.topic.topic.clone()).or_insert((0, why));
                e.0 += 1;
                continue;
            }
        };
        let (log0, wall0) = *first.get_or_insert((m.log_time_ns, tokio::time::Instant::now()));
        let offset_s = m.log_time_ns.saturating_sub(log0) as f64 * 1e-9 / opts.rate;
        let due = wall0 + Duration::from_secs_f64(offset_s);
        tokio::time::sleep_until(due).await;
        let now = tokio::time::Instant::now();
        max_late = max_late.max(now.saturating_duration_since(due).as_secs_f64());
        if let Err(e) = publisher.async_publish(RawCdr(body)).await {
            warnings.push(format!("publish on {} failed: {e:?}", m.topic.topic));
            continue;
        }
        played[*index].published += 1;
        published += 1;
        last_log = m.log_time_ns;
        last_wall = Some(now);
    }
    warnings.extend(messages.warnings().iter().map(|w| w.to_string()));
    for (topic, (n, why)) in skipped {
        warnings.push(format!("{topic}: {n} messages not played ({why})"));
    }
    tokio::time::sleep(Duration::from_secs_f64(opts.linger_s.max(0.0))).await;
    drop(publishers);
    drop(node);
    spin.abort();
    let (recorded_span_s, wall_span_s) = match (first, last_wall) {
        (Some((log0, wall0)), Some(w)) => (
            last_log.saturating_sub(log0) as f64 * 1e-9,
            w.duration_since(wall0).as_secs_f64(),
        ),
        _ => (0.0, 0.0),
    };
    Ok(PlayReport {
        topics: played,
        published,
        recorded_span_s,
        wall_span_s,
        max_late_s: max_late,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::interface::{COMMAND_QOS, LATCHED_QOS, ROSOUT_QOS};
    use crate::record::{offered_qos_profiles_yaml, QosYamlStyle};

    fn topic_with(qos: &Qos, style: QosYamlStyle) -> BagTopic {
        BagTopic {
            channel_id: 1,
            topic: "/dragline/state".into(),
            type_name: "dragline_msgs/msg/EquilibriumState".into(),
            message_encoding: "cdr".into(),
            schema_encoding: "ros2msg".into(),
            definition: String::new(),
            offered_qos_profiles: Some(offered_qos_profiles_yaml(&[qos.recorded()], style)),
            type_hash: None,
        }
    }

    #[test]
    fn the_recorded_qos_is_read_back_in_both_yaml_styles() {
        for style in [QosYamlStyle::Names, QosYamlStyle::Integers] {
            for q in [COMMAND_QOS, LATCHED_QOS, ROSOUT_QOS] {
                assert_eq!(recorded_qos(&topic_with(&q, style)), q, "{style:?}");
            }
        }
        let mut none = topic_with(&LATCHED_QOS, QosYamlStyle::Names);
        none.offered_qos_profiles = None;
        assert_eq!(recorded_qos(&none), COMMAND_QOS);
    }

    #[test]
    fn raw_bytes_serialize_to_themselves() {
        let msg = crate::node::msgs::Float64 { data: -1.25 };
        let wire = crate::node::msgs::to_cdr(&msg).expect("cdr");
        let raw = RawCdr(body("std_msgs/msg/Float64", &wire).expect("LE"));
        assert_eq!(crate::node::msgs::to_cdr(&raw).expect("raw"), wire);
        let mut be = vec![0x00, 0x00, 0x00, 0x00];
        be.extend_from_slice(&(-1.25f64).to_be_bytes());
        let raw = RawCdr(body("std_msgs/msg/Float64", &be).expect("BE re-encoded"));
        assert_eq!(crate::node::msgs::to_cdr(&raw).expect("raw"), wire);
        assert!(body("std_msgs/msg/Float64", &[0x00, 0x07, 0, 0, 1]).is_err());
    }
}
