//! [`WriterTask`]: the recorder's writer thread. It drains the queue, writes the bag files
//! (one [`BagWriter`] at a time), flushes chunks on a timer, rolls files over by size and
//! duration, retries after a write failure, and publishes what it did for the status.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, RecvTimeoutError, TryRecvError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::record::config::RecorderConfig;
use crate::record::error::RecordError;
use crate::record::naming::{bag_file_path, run_stem};
use crate::record::queue::{lock, QueuedMessage, Request, Shared, WriterSide};
use crate::record::rosbag2::RunMetadata;
use crate::record::status::RecorderState;
use crate::record::topic::TopicInfo;
use crate::record::writer::{BagWriter, ChannelId};

/// Messages taken from the queue per round before the status is published.
const BATCH_MESSAGES: usize = 1024;
/// Tries at a free file name before giving up (two runs started in the same second, ...).
const NAME_ATTEMPTS: u32 = 100;

/// A topic known to the writer thread, across files.
struct TopicState {
    info: Arc<TopicInfo>,
    /// Sequence number of the topic's next message (continues across files).
    next_sequence: u32,
    /// Its channel in the current file.
    channel: Option<ChannelId>,
}

/// The writer thread's state.
pub(crate) struct WriterTask {
    config: RecorderConfig,
    start_unix_ns: u64,
    /// The run's directory and file stem, once the first file is opened.
    run: Option<(PathBuf, String)>,
    next_index: u32,
    rx: Receiver<Request>,
    shared: Arc<Shared>,
    current: Option<BagWriter>,
    topics: HashMap<String, Vec<TopicState>>,
    metadata: Vec<(String, BTreeMap<String, String>)>,
    /// When the oldest message not yet flushed was written.
    oldest_pending: Option<Instant>,
    failed_at: Option<Instant>,
    side: WriterSide,
    /// Written / flushed / bytes of the files already closed.
    closed_written: u64,
    closed_flushed: u64,
    closed_bytes: u64,
}

impl WriterTask {
    /// The writer thread's state before its first file; `rx` is the queue's receiving end.
    pub(crate) fn new(
        config: RecorderConfig,
        start_unix_ns: u64,
        rx: Receiver<Request>,
        shared: Arc<Shared>,
    ) -> Self {
        let side = lock(&shared.writer).clone();
        WriterTask {
            config,
            start_unix_ns,
            run: None,
            next_index: 0,
            rx,
            shared,
            current: None,
            topics: HashMap::new(),
            metadata: Vec::new(),
            oldest_pending: None,
            failed_at: None,
            side,
            closed_written: 0,
            closed_flushed: 0,
            closed_bytes: 0,
        }
    }

    /// The thread's body: writes until [`Request::Finish`], then finishes the current file.
    pub(crate) fn run(mut self) -> Result<(), Arc<RecordError>> {
        loop {
            let timeout = self
                .next_deadline()
                .saturating_duration_since(Instant::now());
            let first = match self.rx.recv_timeout(timeout) {
                Ok(command) => Some(command),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => break,
            };
            let mut finish = false;
            if let Some(command) = first {
                finish = self.handle(command);
                let mut taken = 1;
                while !finish && taken < BATCH_MESSAGES {
                    match self.rx.try_recv() {
                        Ok(command) => finish = self.handle(command),
                        Err(_) => break,
                    }
                    taken += 1;
                }
            }
            self.housekeeping();
            self.publish();
            if finish {
                break;
            }
        }
        self.shutdown()
    }

    /// Handles one command; true for [`Request::Finish`].
    fn handle(&mut self, command: Request) -> bool {
        match command {
            Request::Message(message) => {
                self.shared.queue_len.fetch_sub(1, Ordering::Relaxed);
                self.write_message(message);
                false
            }
            Request::Wake => {
                // Metadata set before the messages that follow it in the queue goes first.
                self.apply_metadata();
                false
            }
            Request::Finish => true,
        }
    }

    fn next_deadline(&self) -> Instant {
        let now = Instant::now();
        let flush = Duration::from_secs_f64(self.config.flush_interval_secs);
        let mut deadline = now + flush;
        if let Some(t) = self.oldest_pending {
            deadline = deadline.min(t + flush);
        }
        if let Some(t) = self.failed_at {
            deadline = deadline.min(t + Duration::from_secs_f64(self.config.retry_interval_secs));
        }
        deadline
    }

    fn housekeeping(&mut self) {
        self.apply_metadata();
        if let Some(t) = self.oldest_pending {
            if t.elapsed().as_secs_f64() >= self.config.flush_interval_secs {
                self.flush();
            }
        }
        if self.current.is_none() {
            let due = self
                .failed_at
                .is_none_or(|t| t.elapsed().as_secs_f64() >= self.config.retry_interval_secs);
            if due {
                self.open_next_file();
            }
        }
    }

    /// Writes metadata set through a handle since the last round.
    fn apply_metadata(&mut self) {
        if !self.shared.metadata_dirty.swap(false, Ordering::SeqCst) {
            return;
        }
        let pending = std::mem::take(&mut *lock(&self.shared.pending_metadata));
        for (name, entries) in pending {
            self.metadata.retain(|(n, _)| *n != name);
            if let Some(w) = &mut self.current {
                if let Err(err) = w.write_metadata(&name, &entries) {
                    self.fail(err, 0);
                }
            }
            self.metadata.push((name, entries));
        }
        self.note_flushes();
    }

    fn flush(&mut self) {
        if let Some(w) = &mut self.current {
            if let Err(err) = w.flush() {
                let _ = self.fail(err, 0);
            }
        }
        self.note_flushes();
    }

    /// Clears the flush timer when nothing is pending (the writer flushes at the chunk size).
    fn note_flushes(&mut self) {
        match &self.current {
            Some(w) if w.messages_pending() > 0 => {}
            _ => self.oldest_pending = None,
        }
    }

    fn write_message(&mut self, message: QueuedMessage) {
        if self.should_roll(message.log_time_ns) {
            self.roll();
        }
        let Some(writer) = &mut self.current else {
            self.side.dropped_write_failure += 1;
            return;
        };
        let states = self.topics.entry(message.topic.topic.clone()).or_default();
        let index = match states
            .iter()
            .position(|s| s.info.type_name == message.topic.type_name)
        {
            Some(i) => i,
            None => {
                states.push(TopicState {
                    info: Arc::clone(&message.topic),
                    next_sequence: 0,
                    channel: None,
                });
                states.len() - 1
            }
        };
        let state = &mut states[index];
        let channel = match state.channel {
            Some(c) => c,
            None => match writer.add_topic(&state.info) {
                Ok(c) => {
                    state.channel = Some(c);
                    c
                }
                Err(err) => {
                    let _ = self.fail(err, 1);
                    return;
                }
            },
        };
        let sequence = state.next_sequence;
        state.next_sequence = state.next_sequence.wrapping_add(1);
        let before = writer.messages_written();
        match writer.write(
            channel,
            sequence,
            message.log_time_ns,
            message.publish_time_ns,
            &message.data,
        ) {
            Ok(()) => {
                if writer.messages_pending() == 0 {
                    self.oldest_pending = None;
                } else if self.oldest_pending.is_none() {
                    self.oldest_pending = Some(Instant::now());
                }
            }
            Err(err) => {
                let unaccepted = u64::from(writer.messages_written() == before);
                let _ = self.fail(err, unaccepted);
            }
        }
    }

    fn should_roll(&self, log_time_ns: u64) -> bool {
        let Some(w) = &self.current else {
            return false;
        };
        if self.config.max_file_bytes > 0 && w.size_bytes() >= self.config.max_file_bytes {
            return true;
        }
        if self.config.max_file_duration_secs > 0.0 {
            if let Some(first) = w.first_log_time_ns() {
                let span_secs = log_time_ns.saturating_sub(first) as f64 * 1e-9;
                return span_secs >= self.config.max_file_duration_secs;
            }
        }
        false
    }

    /// Opens the next file, re-registering every topic and metadata record, then finishes the
    /// current one (summary): there is always a file open, and the message that triggered the
    /// roll-over goes to the new file.
    fn roll(&mut self) {
        if let Some(w) = &mut self.current {
            if let Err(err) = w.flush() {
                // The error is in the status; the next file is opened regardless.
                let _ = self.fail(err, 0);
            }
        }
        let old = self.current.take();
        self.oldest_pending = None;
        let opened = self.open_next_file();
        if let Some(old) = old {
            let _ = self.finish_writer(old);
        }
        if opened {
            self.side.rollovers += 1;
        }
    }

    /// Flushes and finishes the current file (summary), if any.
    fn close_current(&mut self) -> Result<(), Arc<RecordError>> {
        if let Some(w) = &mut self.current {
            if let Err(err) = w.flush() {
                return Err(self.fail(err, 0));
            }
        }
        let Some(writer) = self.current.take() else {
            return Ok(());
        };
        self.oldest_pending = None;
        self.side.current_file = None;
        self.finish_writer(writer)
    }

    /// Writes the summary of a flushed file and adds it to the closed files' counts.
    fn finish_writer(&mut self, writer: BagWriter) -> Result<(), Arc<RecordError>> {
        self.closed_written += writer.messages_written();
        self.closed_flushed += writer.messages_flushed();
        let bytes_before_summary = writer.size_bytes();
        match writer.finish() {
            Ok(file) => {
                self.closed_bytes += file.size_bytes;
                Ok(())
            }
            Err(err) => {
                // Every message was flushed before: only the summary is missing.
                self.closed_bytes += bytes_before_summary;
                let err = Arc::new(err);
                self.record_error(Arc::clone(&err));
                Err(err)
            }
        }
    }

    /// Opens the next file of the run (creating the directory), registers every known topic
    /// and writes the metadata. On failure the state becomes [`RecorderState::Failed`].
    pub(crate) fn open_next_file(&mut self) -> bool {
        match self.try_open() {
            Ok(writer) => {
                self.side.files.push(writer.path().to_path_buf());
                self.side.current_file = Some(writer.path().to_path_buf());
                self.side.state = RecorderState::Recording;
                self.current = Some(writer);
                self.failed_at = None;
                true
            }
            Err(err) => {
                self.failed_at = Some(Instant::now());
                let err = Arc::new(err);
                self.side.state = RecorderState::Failed(Arc::clone(&err));
                self.record_error(err);
                false
            }
        }
    }

    /// The run's directory and file stem, `{directory}/{prefix}_{UTC start}` (with `-N`
    /// added if another run started in the same second), created on the first call.
    fn run_dir(&mut self) -> Result<(PathBuf, String), RecordError> {
        if let Some(run) = &self.run {
            return Ok(run.clone());
        }
        let base_dir = &self.config.directory;
        std::fs::create_dir_all(base_dir).map_err(|source| RecordError::CreateDir {
            path: base_dir.clone(),
            source,
        })?;
        let base = run_stem(&self.config.file_prefix, self.start_unix_ns);
        let mut attempt = 0;
        loop {
            let stem = match attempt {
                0 => base.clone(),
                n => format!("{base}-{n}"),
            };
            let dir = base_dir.join(&stem);
            match std::fs::create_dir(&dir) {
                Ok(()) => {
                    self.run = Some((dir.clone(), stem.clone()));
                    return Ok((dir, stem));
                }
                Err(e)
                    if e.kind() == std::io::ErrorKind::AlreadyExists
                        && attempt + 1 < NAME_ATTEMPTS =>
                {
                    attempt += 1;
                }
                Err(source) => return Err(RecordError::CreateDir { path: dir, source }),
            }
        }
    }

    fn try_open(&mut self) -> Result<BagWriter, RecordError> {
        let (dir, stem) = self.run_dir()?;
        let mut index = self.next_index;
        let mut attempt = 0;
        let mut writer = loop {
            let path = bag_file_path(&dir, &stem, index);
            match BagWriter::create(&path, &self.config.write) {
                Ok(writer) => break writer,
                Err(RecordError::CreateFile { source, .. })
                    if source.kind() == std::io::ErrorKind::AlreadyExists
                        && attempt + 1 < NAME_ATTEMPTS =>
                {
                    attempt += 1;
                    index += 1;
                }
                Err(err) => return Err(err),
            }
        };
        match self.prepare(&mut writer) {
            Ok(()) => {
                self.next_index = index + 1;
                Ok(writer)
            }
            Err(err) => {
                // Leave no empty file behind for each retry on a full disk.
                let path = writer.path().to_path_buf();
                drop(writer);
                let _ = std::fs::remove_file(path);
                Err(err)
            }
        }
    }

    /// Writes the run directory's `metadata.yaml` from its files, as rosbag2 does on close. A
    /// failure (a full disk) is recorded in the status; the files themselves are whole.
    fn write_run_metadata(&mut self) {
        let Some((dir, _)) = self.run.clone() else {
            return;
        };
        let written =
            RunMetadata::from_written_files(&dir, &self.side.files).and_then(|m| m.write(&dir));
        if let Err(err) = written {
            self.record_error(Arc::new(err));
        }
    }

    /// Registers every known topic and writes the metadata in a new file.
    fn prepare(&mut self, writer: &mut BagWriter) -> Result<(), RecordError> {
        for states in self.topics.values_mut() {
            for state in states.iter_mut() {
                state.channel = Some(writer.add_topic(&state.info)?);
            }
        }
        for (name, entries) in &self.metadata {
            writer.write_metadata(name, entries)?;
        }
        writer.flush()
    }

    /// A write failed: the open chunk's messages (and `unaccepted` more) are lost, the file is
    /// left as it is (readable up to its last flushed chunk) and a new one is tried later.
    fn fail(&mut self, err: RecordError, unaccepted: u64) -> Arc<RecordError> {
        let mut lost = unaccepted;
        if let Some(writer) = self.current.take() {
            lost += writer.messages_pending();
            self.closed_written += writer.messages_flushed();
            self.closed_flushed += writer.messages_flushed();
            self.closed_bytes += writer.size_bytes();
            // Dropping a failed writer writes nothing more.
            drop(writer);
        }
        self.side.dropped_write_failure += lost;
        self.side.current_file = None;
        self.oldest_pending = None;
        self.failed_at = Some(Instant::now());
        for states in self.topics.values_mut() {
            for state in states.iter_mut() {
                state.channel = None;
            }
        }
        let err = Arc::new(err);
        self.side.state = RecorderState::Failed(Arc::clone(&err));
        self.record_error(Arc::clone(&err));
        err
    }

    fn record_error(&mut self, err: Arc<RecordError>) {
        self.side.error_count += 1;
        self.side.last_error = Some(err);
    }

    /// Copies the writer-side counters to the shared status.
    pub(crate) fn publish(&mut self) {
        let (written, flushed, bytes) = match &self.current {
            Some(w) => (w.messages_written(), w.messages_flushed(), w.size_bytes()),
            None => (0, 0, 0),
        };
        self.side.messages_written = self.closed_written + written;
        self.side.messages_flushed = self.closed_flushed + flushed;
        self.side.bytes_written = self.closed_bytes + bytes;
        *lock(&self.shared.writer) = self.side.clone();
    }

    /// Refuses new messages, writes those already queued, and finishes the current file.
    fn shutdown(mut self) -> Result<(), Arc<RecordError>> {
        self.shared.stopped.store(true, Ordering::SeqCst);
        // Every record() call that saw `stopped == false` has its message in the queue once
        // `in_flight` is back to zero.
        while self.shared.in_flight.load(Ordering::SeqCst) > 0 {
            std::thread::yield_now();
        }
        loop {
            match self.rx.try_recv() {
                Ok(Request::Message(message)) => {
                    self.shared.queue_len.fetch_sub(1, Ordering::Relaxed);
                    self.write_message(message);
                }
                Ok(_) => {}
                Err(TryRecvError::Empty) | Err(TryRecvError::Disconnected) => break,
            }
        }
        self.apply_metadata();
        let result = self.close_current();
        self.write_run_metadata();
        self.side.state = RecorderState::Finished;
        self.publish();
        result
    }
}
