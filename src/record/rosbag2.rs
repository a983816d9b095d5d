//! A run's bag as rosbag2 lays it out: a directory holding the run's `.mcap` files and
//! `metadata.yaml`, the file `ros2 bag info`, `ros2 bag play` and the `rosbags` Python library
//! open first. The metadata is built from the files themselves (their summaries, or a read
//! through when a file was cut short), so the recorder's finish and `dragline bag-info
//! --reindex` after a kill write the same thing.
//!
//! The layout is that of rosbag2's `rosbag2_storage/yaml.hpp` for bag format 9 (Iron, Jazzy):
//! the offered QoS profiles as a YAML sequence with the policies as words. Built with the
//! `humble` feature it is format 5 (Humble): the profiles as one YAML string with the policies
//! as integers, and no type hashes, custom data or distribution.

use crate::record::error::RecordError;
use crate::record::info::BagInfo;
use crate::record::reader::{BagReader, TopicFilter};
use crate::record::topic::TopicInfo;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The metadata file's name in a bag directory.
pub const METADATA_FILE: &str = "metadata.yaml";

/// The bag format version written: 9 for Jazzy (and Iron), 5 for Humble.
pub const VERSION: u32 = if cfg!(feature = "humble") { 5 } else { 9 };

/// The ROS 2 distribution written in the metadata.
pub const ROS_DISTRO: &str = if cfg!(feature = "humble") {
    "humble"
} else {
    "jazzy"
};

/// One file of the run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileEntry {
    /// Its path relative to the directory.
    pub path: String,
    /// First message log time, ns since the Unix epoch (0 without messages).
    pub start_ns: u64,
    /// Last minus first message log time, ns.
    pub duration_ns: u64,
    /// Messages in it that can be read.
    pub message_count: u64,
}

/// One topic across the run's files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicEntry {
    pub name: String,
    /// The type (schema) name, `std_msgs/msg/Float64`.
    pub type_name: String,
    /// `cdr`.
    pub serialization_format: String,
    /// The channel's `offered_qos_profiles` YAML (empty if the channel had none).
    pub offered_qos_profiles: String,
    /// The channel's `topic_type_hash` (`RIHS01_...`), empty if unknown.
    pub type_description_hash: String,
    /// Messages of the topic in all files.
    pub message_count: u64,
}

/// A bag directory's `metadata.yaml`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunMetadata {
    pub files: Vec<FileEntry>,
    /// Topics by name.
    pub topics: Vec<TopicEntry>,
    /// First message log time over all files, ns since the Unix epoch (0 without messages).
    pub start_ns: u64,
    /// Last minus first message log time over all files, ns.
    pub duration_ns: u64,
    pub message_count: u64,
}

/// The `.mcap` files of a bag directory, in roll-over order (`..._0.mcap`, `..._1.mcap`, ...,
/// then any others by name).
pub fn bag_files(dir: &Path) -> Result<Vec<PathBuf>, RecordError> {
    let read = std::fs::read_dir(dir).map_err(|source| RecordError::ListDir {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = read
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    files.sort_by_key(|p| (roll_index(p).unwrap_or(u64::MAX), p.clone()));
    Ok(files)
}

/// The files of a bag named on the command line: the file itself, or a bag directory's
/// `.mcap` files in roll-over order (refused when it has none).
pub fn run_files(path: &Path) -> Result<Vec<PathBuf>, RecordError> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let files = bag_files(path)?;
    if files.is_empty() {
        return Err(RecordError::NoBagFiles {
            path: path.to_path_buf(),
        });
    }
    Ok(files)
}

/// `N` of a file named `..._N.mcap`.
fn roll_index(p: &Path) -> Option<u64> {
    let stem = p.file_stem()?.to_str()?;
    stem.rsplit_once('_')?.1.parse().ok()
}

impl RunMetadata {
    /// The metadata of files this process has just written (paths inside `dir`): from their
    /// summaries alone (a read through for a file without one), so finishing a long run does
    /// not read it all again.
    pub fn from_written_files(dir: &Path, files: &[PathBuf]) -> Result<RunMetadata, RecordError> {
        let mut infos = Vec::with_capacity(files.len());
        for f in files {
            infos.push(BagReader::open(f)?.summary_info()?);
        }
        Ok(RunMetadata::from_infos(dir, &infos))
    }

    /// The metadata of files already summarised.
    pub fn from_infos(dir: &Path, infos: &[BagInfo]) -> RunMetadata {
        let mut topics: BTreeMap<String, TopicEntry> = BTreeMap::new();
        let mut files = Vec::with_capacity(infos.len());
        let (mut start, mut end) = (u64::MAX, 0);
        for info in infos {
            let rel = info.path.strip_prefix(dir).unwrap_or(&info.path);
            files.push(FileEntry {
                path: rel.to_string_lossy().into_owned(),
                start_ns: info.start_time_ns.unwrap_or(0),
                duration_ns: info.duration_ns(),
                message_count: info.message_count,
            });
            if let (Some(s), Some(e)) = (info.start_time_ns, info.end_time_ns) {
                start = start.min(s);
                end = end.max(e);
            }
            for t in &info.topics {
                let entry = topics
                    .entry(t.topic.topic.clone())
                    .or_insert_with(|| TopicEntry {
                        name: t.topic.topic.clone(),
                        type_name: t.topic.type_name.clone(),
                        serialization_format: t.topic.message_encoding.clone(),
                        offered_qos_profiles: t
                            .topic
                            .offered_qos_profiles
                            .clone()
                            .unwrap_or_default(),
                        type_description_hash: t.topic.type_hash.clone().unwrap_or_default(),
                        message_count: 0,
                    });
                entry.message_count += t.message_count;
            }
        }
        let (start_ns, duration_ns) = if start <= end {
            (start, end - start)
        } else {
            (0, 0)
        };
        RunMetadata {
            message_count: files.iter().map(|f| f.message_count).sum(),
            files,
            topics: topics.into_values().collect(),
            start_ns,
            duration_ns,
        }
    }

    /// The YAML text, laid out as rosbag2 (yaml-cpp) writes it.
    pub fn to_yaml(&self) -> String {
        let mut y = String::from("rosbag2_bagfile_information:\n");
        let _ = writeln!(y, "  version: {VERSION}");
        y.push_str("  storage_identifier: mcap\n");
        let _ = writeln!(y, "  duration:\n    nanoseconds: {}", self.duration_ns);
        let _ = writeln!(
            y,
            "  starting_time:\n    nanoseconds_since_epoch: {}",
            self.start_ns
        );
        let _ = writeln!(y, "  message_count: {}", self.message_count);
        list_key(&mut y, "topics_with_message_count", self.topics.is_empty());
        for t in &self.topics {
            y.push_str("    - topic_metadata:\n");
            let _ = writeln!(y, "        name: {}", scalar(&t.name));
            let _ = writeln!(y, "        type: {}", scalar(&t.type_name));
            let _ = writeln!(
                y,
                "        serialization_format: {}",
                scalar(&t.serialization_format)
            );
            y.push_str(&qos_field(&t.offered_qos_profiles));
            if VERSION >= 7 {
                let _ = writeln!(
                    y,
                    "        type_description_hash: {}",
                    scalar(&t.type_description_hash)
                );
            }
            let _ = writeln!(y, "      message_count: {}", t.message_count);
        }
        y.push_str("  compression_format: \"\"\n  compression_mode: \"\"\n");
        list_key(&mut y, "relative_file_paths", self.files.is_empty());
        for f in &self.files {
            let _ = writeln!(y, "    - {}", scalar(&f.path));
        }
        list_key(&mut y, "files", self.files.is_empty());
        for f in &self.files {
            let _ = writeln!(y, "    - path: {}", scalar(&f.path));
            let _ = writeln!(
                y,
                "      starting_time:\n        nanoseconds_since_epoch: {}",
                f.start_ns
            );
            let _ = writeln!(y, "      duration:\n        nanoseconds: {}", f.duration_ns);
            let _ = writeln!(y, "      message_count: {}", f.message_count);
        }
        if VERSION >= 6 {
            y.push_str("  custom_data: ~\n");
        }
        if VERSION >= 8 {
            let _ = writeln!(y, "  ros_distro: {ROS_DISTRO}");
        }
        y
    }

    /// Writes `dir/metadata.yaml` (through a temporary file and a rename, so a reader never
    /// sees half of it). Returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, RecordError> {
        let path = dir.join(METADATA_FILE);
        let tmp = dir.join(format!(".{METADATA_FILE}.tmp"));
        let io = |source| RecordError::WriteMetadata {
            path: path.clone(),
            source,
        };
        std::fs::write(&tmp, self.to_yaml()).map_err(io)?;
        std::fs::rename(&tmp, &path).map_err(io)?;
        Ok(path)
    }
}

/// What [`reindex`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reindexed {
    /// The `metadata.yaml` written.
    pub metadata_path: PathBuf,
    /// The metadata written.
    pub metadata: RunMetadata,
    /// Each file's summary as written (every chunk checked), in roll-over order.
    pub infos: Vec<BagInfo>,
    /// Files that had no summary (a killed recording) and were rewritten with one, each with
    /// the name its original was kept under.
    pub repaired: Vec<(PathBuf, PathBuf)>,
}

/// Makes a bag directory whole again after a recording was killed: every `.mcap` file
/// without its summary is rewritten with every message that can be read from it, its
/// channels and metadata records, and a summary (the original is kept beside it as
/// `NAME.mcap.orig`), and `metadata.yaml` is written from the files. Readers that need the
/// summary (rosbag2, `rosbags`) can then open the directory.
pub fn reindex(dir: &Path) -> Result<Reindexed, RecordError> {
    let mut repaired = Vec::new();
    let mut infos = Vec::new();
    for f in &bag_files(dir)? {
        let reader = BagReader::open(f)?;
        let info = reader.info()?;
        if reader.is_complete() {
            infos.push(info);
        } else {
            repaired.push((f.clone(), repair(f, &reader, &info)?));
            infos.push(BagReader::open(f)?.info()?);
        }
    }
    let metadata = RunMetadata::from_infos(dir, &infos);
    let metadata_path = metadata.write(dir)?;
    Ok(Reindexed {
        metadata_path,
        metadata,
        infos,
        repaired,
    })
}

/// Rewrites `file` (an MCAP file without its summary, open in `reader`, described by
/// `info`) from what can be read of it, keeping the original as `file.orig`. Returns the
/// original's new path.
fn repair(file: &Path, reader: &BagReader, info: &BagInfo) -> Result<PathBuf, RecordError> {
    let mut name = file.as_os_str().to_owned();
    name.push(".repaired");
    let tmp = PathBuf::from(name);
    let _ = std::fs::remove_file(&tmp);
    let mut writer = crate::record::BagWriter::create(&tmp, &Default::default())?;
    let mut channels = std::collections::HashMap::new();
    for t in &info.topics {
        let topic = TopicInfo::with_schema(
            t.topic.topic.clone(),
            t.topic.type_name.clone(),
            t.topic.schema_encoding.clone(),
            t.topic.definition.clone(),
            t.topic.type_hash.clone(),
            t.topic.offered_qos_profiles.clone().unwrap_or_default(),
        );
        channels.insert(t.topic.channel_id, writer.add_topic(&topic)?);
    }
    for m in &info.metadata {
        writer.write_metadata(&m.name, &m.entries)?;
    }
    for m in reader.messages(&TopicFilter::all())? {
        if let Some(&channel) = channels.get(&m.topic.channel_id) {
            writer.write(
                channel,
                m.sequence,
                m.log_time_ns,
                m.publish_time_ns,
                &m.data,
            )?;
        }
    }
    writer.finish()?;
    let mut orig = file.as_os_str().to_owned();
    orig.push(".orig");
    let orig = PathBuf::from(orig);
    let moved = |source| RecordError::CreateFile {
        path: file.to_path_buf(),
        source,
    };
    std::fs::rename(file, &orig).map_err(moved)?;
    std::fs::rename(&tmp, file).map_err(moved)?;
    Ok(orig)
}

/// A top-level key whose value is a sequence: its items follow, or `[]` when it has none.
fn list_key(y: &mut String, key: &str, empty: bool) {
    let _ = writeln!(y, "  {key}:{}", if empty { " []" } else { "" });
}

/// `offered_qos_profiles` as format 9 nests it (the YAML sequence itself) or format 5 quotes
/// it (one string); `""` when the channel had none.
fn qos_field(yaml: &str) -> String {
    let yaml = yaml.trim_end();
    if yaml.is_empty() {
        return "        offered_qos_profiles: \"\"\n".into();
    }
    if VERSION < 9 {
        return format!("        offered_qos_profiles: {}\n", quoted(yaml));
    }
    let mut out = String::from("        offered_qos_profiles:\n");
    for line in yaml.lines() {
        let _ = writeln!(out, "          {line}");
    }
    out
}

/// A plain YAML scalar when it reads back as the same string, else double-quoted.
fn scalar(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/_.-".contains(c))
        && !s.starts_with(['-', '.'])
        && s.parse::<f64>().is_err()
        && !matches!(
            s,
            "true" | "false" | "null" | "yes" | "no" | "on" | "off" | "~"
        );
    if plain {
        s.to_string()
    } else {
        quoted(s)
    }
}

/// A double-quoted YAML scalar (JSON's escaping is YAML's).
fn quoted(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::qos::{offered_qos_profiles_yaml, QosProfile, QosYamlStyle};

    fn sample() -> RunMetadata {
        RunMetadata {
            files: vec![
                FileEntry {
                    path: "run_0.mcap".into(),
                    start_ns: 10,
                    duration_ns: 5,
                    message_count: 3,
                },
                FileEntry {
                    path: "run_1.mcap".into(),
                    start_ns: 20,
                    duration_ns: 0,
                    message_count: 1,
                },
            ],
            topics: vec![TopicEntry {
                name: "/dragline/state".into(),
                type_name: "dragline_msgs/msg/EquilibriumState".into(),
                serialization_format: "cdr".into(),
                offered_qos_profiles: offered_qos_profiles_yaml(
                    &[QosProfile::reliable(1)],
                    QosYamlStyle::default(),
                ),
                type_description_hash: String::new(),
                message_count: 4,
            }],
            start_ns: 10,
            duration_ns: 10,
            message_count: 4,
        }
    }

    #[test]
    fn the_yaml_reads_back_with_rosbag2s_fields() {
        let text = sample().to_yaml();
        let v: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).expect("valid YAML");
        let m = &v["rosbag2_bagfile_information"];
        assert_eq!(m["version"].as_u64(), Some(u64::from(VERSION)));
        assert_eq!(m["storage_identifier"].as_str(), Some("mcap"));
        assert_eq!(m["duration"]["nanoseconds"].as_u64(), Some(10));
        assert_eq!(
            m["starting_time"]["nanoseconds_since_epoch"].as_u64(),
            Some(10)
        );
        assert_eq!(m["message_count"].as_u64(), Some(4));
        let t = &m["topics_with_message_count"][0];
        assert_eq!(t["message_count"].as_u64(), Some(4));
        assert_eq!(
            t["topic_metadata"]["name"].as_str(),
            Some("/dragline/state")
        );
        let qos = &t["topic_metadata"]["offered_qos_profiles"];
        if VERSION >= 9 {
            assert_eq!(qos[0]["reliability"].as_str(), Some("reliable"));
            assert_eq!(qos[0]["depth"].as_u64(), Some(1));
            assert_eq!(
                t["topic_metadata"]["type_description_hash"].as_str(),
                Some("")
            );
            assert_eq!(m["ros_distro"].as_str(), Some("jazzy"));
        } else {
            assert!(qos.as_str().is_some_and(|s| s.contains("reliability: 1")));
        }
        assert_eq!(m["relative_file_paths"][1].as_str(), Some("run_1.mcap"));
        assert_eq!(m["files"][0]["message_count"].as_u64(), Some(3));
        assert_eq!(
            m["files"][1]["starting_time"]["nanoseconds_since_epoch"].as_u64(),
            Some(20)
        );
        assert_eq!(m["compression_format"].as_str(), Some(""));
    }

    #[test]
    fn an_empty_run_is_valid_yaml_too() {
        let e = RunMetadata::from_infos(Path::new("/x"), &[]);
        let v: serde_yaml_ng::Value = serde_yaml_ng::from_str(&e.to_yaml()).expect("valid YAML");
        let m = &v["rosbag2_bagfile_information"];
        assert_eq!(m["files"].as_sequence().map(Vec::len), Some(0));
        assert_eq!(
            m["topics_with_message_count"].as_sequence().map(Vec::len),
            Some(0)
        );
    }

    #[test]
    fn scalars_that_would_change_meaning_are_quoted() {
        assert_eq!(scalar("/a/b_c"), "/a/b_c");
        assert_eq!(scalar("1.5"), "\"1.5\"");
        assert_eq!(scalar("true"), "\"true\"");
        assert_eq!(scalar(""), "\"\"");
        assert_eq!(scalar("a: b"), "\"a: b\"");
    }

    #[test]
    fn files_sort_by_their_roll_over_index() {
        let dir = tempfile::tempdir().expect("tempdir");
        for n in [
            "r_10.mcap",
            "r_2.mcap",
            "r_0.mcap",
            "metadata.yaml",
            "other.mcap",
        ] {
            std::fs::write(dir.path().join(n), b"").expect("write");
        }
        let names: Vec<String> = bag_files(dir.path())
            .expect("list")
            .iter()
            .map(|p| {
                p.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default()
            })
            .collect();
        assert_eq!(names, ["r_0.mcap", "r_2.mcap", "r_10.mcap", "other.mcap"]);
    }
}
