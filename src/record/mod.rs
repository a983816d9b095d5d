//! MCAP recording and reading, the way rosbag2's MCAP storage does it (`ros2` profile,
//! `ros2msg` schemas, `cdr` messages, zstd chunks, summary and indexes).
//!
//! - [`BagWriter`] writes one file (or any `Write + Seek` sink); [`Recorder`] runs one on its own thread behind a bounded
//!   queue fed by cheap [`RecorderHandle`]s, flushes chunks on a timer, rolls files over by
//!   size and duration, and reports drops and disk errors through [`RecorderStatus`].
//! - [`BagReader`] lists a file's topics ([`BagInfo`], as `ros2 bag info`) and iterates its
//!   messages ([`BagMessages`]), recovering a truncated file up to its last complete chunk and
//!   every intact chunk around a damaged one.

mod chunk;
mod config;
mod damage;
mod error;
mod info;
mod naming;
mod qos;
mod queue;
mod reader;
mod recorder;
pub mod rosbag2;
mod scan;
mod status;
mod topic;
pub mod type_hash;
mod warning;
mod writer;
mod writer_task;

pub use config::RecorderConfig;
pub use damage::BagDamage;
pub use error::{DropReason, RecordError};
pub use info::{BagInfo, BagMetadata, TopicSummary};
pub use naming::{bag_file_path, run_stem, UtcTime};
pub use qos::{
    offered_qos_profiles_yaml, Durability, History, Liveliness, QosProfile, QosYamlStyle,
    Reliability, RmwTime,
};
pub use reader::{BagMessage, BagMessages, BagReader, TopicFilter};
pub use recorder::{Recorder, RecorderHandle};
pub use status::{RecorderState, RecorderStatus};
pub use topic::{
    definition_text, BagTopic, TopicInfo, CDR_MESSAGE_ENCODING, DEFINITION_SEPARATOR,
    OFFERED_QOS_PROFILES_KEY, ROS2IDL_SCHEMA_ENCODING, ROS2MSG_SCHEMA_ENCODING,
};
pub use warning::BagWarning;
pub use writer::{BagWriteOptions, BagWriter, ChannelId, WrittenFile, ROS2_PROFILE};
