//! One chunk record taken apart on its own: its framing checked, its content decompressed and
//! checked against its CRC before any record inside it is believed.

use mcap::records::op;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

/// Opcode and length prefix of every MCAP record, in bytes.
pub(crate) const RECORD_PREFIX_BYTES: u64 = 9;
/// A chunk body's fixed fields before its compression name: start time, end time,
/// uncompressed size (8 bytes each), uncompressed CRC and the name's length (4 bytes each).
const CHUNK_FIXED_BYTES: u64 = 8 + 8 + 8 + 4 + 4;
/// Longest compression name taken for real when looking for a chunk (`zstd`, `lz4`, ``), bytes.
const COMPRESSION_NAME_MAX_BYTES: u64 = 32;

/// Bytes needed from a record's start to check its chunk framing ([`chunk_length`]) for a
/// compression name of `name_bytes`.
pub(crate) fn chunk_probe_bytes(name_bytes: u64) -> u64 {
    RECORD_PREFIX_BYTES + CHUNK_FIXED_BYTES + name_bytes + 8
}

/// The length of the compression name of a chunk record starting with `head` (at least
/// `chunk_probe_bytes(0) - 8` bytes), if the start is a chunk record's.
pub(crate) fn chunk_name_bytes(head: &[u8]) -> Option<u64> {
    let at = usize::try_from(RECORD_PREFIX_BYTES + CHUNK_FIXED_BYTES - 4).ok()?;
    let name = u64::from(u32::from_le_bytes(head.get(at..at + 4)?.try_into().ok()?));
    (head.first() == Some(&op::CHUNK) && name <= COMPRESSION_NAME_MAX_BYTES).then_some(name)
}

/// The whole record's length in bytes (prefix included) that the fields inside the chunk give
/// (fixed fields, name, compressed data), if `head` (its first [`chunk_probe_bytes`] bytes) is
/// the start of a chunk record. The record's own length field is not used: it may be the
/// damaged part.
pub(crate) fn chunk_length(head: &[u8]) -> Option<u64> {
    let name = chunk_name_bytes(head)?;
    let at = usize::try_from(RECORD_PREFIX_BYTES + CHUNK_FIXED_BYTES + name).ok()?;
    let data = u64::from_le_bytes(head.get(at..at + 8)?.try_into().ok()?);
    (RECORD_PREFIX_BYTES + CHUNK_FIXED_BYTES + name + 8).checked_add(data)
}

/// The records inside one chunk: opcode and body of each.
pub(crate) type ChunkRecords = Vec<(u8, Vec<u8>)>;

/// Decompresses `record` (a whole chunk record, prefix included), checks its CRC, and returns
/// the records inside, or why the chunk cannot be read. Records and decompressed content are
/// limited to `limit_bytes`.
pub(crate) fn decode_chunk(record: &[u8], limit_bytes: u64) -> Result<ChunkRecords, String> {
    let options = LinearReaderOptions::default()
        .with_skip_start_magic(true)
        .with_skip_end_magic(true)
        // The CRC is checked before any record is yielded: a damaged chunk yields nothing.
        .with_prevalidate_chunk_crcs(true)
        .with_record_length_limit(usize::try_from(limit_bytes).unwrap_or(usize::MAX));
    let mut reader = LinearReader::new_with_options(options);
    let mut input = record;
    let mut records = Vec::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            LinearReadEvent::ReadRequest(need) => {
                let n = need.min(input.len());
                reader.insert(n).copy_from_slice(&input[..n]);
                reader.notify_read(n);
                input = &input[n..];
            }
            LinearReadEvent::Record { opcode, data } => records.push((opcode, data.to_vec())),
        }
    }
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunk_head(len: u64, name: &[u8], data: u64) -> Vec<u8> {
        let mut h = vec![op::CHUNK];
        h.extend_from_slice(&len.to_le_bytes());
        h.extend_from_slice(&[0u8; 28]);
        h.extend_from_slice(&(name.len() as u32).to_le_bytes());
        h.extend_from_slice(name);
        h.extend_from_slice(&data.to_le_bytes());
        h
    }

    #[test]
    fn length_from_the_fields_inside() {
        let h = chunk_head(32 + 4 + 8 + 100, b"zstd", 100);
        assert_eq!(chunk_length(&h), Some(9 + 32 + 4 + 8 + 100));
        let damaged_length_field = chunk_head(1 << 40, b"zstd", 100);
        assert_eq!(
            chunk_length(&damaged_length_field),
            Some(9 + 32 + 4 + 8 + 100)
        );
        assert_eq!(chunk_length(&chunk_head(0, &[b'z'; 33], 100)), None);
        let mut other = h.clone();
        other[0] = op::MESSAGE;
        assert_eq!(chunk_length(&other), None);
        assert_eq!(chunk_length(&h[..20]), None);
    }

    #[test]
    fn garbage_is_not_a_chunk() {
        assert!(decode_chunk(&[op::CHUNK, 1, 0, 0, 0, 0, 0, 0, 0, 0], 1 << 20).is_err());
        let mut h = chunk_head(32 + 4 + 8 + 3, b"zstd", 3);
        // 16 bytes uncompressed, from 3 bytes that are not zstd.
        h[9 + 16] = 16;
        h.extend_from_slice(&[1, 2, 3]);
        assert!(decode_chunk(&h, 1 << 20).is_err());
    }
}
