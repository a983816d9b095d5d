//! A start-to-end pass over an MCAP file's records that reads past damage: a chunk that fails
//! its checks (CRC, lengths, decompression) is reported and skipped, and after a record that
//! cannot be framed the pass resynchronises on the next intact chunk. It stops only at the
//! data end, the end of the file, or when no intact chunk follows the damage.

use std::collections::VecDeque;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use mcap::records::{op, Record};

use crate::record::chunk::{
    chunk_length, chunk_name_bytes, chunk_probe_bytes, decode_chunk, ChunkRecords,
    RECORD_PREFIX_BYTES,
};
use crate::record::error::RecordError;
use crate::record::warning::BagWarning;

/// Largest record or chunk (compressed or not) the reader accepts, unless the file is larger:
/// a damaged length field then gives a warning, not a huge allocation.
const RECORD_LENGTH_LIMIT_BYTES: u64 = 256 * 1024 * 1024;
/// Bytes read at a time while searching for the next chunk after damage.
const SEARCH_BLOCK_BYTES: u64 = 64 * 1024;
/// Length of the MCAP magic at the start of the file, bytes.
const MAGIC_BYTES: u64 = 8;

/// One record of interest, owned.
pub(crate) enum Scanned {
    Header(mcap::records::Header),
    Schema {
        id: u16,
        name: String,
        encoding: String,
        data: Vec<u8>,
    },
    Channel(mcap::records::Channel),
    /// A message the caller wanted (see [`Scanner::next`]), with its payload.
    Message {
        header: mcap::records::MessageHeader,
        data: Vec<u8>,
    },
    /// A message the caller did not want: only its header.
    SkippedMessage(mcap::records::MessageHeader),
    Metadata(mcap::records::Metadata),
    /// The data end record: everything after it is the summary section.
    DataEnd,
}

/// A damaged chunk whose warning waits for the message indexes after it (their entries are
/// the messages it held).
struct LostChunk {
    offset_bytes: u64,
    reason: String,
    lost_messages: Option<u64>,
}

impl LostChunk {
    fn warning(self) -> BagWarning {
        BagWarning::CorruptChunk {
            offset_bytes: self.offset_bytes,
            reason: self.reason,
            lost_messages: self.lost_messages,
        }
    }
}

/// What lies at the reading position.
enum Framed {
    /// The end of the file, exactly at a record boundary.
    End,
    /// A record whose length fits in the file: its opcode and whole bytes (prefix included).
    Record { opcode: u8, bytes: Vec<u8> },
    /// Not a record: an unknown opcode, or a length beyond the file (`cut`) or the limit.
    Bad { reason: String, cut: bool },
}

/// Reads a file's records from start to end, reading past damage (see the module).
pub(crate) struct Scanner {
    file: File,
    file_size_bytes: u64,
    limit_bytes: u64,
    /// Where the next top-level record starts, bytes from the start of the file.
    pos: u64,
    /// The end of the last chunk read (or of the magic): every record before it was framed by
    /// a checked chunk, so a search for the next chunk after damage starts here.
    confirmed: u64,
    /// The furthest position framed so far: records before it were yielded already.
    high_water: u64,
    /// Records of the chunk being read, and where that chunk starts.
    chunk: VecDeque<(u8, Vec<u8>)>,
    chunk_offset: u64,
    /// Warnings and records due before anything else.
    ready: VecDeque<Result<Scanned, BagWarning>>,
    lost: Option<LostChunk>,
    /// Starts of the chunks read, bytes from the start of the file.
    chunks_read: Vec<u64>,
    finished: bool,
}

impl Scanner {
    /// Opens `path` for a pass from its start (after the magic, which the caller checked).
    pub(crate) fn open(path: &Path) -> Result<Self, RecordError> {
        let open_err = |source: io::Error| RecordError::Open {
            path: PathBuf::from(path),
            source,
        };
        let file = File::open(path).map_err(open_err)?;
        let file_size_bytes = file.metadata().map_err(open_err)?.len();
        Ok(Scanner {
            file,
            file_size_bytes,
            limit_bytes: file_size_bytes.max(RECORD_LENGTH_LIMIT_BYTES),
            pos: MAGIC_BYTES.min(file_size_bytes),
            confirmed: MAGIC_BYTES.min(file_size_bytes),
            high_water: 0,
            chunk: VecDeque::new(),
            chunk_offset: 0,
            ready: VecDeque::new(),
            lost: None,
            chunks_read: Vec::new(),
            finished: false,
        })
    }

    /// The file's size, in bytes.
    pub(crate) fn file_size_bytes(&self) -> u64 {
        self.file_size_bytes
    }

    /// Starts of the chunks read so far (intact ones), bytes from the start of the file.
    pub(crate) fn chunks_read(&self) -> &[u64] {
        &self.chunks_read
    }

    /// The next record or warning; `None` at the data end, at the end of the file, or once
    /// reading had to stop. `want` tells whether a message on a channel id is wanted with its
    /// payload.
    pub(crate) fn next(
        &mut self,
        want: &dyn Fn(u16) -> bool,
    ) -> Option<Result<Scanned, BagWarning>> {
        loop {
            if let Some(item) = self.ready.pop_front() {
                return Some(item);
            }
            if let Some((opcode, body)) = self.chunk.pop_front() {
                match scanned(opcode, &body, want) {
                    Ok(Some(s)) => return Some(Ok(s)),
                    Ok(None) => continue,
                    Err(reason) => {
                        return Some(Err(BagWarning::CorruptChunk {
                            offset_bytes: self.chunk_offset,
                            reason: format!("a record inside does not parse: {reason}"),
                            lost_messages: None,
                        }))
                    }
                }
            }
            if self.finished {
                return None;
            }
            if let Err(w) = self.step(want) {
                self.stop(Err(w));
            }
        }
    }

    /// Reads one top-level record and queues what it gives.
    fn step(&mut self, want: &dyn Fn(u16) -> bool) -> Result<(), BagWarning> {
        let offset = self.pos;
        if let Some((op::CHUNK, length_field)) = self.frame_head(offset)? {
            // A chunk is framed by the fields inside it, checked by its CRC: a damaged record
            // length field then costs nothing.
            if let Some((len, records)) = self.chunk_at(offset)? {
                self.flush_lost();
                let recorded = length_field.saturating_add(RECORD_PREFIX_BYTES);
                if recorded != len {
                    self.ready.push_back(Err(BagWarning::ChunkLengthDamaged {
                        offset_bytes: offset,
                        recorded_bytes: recorded,
                        actual_bytes: len,
                    }));
                }
                self.start_chunk(offset, len, records);
                return Ok(());
            }
        }
        let (opcode, bytes) = match self.frame(offset)? {
            Framed::End => {
                self.stop(Ok(None));
                return Ok(());
            }
            Framed::Bad { reason, cut } => return self.resync(offset, reason, cut),
            Framed::Record { opcode, bytes } => (opcode, bytes),
        };
        let end = offset + bytes.len() as u64;
        // Back before damage (see `resync`): what was yielded there is not yielded again.
        let revisit = offset < self.high_water;
        self.high_water = self.high_water.max(end);
        let body = &bytes[RECORD_PREFIX_BYTES as usize..];
        match opcode {
            op::MESSAGE_INDEX if self.lost.is_some() => {
                let entries = match mcap::parse_record(opcode, body) {
                    Ok(Record::MessageIndex(index)) => Some(index.records.len() as u64),
                    _ => None,
                };
                if let Some(lost) = &mut self.lost {
                    lost.lost_messages = lost.lost_messages.zip(entries).map(|(a, b)| a + b);
                }
                self.pos = end;
            }
            op::CHUNK => {
                // Not intact (see above): why, and whether its framing can be trusted.
                self.flush_lost();
                let reason = match decode_chunk(&bytes, self.limit_bytes) {
                    Ok(_) => "its record length disagrees with the lengths inside it".to_string(),
                    Err(reason) => reason,
                };
                // Its lengths agree and a record follows: its message indexes come next, and
                // their entries are the messages it held.
                if chunk_length(&bytes) == Some(bytes.len() as u64) && self.plausible_at(end)? {
                    self.lost = Some(LostChunk {
                        offset_bytes: offset,
                        reason,
                        lost_messages: Some(0),
                    });
                    self.pos = end;
                } else {
                    self.ready.push_back(Err(BagWarning::CorruptChunk {
                        offset_bytes: offset,
                        reason,
                        lost_messages: None,
                    }));
                    return self.resync_quietly(offset);
                }
            }
            op::DATA_END | op::FOOTER => {
                self.flush_lost();
                self.stop(Ok((opcode == op::DATA_END).then_some(Scanned::DataEnd)));
            }
            op::HEADER | op::SCHEMA | op::CHANNEL | op::MESSAGE | op::METADATA => {
                self.flush_lost();
                match scanned(opcode, body, want) {
                    Ok(s) => {
                        if !revisit {
                            self.ready.extend(s.map(Ok));
                        }
                        self.pos = end;
                    }
                    Err(reason) => return self.resync(offset, reason, false),
                }
            }
            _ => {
                self.flush_lost();
                self.pos = end;
            }
        }
        Ok(())
    }

    /// Ends the pass, with a last item.
    fn stop(&mut self, last: Result<Option<Scanned>, BagWarning>) {
        self.flush_lost();
        match last {
            Ok(s) => self.ready.extend(s.map(Ok)),
            Err(w) => self.ready.push_back(Err(w)),
        }
        self.finished = true;
    }

    fn flush_lost(&mut self) {
        if let Some(lost) = self.lost.take() {
            self.ready.push_back(Err(lost.warning()));
        }
    }

    /// Reads on from the chunk at `offset`, `len` bytes long, its records first.
    fn start_chunk(&mut self, offset: u64, len: u64, records: ChunkRecords) {
        self.chunk = records.into();
        self.chunk_offset = offset;
        self.chunks_read.push(offset);
        self.pos = offset + len;
        self.confirmed = self.pos;
        self.high_water = self.high_water.max(self.pos);
    }

    /// After a record at `offset` that cannot be read for `reason`: goes on at the next intact
    /// chunk, saying what was skipped, or stops (truncated when the record ran past the end).
    /// The search starts after the last chunk read, not at `offset`: the length of a record
    /// between them (a message index, say) may be what was damaged, and have led past chunks.
    fn resync(&mut self, offset: u64, reason: String, cut: bool) -> Result<(), BagWarning> {
        self.flush_lost();
        let from = if self.confirmed < offset {
            self.confirmed
        } else {
            offset + 1
        };
        match self.find_chunk(from)? {
            Some((at, bytes, records)) => {
                self.ready.push_back(Err(BagWarning::Skipped {
                    offset_bytes: offset,
                    resumed_at_bytes: at,
                    reason,
                }));
                self.start_chunk(at, bytes, records);
            }
            None if cut => self.stop(Err(BagWarning::Truncated {
                offset_bytes: offset,
                file_size_bytes: self.file_size_bytes,
            })),
            None => self.stop(Err(BagWarning::Damaged {
                offset_bytes: offset,
                reason,
            })),
        }
        Ok(())
    }

    /// Goes on at the next intact chunk after a damaged chunk at `offset` (already reported),
    /// or stops.
    fn resync_quietly(&mut self, offset: u64) -> Result<(), BagWarning> {
        match self.find_chunk(offset + 1)? {
            Some((at, bytes, records)) => self.start_chunk(at, bytes, records),
            None => self.stop(Ok(None)),
        }
        Ok(())
    }

    /// The first intact chunk at or after `from`: its offset, length and records. A candidate
    /// is an opcode 0x06 followed by a plausible compression name and length, whose content
    /// decompresses and matches its CRC.
    fn find_chunk(&mut self, from: u64) -> Result<Option<(u64, u64, ChunkRecords)>, BagWarning> {
        let mut block_start = from;
        while block_start < self.file_size_bytes {
            let n = SEARCH_BLOCK_BYTES.min(self.file_size_bytes - block_start);
            let block = self.read_at(block_start, n)?;
            for (i, _) in block.iter().enumerate().filter(|(_, b)| **b == op::CHUNK) {
                let at = block_start + i as u64;
                // Most candidates fail on the compression name's length: check it in the
                // block when it is there, without another read.
                let probe = usize::try_from(chunk_probe_bytes(0)).unwrap_or(usize::MAX);
                if block.len() - i >= probe && chunk_name_bytes(&block[i..]).is_none() {
                    continue;
                }
                if let Some(found) = self.chunk_at(at)? {
                    return Ok(Some((at, found.0, found.1)));
                }
            }
            block_start += n;
        }
        Ok(None)
    }

    /// The intact chunk at `at`, if there is one: its length and records.
    fn chunk_at(&mut self, at: u64) -> Result<Option<(u64, ChunkRecords)>, BagWarning> {
        let left = self.file_size_bytes - at;
        let short = chunk_probe_bytes(0);
        if left < short {
            return Ok(None);
        }
        let head = self.read_at(at, short)?;
        let Some(name) = chunk_name_bytes(&head) else {
            return Ok(None);
        };
        if left < chunk_probe_bytes(name) {
            return Ok(None);
        }
        let head = self.read_at(at, chunk_probe_bytes(name))?;
        let Some(len) = chunk_length(&head).filter(|&l| l <= left && l <= self.limit_bytes) else {
            return Ok(None);
        };
        let mut bytes = self.read_at(at, len)?;
        // Decoded by the lengths inside it, whatever its length field says.
        bytes[1..9].copy_from_slice(&(len - RECORD_PREFIX_BYTES).to_le_bytes());
        Ok(decode_chunk(&bytes, self.limit_bytes)
            .ok()
            .map(|records| (len, records)))
    }

    /// True when a record could start at `at`: the end of the file, or a known opcode whose
    /// length fits in the file.
    fn plausible_at(&mut self, at: u64) -> Result<bool, BagWarning> {
        Ok(match self.frame_head(at)? {
            None => at == self.file_size_bytes,
            Some((opcode, len)) => {
                known_opcode(opcode) && len <= self.file_size_bytes - at - RECORD_PREFIX_BYTES
            }
        })
    }

    /// Opcode and length of the record at `at`, if the file has 9 bytes there.
    fn frame_head(&mut self, at: u64) -> Result<Option<(u8, u64)>, BagWarning> {
        if self.file_size_bytes.saturating_sub(at) < RECORD_PREFIX_BYTES {
            return Ok(None);
        }
        let head = self.read_at(at, RECORD_PREFIX_BYTES)?;
        let mut len = [0u8; 8];
        len.copy_from_slice(&head[1..9]);
        Ok(Some((head[0], u64::from_le_bytes(len))))
    }

    fn frame(&mut self, at: u64) -> Result<Framed, BagWarning> {
        let left = self.file_size_bytes.saturating_sub(at);
        if left == 0 {
            return Ok(Framed::End);
        }
        let Some((opcode, len)) = self.frame_head(at)? else {
            return Ok(Framed::Bad {
                reason: format!("{left} bytes left, less than a record's opcode and length"),
                cut: true,
            });
        };
        if !known_opcode(opcode) {
            return Ok(Framed::Bad {
                reason: format!("unknown opcode {opcode:#04x}"),
                cut: false,
            });
        }
        let room = left - RECORD_PREFIX_BYTES;
        if len > room {
            return Ok(Framed::Bad {
                reason: format!(
                    "record of opcode {opcode:#04x} claims {len} bytes, {room} left in the file"
                ),
                cut: true,
            });
        }
        if len > self.limit_bytes {
            return Ok(Framed::Bad {
                reason: format!("record of opcode {opcode:#04x} claims {len} bytes"),
                cut: false,
            });
        }
        let bytes = self.read_at(at, RECORD_PREFIX_BYTES + len)?;
        Ok(Framed::Record { opcode, bytes })
    }

    /// `len` bytes at `at` (the caller checked they are in the file).
    fn read_at(&mut self, at: u64, len: u64) -> Result<Vec<u8>, BagWarning> {
        let failed = |err: io::Error| BagWarning::ReadFailed {
            offset_bytes: at,
            reason: err.to_string(),
        };
        let len = usize::try_from(len).map_err(|e| BagWarning::ReadFailed {
            offset_bytes: at,
            reason: e.to_string(),
        })?;
        self.file.seek(SeekFrom::Start(at)).map_err(failed)?;
        let mut buf = vec![0u8; len];
        self.file.read_exact(&mut buf).map_err(failed)?;
        Ok(buf)
    }
}

/// Opcodes of the MCAP specification (0x01 header to 0x0F data end) and the user range.
fn known_opcode(opcode: u8) -> bool {
    matches!(opcode, op::HEADER..=op::DATA_END | 0x80..=0xff)
}

/// The record of interest `opcode` and `body` make, if it is one, or why it does not parse.
fn scanned(opcode: u8, body: &[u8], want: &dyn Fn(u16) -> bool) -> Result<Option<Scanned>, String> {
    if !matches!(
        opcode,
        op::HEADER | op::SCHEMA | op::CHANNEL | op::MESSAGE | op::METADATA
    ) {
        return Ok(None);
    }
    let record = mcap::parse_record(opcode, body).map_err(|e| e.to_string())?;
    Ok(Some(match record {
        Record::Header(header) => Scanned::Header(header),
        Record::Schema { header, data } => Scanned::Schema {
            id: header.id,
            name: header.name,
            encoding: header.encoding,
            data: data.into_owned(),
        },
        Record::Channel(channel) => Scanned::Channel(channel),
        Record::Message { header, data } => {
            if want(header.channel_id) {
                Scanned::Message {
                    header,
                    data: data.into_owned(),
                }
            } else {
                Scanned::SkippedMessage(header)
            }
        }
        Record::Metadata(metadata) => Scanned::Metadata(metadata),
        _ => return Ok(None),
    }))
}
