//! [`BagInfo`]: what `dragline bag-info` prints, in the manner of `ros2 bag info`.

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

use crate::record::naming::UtcTime;
use crate::record::topic::BagTopic;
use crate::record::warning::BagWarning;

/// A topic and how many messages it has in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicSummary {
    /// The topic.
    pub topic: Arc<BagTopic>,
    /// Its messages that can be read.
    pub message_count: u64,
    /// Its messages the summary counts but that are in damaged parts of the file (0 when
    /// nothing is damaged or the file has no summary).
    pub lost_message_count: u64,
}

/// A metadata record (e.g. the rig YAML and the node's parameters).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagMetadata {
    /// The record's name.
    pub name: String,
    /// Its string map.
    pub entries: BTreeMap<String, String>,
}

/// A summary of one bag file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagInfo {
    /// The file.
    pub path: PathBuf,
    /// Its size, in bytes.
    pub file_size_bytes: u64,
    /// The MCAP header's profile (`ros2`), if the header could be read.
    pub profile: Option<String>,
    /// The library that wrote it.
    pub library: Option<String>,
    /// True when the file has its summary section (it was finished properly). When false the
    /// counts are those of the messages recovered by reading the file through.
    pub complete: bool,
    /// Messages in the file that can be read (all topics).
    pub message_count: u64,
    /// Earliest log time, ns since the Unix epoch; `None` without messages.
    pub start_time_ns: Option<u64>,
    /// Latest log time, ns since the Unix epoch; `None` without messages.
    pub end_time_ns: Option<u64>,
    /// Chunks in the file (from the summary).
    pub chunk_count: Option<u64>,
    /// Chunk compressions used (`zstd`; empty string for none), from the summary.
    pub compression: Vec<String>,
    /// Topics, sorted by name.
    pub topics: Vec<TopicSummary>,
    /// Metadata records.
    pub metadata: Vec<BagMetadata>,
    /// Everything noticed while reading.
    pub warnings: Vec<BagWarning>,
}

impl BagInfo {
    /// Time from the first to the last message, in ns (0 without messages).
    pub fn duration_ns(&self) -> u64 {
        match (self.start_time_ns, self.end_time_ns) {
            (Some(s), Some(e)) => e.saturating_sub(s),
            _ => 0,
        }
    }

    /// The summary of `topic`, if the file has it.
    pub fn topic(&self, topic: &str) -> Option<&TopicSummary> {
        self.topics.iter().find(|t| t.topic.topic == topic)
    }
}

fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 {
        format!("{bytes} B")
    } else {
        format!("{value:.1} {}", UNITS[unit])
    }
}

fn stamp(ns: u64) -> String {
    format!(
        "{} UTC ({}.{:09})",
        UtcTime::from_unix_ns(ns).human(),
        ns / 1_000_000_000,
        ns % 1_000_000_000
    )
}

impl fmt::Display for BagInfo {
    /// The layout of `ros2 bag info`, times in UTC.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const PAD: &str = "                   ";
        let name = self
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.path.display().to_string());
        writeln!(f, "Files:             {name}")?;
        writeln!(
            f,
            "Bag size:          {}",
            human_bytes(self.file_size_bytes)
        )?;
        writeln!(f, "Storage id:        mcap")?;
        if let Some(profile) = &self.profile {
            writeln!(f, "Profile:           {profile}")?;
        }
        let d = self.duration_ns();
        writeln!(
            f,
            "Duration:          {}.{:09}s",
            d / 1_000_000_000,
            d % 1_000_000_000
        )?;
        if let (Some(s), Some(e)) = (self.start_time_ns, self.end_time_ns) {
            writeln!(f, "Start:             {}", stamp(s))?;
            writeln!(f, "End:               {}", stamp(e))?;
        }
        writeln!(f, "Messages:          {}", self.message_count)?;
        if let Some(chunks) = self.chunk_count {
            let compression = if self.compression.is_empty() {
                String::new()
            } else {
                format!(" ({})", self.compression.join(", "))
            };
            writeln!(f, "Chunks:            {chunks}{compression}")?;
        }
        if !self.complete {
            writeln!(
                f,
                "Complete:          no (no summary; counts are what could be recovered)"
            )?;
        }
        if self.topics.is_empty() {
            writeln!(f, "Topic information: ")?;
        }
        for (i, t) in self.topics.iter().enumerate() {
            let lead = if i == 0 { "Topic information: " } else { PAD };
            let lost = if t.lost_message_count > 0 {
                format!(" ({} lost)", t.lost_message_count)
            } else {
                String::new()
            };
            writeln!(
                f,
                "{lead}Topic: {} | Type: {} | Count: {}{lost} | Serialization Format: {}",
                t.topic.topic, t.topic.type_name, t.message_count, t.topic.message_encoding
            )?;
        }
        for (i, m) in self.metadata.iter().enumerate() {
            let lead = if i == 0 { "Metadata:          " } else { PAD };
            let keys: Vec<&str> = m.entries.keys().map(String::as_str).collect();
            writeln!(f, "{lead}{} ({})", m.name, keys.join(", "))?;
        }
        for (i, w) in self.warnings.iter().enumerate() {
            let lead = if i == 0 { "Warnings:          " } else { PAD };
            writeln!(f, "{lead}{w}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::human_bytes;

    #[test]
    fn sizes_in_binary_units() {
        assert_eq!(human_bytes(512), "512 B");
        assert_eq!(human_bytes(1536), "1.5 KiB");
        assert_eq!(human_bytes(3 * 1024 * 1024), "3.0 MiB");
    }
}
