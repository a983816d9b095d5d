//! The one error type of the recorder, writer and reader.

use std::io;
use std::path::PathBuf;

/// Everything that can go wrong while recording or reading a bag.
///
/// Each variant names the file or directory it concerns, so a message on `/rosout` or a CLI
/// error says where the problem is without more context.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// A configuration value is out of range (for example a negative flush interval).
    #[error("invalid recorder setting `{field}`: {reason}")]
    InvalidConfig {
        /// The offending field of [`crate::record::RecorderConfig`].
        field: &'static str,
        /// Why it was refused.
        reason: String,
    },
    /// The bag directory does not exist and could not be created.
    #[error("cannot create bag directory {path}: {source}")]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A new bag file could not be created (unwritable directory, read-only file system, ...).
    #[error("cannot create bag file {path}: {source}")]
    CreateFile {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// The disk (or the quota) is full: the bag stops at its last flushed chunk.
    #[error("disk full while writing {path}: {source}")]
    DiskFull {
        /// The file being written.
        path: PathBuf,
        /// The underlying error (ENOSPC or EDQUOT).
        source: mcap::McapError,
    },
    /// Any other failure while writing MCAP records.
    #[error("cannot write bag file {path}: {source}")]
    Write {
        /// The file being written.
        path: PathBuf,
        /// The MCAP library's or the operating system's reason.
        source: mcap::McapError,
    },
    /// `fsync` of a flushed chunk failed.
    #[error("cannot sync bag file {path} to disk: {source}")]
    Sync {
        /// The file being synced.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// The writer is refused a call because an earlier write failed.
    #[error("bag file {path} is unusable after an earlier write error")]
    WriterFailed {
        /// The file whose writer failed.
        path: PathBuf,
    },
    /// The recorder's writer thread could not be started.
    #[error("cannot start the recorder thread: {source}")]
    Spawn {
        /// The operating system's reason.
        source: io::Error,
    },
    /// The recorder's writer thread panicked (a bug); the current file may lack its summary.
    #[error("the recorder thread panicked; {path:?} may lack its summary")]
    WriterPanicked {
        /// The file that was open, if any.
        path: Option<PathBuf>,
    },
    /// A directory named as a bag holds no `.mcap` file.
    #[error("{path}: a directory without any .mcap file: give a bag directory (as the node records, holding metadata.yaml and its .mcap files) or one .mcap file")]
    NoBagFiles {
        /// The directory.
        path: PathBuf,
    },
    /// A bag directory could not be listed.
    #[error("cannot list bag directory {path}: {source}")]
    ListDir {
        /// The directory.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A bag directory's `metadata.yaml` could not be written (its `.mcap` files are whole).
    #[error("cannot write {path}: {source}; the bag files are intact: `dragline bag-info --reindex` on their directory writes it once that is possible")]
    WriteMetadata {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A bag file could not be opened or read.
    #[error("cannot read bag file {path}: {source}")]
    Open {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: io::Error,
    },
    /// The file does not start with the MCAP magic bytes.
    #[error("{path} is not an MCAP file ({found})")]
    NotMcap {
        /// The file.
        path: PathBuf,
        /// What was found instead, for example `starts with 53 51 4c 69` or `empty file`.
        found: String,
    },
    /// The file is MCAP but nothing in it could be read (the header itself is damaged).
    #[error("cannot read MCAP file {path} at byte {offset_bytes}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Where reading stopped, in bytes from the start of the file.
        offset_bytes: u64,
        /// The MCAP library's reason.
        source: mcap::McapError,
    },
}

impl RecordError {
    /// Wraps an MCAP error raised while writing `path`, singling out a full disk.
    pub(crate) fn from_write(path: &std::path::Path, source: mcap::McapError) -> Self {
        let full = match &source {
            mcap::McapError::Io(err) => is_disk_full(err),
            _ => false,
        };
        if full {
            RecordError::DiskFull {
                path: path.to_path_buf(),
                source,
            }
        } else {
            RecordError::Write {
                path: path.to_path_buf(),
                source,
            }
        }
    }

    /// True for the errors that mean "no space left" (ENOSPC, EDQUOT).
    pub fn is_disk_full(&self) -> bool {
        matches!(self, RecordError::DiskFull { .. })
            || matches!(self, RecordError::CreateFile { source, .. } if is_disk_full(source))
            || matches!(self, RecordError::Sync { source, .. } if is_disk_full(source))
    }
}

/// ENOSPC (28) and EDQUOT (122 on Linux) both mean the bag cannot grow.
fn is_disk_full(err: &io::Error) -> bool {
    err.kind() == io::ErrorKind::StorageFull || matches!(err.raw_os_error(), Some(28) | Some(122))
}

/// Why [`crate::record::RecorderHandle::record`] did not queue a message. Every such message is
/// also counted in [`crate::record::RecorderStatus`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DropReason {
    /// The queue to the writer thread is full: the disk does not keep up.
    #[error("recorder queue full (capacity {capacity_messages} messages)")]
    QueueFull {
        /// The configured queue capacity, in messages.
        capacity_messages: usize,
    },
    /// The recorder has finished (or its thread has died); nothing more is recorded.
    #[error("recorder stopped")]
    Stopped,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enospc_is_a_full_disk_and_other_errors_are_not() {
        let path = std::path::Path::new("bags/x.mcap");
        let full =
            RecordError::from_write(path, mcap::McapError::Io(io::Error::from_raw_os_error(28)));
        assert!(full.is_disk_full());
        assert!(full
            .to_string()
            .starts_with("disk full while writing bags/x.mcap"));
        let denied = RecordError::from_write(
            path,
            mcap::McapError::Io(io::Error::from(io::ErrorKind::PermissionDenied)),
        );
        assert!(!denied.is_disk_full());
        assert!(matches!(denied, RecordError::Write { .. }));
    }
}
