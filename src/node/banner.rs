//! The startup banner: what the node offers (every topic it publishes and subscribes, with its
//! type and QoS in short, `~/settle`, where it records) and two copy-paste commands that drive
//! it, a `ros2 topic pub --once` line and the ROS-free `dragline cmd` line. Built from the
//! node's resolved names and settings by one pure function, [`banner`]; the node prints it on
//! stdout and publishes it once on `/rosout`.

use crate::node::client::client_ros_args;
use crate::node::interface::{self, Qos};
use crate::node::msgs::{
    Command as CommandMsg, DiagnosticArray, EquilibriumState, Float64, Log, MarkerArray,
    PayloadEstimate, PoseStamped, RosType, TFMessage, TightLine,
};
use crate::node::names::{NameError, NameResolver};
use crate::node::settings::Settings;

/// `dragline_msgs/srv/Settle`, the type of `~/settle`.
const SETTLE_TYPE: &str = "dragline_msgs/srv/Settle";

/// What the banner is made from.
#[derive(Debug, Clone)]
pub struct BannerInfo<'a> {
    /// The node's names (after `__ns`, `__node` and the remaps).
    pub resolver: &'a NameResolver,
    /// `ROS_DOMAIN_ID`.
    pub domain_id: u16,
    /// The startup settings: rig, initial command (the example commands send it), service
    /// mapping.
    pub settings: &'a Settings,
    /// Whether `/rosout` is published.
    pub rosout: bool,
    /// Where it records: `None` not recording, `Ok(file)`, or why there is no file.
    pub recording: Option<Result<String, String>>,
}

/// One line of the topic table: resolved name, type, short QoS.
struct Row {
    name: String,
    type_name: &'static str,
    qos: &'static str,
}

/// `latched` (transient local: a late joiner gets the last one) or `stream` (volatile).
fn qos_word(q: Qos) -> &'static str {
    if q.transient_local {
        "latched"
    } else if !q.reliable {
        "best effort"
    } else {
        "stream"
    }
}

fn row<M: RosType>(r: &NameResolver, relative: &str, qos: Qos) -> Result<Row, NameError> {
    Ok(Row {
        name: r.resolve_topic(relative)?,
        type_name: M::TYPE_NAME,
        qos: qos_word(qos),
    })
}

/// What the node publishes, in the order `Outputs::create` makes it.
fn published(info: &BannerInfo) -> Result<Vec<Row>, NameError> {
    use interface::*;
    let r = info.resolver;
    let mut rows = vec![
        row::<EquilibriumState>(r, STATE, LATCHED_QOS)?,
        row::<PoseStamped>(r, BUCKET_POSE, LATCHED_QOS)?,
        row::<Float64>(r, CARRY_ANGLE, LATCHED_QOS)?,
    ];
    for rope in &info.settings.rig.ropes {
        let topic = format!("{TENSION_PREFIX}{}", rope.name);
        rows.push(row::<Float64>(r, &topic, LATCHED_QOS)?);
    }
    rows.extend([
        row::<MarkerArray>(r, MARKERS, LATCHED_QOS)?,
        row::<EquilibriumState>(r, TRANSIENT, STREAM_QOS)?,
        row::<TFMessage>(r, TF, LATCHED_QOS)?,
        row::<DiagnosticArray>(r, DIAGNOSTICS, LATCHED_QOS)?,
        row::<TightLine>(r, TIGHT_LINE, LATCHED_QOS)?,
        row::<PayloadEstimate>(r, PAYLOAD_ESTIMATE, LATCHED_QOS)?,
    ]);
    if info.rosout {
        rows.push(row::<Log>(r, ROSOUT, ROSOUT_QOS)?);
    }
    Ok(rows)
}

fn subscribed(r: &NameResolver) -> Result<Vec<Row>, NameError> {
    use interface::*;
    Ok(vec![
        row::<Float64>(r, HOIST_LENGTH_CMD, COMMAND_QOS)?,
        row::<Float64>(r, DRAG_LENGTH_CMD, COMMAND_QOS)?,
        row::<Float64>(r, BOOM_AZIMUTH_CMD, COMMAND_QOS)?,
        row::<CommandMsg>(r, COMMAND, COMMAND_QOS)?,
        row::<Float64>(r, HOIST_TENSION_MEASURED, MEASURED_QOS)?,
        row::<Float64>(r, DRAG_TENSION_MEASURED, MEASURED_QOS)?,
    ])
}

/// `title`, then one aligned line per row (`widths`: name and type columns).
fn table(out: &mut String, title: &str, rows: &[Row], widths: (usize, usize)) {
    let (w, t) = widths;
    out.push_str(title);
    out.push('\n');
    for r in rows {
        out.push_str(&format!(
            "  {:<w$}  {:<t$}  {}\n",
            r.name, r.type_name, r.qos
        ));
    }
}

/// The banner text (several lines, each ending in a newline). Its first line is the node's
/// one-line summary: name, domain, rig, startup command, service mapping.
pub fn banner(info: &BannerInfo) -> Result<String, NameError> {
    let r = info.resolver;
    let s = info.settings;
    let mut out = format!(
        "{} up on DDS domain {}: rig '{}' ({}), settling the startup command hoist {:.4} m, \
         drag {:.4} m, azimuth {:.4} rad; services answer Fast DDS, Cyclone and basic clients \
         ({} wins a tie)\n",
        r.fully_qualified_node_name(),
        info.domain_id,
        s.rig.name,
        if s.rig_file.is_empty() {
            "embedded reference rig"
        } else {
            s.rig_file.as_str()
        },
        s.initial.hoist_length_m,
        s.initial.drag_length_m,
        s.initial.boom_azimuth_rad,
        s.service_mapping.as_str(),
    );
    let publishes = published(info)?;
    let subscribes = subscribed(r)?;
    let all = publishes.iter().chain(&subscribes);
    let widths = (
        all.clone().map(|x| x.name.len()).max().unwrap_or(0),
        all.map(|x| x.type_name.len()).max().unwrap_or(0),
    );
    table(
        &mut out,
        "publishes (latched: a late subscriber gets the last message; stream: volatile):",
        &publishes,
        widths,
    );
    table(&mut out, "subscribes:", &subscribes, widths);
    out.push_str(&format!(
        "service:\n  {}  {SETTLE_TYPE}\n",
        r.resolve_service(interface::SETTLE_SERVICE)?
    ));
    match &info.recording {
        Some(Ok(path)) => out.push_str(&format!("recording to {path}\n")),
        Some(Err(why)) => out.push_str(&format!("recording: no file ({why})\n")),
        None => out.push_str("not recording (record:=false)\n"),
    }
    let c = &s.initial;
    out.push_str(&format!(
        "try:\n  {}ros2 topic pub --once {} std_msgs/msg/Float64 \"{{data: {:.4}}}\"\n",
        domain_prefix(info.domain_id),
        r.resolve_topic(interface::DRAG_LENGTH_CMD)?,
        c.drag_length_m
    ));
    out.push_str(&format!(
        "  {}\n",
        dragline_cmd(r, info.domain_id, c.hoist_length_m, c.drag_length_m)?
    ));
    Ok(out)
}

/// `ROS_DOMAIN_ID=N ` for a domain other than 0, so a copied line reaches the node from any
/// shell.
fn domain_prefix(domain_id: u16) -> String {
    if domain_id == 0 {
        String::new()
    } else {
        format!("ROS_DOMAIN_ID={domain_id} ")
    }
}

/// The `dragline cmd` line that reaches the node `r` names on `domain_id` (with `--ros-args`
/// when its names are not the defaults).
pub fn dragline_cmd(
    r: &NameResolver,
    domain_id: u16,
    hoist_m: f64,
    drag_m: f64,
) -> Result<String, NameError> {
    let mut line = format!(
        "{}dragline cmd --hoist {hoist_m:.4} --drag {drag_m:.4}",
        domain_prefix(domain_id)
    );
    let ros = client_ros_args(r)?;
    if !ros.is_empty() {
        line.push_str(" --ros-args");
        for a in ros {
            line.push(' ');
            line.push_str(&a);
        }
    }
    Ok(line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::rcl::RosArgs;

    fn text(args: &[&str], domain_id: u16, recording: Option<Result<String, String>>) -> String {
        let r = RosArgs::parse(args)
            .expect("ROS arguments")
            .name_resolver(interface::NODE_NAME, interface::NAMESPACE)
            .expect("names");
        let mut settings = Settings::defaults("").expect("default settings");
        settings.initial.hoist_length_m = 8.001;
        settings.initial.drag_length_m = 4.29768;
        banner(&BannerInfo {
            resolver: &r,
            domain_id,
            settings: &settings,
            rosout: true,
            recording,
        })
        .expect("banner")
    }

    #[test]
    fn lists_topics_types_qos_and_the_two_commands() {
        let t = text(&[], 0, Some(Ok("bags/x.mcap".into())));
        assert!(
            t.starts_with("/dragline/dragline_equilibrium up on DDS domain 0: rig '"),
            "{t}"
        );
        let line = |needle: &str| {
            t.lines()
                .find(|l| l.contains(needle))
                .unwrap_or_else(|| panic!("{needle} not in\n{t}"))
                .to_owned()
        };
        for (topic, ty, qos) in [
            (
                "/dragline/state ",
                "dragline_msgs/msg/EquilibriumState",
                "latched",
            ),
            (
                "/dragline/tension/left_drag_chain ",
                "std_msgs/msg/Float64",
                "latched",
            ),
            (
                "/dragline/dragline_equilibrium/transient ",
                "dragline_msgs/msg/EquilibriumState",
                "stream",
            ),
            (
                "/dragline/drag_length_cmd ",
                "std_msgs/msg/Float64",
                "stream",
            ),
            ("/dragline/command ", "dragline_msgs/msg/Command", "stream"),
            ("/rosout ", "rcl_interfaces/msg/Log", "latched"),
        ] {
            let l = line(topic);
            assert!(l.contains(ty) && l.ends_with(qos), "{l}");
        }
        assert_eq!(t.matches("/dragline/tension/").count(), 9, "{t}");
        assert!(line("/dragline/dragline_equilibrium/settle").contains(SETTLE_TYPE));
        assert!(t.contains("recording to bags/x.mcap\n"));
        assert!(t.contains(
            "  ros2 topic pub --once /dragline/drag_length_cmd std_msgs/msg/Float64 \"{data: 4.2977}\"\n"
        ));
        assert!(
            t.ends_with("  dragline cmd --hoist 8.0010 --drag 4.2977\n"),
            "{t}"
        );
    }

    #[test]
    fn namespaces_remaps_and_domains_show_in_the_commands() {
        let t = text(
            &["-r", "__ns:=/x", "-r", "drag_length_cmd:=/drum/drag"],
            7,
            None,
        );
        assert!(t.starts_with("/x/dragline_equilibrium up on DDS domain 7:"));
        assert!(
            t.contains("  ROS_DOMAIN_ID=7 ros2 topic pub --once /drum/drag std_msgs/msg/Float64")
        );
        assert!(t.contains(
            "  ROS_DOMAIN_ID=7 dragline cmd --hoist 8.0010 --drag 4.2977 --ros-args -r __ns:=/x\n"
        ));
        assert!(t.contains("not recording"));
        assert!(t.contains("  /x/state "));
        let t = text(&[], 0, Some(Err("permission denied".into())));
        assert!(
            t.contains("recording: no file (permission denied)\n"),
            "{t}"
        );
    }
}
