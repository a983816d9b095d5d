//! What a reader tells about a file it could read only in part, or not as asked.

use std::fmt;

/// Something a [`crate::record::BagReader`] noticed but read past: the caller reports it and
/// goes on with what was recovered.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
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
    /// A record is damaged and no intact chunk follows it: reading stopped there.
    Damaged {
        /// Where the damaged record starts, in bytes from the start of the file.
        offset_bytes: u64,
        /// What is wrong with it.
        reason: String,
    },
    /// A chunk is damaged (its CRC does not match, its lengths disagree, it does not
    /// decompress): its messages are lost, reading went on after it.
    CorruptChunk {
        /// Where the chunk record starts, in bytes from the start of the file.
        offset_bytes: u64,
        /// What is wrong with it.
        reason: String,
        /// The messages it held, from the message indexes after it (`None`: unknown).
        lost_messages: Option<u64>,
    },
    /// A chunk is intact but its record's length field is damaged: it was read by the lengths
    /// inside it.
    ChunkLengthDamaged {
        /// Where the chunk record starts, in bytes from the start of the file.
        offset_bytes: u64,
        /// The record length its length field gives (prefix included), bytes.
        recorded_bytes: u64,
        /// Its length by the fields inside it (prefix included), bytes.
        actual_bytes: u64,
    },
    /// A record could not be read; reading went on at the next intact chunk, skipping the
    /// bytes between (or, when a length field before the record led there, at the first chunk
    /// after the last one read).
    Skipped {
        /// Where the unreadable record starts, in bytes from the start of the file.
        offset_bytes: u64,
        /// Where the next intact chunk starts, in bytes from the start of the file.
        resumed_at_bytes: u64,
        /// What is wrong with the record.
        reason: String,
    },
    /// The summary counts messages that reading the file did not find (they were in damaged
    /// chunks or skipped bytes).
    MessagesLost {
        /// Messages not recovered.
        lost: u64,
        /// Messages the summary's statistics count.
        total: u64,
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

impl BagWarning {
    /// True when reading stopped before the end of the data (truncation, damage with nothing
    /// intact after it, a read error).
    pub fn is_stop(&self) -> bool {
        matches!(
            self,
            BagWarning::Truncated { .. }
                | BagWarning::Damaged { .. }
                | BagWarning::ReadFailed { .. }
        )
    }

    /// True when part of the file's data could not be read (messages may be lost).
    pub fn is_damage(&self) -> bool {
        self.is_stop()
            || matches!(
                self,
                BagWarning::CorruptChunk { .. }
                    | BagWarning::ChunkLengthDamaged { .. }
                    | BagWarning::Skipped { .. }
                    | BagWarning::MessagesLost { .. }
            )
    }

    /// Where the damaged chunk or record starts, bytes from the start of the file, for a
    /// warning about damage found in the data (not a truncation or a read error).
    pub fn damage_offset_bytes(&self) -> Option<u64> {
        match self {
            BagWarning::Damaged { offset_bytes, .. }
            | BagWarning::CorruptChunk { offset_bytes, .. }
            | BagWarning::ChunkLengthDamaged { offset_bytes, .. }
            | BagWarning::Skipped { offset_bytes, .. } => Some(*offset_bytes),
            _ => None,
        }
    }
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
            } if offset_bytes == file_size_bytes => write!(
                f,
                "file ends after {file_size_bytes} bytes without its data end record: \
                 recovered every complete chunk"
            ),
            BagWarning::Truncated {
                offset_bytes,
                file_size_bytes,
            } => write!(
                f,
                "file ends inside a record (the one at byte {offset_bytes} of {file_size_bytes}): \
                 recovered everything up to the last complete chunk"
            ),
            BagWarning::Damaged {
                offset_bytes,
                reason,
            } => write!(
                f,
                "damaged record at byte {offset_bytes} ({reason}) and no intact chunk after it: \
                 stopped there, keeping everything before it"
            ),
            BagWarning::CorruptChunk {
                offset_bytes,
                reason,
                lost_messages,
            } => {
                write!(f, "damaged chunk at byte {offset_bytes} ({reason}): skipped")?;
                match lost_messages {
                    Some(n) => write!(f, ", its {n} messages lost"),
                    None => write!(f, ", its messages lost"),
                }
            }
            BagWarning::ChunkLengthDamaged {
                offset_bytes,
                recorded_bytes,
                actual_bytes,
            } => write!(
                f,
                "chunk at byte {offset_bytes} has a damaged length field ({recorded_bytes} bytes \
                 instead of {actual_bytes}): read by the lengths inside it, nothing lost"
            ),
            BagWarning::Skipped {
                offset_bytes,
                resumed_at_bytes,
                reason,
            } if resumed_at_bytes < offset_bytes => write!(
                f,
                "damaged record near byte {offset_bytes} ({reason}): a length field before it \
                 was wrong; read on from the intact chunk at byte {resumed_at_bytes}"
            ),
            BagWarning::Skipped {
                offset_bytes,
                resumed_at_bytes,
                reason,
            } => write!(
                f,
                "damaged record at byte {offset_bytes} ({reason}): skipped {} bytes to the \
                 intact chunk at byte {resumed_at_bytes}",
                resumed_at_bytes.saturating_sub(*offset_bytes)
            ),
            BagWarning::MessagesLost { lost, total } => write!(
                f,
                "{lost} of the {total} messages the summary counts are in damaged parts of the \
                 file and were not recovered"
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
