//! Topics on both sides of a bag: [`TopicInfo`] (what the recorder needs to know about a topic:
//! name, type, definition text and offered QoS) and [`BagTopic`] (a channel as read back), with
//! the ROS 2 encodings both sides agree on. The writer, the reader and the bag summary all
//! import it, so it sits below them.

use std::sync::Arc;

use crate::record::type_hash::rihs01;

/// Schema encoding of ROS 2 `.msg` definitions.
pub const ROS2MSG_SCHEMA_ENCODING: &str = "ros2msg";
/// Schema encoding of ROS 2 IDL definitions (rosbag2 writes it for types it has as `.idl`).
pub const ROS2IDL_SCHEMA_ENCODING: &str = "ros2idl";
/// Message encoding of ROS 2 serialized messages (XCDR1 with the 4-byte encapsulation header).
pub const CDR_MESSAGE_ENCODING: &str = "cdr";
/// The channel metadata key rosbag2 stores each topic's offered QoS under.
pub const OFFERED_QOS_PROFILES_KEY: &str = "offered_qos_profiles";
/// The channel metadata key rosbag2 stores each topic's type hash (`RIHS01_...`) under.
pub const TOPIC_TYPE_HASH_KEY: &str = "topic_type_hash";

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
    /// The schema's encoding: [`ROS2MSG_SCHEMA_ENCODING`] or [`ROS2IDL_SCHEMA_ENCODING`].
    pub schema_encoding: String,
    /// The schema's text. `ros2msg`: the type's `.msg`, then each nested type after a
    /// [`DEFINITION_SEPARATOR`] line and a `MSG: pkg/Type` line (see [`definition_text`]);
    /// `ros2idl`: each type after the separator and `IDL: pkg/sub/Type`.
    pub definition: String,
    /// rosbag2's `offered_qos_profiles` YAML (see [`crate::record::offered_qos_profiles_yaml`]).
    pub offered_qos_profiles: String,
    /// The channel's `topic_type_hash` (`RIHS01_...`), if it has one.
    pub type_hash: Option<String>,
}

impl TopicInfo {
    /// A shareable topic description.
    pub fn new(
        topic: impl Into<String>,
        type_name: impl Into<String>,
        definition: impl Into<String>,
        offered_qos_profiles: impl Into<String>,
    ) -> Arc<Self> {
        let (type_name, definition) = (type_name.into(), definition.into());
        // As rosbag2 Jazzy's MCAP plugin does, for message types. A service's request or
        // reply recorded as a topic gets none: rosbag2 records services as service events,
        // and a reader that checks hashes (rosbags) cannot compute one for `pkg/srv/T_Request`
        // and would refuse the whole bag. A definition that cannot be hashed (not one of
        // ours) leaves the key out rather than stopping the recording.
        let type_hash = if type_name.contains("/msg/") {
            rihs01(&type_name, &definition).ok()
        } else {
            None
        };
        TopicInfo::with_schema(
            topic,
            type_name,
            ROS2MSG_SCHEMA_ENCODING,
            definition,
            type_hash,
            offered_qos_profiles,
        )
    }

    /// A shareable topic description with its schema as given.
    pub fn with_schema(
        topic: impl Into<String>,
        type_name: impl Into<String>,
        schema_encoding: impl Into<String>,
        definition: impl Into<String>,
        type_hash: Option<String>,
        offered_qos_profiles: impl Into<String>,
    ) -> Arc<Self> {
        Arc::new(TopicInfo {
            topic: topic.into(),
            type_name: type_name.into(),
            schema_encoding: schema_encoding.into(),
            definition: definition.into(),
            offered_qos_profiles: offered_qos_profiles.into(),
            type_hash,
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

/// A topic (MCAP channel) of a bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagTopic {
    /// The MCAP channel id (per file).
    pub channel_id: u16,
    /// Topic name.
    pub topic: String,
    /// Type name (the schema name), e.g. `std_msgs/msg/Float64`; empty without a schema.
    pub type_name: String,
    /// Message encoding, `cdr` for ROS 2.
    pub message_encoding: String,
    /// Schema encoding, `ros2msg` for ROS 2 `.msg` definitions.
    pub schema_encoding: String,
    /// The full definition text from the schema.
    pub definition: String,
    /// The `offered_qos_profiles` YAML, if the channel has it.
    pub offered_qos_profiles: Option<String>,
    /// The `topic_type_hash` (`RIHS01_...`), if the channel has it.
    pub type_hash: Option<String>,
}

impl BagTopic {
    /// True for a ROS 2 channel: `cdr` messages with a `ros2msg` or `ros2idl` schema.
    pub fn is_ros2(&self) -> bool {
        self.message_encoding == CDR_MESSAGE_ENCODING
            && [ROS2MSG_SCHEMA_ENCODING, ROS2IDL_SCHEMA_ENCODING]
                .contains(&self.schema_encoding.as_str())
    }

    pub(crate) fn from_parts(
        channel: &mcap::records::Channel,
        schema: Option<&SchemaParts>,
    ) -> Self {
        BagTopic {
            channel_id: channel.id,
            topic: channel.topic.clone(),
            type_name: schema.map(|s| s.name.clone()).unwrap_or_default(),
            message_encoding: channel.message_encoding.clone(),
            schema_encoding: schema.map(|s| s.encoding.clone()).unwrap_or_default(),
            definition: schema
                .map(|s| String::from_utf8_lossy(&s.data).into_owned())
                .unwrap_or_default(),
            offered_qos_profiles: channel.metadata.get(OFFERED_QOS_PROFILES_KEY).cloned(),
            type_hash: channel.metadata.get(TOPIC_TYPE_HASH_KEY).cloned(),
        }
    }

    pub(crate) fn from_summary(channel: &mcap::Channel<'_>) -> Self {
        let schema = channel.schema.as_ref().map(|s| SchemaParts {
            name: s.name.clone(),
            encoding: s.encoding.clone(),
            data: s.data.to_vec(),
        });
        let record = mcap::records::Channel {
            id: channel.id,
            schema_id: channel.schema.as_ref().map_or(0, |s| s.id),
            topic: channel.topic.clone(),
            message_encoding: channel.message_encoding.clone(),
            metadata: channel.metadata.clone(),
        };
        BagTopic::from_parts(&record, schema.as_ref())
    }
}

/// A schema as read from a file, before it is joined to its channels.
pub(crate) struct SchemaParts {
    /// Type name, e.g. `std_msgs/msg/Float64`.
    pub(crate) name: String,
    /// Schema encoding, e.g. `ros2msg`.
    pub(crate) encoding: String,
    /// The definition text, as bytes.
    pub(crate) data: Vec<u8>,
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
