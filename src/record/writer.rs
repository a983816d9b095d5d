//! [`BagWriter`]: one MCAP bag written the way rosbag2's MCAP storage writes it, into a file
//! ([`BagWriter::create`]) or any `Write + Seek` sink ([`BagWriter::new`], e.g. a
//! `Cursor<Vec<u8>>` in tests), like `mcap::Writer<W>`; the bytes are the same either way.
//!
//! Header profile `ros2`; one schema per type (`pkg/msg/Type`, encoding `ros2msg`, the full
//! definition text); one channel per topic (message encoding `cdr`, metadata
//! `offered_qos_profiles`); zstd chunks with message indexes; metadata records; on
//! [`BagWriter::finish`] (or [`BagWriter::finish_into_inner`]) a summary section with
//! statistics, chunk indexes and summary offsets.
//!
//! Chunks are assembled in memory and written whole when closed, so a file cut short by a crash
//! ends in at most one incomplete chunk: every chunk closed before it stays readable.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::record::error::RecordError;
use crate::record::topic::{
    TopicInfo, CDR_MESSAGE_ENCODING, OFFERED_QOS_PROFILES_KEY, TOPIC_TYPE_HASH_KEY,
};

/// The MCAP header profile rosbag2 writes.
pub const ROS2_PROFILE: &str = "ros2";

/// Bytes of an MCAP message record besides its payload (opcode, length, header fields).
const MESSAGE_RECORD_OVERHEAD_BYTES: u64 = 1 + 8 + 2 + 4 + 8 + 8;

/// How a [`BagWriter`] lays out its file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagWriteOptions {
    /// A chunk is closed (compressed and written) once it holds this many uncompressed bytes.
    /// Default 1 MiB, rosbag2's order of magnitude (768 KiB).
    pub chunk_size_bytes: u64,
    /// zstd compression level; 0 is zstd's default (3). Default 0.
    pub zstd_level: u32,
    /// `fdatasync` the file after each flush: survives power loss, not only a process crash, at
    /// the cost of a disk round trip per flush. Default `false`.
    pub sync_on_flush: bool,
    /// Refuse to overwrite an existing file. Default `true`.
    pub create_new: bool,
}

impl Default for BagWriteOptions {
    fn default() -> Self {
        BagWriteOptions {
            chunk_size_bytes: 1024 * 1024,
            zstd_level: 0,
            sync_on_flush: false,
            create_new: true,
        }
    }
}

/// A channel registered in one file by [`BagWriter::add_topic`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ChannelId(pub u16);

/// What a finished file holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WrittenFile {
    /// The file.
    pub path: PathBuf,
    /// Messages in it.
    pub message_count: u64,
    /// Its size, in bytes.
    pub size_bytes: u64,
}

/// Writes one rosbag2-style MCAP bag into a sink `W`: a file for the
/// [`crate::record::Recorder`] ([`BagWriter::create`], the default `W`), or any `Write + Seek`
/// such as a `std::io::Cursor<Vec<u8>>` ([`BagWriter::new`]), the way `mcap::Writer<W>` does.
/// Not thread safe on its own: the recorder runs one on its writer thread.
pub struct BagWriter<W: Write + Seek = BufWriter<File>> {
    /// The file being written, or the name given to the sink; errors name it.
    path: PathBuf,
    mcap: mcap::Writer<CountingSink<W>>,
    /// A second handle on the file, for `fdatasync` (files only).
    sync_file: Option<File>,
    position_bytes: Arc<AtomicU64>,
    chunk_size_bytes: u64,
    schemas: HashMap<String, u16>,
    channels: HashMap<String, Vec<(String, ChannelId)>>,
    pending_bytes: u64,
    messages_written: u64,
    messages_flushed: u64,
    first_log_time_ns: Option<u64>,
    failed: bool,
}

impl<W: Write + Seek> std::fmt::Debug for BagWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BagWriter")
            .field("path", &self.path)
            .field("messages_written", &self.messages_written)
            .field("messages_flushed", &self.messages_flushed)
            .field("failed", &self.failed)
            .finish_non_exhaustive()
    }
}

impl BagWriter<BufWriter<File>> {
    /// Creates `path` and writes the MCAP magic and header (profile `ros2`), flushed to the OS.
    pub fn create(path: &Path, options: &BagWriteOptions) -> Result<Self, RecordError> {
        let mut open = File::options();
        open.write(true);
        if options.create_new {
            open.create_new(true);
        } else {
            open.create(true).truncate(true);
        }
        let file = open.open(path).map_err(|source| RecordError::CreateFile {
            path: path.to_path_buf(),
            source,
        })?;
        let sync_file = if options.sync_on_flush {
            Some(file.try_clone().map_err(|source| RecordError::CreateFile {
                path: path.to_path_buf(),
                source,
            })?)
        } else {
            None
        };
        let sink = BufWriter::with_capacity(256 * 1024, file);
        let mut writer = Self::start(sink, path.to_path_buf(), sync_file, options)?;
        if let Err(err) = writer.flush() {
            drop(writer);
            if options.create_new {
                // We created it and nothing useful is in it: leave no empty bag behind.
                let _ = std::fs::remove_file(path);
            }
            return Err(err);
        }
        Ok(writer)
    }

    /// Closes the last chunk and writes the summary section (schemas, channels, statistics,
    /// chunk and metadata indexes, summary offsets) and the footer; with `sync_on_flush`, syncs
    /// the file to disk.
    pub fn finish(mut self) -> Result<WrittenFile, RecordError> {
        let sync_file = self.sync_file.take();
        let (_file, written) = self.finish_into_inner()?;
        if let Some(file) = &sync_file {
            file.sync_data().map_err(|source| RecordError::Sync {
                path: written.path.clone(),
                source,
            })?;
        }
        Ok(written)
    }
}

impl<W: Write + Seek> BagWriter<W> {
    /// Writes the MCAP magic and header (profile `ros2`) into `sink` and flushes it. `name`
    /// stands for the sink in errors and in [`WrittenFile::path`] (e.g. `memory.mcap`).
    /// `options.create_new` and `options.sync_on_flush` concern files and are ignored here.
    pub fn new(
        sink: W,
        name: impl Into<PathBuf>,
        options: &BagWriteOptions,
    ) -> Result<Self, RecordError> {
        let mut writer = Self::start(sink, name.into(), None, options)?;
        writer.flush()?;
        Ok(writer)
    }

    /// Wraps `sink` in the byte counter and starts the MCAP stream (magic and header, not yet
    /// flushed).
    fn start(
        sink: W,
        path: PathBuf,
        sync_file: Option<File>,
        options: &BagWriteOptions,
    ) -> Result<Self, RecordError> {
        let position_bytes = Arc::new(AtomicU64::new(0));
        let sink = CountingSink {
            inner: sink,
            position_bytes: Arc::clone(&position_bytes),
        };
        let write_options = mcap::WriteOptions::new()
            .profile(ROS2_PROFILE)
            .library(concat!(
                "dragline-equilibrium/",
                env!("CARGO_PKG_VERSION"),
                " (",
                "mcap-rust)"
            ))
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(options.zstd_level)
            // Compress on the writer thread only: keep the other cores for physics and DDS.
            .compression_threads(0)
            // Chunks are closed by us (size or flush), so we know which messages are on disk.
            .chunk_size(None)
            // Assemble each chunk in memory and write it whole: a crash cannot leave a chunk
            // header with placeholder lengths in the middle of the file.
            .disable_seeking(true);
        let mcap = mcap::Writer::with_options(sink, write_options)
            .map_err(|source| RecordError::from_write(&path, source))?;
        Ok(BagWriter {
            path,
            mcap,
            sync_file,
            position_bytes,
            chunk_size_bytes: options.chunk_size_bytes.max(1),
            schemas: HashMap::new(),
            channels: HashMap::new(),
            pending_bytes: 0,
            messages_written: 0,
            messages_flushed: 0,
            first_log_time_ns: None,
            failed: false,
        })
    }

    /// The file being written (or the name given to the sink).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Bytes handed to the operating system or waiting in the write buffer (the file's size
    /// after the next flush, less the chunk still being assembled).
    pub fn size_bytes(&self) -> u64 {
        self.position_bytes.load(Ordering::Relaxed)
    }

    /// Messages accepted by [`BagWriter::write`].
    pub fn messages_written(&self) -> u64 {
        self.messages_written
    }

    /// Messages in chunks that have been closed and flushed to the operating system: what a
    /// `kill -9` now would leave readable.
    pub fn messages_flushed(&self) -> u64 {
        self.messages_flushed
    }

    /// Messages still in the open chunk (lost if the process dies now).
    pub fn messages_pending(&self) -> u64 {
        self.messages_written - self.messages_flushed
    }

    /// Log time of the first message written, in ns.
    pub fn first_log_time_ns(&self) -> Option<u64> {
        self.first_log_time_ns
    }

    /// True once a write has failed; every later call returns [`RecordError::WriterFailed`].
    pub fn has_failed(&self) -> bool {
        self.failed
    }

    fn check_usable(&self) -> Result<(), RecordError> {
        if self.failed {
            Err(RecordError::WriterFailed {
                path: self.path.clone(),
            })
        } else {
            Ok(())
        }
    }

    fn fail(&mut self, source: mcap::McapError) -> RecordError {
        self.failed = true;
        RecordError::from_write(&self.path, source)
    }

    /// Registers a topic: its type's schema (once per type name) and its channel (once per
    /// `(topic, type)`). Registering again returns the existing channel.
    ///
    /// The new records go in a chunk of their own (the chunk in progress is closed first, and
    /// theirs after them): MCAP defines a channel once, so a damaged chunk that also held
    /// messages would take the definition with it, and without a summary (after kill -9) a
    /// reader could not name the messages of the intact chunks after it.
    pub fn add_topic(&mut self, topic: &TopicInfo) -> Result<ChannelId, RecordError> {
        if let Some(id) = self.channel_of(&topic.topic, &topic.type_name) {
            return Ok(id);
        }
        self.check_usable()?;
        if self.messages_written > self.messages_flushed {
            self.flush()?;
        }
        let schema_id = match self.schemas.get(&topic.type_name) {
            Some(&id) => id,
            None => {
                let id = self
                    .mcap
                    .add_schema(
                        &topic.type_name,
                        &topic.schema_encoding,
                        topic.definition.as_bytes(),
                    )
                    .map_err(|e| self.fail(e))?;
                self.schemas.insert(topic.type_name.clone(), id);
                id
            }
        };
        let mut metadata = BTreeMap::new();
        metadata.insert(
            OFFERED_QOS_PROFILES_KEY.to_string(),
            topic.offered_qos_profiles.clone(),
        );
        if let Some(hash) = &topic.type_hash {
            metadata.insert(TOPIC_TYPE_HASH_KEY.to_string(), hash.clone());
        }
        let id = self
            .mcap
            .add_channel(schema_id, &topic.topic, CDR_MESSAGE_ENCODING, &metadata)
            .map_err(|e| self.fail(e))?;
        let id = ChannelId(id);
        self.channels
            .entry(topic.topic.clone())
            .or_default()
            .push((topic.type_name.clone(), id));
        self.flush()?;
        Ok(id)
    }

    /// The channel of `(topic, type_name)` if it is registered in this file.
    pub fn channel_of(&self, topic: &str, type_name: &str) -> Option<ChannelId> {
        self.channels
            .get(topic)?
            .iter()
            .find(|(t, _)| t == type_name)
            .map(|&(_, id)| id)
    }

    /// Writes one message: `data` is the CDR payload with its encapsulation header,
    /// `log_time_ns` the receive (or send) time, `publish_time_ns` the send time or the
    /// message's own stamp, both in ns. Closes the chunk once it reaches the chunk size.
    pub fn write(
        &mut self,
        channel: ChannelId,
        sequence: u32,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        self.check_usable()?;
        let header = mcap::records::MessageHeader {
            channel_id: channel.0,
            sequence,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
        };
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|e| self.fail(e))?;
        self.messages_written += 1;
        self.first_log_time_ns.get_or_insert(log_time_ns);
        self.pending_bytes += MESSAGE_RECORD_OVERHEAD_BYTES + data.len() as u64;
        if self.pending_bytes >= self.chunk_size_bytes {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes a metadata record (`name` and a string map, e.g. `dragline` with the rig YAML and
    /// the node's parameters). Closes and flushes the current chunk first.
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: &BTreeMap<String, String>,
    ) -> Result<(), RecordError> {
        self.check_usable()?;
        let metadata = mcap::records::Metadata {
            name: name.to_string(),
            metadata: entries.clone(),
        };
        self.mcap
            .write_metadata(&metadata)
            .map_err(|e| self.fail(e))?;
        self.flush()
    }

    /// Closes the open chunk and hands everything to the operating system (and to the disk,
    /// with `sync_on_flush`): from here on a crash loses nothing written so far.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.check_usable()?;
        self.mcap.flush().map_err(|e| self.fail(e))?;
        if let Some(file) = &self.sync_file {
            if let Err(source) = file.sync_data() {
                self.failed = true;
                return Err(RecordError::Sync {
                    path: self.path.clone(),
                    source,
                });
            }
        }
        self.messages_flushed = self.messages_written;
        self.pending_bytes = 0;
        Ok(())
    }

    /// Closes the last chunk, writes the summary section (schemas, channels, statistics,
    /// chunk and metadata indexes, summary offsets) and the footer, flushes the sink and hands
    /// it back with what it holds.
    pub fn finish_into_inner(mut self) -> Result<(W, WrittenFile), RecordError> {
        self.check_usable()?;
        if let Err(e) = self.mcap.finish() {
            return Err(self.fail(e));
        }
        let BagWriter {
            path,
            mcap,
            position_bytes,
            messages_written,
            ..
        } = self;
        let mut sink = mcap.into_inner();
        sink.flush()
            .map_err(|source| RecordError::from_write(&path, source.into()))?;
        let written = WrittenFile {
            path,
            message_count: messages_written,
            size_bytes: position_bytes.load(Ordering::Relaxed),
        };
        Ok((sink.inner, written))
    }
}

/// The sink (a file behind its buffer, or a buffer in memory), counting the bytes written (the
/// bag's logical size).
struct CountingSink<W> {
    inner: W,
    position_bytes: Arc<AtomicU64>,
}

impl<W: Write> Write for CountingSink<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.position_bytes.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

impl<W: Seek> Seek for CountingSink<W> {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        if pos == SeekFrom::Current(0) {
            return Ok(self.position_bytes.load(Ordering::Relaxed));
        }
        let at = self.inner.seek(pos)?;
        self.position_bytes.store(at, Ordering::Relaxed);
        Ok(at)
    }
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use super::*;
    use crate::record::reader::{BagReader, TopicFilter};

    /// One message the fixture wrote, as a reader should give it back.
    #[derive(Debug, Clone, PartialEq, Eq)]
    struct Sent {
        topic: String,
        type_name: String,
        sequence: u32,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: Vec<u8>,
    }

    /// Small chunks, so the fixture spans several.
    fn options() -> BagWriteOptions {
        BagWriteOptions {
            chunk_size_bytes: 96,
            ..BagWriteOptions::default()
        }
    }

    fn topics() -> Vec<Arc<TopicInfo>> {
        let qos = "- history: 1\n  depth: 10\n";
        vec![
            TopicInfo::new("/rig/state", "std_msgs/msg/String", "string data\n", qos),
            TopicInfo::new(
                "/rig/pose",
                "geometry_msgs/msg/Pose",
                "Point position\nQuaternion orientation\n",
                qos,
            ),
            // A second topic of the first type: its schema is written once.
            TopicInfo::new("/rosout_text", "std_msgs/msg/String", "string data\n", qos),
        ]
    }

    fn metadata() -> BTreeMap<String, String> {
        BTreeMap::from([
            ("rig".to_string(), "name: test rig\n".to_string()),
            ("parameters".to_string(), "drag_m: 1.5\n".to_string()),
        ])
    }

    /// Writes three topics (two schemas), twelve messages of growing size with log times out of
    /// step with their publish times, and a metadata record between them.
    fn write_fixture<W: Write + Seek>(writer: &mut BagWriter<W>) -> Vec<Sent> {
        let topics = topics();
        let channels: Vec<ChannelId> = topics
            .iter()
            .map(|t| writer.add_topic(t).expect("add topic"))
            .collect();
        // Registering again gives the same channel.
        assert_eq!(writer.add_topic(&topics[1]).expect("again"), channels[1]);
        let mut sent = Vec::new();
        for i in 0..12u32 {
            let k = (i as usize * 7) % topics.len();
            let data: Vec<u8> = [0u8, 1, 0, 0]
                .into_iter()
                .chain((0..=i).map(|b| (b * 31 + 7) as u8))
                .collect();
            let log_time_ns = 1_700_000_000_000_000_000 + u64::from(i) * 10_000_000;
            let publish_time_ns = log_time_ns - 1_000 * u64::from(i % 3);
            writer
                .write(channels[k], i, log_time_ns, publish_time_ns, &data)
                .expect("write");
            sent.push(Sent {
                topic: topics[k].topic.clone(),
                type_name: topics[k].type_name.clone(),
                sequence: i,
                log_time_ns,
                publish_time_ns,
                data,
            });
            if i == 5 {
                writer
                    .write_metadata("dragline", &metadata())
                    .expect("metadata");
            }
        }
        assert_eq!(writer.messages_written(), 12);
        sent
    }

    fn bag_in_memory() -> (Vec<u8>, WrittenFile, Vec<Sent>) {
        let mut writer =
            BagWriter::new(Cursor::new(Vec::new()), "memory.mcap", &options()).expect("new");
        let sent = write_fixture(&mut writer);
        let (cursor, written) = writer.finish_into_inner().expect("finish");
        (cursor.into_inner(), written, sent)
    }

    #[test]
    fn a_bag_written_into_memory_reads_back_with_mcap() {
        let (bytes, written, sent) = bag_in_memory();
        assert_eq!(written.path, PathBuf::from("memory.mcap"));
        assert_eq!(written.message_count, 12);
        assert_eq!(written.size_bytes, bytes.len() as u64);

        let read: Vec<Sent> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .map(|m| {
                let m = m.expect("message");
                let schema = m.channel.schema.as_ref().expect("schema");
                assert_eq!(m.channel.message_encoding, CDR_MESSAGE_ENCODING);
                assert_eq!(schema.encoding, crate::record::ROS2MSG_SCHEMA_ENCODING);
                Sent {
                    topic: m.channel.topic.clone(),
                    type_name: schema.name.clone(),
                    sequence: m.sequence,
                    log_time_ns: m.log_time,
                    publish_time_ns: m.publish_time,
                    data: m.data.into_owned(),
                }
            })
            .collect();
        assert_eq!(read, sent);

        let summary = mcap::Summary::read(&bytes)
            .expect("summary readable")
            .expect("summary present");
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, 12);
        assert_eq!(stats.schema_count, 2);
        assert_eq!(stats.channel_count, 3);
        assert_eq!(stats.metadata_count, 1);
        assert_eq!(stats.attachment_count, 0);
        assert!(stats.chunk_count >= 2, "{} chunks", stats.chunk_count);
        assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
        assert_eq!(stats.message_start_time, sent[0].log_time_ns);
        assert_eq!(stats.message_end_time, sent[11].log_time_ns);
        let mut per_topic: BTreeMap<String, u64> = BTreeMap::new();
        for (id, count) in &stats.channel_message_counts {
            per_topic.insert(summary.channels[id].topic.clone(), *count);
        }
        assert_eq!(
            per_topic,
            BTreeMap::from([
                ("/rig/pose".to_string(), 4),
                ("/rig/state".to_string(), 4),
                ("/rosout_text".to_string(), 4),
            ])
        );
        for (topic, channel) in summary.channels.values().map(|c| (&c.topic, c)) {
            let info = topics().into_iter().find(|t| t.topic == *topic);
            let info = info.expect("a fixture topic");
            let schema = channel.schema.as_ref().expect("schema");
            assert_eq!(schema.name, info.type_name);
            assert_eq!(&schema.data[..], info.definition.as_bytes());
            assert_eq!(
                channel.metadata.get(OFFERED_QOS_PROFILES_KEY),
                Some(&info.offered_qos_profiles)
            );
        }
        assert_eq!(summary.metadata_indexes.len(), 1);
        let record = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).expect("metadata");
        assert_eq!(record.name, "dragline");
        assert_eq!(record.metadata, metadata());
    }

    #[test]
    fn a_bag_in_memory_has_the_bytes_of_a_bag_file_and_reads_back_with_bag_reader() {
        let (bytes, _, sent) = bag_in_memory();
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("file.mcap");
        let mut writer = BagWriter::create(&path, &options()).expect("create");
        assert_eq!(write_fixture(&mut writer), sent);
        let written = writer.finish().expect("finish");
        assert_eq!(written.path, path);
        assert_eq!(written.message_count, 12);
        assert_eq!(written.size_bytes, bytes.len() as u64);
        // BagReader reads files only: the bag in memory is checked through its file twin.
        assert!(std::fs::read(&path).expect("read file") == bytes);

        let reader = BagReader::open(&path).expect("open");
        assert!(reader.is_complete());
        assert!(reader.warnings().is_empty(), "{:?}", reader.warnings());
        let info = reader.info().expect("info");
        assert_eq!(info.profile.as_deref(), Some(ROS2_PROFILE));
        assert_eq!(info.message_count, 12);
        assert_eq!(info.start_time_ns, Some(sent[0].log_time_ns));
        assert_eq!(info.end_time_ns, Some(sent[11].log_time_ns));
        let counts: Vec<(&str, &str, u64)> = info
            .topics
            .iter()
            .map(|t| {
                (
                    t.topic.topic.as_str(),
                    t.topic.type_name.as_str(),
                    t.message_count,
                )
            })
            .collect();
        assert_eq!(
            counts,
            [
                ("/rig/pose", "geometry_msgs/msg/Pose", 4),
                ("/rig/state", "std_msgs/msg/String", 4),
                ("/rosout_text", "std_msgs/msg/String", 4),
            ]
        );
        assert_eq!(info.metadata.len(), 1);
        assert_eq!(info.metadata[0].name, "dragline");
        assert_eq!(info.metadata[0].entries, metadata());

        let mut messages = reader.messages(&TopicFilter::all()).expect("messages");
        let read: Vec<Sent> = messages
            .by_ref()
            .map(|m| Sent {
                topic: m.topic.topic.clone(),
                type_name: m.topic.type_name.clone(),
                sequence: m.sequence,
                log_time_ns: m.log_time_ns,
                publish_time_ns: m.publish_time_ns,
                data: m.data,
            })
            .collect();
        assert!(messages.warnings().is_empty(), "{:?}", messages.warnings());
        assert_eq!(read, sent);
    }
}
