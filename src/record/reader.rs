//! [`BagReader`]: open an MCAP bag, describe it, and iterate its messages, recovering what a
//! crash left behind.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::sans_io::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};

use crate::record::error::RecordError;
use crate::record::info::{BagInfo, BagMetadata, TopicSummary};
use crate::record::scan::{Scanned, Scanner};
use crate::record::topic::{BagTopic, SchemaParts};
use crate::record::warning::BagWarning;
use crate::record::writer::ROS2_PROFILE;

/// Largest summary record accepted, in bytes, unless the file is larger.
const SUMMARY_RECORD_LIMIT_BYTES: u64 = 256 * 1024 * 1024;

/// One recorded message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagMessage {
    /// Its topic (shared by all messages of the topic).
    pub topic: Arc<BagTopic>,
    /// The MCAP sequence number.
    pub sequence: u32,
    /// Receive (or send) time, ns.
    pub log_time_ns: u64,
    /// Publish time (the sender's time or the message's stamp), ns.
    pub publish_time_ns: u64,
    /// The serialized message (CDR with its 4-byte encapsulation header for ROS 2).
    pub data: Vec<u8>,
}

/// Which topics [`BagReader::messages`] yields.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TopicFilter {
    topics: Vec<(String, Option<String>)>,
}

enum Selection {
    Take,
    Skip,
    Mismatch { expected: String },
}

impl TopicFilter {
    /// Every topic.
    pub fn all() -> Self {
        TopicFilter::default()
    }

    /// Adds a topic, of whatever type.
    pub fn topic(mut self, topic: impl Into<String>) -> Self {
        self.topics.push((topic.into(), None));
        self
    }

    /// Adds a topic that must have `type_name`; if the bag has it with another type, its
    /// messages are skipped with a [`BagWarning::TypeMismatch`].
    pub fn topic_with_type(
        mut self,
        topic: impl Into<String>,
        type_name: impl Into<String>,
    ) -> Self {
        self.topics.push((topic.into(), Some(type_name.into())));
        self
    }

    /// True when no topic was named (every topic is taken).
    pub fn is_all(&self) -> bool {
        self.topics.is_empty()
    }

    fn select(&self, topic: &BagTopic) -> Selection {
        if self.topics.is_empty() {
            return Selection::Take;
        }
        let mut mismatch = None;
        for (name, expected) in &self.topics {
            if *name != topic.topic {
                continue;
            }
            match expected {
                None => return Selection::Take,
                Some(t) if *t == topic.type_name => return Selection::Take,
                Some(t) => mismatch = Some(t.clone()),
            }
        }
        match mismatch {
            Some(expected) => Selection::Mismatch { expected },
            None => Selection::Skip,
        }
    }
}

/// An MCAP bag opened for reading. Opening reads the header and, when the file was finished,
/// its summary; a file without one (a crash) is read from start to end instead.
#[derive(Debug)]
pub struct BagReader {
    path: PathBuf,
    file_size_bytes: u64,
    header: Option<mcap::records::Header>,
    summary: Option<mcap::Summary>,
    warnings: Vec<BagWarning>,
}

impl BagReader {
    /// Opens `path`. Fails only if it cannot be read or is not MCAP at all
    /// ([`RecordError::NotMcap`]); a damaged or truncated MCAP file opens with warnings.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref().to_path_buf();
        let open_err = |source: io::Error| RecordError::Open {
            path: path.clone(),
            source,
        };
        let mut file = File::open(&path).map_err(open_err)?;
        let file_meta = file.metadata().map_err(open_err)?;
        let file_size_bytes = file_meta.len();
        if file_meta.is_dir() {
            return Err(RecordError::NotMcap {
                path,
                found: "a directory".to_string(),
            });
        }
        let mut magic = [0u8; 8];
        let got = read_up_to(&mut file, &mut magic).map_err(open_err)?;
        if got < magic.len() || magic != mcap::MAGIC {
            return Err(RecordError::NotMcap {
                found: describe_start(&magic[..got]),
                path,
            });
        }
        let mut warnings = Vec::new();

        let mut header = None;
        let mut scanner = Scanner::open(&path)?;
        match scanner.next(&|_| false) {
            Some(Ok(Scanned::Header(h))) => header = Some(h),
            Some(Err(w)) => warnings.push(w),
            _ => {}
        }
        if let Some(h) = &header {
            if h.profile != ROS2_PROFILE {
                warnings.push(BagWarning::NotRos2Profile {
                    profile: h.profile.clone(),
                });
            }
        }

        let mut tail = [0u8; 8];
        let ends_with_magic = file_size_bytes >= 16
            && file.seek(SeekFrom::End(-8)).is_ok()
            && read_up_to(&mut file, &mut tail).map_err(open_err)? == 8
            && tail == mcap::MAGIC;
        let summary = if ends_with_magic {
            match read_summary(&mut file, file_size_bytes) {
                Ok(Some(summary)) => Some(summary),
                Ok(None) => {
                    warnings.push(BagWarning::NoSummary);
                    None
                }
                Err(err) => {
                    warnings.push(BagWarning::SummaryUnreadable {
                        reason: err.to_string(),
                    });
                    None
                }
            }
        } else {
            warnings.push(BagWarning::NoSummary);
            None
        };
        Ok(BagReader {
            path,
            file_size_bytes,
            header,
            summary,
            warnings,
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// What opening the file noticed (no summary, other profile, ...).
    pub fn warnings(&self) -> &[BagWarning] {
        &self.warnings
    }

    /// True when the file was finished properly (it has its summary section).
    pub fn is_complete(&self) -> bool {
        self.summary.is_some()
    }

    /// Topics, types, counts, time span, metadata: what `ros2 bag info` shows. From the
    /// summary when there is one, with every chunk read to check it, otherwise by reading the
    /// whole file.
    pub fn info(&self) -> Result<BagInfo, RecordError> {
        self.info_checked(true)
    }

    /// [`BagReader::info`] from the summary alone when the file has one (no chunk is read):
    /// for a file just finished by this process, whose summary is known good.
    pub fn summary_info(&self) -> Result<BagInfo, RecordError> {
        self.info_checked(false)
    }

    fn info_checked(&self, check_chunks: bool) -> Result<BagInfo, RecordError> {
        let mut info = BagInfo {
            path: self.path.clone(),
            file_size_bytes: self.file_size_bytes,
            profile: self.header.as_ref().map(|h| h.profile.clone()),
            library: self.header.as_ref().map(|h| h.library.clone()),
            complete: false,
            message_count: 0,
            start_time_ns: None,
            end_time_ns: None,
            chunk_count: None,
            compression: Vec::new(),
            topics: Vec::new(),
            metadata: Vec::new(),
            warnings: self.warnings.clone(),
        };
        match self.summary.as_ref().filter(|s| s.stats.is_some()) {
            Some(summary) => {
                self.info_from_summary(summary, &mut info)?;
                if check_chunks {
                    self.check_against_scan(summary, &mut info)?;
                }
            }
            None => {
                self.info_from_scan(&mut info)?;
            }
        }
        info.topics
            .sort_by(|a, b| a.topic.topic.cmp(&b.topic.topic));
        for t in &info.topics {
            if !t.topic.is_ros2() {
                info.warnings.push(BagWarning::NotRos2Encoding {
                    topic: t.topic.topic.clone(),
                    message_encoding: t.topic.message_encoding.clone(),
                    schema_encoding: t.topic.schema_encoding.clone(),
                });
            }
        }
        // Opening and reading may notice the same thing (a damaged header): say it once.
        let mut seen = HashSet::new();
        info.warnings.retain(|w| seen.insert(w.clone()));
        Ok(info)
    }

    /// Reads every chunk (checking its CRC) even though the summary describes the file: when
    /// damage is found, the counts and times become those of the messages that can be read,
    /// and the warnings say what is damaged and how many messages the summary counts are lost.
    fn check_against_scan(
        &self,
        summary: &mcap::Summary,
        info: &mut BagInfo,
    ) -> Result<(), RecordError> {
        let mut scan = BagInfo {
            message_count: 0,
            start_time_ns: None,
            end_time_ns: None,
            warnings: Vec::new(),
            topics: Vec::new(),
            metadata: Vec::new(),
            ..info.clone()
        };
        let read: HashSet<u64> = self.info_from_scan(&mut scan)?.into_iter().collect();
        if !scan.warnings.iter().any(BagWarning::is_damage) {
            return Ok(());
        }
        let total = info.message_count;
        info.message_count = scan.message_count;
        info.start_time_ns = scan.start_time_ns;
        info.end_time_ns = scan.end_time_ns;
        for t in &mut info.topics {
            let read = scan
                .topics
                .iter()
                .find(|s| s.topic.channel_id == t.topic.channel_id)
                .map_or(0, |s| s.message_count);
            t.lost_message_count = t.message_count.saturating_sub(read);
            t.message_count = read;
        }
        info.warnings
            .extend(scan.warnings.into_iter().filter(BagWarning::is_damage));
        self.name_lost_chunks(summary, &read, info)?;
        if total > scan.message_count {
            info.warnings.push(BagWarning::MessagesLost {
                lost: total - scan.message_count,
                total,
            });
        }
        Ok(())
    }

    fn info_from_summary(
        &self,
        summary: &mcap::Summary,
        info: &mut BagInfo,
    ) -> Result<(), RecordError> {
        info.complete = true;
        let counts = summary
            .stats
            .as_ref()
            .map(|s| s.channel_message_counts.clone())
            .unwrap_or_default();
        if let Some(stats) = &summary.stats {
            info.message_count = stats.message_count;
            if stats.message_count > 0 {
                info.start_time_ns = Some(stats.message_start_time);
                info.end_time_ns = Some(stats.message_end_time);
            }
            info.chunk_count = Some(u64::from(stats.chunk_count));
        }
        let mut compression: Vec<String> = summary
            .chunk_indexes
            .iter()
            .map(|c| c.compression.clone())
            .collect();
        compression.sort();
        compression.dedup();
        info.compression = compression;
        for channel in summary.channels.values() {
            info.topics.push(TopicSummary {
                topic: Arc::new(BagTopic::from_summary(channel)),
                message_count: counts.get(&channel.id).copied().unwrap_or(0),
                lost_message_count: 0,
            });
        }
        let mut file = File::open(&self.path).map_err(|source| RecordError::Open {
            path: self.path.clone(),
            source,
        })?;
        for index in &summary.metadata_indexes {
            match read_metadata(&mut file, index, self.file_size_bytes) {
                Ok(m) => info.metadata.push(BagMetadata {
                    name: m.name,
                    entries: m.metadata,
                }),
                Err(err) => info.warnings.push(BagWarning::MetadataUnreadable {
                    name: index.name.clone(),
                    reason: err.to_string(),
                }),
            }
        }
        Ok(())
    }

    /// The summary's chunk indexes name the chunks the scan did not read (skipped with damage
    /// before them) and, from their message indexes, the messages each held.
    fn name_lost_chunks(
        &self,
        summary: &mcap::Summary,
        read: &HashSet<u64>,
        info: &mut BagInfo,
    ) -> Result<(), RecordError> {
        let mut file = File::open(&self.path).map_err(|source| RecordError::Open {
            path: self.path.clone(),
            source,
        })?;
        let by_offset: HashMap<u64, &mcap::records::ChunkIndex> = summary
            .chunk_indexes
            .iter()
            .map(|c| (c.chunk_start_offset, c))
            .collect();
        let mut named = HashSet::new();
        for w in &mut info.warnings {
            if let BagWarning::CorruptChunk {
                offset_bytes,
                lost_messages,
                ..
            } = w
            {
                named.insert(*offset_bytes);
                if lost_messages.is_none() {
                    *lost_messages = by_offset
                        .get(offset_bytes)
                        .and_then(|c| indexed_messages(&mut file, c, self.file_size_bytes));
                }
            }
        }
        let mut unread: Vec<&mcap::records::ChunkIndex> = summary
            .chunk_indexes
            .iter()
            .filter(|c| !read.contains(&c.chunk_start_offset))
            .filter(|c| !named.contains(&c.chunk_start_offset))
            .collect();
        unread.sort_by_key(|c| c.chunk_start_offset);
        for c in unread {
            info.warnings.push(BagWarning::CorruptChunk {
                offset_bytes: c.chunk_start_offset,
                reason: "not read: in the bytes skipped after damage".to_string(),
                lost_messages: indexed_messages(&mut file, c, self.file_size_bytes),
            });
        }
        Ok(())
    }

    /// Reads the file through; returns the starts of the chunks read.
    fn info_from_scan(&self, info: &mut BagInfo) -> Result<Vec<u64>, RecordError> {
        let mut scanner = Scanner::open(&self.path)?;
        let mut schemas: HashMap<u16, SchemaParts> = HashMap::new();
        // The summary's channels name the messages of a chunk whose channel records were
        // in a damaged chunk.
        let mut topics: BTreeMap<u16, BagTopic> = self
            .summary
            .iter()
            .flat_map(|s| s.channels.values())
            .map(|c| (c.id, BagTopic::from_summary(c)))
            .collect();
        let mut counts: HashMap<u16, u64> = HashMap::new();
        let mut unknown_channels = HashSet::new();
        let mut saw_data_end = false;
        let mut warnings = Vec::new();
        while let Some(item) = scanner.next(&|_| false) {
            match item {
                Ok(Scanned::Schema {
                    id,
                    name,
                    encoding,
                    data,
                }) => {
                    schemas.entry(id).or_insert(SchemaParts {
                        name,
                        encoding,
                        data,
                    });
                }
                Ok(Scanned::Channel(channel)) => {
                    topics.entry(channel.id).or_insert_with(|| {
                        BagTopic::from_parts(&channel, schemas.get(&channel.schema_id))
                    });
                }
                Ok(Scanned::SkippedMessage(header)) | Ok(Scanned::Message { header, .. }) => {
                    if !topics.contains_key(&header.channel_id) {
                        if unknown_channels.insert(header.channel_id) {
                            info.warnings.push(BagWarning::UnknownChannel {
                                channel_id: header.channel_id,
                            });
                        }
                        continue;
                    }
                    *counts.entry(header.channel_id).or_insert(0) += 1;
                    info.message_count += 1;
                    let t = header.log_time;
                    info.start_time_ns = Some(info.start_time_ns.map_or(t, |s| s.min(t)));
                    info.end_time_ns = Some(info.end_time_ns.map_or(t, |e| e.max(t)));
                }
                Ok(Scanned::Metadata(m)) => info.metadata.push(BagMetadata {
                    name: m.name,
                    entries: m.metadata,
                }),
                Ok(Scanned::DataEnd) => saw_data_end = true,
                Ok(Scanned::Header(_)) => {}
                Err(w) => warnings.push(w),
            }
        }
        if !saw_data_end && !warnings.iter().any(BagWarning::is_stop) {
            warnings.push(BagWarning::Truncated {
                offset_bytes: scanner.file_size_bytes(),
                file_size_bytes: scanner.file_size_bytes(),
            });
        }
        info.warnings.extend(warnings);
        for (id, topic) in topics {
            info.topics.push(TopicSummary {
                topic: Arc::new(topic),
                message_count: counts.get(&id).copied().unwrap_or(0),
                lost_message_count: 0,
            });
        }
        Ok(scanner.chunks_read().to_vec())
    }

    /// The messages of the topics in `filter`, in file order (the order they were recorded).
    /// A damaged chunk is skipped with a warning ([`BagWarning::CorruptChunk`]); after damage
    /// that breaks the records' framing, reading goes on at the next intact chunk
    /// ([`BagWarning::Skipped`]); it stops at the end of a truncated file.
    pub fn messages(&self, filter: &TopicFilter) -> Result<BagMessages, RecordError> {
        let scanner = Scanner::open(&self.path)?;
        let mut messages = BagMessages {
            scanner,
            filter: filter.clone(),
            schemas: HashMap::new(),
            topics: HashMap::new(),
            selected: HashSet::new(),
            seen_topics: HashSet::new(),
            unknown_channels: HashSet::new(),
            warned_channels: HashSet::new(),
            warnings: Vec::new(),
            saw_data_end: false,
            ended: false,
        };
        if let Some(summary) = &self.summary {
            for channel in summary.channels.values() {
                messages.add_topic(BagTopic::from_summary(channel));
            }
        }
        Ok(messages)
    }
}

/// The messages of a bag, as an iterator. Inspect [`BagMessages::warnings`] once it ends.
pub struct BagMessages {
    scanner: Scanner,
    filter: TopicFilter,
    schemas: HashMap<u16, SchemaParts>,
    topics: HashMap<u16, Arc<BagTopic>>,
    selected: HashSet<u16>,
    seen_topics: HashSet<String>,
    unknown_channels: HashSet<u16>,
    warned_channels: HashSet<u16>,
    warnings: Vec<BagWarning>,
    saw_data_end: bool,
    ended: bool,
}

impl std::fmt::Debug for BagMessages {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BagMessages")
            .field("topics", &self.topics.len())
            .field("warnings", &self.warnings)
            .finish_non_exhaustive()
    }
}

impl BagMessages {
    /// What reading noticed so far: truncation, damage, topics asked for but absent, type
    /// mismatches, non-ROS 2 channels. Complete once the iterator has returned `None`.
    pub fn warnings(&self) -> &[BagWarning] {
        &self.warnings
    }

    /// Topics seen so far, by channel id.
    pub fn topics(&self) -> impl Iterator<Item = &Arc<BagTopic>> {
        self.topics.values()
    }

    fn add_topic(&mut self, topic: BagTopic) {
        if self.topics.contains_key(&topic.channel_id) {
            return;
        }
        self.seen_topics.insert(topic.topic.clone());
        match self.filter.select(&topic) {
            Selection::Take => {
                self.selected.insert(topic.channel_id);
                if !topic.is_ros2() && self.warned_channels.insert(topic.channel_id) {
                    self.warnings.push(BagWarning::NotRos2Encoding {
                        topic: topic.topic.clone(),
                        message_encoding: topic.message_encoding.clone(),
                        schema_encoding: topic.schema_encoding.clone(),
                    });
                }
            }
            Selection::Mismatch { expected } => self.warnings.push(BagWarning::TypeMismatch {
                topic: topic.topic.clone(),
                expected,
                found: topic.type_name.clone(),
            }),
            Selection::Skip => {}
        }
        self.topics.insert(topic.channel_id, Arc::new(topic));
    }

    fn end(&mut self) {
        if self.ended {
            return;
        }
        self.ended = true;
        if !self.saw_data_end && !self.warnings.iter().any(BagWarning::is_stop) {
            self.warnings.push(BagWarning::Truncated {
                offset_bytes: self.scanner.file_size_bytes(),
                file_size_bytes: self.scanner.file_size_bytes(),
            });
        }
        let mut missing: Vec<String> = self
            .filter
            .topics
            .iter()
            .map(|(t, _)| t.clone())
            .filter(|t| !self.seen_topics.contains(t))
            .collect();
        missing.sort();
        missing.dedup();
        for topic in missing {
            self.warnings.push(BagWarning::UnknownTopic { topic });
        }
    }
}

impl Iterator for BagMessages {
    type Item = BagMessage;

    fn next(&mut self) -> Option<BagMessage> {
        loop {
            let selected = &self.selected;
            let item = match self.scanner.next(&|id| selected.contains(&id)) {
                Some(item) => item,
                None => {
                    self.end();
                    return None;
                }
            };
            match item {
                Ok(Scanned::Message { header, data }) => {
                    match self.topics.get(&header.channel_id) {
                        Some(topic) => {
                            return Some(BagMessage {
                                topic: Arc::clone(topic),
                                sequence: header.sequence,
                                log_time_ns: header.log_time,
                                publish_time_ns: header.publish_time,
                                data,
                            })
                        }
                        None => self.unknown_channel(header.channel_id),
                    }
                }
                Ok(Scanned::SkippedMessage(header)) => {
                    if !self.topics.contains_key(&header.channel_id) {
                        self.unknown_channel(header.channel_id);
                    }
                }
                Ok(Scanned::Schema {
                    id,
                    name,
                    encoding,
                    data,
                }) => {
                    self.schemas.entry(id).or_insert(SchemaParts {
                        name,
                        encoding,
                        data,
                    });
                }
                Ok(Scanned::Channel(channel)) => {
                    let topic =
                        BagTopic::from_parts(&channel, self.schemas.get(&channel.schema_id));
                    self.add_topic(topic);
                }
                Ok(Scanned::DataEnd) => self.saw_data_end = true,
                Ok(Scanned::Header(_)) | Ok(Scanned::Metadata(_)) => {}
                Err(w) => self.warnings.push(w),
            }
        }
    }
}

impl BagMessages {
    fn unknown_channel(&mut self, channel_id: u16) {
        if self.unknown_channels.insert(channel_id) {
            self.warnings
                .push(BagWarning::UnknownChannel { channel_id });
        }
    }
}

fn read_up_to(file: &mut File, buf: &mut [u8]) -> io::Result<usize> {
    let mut filled = 0;
    while filled < buf.len() {
        match file.read(&mut buf[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(err) if err.kind() == io::ErrorKind::Interrupted => continue,
            Err(err) => return Err(err),
        }
    }
    Ok(filled)
}

/// `empty file`, or the first bytes in hex and as text, for a "not MCAP" message.
fn describe_start(bytes: &[u8]) -> String {
    if bytes.is_empty() {
        return "empty file".to_string();
    }
    let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02x}")).collect();
    let text: String = bytes
        .iter()
        .map(|&b| {
            if b.is_ascii_graphic() || b == b' ' {
                b as char
            } else {
                '.'
            }
        })
        .collect();
    format!("starts with {} \"{text}\"", hex.join(" "))
}

/// The messages a chunk held, from the message index records its chunk index points at;
/// `None` when one of them cannot be read.
fn indexed_messages(
    file: &mut File,
    chunk: &mcap::records::ChunkIndex,
    file_size_bytes: u64,
) -> Option<u64> {
    let mut total = 0u64;
    for &offset in chunk.message_index_offsets.values() {
        let mut prefix = [0u8; 9];
        file.seek(SeekFrom::Start(offset)).ok()?;
        file.read_exact(&mut prefix).ok()?;
        let len = u64::from_le_bytes(prefix[1..].try_into().ok()?);
        let fits = offset
            .checked_add(9)
            .and_then(|o| o.checked_add(len))
            .is_some_and(|end| end <= file_size_bytes);
        if prefix[0] != mcap::records::op::MESSAGE_INDEX
            || len > chunk.message_index_length
            || !fits
        {
            return None;
        }
        let mut body = vec![0u8; usize::try_from(len).ok()?];
        file.read_exact(&mut body).ok()?;
        match mcap::parse_record(prefix[0], &body).ok()? {
            mcap::records::Record::MessageIndex(index) => total += index.records.len() as u64,
            _ => return None,
        }
    }
    Some(total)
}

fn read_summary(
    file: &mut File,
    file_size_bytes: u64,
) -> Result<Option<mcap::Summary>, mcap::McapError> {
    let limit = file_size_bytes.max(SUMMARY_RECORD_LIMIT_BYTES);
    let mut reader = SummaryReader::new_with_options(
        SummaryReaderOptions::default()
            .with_file_size(file_size_bytes)
            .with_record_length_limit(usize::try_from(limit).unwrap_or(usize::MAX)),
    );
    while let Some(event) = reader.next_event() {
        match event? {
            SummaryReadEvent::ReadRequest(need) => {
                let n = loop {
                    match file.read(reader.insert(need)) {
                        Ok(n) => break n,
                        Err(err) if err.kind() == io::ErrorKind::Interrupted => continue,
                        Err(err) => return Err(err.into()),
                    }
                };
                reader.notify_read(n);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = file.seek(to)?;
                reader.notify_seeked(pos);
            }
        }
    }
    Ok(reader.finish())
}

/// Why one metadata record named by the summary's index cannot be read: a warning of the bag's
/// info ([`BagWarning::MetadataUnreadable`]), not an error of the whole file.
#[derive(Debug, thiserror::Error)]
enum MetadataError {
    /// The index entry reaches outside the file (or is shorter than a record header).
    #[error("index points outside the file (offset {offset_bytes}, length {length_bytes})")]
    OutsideFile {
        /// Where the record would start, in bytes from the start of the file.
        offset_bytes: u64,
        /// The record's length, in bytes.
        length_bytes: u64,
    },
    /// Seeking to or reading the record failed.
    #[error(transparent)]
    Io(#[from] io::Error),
    /// The record is longer than this machine can address.
    #[error(transparent)]
    TooLong(#[from] std::num::TryFromIntError),
    /// The index points at another kind of record.
    #[error("index points at a record of opcode {opcode:#04x}")]
    NotMetadata {
        /// The opcode found there.
        opcode: u8,
    },
    /// The record does not parse.
    #[error(transparent)]
    Parse(#[from] mcap::McapError),
}

fn read_metadata(
    file: &mut File,
    index: &mcap::records::MetadataIndex,
    file_size_bytes: u64,
) -> Result<mcap::records::Metadata, MetadataError> {
    let end = index.offset.checked_add(index.length);
    if index.length < 9 || end.is_none_or(|e| e > file_size_bytes) {
        return Err(MetadataError::OutsideFile {
            offset_bytes: index.offset,
            length_bytes: index.length,
        });
    }
    file.seek(SeekFrom::Start(index.offset))?;
    let len = usize::try_from(index.length)?;
    let mut buf = vec![0u8; len];
    file.read_exact(&mut buf)?;
    match mcap::parse_record(buf[0], &buf[9..])? {
        mcap::records::Record::Metadata(m) => Ok(m),
        other => Err(MetadataError::NotMetadata {
            opcode: other.opcode(),
        }),
    }
}
