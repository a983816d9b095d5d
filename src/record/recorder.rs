//! [`Recorder`]: a [`BagWriter`] on its own thread, fed through a bounded queue by cheap,
//! cloneable, non-blocking [`RecorderHandle`]s.
//!
//! The calling side (DDS callbacks, the physics worker) never waits on the disk: a full queue
//! refuses the message and counts it. The writer thread closes and flushes the open chunk at
//! least every `flush_interval_secs`, rolls files over by size and by (log-time) duration, and
//! when a file cannot be written it says so in [`RecorderStatus`], counts what is lost, and
//! tries a new file every `retry_interval_secs`.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use crate::record::error::{DropReason, RecordError};
use crate::record::naming::{bag_file_path, run_stem};
use crate::record::status::{RecorderState, RecorderStatus};
use crate::record::topic::TopicInfo;
use crate::record::writer::{BagWriteOptions, BagWriter, ChannelId};

/// Messages taken from the queue per round before the status is published.
const BATCH_MESSAGES: usize = 1024;
/// Tries at a free file name before giving up (two runs started in the same second, ...).
const NAME_ATTEMPTS: u32 = 100;

/// How and where to record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecorderConfig {
    /// Directory of the bag files, created if missing. Default `./bags`.
    pub directory: PathBuf,
    /// File name prefix: files are `{prefix}_{UTC start}_{index}.mcap`. Default `dragline`.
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

/// A message on its way to the writer thread.
struct QueuedMessage {
    topic: Arc<TopicInfo>,
    log_time_ns: u64,
    publish_time_ns: u64,
    data: Vec<u8>,
}

enum Command {
    Message(QueuedMessage),
    /// Something changed outside the queue (metadata): look.
    Wake,
    Finish,
}

/// What the writer thread publishes for [`RecorderStatus`].
#[derive(Debug, Clone)]
struct WriterSide {
    state: RecorderState,
    current_file: Option<PathBuf>,
    files: Vec<PathBuf>,
    messages_written: u64,
    messages_flushed: u64,
    bytes_written: u64,
    dropped_write_failure: u64,
    rollovers: u64,
    last_error: Option<Arc<RecordError>>,
    error_count: u64,
}

struct Shared {
    capacity_messages: usize,
    queue_len: AtomicUsize,
    in_flight: AtomicUsize,
    stopped: AtomicBool,
    messages_queued: AtomicU64,
    dropped_queue_full: AtomicU64,
    dropped_stopped: AtomicU64,
    metadata_dirty: AtomicBool,
    pending_metadata: Mutex<Vec<(String, BTreeMap<String, String>)>>,
    writer: Mutex<WriterSide>,
}

/// Locks a mutex whose holder may have panicked: the data are plain counters, still valid.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Shared {
    fn status(&self) -> RecorderStatus {
        let w = lock(&self.writer).clone();
        RecorderStatus {
            state: w.state,
            current_file: w.current_file,
            files: w.files,
            messages_queued: self.messages_queued.load(Ordering::Relaxed),
            messages_written: w.messages_written,
            messages_flushed: w.messages_flushed,
            bytes_written: w.bytes_written,
            queue_len_messages: self.queue_len.load(Ordering::Relaxed),
            queue_capacity_messages: self.capacity_messages,
            dropped_queue_full: self.dropped_queue_full.load(Ordering::Relaxed),
            dropped_write_failure: w.dropped_write_failure,
            dropped_stopped: self.dropped_stopped.load(Ordering::Relaxed),
            rollovers: w.rollovers,
            last_error: w.last_error,
            error_count: w.error_count,
        }
    }
}

/// The recording side's handle: cheap to clone, `Send + Sync`, never blocks.
#[derive(Clone)]
pub struct RecorderHandle {
    tx: SyncSender<Command>,
    shared: Arc<Shared>,
}

impl std::fmt::Debug for RecorderHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RecorderHandle").finish_non_exhaustive()
    }
}

impl RecorderHandle {
    /// Queues one message of `topic`: `cdr` is the serialized message with its 4-byte
    /// encapsulation header (the bytes that went over the wire), `log_time_ns` the receive (or
    /// send) time and `publish_time_ns` the send time or the message's stamp, in ns. Returns at
    /// once; a refused message is counted in [`RecorderStatus`] as well as reported here.
    pub fn record(
        &self,
        topic: &Arc<TopicInfo>,
        log_time_ns: u64,
        publish_time_ns: u64,
        cdr: Vec<u8>,
    ) -> Result<(), DropReason> {
        let shared = &*self.shared;
        shared.in_flight.fetch_add(1, Ordering::SeqCst);
        let result = if shared.stopped.load(Ordering::SeqCst) {
            Err(DropReason::Stopped)
        } else {
            shared.queue_len.fetch_add(1, Ordering::Relaxed);
            let message = QueuedMessage {
                topic: Arc::clone(topic),
                log_time_ns,
                publish_time_ns,
                data: cdr,
            };
            match self.tx.try_send(Command::Message(message)) {
                Ok(()) => Ok(()),
                Err(e) => {
                    shared.queue_len.fetch_sub(1, Ordering::Relaxed);
                    match e {
                        TrySendError::Full(_) => Err(DropReason::QueueFull {
                            capacity_messages: shared.capacity_messages,
                        }),
                        TrySendError::Disconnected(_) => Err(DropReason::Stopped),
                    }
                }
            }
        };
        shared.in_flight.fetch_sub(1, Ordering::SeqCst);
        let counter = match result {
            Ok(()) => &shared.messages_queued,
            Err(DropReason::QueueFull { .. }) => &shared.dropped_queue_full,
            Err(DropReason::Stopped) => &shared.dropped_stopped,
        };
        counter.fetch_add(1, Ordering::Relaxed);
        result
    }

    /// Writes a metadata record `name` (e.g. `dragline` with the rig YAML and the node's
    /// parameters) to the current file, and again to every file rolled over to. A later call
    /// with the same name replaces it for later files. Never blocks on the disk; refused with
    /// [`DropReason::Stopped`] once the recorder has finished.
    pub fn set_metadata(
        &self,
        name: impl Into<String>,
        entries: BTreeMap<String, String>,
    ) -> Result<(), DropReason> {
        if self.shared.stopped.load(Ordering::SeqCst) {
            return Err(DropReason::Stopped);
        }
        lock(&self.shared.pending_metadata).push((name.into(), entries));
        self.shared.metadata_dirty.store(true, Ordering::SeqCst);
        // If the queue is full the writer is busy and will see the flag on its next round.
        let _ = self.tx.try_send(Command::Wake);
        Ok(())
    }

    /// A snapshot of the counters and the state.
    pub fn status(&self) -> RecorderStatus {
        self.shared.status()
    }
}

/// The recorder: owns the writer thread. [`Recorder::finish`] (or dropping it) drains the queue
/// and writes the current file's summary.
pub struct Recorder {
    handle: RecorderHandle,
    thread: Option<JoinHandle<Result<(), Arc<RecordError>>>>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("status", &self.handle.status())
            .finish_non_exhaustive()
    }
}

impl Recorder {
    /// Creates the directory and the first file (named by the current UTC time) and starts the
    /// writer thread. Fails only on an invalid configuration or if no thread can be started: a
    /// directory or file that cannot be written is reported by [`Recorder::status`] (state
    /// [`RecorderState::Failed`]) and retried, while the handles keep accepting (and counting)
    /// messages.
    pub fn start(config: RecorderConfig) -> Result<Recorder, RecordError> {
        config.validate()?;
        let mut config = config;
        config.write.create_new = true;
        let start_unix_ns = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
            .unwrap_or(0);
        let (tx, rx) = mpsc::sync_channel(config.queue_capacity_messages);
        let shared = Arc::new(Shared {
            capacity_messages: config.queue_capacity_messages,
            queue_len: AtomicUsize::new(0),
            in_flight: AtomicUsize::new(0),
            stopped: AtomicBool::new(false),
            messages_queued: AtomicU64::new(0),
            dropped_queue_full: AtomicU64::new(0),
            dropped_stopped: AtomicU64::new(0),
            metadata_dirty: AtomicBool::new(false),
            pending_metadata: Mutex::new(Vec::new()),
            writer: Mutex::new(WriterSide {
                state: RecorderState::Recording,
                current_file: None,
                files: Vec::new(),
                messages_written: 0,
                messages_flushed: 0,
                bytes_written: 0,
                dropped_write_failure: 0,
                rollovers: 0,
                last_error: None,
                error_count: 0,
            }),
        });
        let mut worker = Worker::new(config, start_unix_ns, rx, Arc::clone(&shared));
        worker.open_next_file();
        worker.publish();
        let thread = std::thread::Builder::new()
            .name("dragline-recorder".to_string())
            .spawn(move || worker.run())
            .map_err(|source| RecordError::Spawn { source })?;
        Ok(Recorder {
            handle: RecorderHandle { tx, shared },
            thread: Some(thread),
        })
    }

    /// A handle for the recording side (clone it freely).
    pub fn handle(&self) -> RecorderHandle {
        self.handle.clone()
    }

    /// A snapshot of the counters and the state.
    pub fn status(&self) -> RecorderStatus {
        self.handle.status()
    }

    /// Writes every queued message, finishes the current file (summary section), stops the
    /// thread and returns the final status. Later [`RecorderHandle::record`] calls are refused
    /// ([`DropReason::Stopped`]). Fails if the last file could not be finished (it then stays
    /// readable up to its last flushed chunk) or the thread panicked.
    pub fn finish(mut self) -> Result<RecorderStatus, Arc<RecordError>> {
        self.stop()
    }

    fn stop(&mut self) -> Result<RecorderStatus, Arc<RecordError>> {
        let Some(thread) = self.thread.take() else {
            return Ok(self.status());
        };
        // A blocking send: the writer thread is draining the queue, so this gets through.
        let _ = self.handle.tx.send(Command::Finish);
        let outcome = match thread.join() {
            Ok(outcome) => outcome,
            Err(_) => {
                let status = self.status();
                self.handle.shared.stopped.store(true, Ordering::SeqCst);
                Err(Arc::new(RecordError::WriterPanicked {
                    path: status.current_file,
                }))
            }
        };
        outcome.map(|()| self.status())
    }
}

impl Drop for Recorder {
    /// Finishes the current file like [`Recorder::finish`], ignoring errors (they are in the
    /// status, which handles can still read).
    fn drop(&mut self) {
        let _ = self.stop();
    }
}

/// A topic known to the writer thread, across files.
struct TopicState {
    info: Arc<TopicInfo>,
    /// Sequence number of the topic's next message (continues across files).
    next_sequence: u32,
    /// Its channel in the current file.
    channel: Option<ChannelId>,
}

/// The writer thread's state.
struct Worker {
    config: RecorderConfig,
    start_unix_ns: u64,
    stem: Option<String>,
    next_index: u32,
    rx: Receiver<Command>,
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

impl Worker {
    fn new(
        config: RecorderConfig,
        start_unix_ns: u64,
        rx: Receiver<Command>,
        shared: Arc<Shared>,
    ) -> Self {
        let side = lock(&shared.writer).clone();
        Worker {
            config,
            start_unix_ns,
            stem: None,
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

    fn run(mut self) -> Result<(), Arc<RecordError>> {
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

    /// Handles one command; true for [`Command::Finish`].
    fn handle(&mut self, command: Command) -> bool {
        match command {
            Command::Message(message) => {
                self.shared.queue_len.fetch_sub(1, Ordering::Relaxed);
                self.write_message(message);
                false
            }
            Command::Wake => {
                // Metadata set before the messages that follow it in the queue goes first.
                self.apply_metadata();
                false
            }
            Command::Finish => true,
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
    fn open_next_file(&mut self) -> bool {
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

    fn try_open(&mut self) -> Result<BagWriter, RecordError> {
        let dir = &self.config.directory;
        std::fs::create_dir_all(dir).map_err(|source| RecordError::CreateDir {
            path: dir.clone(),
            source,
        })?;
        let base = run_stem(&self.config.file_prefix, self.start_unix_ns);
        let mut index = self.next_index;
        let mut attempt = 0;
        let (mut writer, stem) = loop {
            let stem = match &self.stem {
                Some(stem) => stem.clone(),
                // Another run started in the same second: add a suffix rather than overwrite.
                None if attempt == 0 => base.clone(),
                None => format!("{base}-{attempt}"),
            };
            let path = bag_file_path(dir, &stem, index);
            match BagWriter::create(&path, &self.config.write) {
                Ok(writer) => break (writer, stem),
                Err(RecordError::CreateFile { source, .. })
                    if source.kind() == std::io::ErrorKind::AlreadyExists
                        && attempt + 1 < NAME_ATTEMPTS =>
                {
                    attempt += 1;
                    if self.stem.is_some() {
                        index += 1;
                    }
                }
                Err(err) => return Err(err),
            }
        };
        match self.prepare(&mut writer) {
            Ok(()) => {
                self.stem = Some(stem);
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
    fn publish(&mut self) {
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
                Ok(Command::Message(message)) => {
                    self.shared.queue_len.fetch_sub(1, Ordering::Relaxed);
                    self.write_message(message);
                }
                Ok(_) => {}
                Err(TryRecvError::Empty) | Err(TryRecvError::Disconnected) => break,
            }
        }
        self.apply_metadata();
        let result = self.close_current();
        self.side.state = RecorderState::Finished;
        self.publish();
        result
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
