//! A start-to-end pass over an MCAP file's records that stops, rather than fails, at the first
//! record it cannot read (the end of a truncated file, a damaged chunk).

use std::fs::File;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

use mcap::records::{op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::record::error::RecordError;
use crate::record::warning::BagWarning;

/// Largest record or chunk (compressed or not) the reader accepts, unless the file is larger:
/// a damaged length field then gives a warning, not a huge allocation.
const RECORD_LENGTH_LIMIT_BYTES: u64 = 256 * 1024 * 1024;
/// Largest single read, in bytes.
const READ_BLOCK_BYTES: usize = 1024 * 1024;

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

/// Drives mcap's sans-io linear reader over a file.
pub(crate) struct Scanner {
    file: File,
    file_size_bytes: u64,
    bytes_read: u64,
    reader: LinearReader,
    finished: bool,
}

impl Scanner {
    /// Opens `path` for a pass from its start (magic included).
    pub(crate) fn open(path: &Path) -> Result<Self, RecordError> {
        let open_err = |source: io::Error| RecordError::Open {
            path: PathBuf::from(path),
            source,
        };
        let file = File::open(path).map_err(open_err)?;
        let file_size_bytes = file.metadata().map_err(open_err)?.len();
        let limit = file_size_bytes.max(RECORD_LENGTH_LIMIT_BYTES);
        let options = LinearReaderOptions::default()
            .with_skip_end_magic(true)
            // Yield a chunk's messages only once its CRC checks out: a torn chunk yields none.
            .with_prevalidate_chunk_crcs(true)
            .with_record_length_limit(usize::try_from(limit).unwrap_or(usize::MAX));
        Ok(Scanner {
            file,
            file_size_bytes,
            bytes_read: 0,
            reader: LinearReader::new_with_options(options),
            finished: false,
        })
    }

    /// The file's size, in bytes.
    pub(crate) fn file_size_bytes(&self) -> u64 {
        self.file_size_bytes
    }

    /// The next record, `None` at the data end or the end of the file, or the warning that
    /// says why reading stopped early. `want` tells whether a message on a channel id is
    /// wanted with its payload.
    pub(crate) fn next(
        &mut self,
        want: &dyn Fn(u16) -> bool,
    ) -> Option<Result<Scanned, BagWarning>> {
        if self.finished {
            return None;
        }
        loop {
            let event = match self.reader.next_event() {
                None => {
                    self.finished = true;
                    return None;
                }
                Some(Err(err)) => {
                    self.finished = true;
                    return Some(Err(self.stop_warning(&err)));
                }
                Some(Ok(event)) => event,
            };
            match event {
                LinearReadEvent::ReadRequest(need) => {
                    let want_bytes = need.clamp(1, READ_BLOCK_BYTES);
                    let buf = self.reader.insert(want_bytes);
                    let n = loop {
                        match self.file.read(buf) {
                            Ok(n) => break n,
                            Err(err) if err.kind() == io::ErrorKind::Interrupted => continue,
                            Err(err) => {
                                self.finished = true;
                                return Some(Err(BagWarning::ReadFailed {
                                    offset_bytes: self.bytes_read,
                                    reason: err.to_string(),
                                }));
                            }
                        }
                    };
                    self.bytes_read += n as u64;
                    self.reader.notify_read(n);
                }
                LinearReadEvent::Record { opcode, data } => {
                    if opcode == op::DATA_END {
                        self.finished = true;
                        return Some(Ok(Scanned::DataEnd));
                    }
                    if !matches!(
                        opcode,
                        op::HEADER | op::SCHEMA | op::CHANNEL | op::MESSAGE | op::METADATA
                    ) {
                        continue;
                    }
                    let record = match mcap::parse_record(opcode, data) {
                        Ok(record) => record,
                        Err(err) => {
                            self.finished = true;
                            let offset_bytes = self.bytes_read;
                            return Some(Err(BagWarning::Damaged {
                                offset_bytes,
                                reason: err.to_string(),
                            }));
                        }
                    };
                    let scanned = match record {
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
                        _ => continue,
                    };
                    return Some(Ok(scanned));
                }
            }
        }
    }

    /// Classifies an error of the linear reader: the end of the file, or damage.
    fn stop_warning(&self, err: &mcap::McapError) -> BagWarning {
        let at_end = self.bytes_read >= self.file_size_bytes;
        let size_limited = matches!(
            err,
            mcap::McapError::RecordTooLarge { .. } | mcap::McapError::ChunkTooLarge(_)
        );
        if at_end || matches!(err, mcap::McapError::UnexpectedEof) {
            BagWarning::Truncated {
                offset_bytes: self.bytes_read,
                file_size_bytes: self.file_size_bytes,
            }
        } else if size_limited {
            BagWarning::Damaged {
                offset_bytes: self.bytes_read,
                reason: format!("{err} (a length field larger than the file)"),
            }
        } else {
            BagWarning::Damaged {
                offset_bytes: self.bytes_read,
                reason: err.to_string(),
            }
        }
    }
}
