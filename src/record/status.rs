//! [`RecorderStatus`]: what the recorder reports to the node (for `/rosout` and diagnostics).

use std::path::PathBuf;
use std::sync::Arc;

use crate::record::error::RecordError;

/// The recorder's state.
#[derive(Debug, Clone)]
pub enum RecorderState {
    /// Writing to [`RecorderStatus::current_file`].
    Recording,
    /// No file can be written (unwritable directory, full disk, ...): incoming messages are
    /// counted in [`RecorderStatus::dropped_write_failure`]; a new file is tried every
    /// `retry_interval_secs`.
    Failed(Arc<RecordError>),
    /// [`crate::record::Recorder::finish`] has run (or the writer thread is gone).
    Finished,
}

/// A snapshot of the recorder's counters. Every message handed to
/// [`crate::record::RecorderHandle::record`] ends up in exactly one of: written (then flushed
/// or still pending), `dropped_queue_full`, `dropped_write_failure`, `dropped_stopped`, or still
/// queued (`queue_len_messages`).
#[derive(Debug, Clone)]
pub struct RecorderStatus {
    /// The state.
    pub state: RecorderState,
    /// The file being written, if any.
    pub current_file: Option<PathBuf>,
    /// Every file of this run so far (finished ones and the current one), oldest first.
    pub files: Vec<PathBuf>,
    /// Messages accepted into the queue.
    pub messages_queued: u64,
    /// Messages handed to the MCAP writer (all files).
    pub messages_written: u64,
    /// Messages in chunks flushed to the operating system (all files): what survives a
    /// `kill -9` now.
    pub messages_flushed: u64,
    /// Bytes written to bag files so far (all files).
    pub bytes_written: u64,
    /// Messages waiting in the queue now.
    pub queue_len_messages: usize,
    /// Queue capacity, in messages.
    pub queue_capacity_messages: usize,
    /// Messages refused because the queue was full (the disk did not keep up).
    pub dropped_queue_full: u64,
    /// Messages lost to a write failure: those in the chunk that could not be written, and
    /// those that arrived while no file could be written.
    pub dropped_write_failure: u64,
    /// Messages refused because the recorder had stopped.
    pub dropped_stopped: u64,
    /// Files rolled over (by size or duration).
    pub rollovers: u64,
    /// The latest error, if any (kept after recovery, for the record).
    pub last_error: Option<Arc<RecordError>>,
    /// How many errors have occurred.
    pub error_count: u64,
}

impl RecorderStatus {
    /// Every message lost so far, whatever the reason.
    pub fn dropped_total(&self) -> u64 {
        self.dropped_queue_full + self.dropped_write_failure + self.dropped_stopped
    }

    /// True while recording and nothing has been lost.
    pub fn is_healthy(&self) -> bool {
        matches!(self.state, RecorderState::Recording) && self.dropped_total() == 0
    }

    /// One line for `/rosout` or a diagnostics message, e.g.
    /// `recording to bags/x_0.mcap: 1200 written, 0 dropped, queue 3/10000`.
    pub fn summary_line(&self) -> String {
        let what = match &self.state {
            RecorderState::Recording => match &self.current_file {
                Some(p) => format!("recording to {}", p.display()),
                None => "recording".to_string(),
            },
            RecorderState::Failed(err) => format!("NOT recording ({err})"),
            RecorderState::Finished => "finished".to_string(),
        };
        format!(
            "{what}: {} written, {} flushed, {} dropped (queue full {}, write failure {}, \
             stopped {}), queue {}/{}",
            self.messages_written,
            self.messages_flushed,
            self.dropped_total(),
            self.dropped_queue_full,
            self.dropped_write_failure,
            self.dropped_stopped,
            self.queue_len_messages,
            self.queue_capacity_messages
        )
    }
}
