//! [`RecorderConfig`]: how and where the recorder writes, read by its handle (queue size) and
//! its writer thread (files, flushing, rollover, retries).

use std::path::PathBuf;

use crate::record::error::RecordError;
use crate::record::writer::BagWriteOptions;

/// How and where to record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecorderConfig {
    /// Directory under which each run gets its bag directory, as rosbag2 lays one out:
    /// `{directory}/{prefix}_{UTC start}/` holding the run's `.mcap` files and, once the run
    /// is finished, `metadata.yaml` (`record::rosbag2`). Created if missing. Default `./bags`.
    pub directory: PathBuf,
    /// Name prefix: the run directory is `{prefix}_{UTC start}` and its files
    /// `{prefix}_{UTC start}_{index}.mcap`. Default `dragline`.
    pub file_prefix: String,
    /// Queue capacity, in messages. Default 10 000 (about 10 s of the node's output at 1 kHz).
    pub queue_capacity_messages: usize,
    /// The open chunk is flushed to the operating system at least this often, in s: a crash
    /// loses at most this much. Default 1 s.
    pub flush_interval_secs: f64,
    /// Roll over to a new file once a file reaches this size, in bytes; 0 for no limit. Files
    /// end at the first chunk boundary past the limit. Default 1 GiB.
    pub max_file_bytes: u64,
    /// Roll over once a file spans this much log time, in s; 0 for no limit. Default 0.
    pub max_file_duration_secs: f64,
    /// After a write failure, a new file is tried this often, in s. Default 5 s.
    pub retry_interval_secs: f64,
    /// File layout (chunk size, compression level, fsync). `create_new` is always on: the
    /// recorder never overwrites a file.
    pub write: BagWriteOptions,
}

impl Default for RecorderConfig {
    fn default() -> Self {
        RecorderConfig {
            directory: PathBuf::from("./bags"),
            file_prefix: "dragline".to_string(),
            queue_capacity_messages: 10_000,
            flush_interval_secs: 1.0,
            max_file_bytes: 1024 * 1024 * 1024,
            max_file_duration_secs: 0.0,
            retry_interval_secs: 5.0,
            write: BagWriteOptions::default(),
        }
    }
}

impl RecorderConfig {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), RecordError> {
        let invalid = |field: &'static str, reason: &str| RecordError::InvalidConfig {
            field,
            reason: reason.to_string(),
        };
        if self.queue_capacity_messages == 0 {
            return Err(invalid("queue_capacity_messages", "must be at least 1"));
        }
        if !(self.flush_interval_secs.is_finite() && self.flush_interval_secs > 0.0) {
            return Err(invalid(
                "flush_interval_secs",
                "must be a positive number of seconds",
            ));
        }
        if !(self.max_file_duration_secs.is_finite() && self.max_file_duration_secs >= 0.0) {
            return Err(invalid(
                "max_file_duration_secs",
                "must be 0 (no limit) or a positive number of seconds",
            ));
        }
        if !(self.retry_interval_secs.is_finite() && self.retry_interval_secs > 0.0) {
            return Err(invalid(
                "retry_interval_secs",
                "must be a positive number of seconds",
            ));
        }
        if self.file_prefix.is_empty() || self.file_prefix.contains(['/', '\\']) {
            return Err(invalid(
                "file_prefix",
                "must be a non-empty file name without slashes",
            ));
        }
        if self.write.chunk_size_bytes == 0 {
            return Err(invalid("write.chunk_size_bytes", "must be at least 1"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_their_field() {
        assert!(RecorderConfig::default().validate().is_ok());
        let bad = [
            RecorderConfig {
                queue_capacity_messages: 0,
                ..RecorderConfig::default()
            },
            RecorderConfig {
                flush_interval_secs: f64::NAN,
                ..RecorderConfig::default()
            },
            RecorderConfig {
                max_file_duration_secs: -1.0,
                ..RecorderConfig::default()
            },
            RecorderConfig {
                file_prefix: "a/b".to_string(),
                ..RecorderConfig::default()
            },
        ];
        let fields: Vec<&str> = bad
            .iter()
            .map(|c| match c.validate() {
                Err(RecordError::InvalidConfig { field, .. }) => field,
                other => panic!("expected InvalidConfig, got {other:?}"),
            })
            .collect();
        assert_eq!(
            fields,
            [
                "queue_capacity_messages",
                "flush_interval_secs",
                "max_file_duration_secs",
                "file_prefix"
            ]
        );
    }
}
