//! Round trips through the MCAP recorder: write, read back, compare; roll-over, truncation,
//! damage, errors and drops.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use common::prereq;
use dragline::record::{
    definition_text, offered_qos_profiles_yaml, BagMessage, BagReader, BagWarning, BagWriteOptions,
    BagWriter, DropReason, QosProfile, QosYamlStyle, RecordError, Recorder, RecorderConfig,
    RecorderState, TopicFilter, TopicInfo,
};

const FLOAT64_DEFINITION: &str = "float64 data\n";

fn float64_topic(name: &str) -> Arc<TopicInfo> {
    TopicInfo::new(
        name,
        "std_msgs/msg/Float64",
        FLOAT64_DEFINITION,
        offered_qos_profiles_yaml(&[QosProfile::reliable(10)], QosYamlStyle::Names),
    )
}

fn blob_topic(name: &str) -> Arc<TopicInfo> {
    TopicInfo::new(
        name,
        "std_msgs/msg/UInt8MultiArray",
        definition_text(
            "MultiArrayLayout layout\nuint8[] data\n",
            &[
                (
                    "std_msgs/MultiArrayLayout",
                    "MultiArrayDimension[] dim\nuint32 data_offset\n",
                ),
                (
                    "std_msgs/MultiArrayDimension",
                    "string label\nuint32 size\nuint32 stride\n",
                ),
            ],
        ),
        offered_qos_profiles_yaml(&[QosProfile::best_effort(5)], QosYamlStyle::Names),
    )
}

/// CDR of `std_msgs/msg/Float64`: encapsulation header, then the little-endian f64.
fn float64_cdr(value: f64) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    out.extend_from_slice(&value.to_le_bytes());
    out
}

/// A deterministic pseudo-random payload of `len` bytes (incompressible enough).
fn noise(seed: u64, len: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8
        })
        .collect()
}

fn config_in(dir: &Path) -> RecorderConfig {
    RecorderConfig {
        directory: dir.to_path_buf(),
        ..RecorderConfig::default()
    }
}

fn read_all(path: &Path) -> (Vec<BagMessage>, Vec<BagWarning>) {
    let reader = BagReader::open(path).expect("open bag");
    let mut messages = reader.messages(&TopicFilter::all()).expect("messages");
    let out: Vec<BagMessage> = messages.by_ref().collect();
    let mut warnings = reader.warnings().to_vec();
    warnings.extend_from_slice(messages.warnings());
    (out, warnings)
}

/// The run's `.mcap` files under the recorder's directory, in roll-over order.
fn bag_files(dir: &Path) -> Vec<PathBuf> {
    common::run_files(dir)
}

fn wait_until(timeout: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < timeout {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    done()
}

#[test]
fn bag_writer_round_trip_keeps_topics_times_and_bytes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("round_trip.mcap");
    let depth = float64_topic("/dragline/depth");
    let blob = blob_topic("/dragline/blob");
    let mut writer = BagWriter::create(&path, &BagWriteOptions::default()).expect("create");
    let c_depth = writer.add_topic(&depth).expect("topic");
    let c_blob = writer.add_topic(&blob).expect("topic");
    assert_eq!(
        writer.add_topic(&depth).expect("again"),
        c_depth,
        "registering twice"
    );
    let mut meta = BTreeMap::new();
    meta.insert(
        "rig_yaml".to_string(),
        "boom:\n  length_m: 100.0\n".to_string(),
    );
    meta.insert("parameters".to_string(), "record: true\n".to_string());
    writer.write_metadata("dragline", &meta).expect("metadata");
    let mut expected = Vec::new();
    for i in 0..500u32 {
        let log = 1_797_087_480_000_000_000 + u64::from(i) * 10_000_000;
        let (topic, channel, data) = if i % 5 == 0 {
            (&blob, c_blob, noise(u64::from(i), 2000))
        } else {
            (&depth, c_depth, float64_cdr(f64::from(i) * 0.5))
        };
        writer
            .write(channel, i, log, log - 1000, &data)
            .expect("write");
        expected.push((topic.topic.clone(), i, log, log - 1000, data));
    }
    let written = writer.finish().expect("finish");
    assert_eq!(written.message_count, 500);

    let reader = BagReader::open(&path).expect("open");
    assert!(reader.is_complete());
    assert!(reader.warnings().is_empty(), "{:?}", reader.warnings());
    let info = reader.info().expect("info");
    assert!(info.warnings.is_empty(), "{:?}", info.warnings);
    assert_eq!(info.profile.as_deref(), Some("ros2"));
    assert_eq!(info.message_count, 500);
    assert_eq!(info.compression, vec!["zstd".to_string()]);
    assert_eq!(info.start_time_ns, Some(1_797_087_480_000_000_000));
    assert_eq!(info.duration_ns(), 499 * 10_000_000);
    let t = info.topic("/dragline/depth").expect("depth topic");
    assert_eq!(t.message_count, 400);
    assert_eq!(t.topic.type_name, "std_msgs/msg/Float64");
    assert_eq!(t.topic.message_encoding, "cdr");
    assert_eq!(t.topic.schema_encoding, "ros2msg");
    assert_eq!(t.topic.definition, FLOAT64_DEFINITION);
    assert!(t
        .topic
        .offered_qos_profiles
        .as_deref()
        .is_some_and(|q| q.contains("reliability: reliable")));
    let b = info.topic("/dragline/blob").expect("blob topic");
    assert_eq!(b.message_count, 100);
    assert!(b
        .topic
        .definition
        .contains("\nMSG: std_msgs/MultiArrayDimension\n"));
    assert_eq!(info.metadata.len(), 1);
    assert_eq!(info.metadata[0].name, "dragline");
    assert_eq!(info.metadata[0].entries, meta);
    let text = info.to_string();
    assert!(text.contains("Topic: /dragline/depth | Type: std_msgs/msg/Float64 | Count: 400 | Serialization Format: cdr"), "{text}");
    assert!(text.contains("Messages:          500"), "{text}");

    let (messages, warnings) = read_all(&path);
    assert!(warnings.is_empty(), "{warnings:?}");
    let got: Vec<_> = messages
        .iter()
        .map(|m| {
            (
                m.topic.topic.clone(),
                m.sequence,
                m.log_time_ns,
                m.publish_time_ns,
                m.data.clone(),
            )
        })
        .collect();
    assert_eq!(got, expected);

    // Only the chosen topic, with its type checked.
    let mut only = reader
        .messages(&TopicFilter::all().topic_with_type("/dragline/depth", "std_msgs/msg/Float64"))
        .expect("messages");
    let depth_values: Vec<f64> = only
        .by_ref()
        .map(|m| {
            assert_eq!(m.topic.type_name, "std_msgs/msg/Float64");
            let bytes: [u8; 8] = m.data[4..12].try_into().expect("8 bytes");
            f64::from_le_bytes(bytes)
        })
        .collect();
    assert_eq!(depth_values.len(), 400);
    assert_eq!(depth_values[0], 0.5);
    assert!(only.warnings().is_empty(), "{:?}", only.warnings());
}

#[test]
fn unknown_topics_and_wrong_types_are_warnings() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("warn.mcap");
    let mut writer = BagWriter::create(&path, &BagWriteOptions::default()).expect("create");
    let c = writer.add_topic(&float64_topic("/a")).expect("topic");
    writer.write(c, 0, 1, 1, &float64_cdr(1.0)).expect("write");
    writer.finish().expect("finish");

    let reader = BagReader::open(&path).expect("open");
    let mut messages = reader
        .messages(
            &TopicFilter::all()
                .topic("/nope")
                .topic_with_type("/a", "geometry_msgs/msg/PoseStamped"),
        )
        .expect("messages");
    assert_eq!(messages.by_ref().count(), 0);
    let warnings = messages.warnings();
    assert!(warnings.contains(&BagWarning::UnknownTopic {
        topic: "/nope".to_string()
    }));
    assert!(warnings.contains(&BagWarning::TypeMismatch {
        topic: "/a".to_string(),
        expected: "geometry_msgs/msg/PoseStamped".to_string(),
        found: "std_msgs/msg/Float64".to_string(),
    }));
}

#[test]
fn recorder_round_trip_from_two_threads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let recorder = Recorder::start(config_in(dir.path())).expect("start");
    assert!(matches!(recorder.status().state, RecorderState::Recording));
    let mut meta = BTreeMap::new();
    meta.insert("rig_yaml".to_string(), "name: test\n".to_string());
    recorder
        .handle()
        .set_metadata("dragline", meta.clone())
        .expect("metadata");
    let threads: Vec<_> = (0..2)
        .map(|k| {
            let handle = recorder.handle();
            std::thread::spawn(move || {
                let topic = float64_topic(&format!("/t{k}"));
                for i in 0..2000u64 {
                    let mut attempt = 0;
                    // A reliable producer for the test: retry on a full queue.
                    while let Err(DropReason::QueueFull { .. }) =
                        handle.record(&topic, i * 1000 + k, i, float64_cdr(i as f64))
                    {
                        attempt += 1;
                        assert!(attempt < 10_000, "queue never drained");
                        std::thread::sleep(Duration::from_micros(50));
                    }
                }
            })
        })
        .collect();
    for t in threads {
        t.join().expect("producer");
    }
    let status = recorder.finish().expect("finish");
    assert!(matches!(status.state, RecorderState::Finished));
    assert_eq!(status.messages_written, 4000);
    assert_eq!(status.messages_flushed, 4000);
    assert_eq!(status.files.len(), 1);
    let name = status.files[0]
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    assert!(
        name.starts_with("dragline_")
            && name.ends_with("Z_0.mcap")
            && name.len() == "dragline_20261212T145800Z_0.mcap".len(),
        "file name {name}"
    );

    let reader = BagReader::open(&status.files[0]).expect("open");
    let info = reader.info().expect("info");
    assert!(info.complete);
    assert_eq!(info.message_count, 4000);
    assert_eq!(info.metadata.len(), 1);
    assert_eq!(info.metadata[0].entries, meta);
    for k in 0..2 {
        let topic = format!("/t{k}");
        let values: Vec<(u32, f64)> = reader
            .messages(&TopicFilter::all().topic(topic.clone()))
            .expect("messages")
            .map(|m| {
                let bytes: [u8; 8] = m.data[4..12].try_into().expect("8 bytes");
                (m.sequence, f64::from_le_bytes(bytes))
            })
            .collect();
        let expected: Vec<(u32, f64)> = (0..2000u32).map(|i| (i, f64::from(i))).collect();
        assert_eq!(
            values, expected,
            "{topic}: in order, none lost, sequences contiguous"
        );
    }
}

/// Sends `n` messages on two topics, spaced `step_ns` in log time, retrying on a full queue.
fn send_reliably(recorder: &Recorder, n: u64, step_ns: u64, payload_bytes: usize) {
    let handle = recorder.handle();
    let a = blob_topic("/roll/a");
    let b = float64_topic("/roll/b");
    for i in 0..n {
        let (topic, data) = if i % 3 == 0 {
            (&b, float64_cdr(i as f64))
        } else {
            (&a, noise(i, payload_bytes))
        };
        while handle
            .record(topic, 1_000_000_000 + i * step_ns, i, data.clone())
            .is_err()
        {
            std::thread::sleep(Duration::from_micros(100));
        }
    }
}

/// Every file is complete, and the files together hold every message, in order, with each
/// topic's sequence numbers continuing across files.
fn check_rolled_run(dir: &Path, n: u64) -> Vec<PathBuf> {
    let files = bag_files(dir);
    let mut all = Vec::new();
    for f in &files {
        let reader = BagReader::open(f).expect("open");
        assert!(reader.is_complete(), "{} lacks its summary", f.display());
        let info = reader.info().expect("info");
        // Every file registers every topic seen before it was opened.
        assert!(info.topic("/roll/a").is_some(), "{}", info);
        let (messages, warnings) = read_all(f);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(messages.len() as u64, info.message_count);
        all.extend(messages);
    }
    assert_eq!(
        all.len() as u64,
        n,
        "messages lost across {} files",
        files.len()
    );
    for (i, m) in all.iter().enumerate() {
        assert_eq!(m.publish_time_ns, i as u64, "order across files");
    }
    for topic in ["/roll/a", "/roll/b"] {
        let seqs: Vec<u32> = all
            .iter()
            .filter(|m| m.topic.topic == topic)
            .map(|m| m.sequence)
            .collect();
        let expected: Vec<u32> = (0..seqs.len() as u32).collect();
        assert_eq!(seqs, expected, "{topic} sequence continues across files");
    }
    files
}

#[test]
fn rolls_over_by_size_without_losing_messages() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut config = config_in(dir.path());
    config.max_file_bytes = 64 * 1024;
    config.write.chunk_size_bytes = 8 * 1024;
    let recorder = Recorder::start(config).expect("start");
    let n = 3000;
    send_reliably(&recorder, n, 1_000_000, 100);
    let status = recorder.finish().expect("finish");
    assert!(status.rollovers >= 3, "only {} rollovers", status.rollovers);
    assert_eq!(status.messages_written, n);
    let files = check_rolled_run(dir.path(), n);
    assert_eq!(files.len() as u64, status.rollovers + 1);
    for f in &files[..files.len() - 1] {
        let size = std::fs::metadata(f).expect("size").len();
        // A file ends at the first chunk past the limit (+ its summary).
        assert!(
            (64 * 1024..64 * 1024 + 16 * 1024).contains(&size),
            "{}: {size} B",
            f.display()
        );
    }
}

#[test]
fn rolls_over_by_duration_without_losing_messages() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut config = config_in(dir.path());
    config.max_file_duration_secs = 2.0;
    let recorder = Recorder::start(config).expect("start");
    // 10 s of log time at 100 Hz.
    let n = 1000;
    send_reliably(&recorder, n, 10_000_000, 100);
    let status = recorder.finish().expect("finish");
    assert_eq!(status.rollovers, 4);
    let files = check_rolled_run(dir.path(), n);
    assert_eq!(files.len(), 5);
    for f in &files {
        let info = BagReader::open(f).expect("open").info().expect("info");
        assert!(info.duration_ns() < 2_000_000_000, "{}", info);
        assert_eq!(info.message_count, 200);
    }
}

/// Writes 3 flushed chunks and returns the file size after each flush.
fn three_chunk_file(path: &Path) -> Vec<u64> {
    let mut writer = BagWriter::create(path, &BagWriteOptions::default()).expect("create");
    let c = writer.add_topic(&blob_topic("/x")).expect("topic");
    let mut sizes = Vec::new();
    for chunk in 0..3u32 {
        for i in 0..100u32 {
            let n = chunk * 100 + i;
            writer
                .write(c, n, u64::from(n), u64::from(n), &noise(u64::from(n), 300))
                .expect("write");
        }
        writer.flush().expect("flush");
        sizes.push(writer.size_bytes());
    }
    writer.finish().expect("finish");
    sizes
}

#[test]
fn file_cut_mid_chunk_reads_up_to_the_last_complete_chunk() {
    let dir = tempfile::tempdir().expect("tempdir");
    let full = dir.path().join("full.mcap");
    let sizes = three_chunk_file(&full);
    let bytes = std::fs::read(&full).expect("read");
    let cut = dir.path().join("cut.mcap");
    // Half way into the third chunk: as if killed while it was being written.
    let at = (sizes[1] + (sizes[2] - sizes[1]) / 2) as usize;
    std::fs::write(&cut, &bytes[..at]).expect("write cut");

    let reader = BagReader::open(&cut).expect("a truncated MCAP file still opens");
    assert!(!reader.is_complete());
    assert!(reader.warnings().contains(&BagWarning::NoSummary));
    let (messages, warnings) = read_all(&cut);
    assert_eq!(messages.len(), 200, "the two complete chunks");
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, BagWarning::Truncated { .. })),
        "{warnings:?}"
    );
    for (i, m) in messages.iter().enumerate() {
        assert_eq!(m.data, noise(i as u64, 300));
    }
    let info = reader.info().expect("info of a truncated file");
    assert!(!info.complete);
    assert_eq!(info.message_count, 200);
    assert_eq!(info.topic("/x").map(|t| t.message_count), Some(200));
    assert!(info.to_string().contains("Warnings:"));

    // Cut exactly at a chunk boundary: both chunks, and a warning that the file is unfinished.
    std::fs::write(&cut, &bytes[..sizes[1] as usize]).expect("write cut");
    let (messages, warnings) = read_all(&cut);
    assert_eq!(messages.len(), 200);
    assert!(
        warnings
            .iter()
            .any(|w| matches!(w, BagWarning::Truncated { .. })),
        "{warnings:?}"
    );
}

#[test]
fn every_truncation_and_damage_is_a_warning_never_a_panic() {
    let dir = tempfile::tempdir().expect("tempdir");
    let full = dir.path().join("full.mcap");
    let sizes = three_chunk_file(&full);
    let bytes = std::fs::read(&full).expect("read");
    let cut = dir.path().join("cut.mcap");
    std::fs::write(&cut, &bytes).expect("write copy");
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(&cut)
        .expect("open copy");
    // Shorter and shorter: the messages recovered never increase, never fall below the
    // chunks that are complete, and nothing fails but "not MCAP" for a cut inside the magic.
    let mut cuts: Vec<usize> = (0..bytes.len()).step_by(97).collect();
    cuts.push(bytes.len() - 1);
    cuts.reverse();
    let mut previous = usize::MAX;
    for at in cuts {
        file.set_len(at as u64).expect("truncate");
        match BagReader::open(&cut) {
            Err(RecordError::NotMcap { .. }) => assert!(at < 8, "cut at {at}"),
            Err(other) => panic!("cut at {at}: {other}"),
            Ok(reader) => {
                let _ = reader.info().expect("info");
                let (messages, _) = read_all(&cut);
                let n = messages.len();
                assert!(n <= previous, "cut at {at}: {n} > {previous}");
                let complete_chunks = sizes.iter().filter(|&&s| s as usize <= at).count();
                assert!(n >= complete_chunks * 100, "cut at {at}: {n} messages");
                if at == bytes.len() - 1 {
                    assert_eq!(n, 300, "only the end magic is missing");
                }
                previous = n;
            }
        }
    }
    // A flipped byte anywhere: whatever is read, nothing panics.
    use std::os::unix::fs::FileExt as _;
    file.set_len(0).expect("truncate");
    file.write_all_at(&bytes, 0).expect("restore");
    for at in (8..bytes.len()).step_by(53) {
        file.write_all_at(&[bytes[at] ^ 0xA5], at as u64)
            .expect("damage");
        if let Ok(reader) = BagReader::open(&cut) {
            let _ = reader.info();
            if let Ok(messages) = reader.messages(&TopicFilter::all()) {
                assert!(messages.count() <= 300);
            }
        }
        file.write_all_at(&bytes[at..=at], at as u64)
            .expect("repair");
    }
}

#[test]
fn a_file_that_is_not_mcap_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let sqlite = dir.path().join("old.db3");
    std::fs::write(&sqlite, b"SQLite format 3\0rest of a rosbag2 sqlite file").expect("write");
    let err = BagReader::open(&sqlite).expect_err("not MCAP");
    assert!(matches!(err, RecordError::NotMcap { .. }));
    let text = err.to_string();
    assert!(
        text.contains("is not an MCAP file") && text.contains("SQLite f"),
        "{text}"
    );

    let empty = dir.path().join("empty.mcap");
    std::fs::write(&empty, b"").expect("write");
    let text = BagReader::open(&empty).expect_err("empty").to_string();
    assert!(text.contains("empty file"), "{text}");

    let missing = dir.path().join("missing.mcap");
    let err = BagReader::open(&missing).expect_err("missing");
    assert!(matches!(err, RecordError::Open { .. }), "{err}");
    assert!(matches!(
        BagReader::open(dir.path()),
        Err(RecordError::NotMcap { .. })
    ));
}

#[test]
fn unwritable_directory_is_reported_and_recording_calls_keep_working() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A directory below a regular file cannot be created, even by root.
    let blocker = dir.path().join("not_a_directory");
    std::fs::write(&blocker, b"x").expect("write");
    let mut config = config_in(&blocker.join("bags"));
    config.retry_interval_secs = 0.05;
    let recorder = Recorder::start(config).expect("start does not fail on the directory");
    let status = recorder.status();
    let RecorderState::Failed(err) = &status.state else {
        panic!("expected a failed state, got {:?}", status.state);
    };
    assert!(matches!(**err, RecordError::CreateDir { .. }), "{err}");
    assert!(err.to_string().contains("not_a_directory"), "{err}");
    assert!(
        status.summary_line().contains("NOT recording"),
        "{}",
        status.summary_line()
    );

    let handle = recorder.handle();
    let topic = float64_topic("/t");
    for i in 0..100 {
        handle
            .record(&topic, i, i, float64_cdr(1.0))
            .expect("queued, not blocked");
    }
    assert!(wait_until(Duration::from_secs(5), || handle
        .status()
        .dropped_write_failure
        == 100));
    std::thread::sleep(Duration::from_millis(200));
    let status = recorder.finish().expect("finish");
    assert_eq!(status.dropped_write_failure, 100);
    assert_eq!(status.messages_written, 0);
    assert!(
        status.error_count >= 2,
        "retried: {} errors",
        status.error_count
    );
}

#[test]
fn a_full_queue_drops_are_counted_and_nothing_is_lost_silently() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut config = config_in(dir.path());
    config.queue_capacity_messages = 1;
    let recorder = Recorder::start(config).expect("start");
    let sent_per_thread = 20_000u64;
    let payload = noise(7, 2048);
    let threads: Vec<_> = (0..2)
        .map(|k| {
            let handle = recorder.handle();
            let payload = payload.clone();
            std::thread::spawn(move || {
                let topic = blob_topic(&format!("/flood{k}"));
                let mut refused = 0u64;
                for i in 0..sent_per_thread {
                    match handle.record(&topic, i, i, payload.clone()) {
                        Ok(()) => {}
                        Err(DropReason::QueueFull { capacity_messages }) => {
                            assert_eq!(capacity_messages, 1);
                            refused += 1;
                        }
                        Err(DropReason::Stopped) => panic!("not stopped yet"),
                    }
                }
                refused
            })
        })
        .collect();
    let refused: u64 = threads
        .into_iter()
        .map(|t| t.join().expect("producer"))
        .sum();
    let mid = recorder.status();
    assert_eq!(mid.dropped_queue_full, refused);
    let status = recorder.finish().expect("finish");
    assert!(
        refused > 0,
        "a queue of 1 against 2 producers must overflow"
    );
    assert_eq!(status.dropped_queue_full, refused);
    assert_eq!(
        status.messages_queued + status.dropped_queue_full,
        2 * sent_per_thread
    );
    assert_eq!(status.messages_written, status.messages_queued);
    assert!(status
        .summary_line()
        .contains(&format!("queue full {refused}")));
    let (messages, _) = read_all(&status.files[0]);
    assert_eq!(messages.len() as u64, status.messages_written);

    // After finish, handles are refused and counted.
    let handle_after = {
        let dir2 = tempfile::tempdir().expect("tempdir");
        let r = Recorder::start(config_in(dir2.path())).expect("start");
        let h = r.handle();
        r.finish().expect("finish");
        h
    };
    let topic = float64_topic("/late");
    assert_eq!(
        handle_after.record(&topic, 0, 0, float64_cdr(0.0)),
        Err(DropReason::Stopped)
    );
    assert_eq!(handle_after.status().dropped_stopped, 1);
}

#[test]
fn flushed_chunks_are_readable_while_recording() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut config = config_in(dir.path());
    config.flush_interval_secs = 0.1;
    let recorder = Recorder::start(config).expect("start");
    let handle = recorder.handle();
    let topic = float64_topic("/live");
    for i in 0..10u64 {
        handle
            .record(&topic, i, i, float64_cdr(i as f64))
            .expect("queued");
    }
    assert!(wait_until(Duration::from_secs(5), || handle
        .status()
        .messages_flushed
        == 10));
    let path = handle.status().current_file.expect("a current file");
    // The file is still open: no summary yet, but every flushed message is there.
    let (messages, warnings) = read_all(&path);
    assert_eq!(messages.len(), 10);
    assert!(warnings.contains(&BagWarning::NoSummary), "{warnings:?}");
    drop(recorder); // drop finishes the file like finish()
    let reader = BagReader::open(&path).expect("open");
    assert!(reader.is_complete(), "drop wrote the summary");
    assert_eq!(reader.info().expect("info").message_count, 10);
}

/// A tmpfs of `size_bytes`, unmounted on drop.
struct TinyTmpfs {
    path: PathBuf,
}

impl TinyTmpfs {
    fn mount(path: &Path, size_bytes: u64) -> Result<Self, String> {
        std::fs::create_dir_all(path).map_err(|e| e.to_string())?;
        let out = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size_bytes}"), "tmpfs"])
            .arg(path)
            .output()
            .map_err(|e| format!("cannot run mount: {e}"))?;
        if out.status.success() {
            Ok(TinyTmpfs {
                path: path.to_path_buf(),
            })
        } else {
            Err(String::from_utf8_lossy(&out.stderr).into_owned())
        }
    }
}

impl Drop for TinyTmpfs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount")
            .arg(&self.path)
            .status();
    }
}

#[test]
fn dev_full_is_reported_as_a_full_disk() {
    if !Path::new("/dev/full").exists() {
        prereq::cannot_run(
            "dev_full_is_reported_as_a_full_disk: no /dev/full on this system",
            "Run it on Linux, which has /dev/full",
        );
        return;
    }
    let options = BagWriteOptions {
        create_new: false,
        ..BagWriteOptions::default()
    };
    let err = BagWriter::create(Path::new("/dev/full"), &options).expect_err("ENOSPC");
    assert!(err.is_disk_full(), "{err}");
    assert!(err.to_string().contains("disk full"), "{err}");
    assert!(Path::new("/dev/full").exists(), "the device is left alone");
}

#[test]
fn a_full_disk_is_reported_and_every_flushed_message_survives() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mount_point = dir.path().join("tiny");
    let tmpfs = match TinyTmpfs::mount(&mount_point, 256 * 1024) {
        Ok(t) => t,
        Err(reason) => {
            prereq::cannot_run(
                &format!(
                    "a_full_disk_is_reported_and_every_flushed_message_survives: \
                     cannot mount a tiny tmpfs (needs root): {reason}"
                ),
                "Run the test as root",
            );
            return;
        }
    };
    let mut config = config_in(&tmpfs.path.join("bags"));
    config.write.chunk_size_bytes = 16 * 1024;
    config.flush_interval_secs = 0.05;
    config.retry_interval_secs = 0.05;
    let recorder = Recorder::start(config).expect("start");
    let handle = recorder.handle();
    let topic = blob_topic("/fill");
    let mut sent = 0u64;
    let start = Instant::now();
    while !matches!(handle.status().state, RecorderState::Failed(_)) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "the disk never filled"
        );
        if handle.record(&topic, sent, sent, noise(sent, 1000)).is_ok() {
            sent += 1;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    let status = handle.status();
    let err = status.last_error.clone().expect("an error");
    assert!(err.is_disk_full(), "{err}");
    assert!(
        status.summary_line().contains("disk full"),
        "{}",
        status.summary_line()
    );
    // Keep sending while the disk is full: the calls return at once and are counted.
    for _ in 0..200 {
        let t = Instant::now();
        if handle.record(&topic, sent, sent, noise(sent, 1000)).is_ok() {
            sent += 1;
        }
        assert!(t.elapsed() < Duration::from_millis(50), "record() blocked");
    }
    std::thread::sleep(Duration::from_millis(300));
    let status = match recorder.finish() {
        Ok(status) => status,
        Err(err) => panic!("finish: {err}"),
    };
    assert_eq!(status.messages_queued, sent);
    assert_eq!(status.messages_written + status.dropped_write_failure, sent);
    assert!(status.dropped_write_failure > 0);
    // Every message the recorder counted as written is in the files, in order.
    let mut recovered = Vec::new();
    for f in bag_files(&tmpfs.path.join("bags")) {
        if let Ok(reader) = BagReader::open(&f) {
            recovered.extend(reader.messages(&TopicFilter::all()).expect("messages"));
        }
    }
    assert_eq!(recovered.len() as u64, status.messages_written);
    assert!(
        status.messages_written > 50,
        "only {} messages fit",
        status.messages_written
    );
    for w in recovered.windows(2) {
        assert!(w[0].log_time_ns < w[1].log_time_ns);
    }
}
