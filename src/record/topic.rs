//! What the recorder needs to know about a topic: name, type, definition text and offered QoS.

use std::sync::Arc;

/// The line rosbag2 puts between the definitions of nested types: exactly 80 `=`.
pub const DEFINITION_SEPARATOR: &str =
    "================================================================================";

/// A topic as it is written to the bag: one MCAP schema per type, one channel per topic.
///
/// Build it once per topic and share it (`Arc`) with every
/// [`crate::record::RecorderHandle::record`] call; the writer thread matches topics by
/// `(topic, type_name)`, so the definition and QoS of the first registration win.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TopicInfo {
    /// Fully qualified topic name, e.g. `/dragline/state`.
    pub topic: String,
    /// ROS 2 type name `pkg/msg/Type`, e.g. `std_msgs/msg/Float64` (the MCAP schema name).
    pub type_name: String,
    /// Full `ros2msg` definition text: the type's `.msg`, then each nested type after a
    /// [`DEFINITION_SEPARATOR`] line and a `MSG: pkg/Type` line (see [`definition_text`]).
    pub definition: String,
    /// rosbag2's `offered_qos_profiles` YAML (see [`crate::record::offered_qos_profiles_yaml`]).
    pub offered_qos_profiles: String,
}

impl TopicInfo {
    /// A shareable topic description.
    pub fn new(
        topic: impl Into<String>,
        type_name: impl Into<String>,
        definition: impl Into<String>,
        offered_qos_profiles: impl Into<String>,
    ) -> Arc<Self> {
        Arc::new(TopicInfo {
            topic: topic.into(),
            type_name: type_name.into(),
            definition: definition.into(),
            offered_qos_profiles: offered_qos_profiles.into(),
        })
    }
}

/// Concatenates a type's `.msg` text and its nested types' texts the way rosbag2's MCAP storage
/// does: `root`, then for each `(name, text)` a newline, a line of 80 `=`, `MSG: name` and the
/// text. `name` is written as given (`geometry_msgs/Pose` or `geometry_msgs/msg/Pose`); list each
/// nested type once, depth first, in the order rosbag2 would (sorted within each level).
pub fn definition_text(root: &str, nested: &[(&str, &str)]) -> String {
    let mut out = String::from(root);
    for (name, text) in nested {
        out.push('\n');
        out.push_str(DEFINITION_SEPARATOR);
        out.push_str("\nMSG: ");
        out.push_str(name);
        out.push('\n');
        out.push_str(text);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separator_is_exactly_eighty_equals_signs() {
        assert_eq!(DEFINITION_SEPARATOR.len(), 80);
        assert!(DEFINITION_SEPARATOR.chars().all(|c| c == '='));
    }

    #[test]
    fn nested_definitions_follow_separator_and_msg_line() {
        let text = definition_text("Point p\n", &[("geometry_msgs/Point", "float64 x\n")]);
        let expected =
            format!("Point p\n\n{DEFINITION_SEPARATOR}\nMSG: geometry_msgs/Point\nfloat64 x\n");
        assert_eq!(text, expected);
    }
}
