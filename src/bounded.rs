//! Bounded reads of the text files a user names (rig files, params files): a size cap, so
//! that `--rig /dev/zero` or a 70 MB file is refused at once instead of read into memory, and
//! a nesting cap checked in one linear pass before any YAML parser sees the text (parsers
//! take seconds to minutes on 10,000 to 100,000 nested levels).

use std::io::Read;
use std::path::Path;

/// Largest rig or params file read (bytes). The reference rig is about 20 kB.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Deepest YAML nesting accepted (block indentation levels and flow brackets together). The
/// reference rig nests 4 deep, an rclcpp params file about 6.
pub const MAX_DEPTH: usize = 64;

/// Why a file was not read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error(
        "it is larger than {} MiB (a rig or params file is a few kB; is it the right file?)",
        MAX_FILE_BYTES >> 20
    )]
    TooLarge,
}

/// The file's bytes, at most [`MAX_FILE_BYTES`] of them (more is [`ReadError::TooLarge`],
/// found after reading one byte past the cap, whatever the file's reported size).
pub fn read_capped(path: &Path) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge);
    }
    Ok(bytes)
}

/// The first line (1-based) at which `text` nests deeper than [`MAX_DEPTH`], and that depth.
/// Depth counts the enclosing block indentation levels, the `- ` entries that open a
/// sequence on the same line, and the open flow brackets (`[`, `{`) outside quotes and
/// comments: a conservative count (it may overcount, never undercount by much).
pub fn too_deep(text: &str) -> Option<(usize, usize)> {
    let mut indents: Vec<usize> = Vec::new();
    let mut flow = 0usize;
    for (i, line) in text.lines().enumerate() {
        let body = line.trim_start_matches(' ');
        if body.is_empty() || body.starts_with('#') {
            continue;
        }
        let depth = if flow == 0 {
            let indent = line.len() - body.len();
            while indents.last().is_some_and(|&top| top >= indent) {
                indents.pop();
            }
            indents.push(indent);
            indents.len() + leading_dashes(body)
        } else {
            indents.len()
        };
        let deepest = depth + flow + deepest_flow(body, &mut flow);
        if deepest > MAX_DEPTH {
            return Some((i + 1, deepest));
        }
    }
    None
}

/// How many `- ` sequence entries open the line (`- - - x` nests three deep).
fn leading_dashes(body: &str) -> usize {
    let mut n = 0;
    let mut rest = body;
    while let Some(r) = rest.strip_prefix("- ").or(rest.strip_prefix("-\t")) {
        n += 1;
        rest = r.trim_start();
    }
    n
}

/// Updates the open flow-bracket count over one line; returns the most brackets opened on it
/// beyond those open at its start.
fn deepest_flow(body: &str, open: &mut usize) -> usize {
    let start = *open;
    let mut most = 0;
    let mut quote: Option<char> = None;
    for c in body.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '\'' | '"') => quote = Some(c),
            (None, '#') => break,
            (None, '[' | '{') => {
                *open += 1;
                most = most.max(open.saturating_sub(start));
            }
            (None, ']' | '}') => *open = open.saturating_sub(1),
            _ => {}
        }
    }
    most
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_rig_is_shallow() {
        assert_eq!(too_deep(crate::rig::REFERENCE_RIG_YAML), None);
    }

    #[test]
    fn deep_flow_block_and_sequence_nesting_is_found_on_its_line() {
        let flow = format!("a: {}1{}\n", "[".repeat(100), "]".repeat(100));
        assert_eq!(too_deep(&flow).map(|(l, _)| l), Some(1));
        let block: String = (0..100)
            .map(|i| format!("{}k{i}:\n", " ".repeat(i)))
            .collect();
        assert_eq!(too_deep(&block).map(|(l, _)| l), Some(MAX_DEPTH + 1));
        let dashes = format!("{}x\n", "- ".repeat(100));
        assert!(too_deep(&dashes).is_some());
        let quoted = format!("a: '{}'\n", "[".repeat(100));
        assert_eq!(too_deep(&quoted), None);
    }

    #[test]
    fn a_file_past_the_cap_is_refused_without_reading_it_all() {
        match read_capped(Path::new("/dev/zero")) {
            Err(ReadError::TooLarge) => {}
            other => panic!("{other:?}"),
        }
    }
}
