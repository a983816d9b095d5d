//! What a reader tells about a file it could read only in part, or not as asked.

use std::fmt;

/// Something a [`crate::record::BagReader`] noticed but read past: the caller reports it and
/// goes on with what was recovered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BagWarning {
    /// No summary section: the file was not finished (crash, `kill -9`, full disk, or it is
    /// still being written). It is read from start to end instead of from its index.
    NoSummary,
    /// The summary section is present but could not be read.
    SummaryUnreadable {
        /// The MCAP library's reason.
        reason: String,
    },
    /// The file ends inside a record: everything up to the last complete chunk was read.
    Truncated {
        /// Roughly where reading stopped, in bytes from the start of the file.
        offset_bytes: u64,
        /// The file's size, in bytes.
        file_size_bytes: u64,
    },
    /// A record (or a chunk's checksum) is damaged: reading stopped there.
    Damaged {
        /// Roughly where reading stopped, in bytes from the start of the file.
        offset_bytes: u64,
        /// The MCAP library's reason.
        reason: String,
    },
    /// Reading the file failed (an I/O error of the operating system): reading stopped there.
    ReadFailed {
        /// Roughly where reading stopped, in bytes from the start of the file.
        offset_bytes: u64,
        /// The operating system's reason.
        reason: String,
    },
    /// A topic was asked for but the file has no such topic.
    UnknownTopic {
        /// The topic asked for.
        topic: String,
    },
    /// A topic was asked for with a type, but the file records it with another type; its
    /// messages are skipped.
    TypeMismatch {
        /// The topic.
        topic: String,
        /// The type asked for.
        expected: String,
        /// The type in the file.
        found: String,
    },
    /// A channel is not ROS 2 CDR with a `ros2msg` schema: ROS 2 tools cannot decode it.
    NotRos2Encoding {
        /// The topic.
        topic: String,
        /// Its message encoding (`cdr` expected).
        message_encoding: String,
        /// Its schema encoding (`ros2msg` expected; empty for no schema).
        schema_encoding: String,
    },
    /// A message refers to a channel that was never defined; such messages are skipped.
    UnknownChannel {
        /// The channel id in the message.
        channel_id: u16,
    },
    /// The header's profile is not `ros2`.
    NotRos2Profile {
        /// The profile found.
        profile: String,
    },
    /// A metadata record listed in the summary could not be read.
    MetadataUnreadable {
        /// The metadata record's name.
        name: String,
        /// Why.
        reason: String,
    },
}

impl fmt::Display for BagWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BagWarning::NoSummary => write!(
                f,
                "no summary section (the file was not finished: crash, kill, full disk, or still \
                 being written); reading it from start to end"
            ),
            BagWarning::SummaryUnreadable { reason } => {
                write!(f, "summary section unreadable ({reason}); reading the file from start to end")
            }
            BagWarning::Truncated {
                offset_bytes,
                file_size_bytes,
            } => write!(
                f,
                "file ends inside a record (read {offset_bytes} of {file_size_bytes} bytes): \
                 recovered everything up to the last complete chunk"
            ),
            BagWarning::Damaged {
                offset_bytes,
                reason,
            } => write!(
                f,
                "damaged record near byte {offset_bytes} ({reason}): stopped there, keeping \
                 everything before it"
            ),
            BagWarning::ReadFailed {
                offset_bytes,
                reason,
            } => write!(f, "read error near byte {offset_bytes} ({reason}): stopped there"),
            BagWarning::UnknownTopic { topic } => write!(f, "topic {topic} is not in this bag"),
            BagWarning::TypeMismatch {
                topic,
                expected,
                found,
            } => write!(
                f,
                "topic {topic} has type {found} in this bag, not {expected}: its messages are skipped"
            ),
            BagWarning::NotRos2Encoding {
                topic,
                message_encoding,
                schema_encoding,
            } => write!(
                f,
                "topic {topic} is encoded as `{message_encoding}` with a `{schema_encoding}` \
                 schema, not ROS 2 `cdr` with `ros2msg`"
            ),
            BagWarning::UnknownChannel { channel_id } => write!(
                f,
                "messages refer to undefined channel {channel_id}: skipped"
            ),
            BagWarning::NotRos2Profile { profile } => {
                write!(f, "MCAP profile is `{profile}`, not `ros2`")
            }
            BagWarning::MetadataUnreadable { name, reason } => {
                write!(f, "metadata record `{name}` unreadable: {reason}")
            }
        }
    }
}
