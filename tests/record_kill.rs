//! `kill -9` of a recording process: the bag it leaves is readable up to its last flushed
//! chunk, which is at most about one flush interval (1 s) old.
//!
//! The test re-runs its own binary as the recording child (the `#[ignore]`d test below, active
//! only with `DRAGLINE_RECORD_KILL_CHILD` set), reads its progress from stdout, and kills it
//! with SIGKILL.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use dragline::record::{
    offered_qos_profiles_yaml, BagReader, BagWarning, QosProfile, QosYamlStyle, Recorder,
    RecorderConfig, TopicFilter, TopicInfo,
};

const CHILD_ENV: &str = "DRAGLINE_RECORD_KILL_CHILD";

fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

/// Message `i`: CDR of a `std_msgs/msg/Float64` holding `i`.
fn payload(i: u64) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    out.extend_from_slice(&(i as f64).to_le_bytes());
    out
}

#[test]
#[ignore = "the child side of kill9_leaves_a_bag_readable_up_to_the_last_second"]
fn kill9_child_records_until_killed() {
    let Some(dir) = std::env::var_os(CHILD_ENV) else {
        return; // run by hand with --ignored: nothing to do
    };
    let recorder = Recorder::start(RecorderConfig {
        directory: dir.into(),
        // The default: a crash loses at most the last second.
        flush_interval_secs: 1.0,
        ..RecorderConfig::default()
    })
    .expect("start");
    let handle = recorder.handle();
    let topic: Arc<TopicInfo> = TopicInfo::new(
        "/kill/value",
        "std_msgs/msg/Float64",
        "float64 data\n",
        offered_qos_profiles_yaml(&[QosProfile::reliable(10)], QosYamlStyle::Names),
    );
    let mut flushed = 0;
    let start = Instant::now();
    let mut i = 0u64;
    // Bounded: the parent kills us long before this.
    while start.elapsed() < Duration::from_secs(60) {
        let now = unix_ns();
        handle.record(&topic, now, now, payload(i)).expect("queued");
        i += 1;
        let status = handle.status();
        if status.messages_flushed != flushed {
            flushed = status.messages_flushed;
            println!("FLUSHED {flushed} {}", unix_ns());
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    println!("TIMEOUT");
}

#[test]
fn kill9_leaves_a_bag_readable_up_to_the_last_second() {
    let dir = tempfile::tempdir().expect("tempdir");
    let exe = std::env::current_exe().expect("test binary");
    let mut child = Command::new(exe)
        .args([
            "--ignored",
            "--exact",
            "kill9_child_records_until_killed",
            "--nocapture",
        ])
        .env(CHILD_ENV, dir.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("spawn the recording child");
    let stdout = child.stdout.take().expect("child stdout");
    let mut last_flushed = 0u64;
    let mut flushes = 0;
    for line in BufReader::new(stdout).lines() {
        let line = line.expect("child output");
        let mut words = line.split_whitespace();
        if words.next() == Some("FLUSHED") {
            last_flushed = words.next().and_then(|w| w.parse().ok()).expect("a count");
            flushes += 1;
            // A few timed flushes, then kill it half way to the next one.
            if flushes == 3 {
                std::thread::sleep(Duration::from_millis(600));
                break;
            }
        }
        assert_ne!(line, "TIMEOUT", "the child was never killed");
    }
    child.kill().expect("SIGKILL");
    let killed_at_ns = unix_ns();
    let status = child.wait().expect("wait");
    assert!(!status.success(), "killed, not exited: {status}");

    let files = common::run_files(dir.path());
    assert_eq!(files.len(), 1, "{files:?}");
    // Killed before it could finish: no metadata.yaml (bag-info --reindex writes it).
    let run = files[0].parent().expect("run directory");
    assert!(!run.join("metadata.yaml").exists());
    let reader = BagReader::open(&files[0]).expect("a killed bag still opens");
    assert!(!reader.is_complete(), "no summary after kill -9");
    let mut messages = reader.messages(&TopicFilter::all()).expect("messages");
    let recovered: Vec<_> = messages.by_ref().collect();
    assert!(
        messages
            .warnings()
            .iter()
            .any(|w| matches!(w, BagWarning::Truncated { .. })),
        "{:?}",
        messages.warnings()
    );
    assert!(
        recovered.len() as u64 >= last_flushed,
        "recovered {} < {last_flushed} reported flushed",
        recovered.len()
    );
    for (i, m) in recovered.iter().enumerate() {
        assert_eq!(m.data, payload(i as u64), "message {i}: a gap-free prefix");
        assert_eq!(m.sequence, i as u32);
    }
    let last = recovered.last().expect("messages");
    let lost_secs = killed_at_ns.saturating_sub(last.log_time_ns) as f64 * 1e-9;
    println!(
        "kill -9: {} messages recovered ({last_flushed} reported flushed), bag ends {lost_secs:.3} s \
         before the kill",
        recovered.len()
    );
    // One flush interval, plus scheduling slack on a loaded 2-core machine.
    assert!(
        lost_secs < 1.5,
        "the bag ends {lost_secs:.3} s before the kill"
    );
    let info = reader.info().expect("info");
    assert!(!info.complete);
    assert_eq!(info.message_count, recovered.len() as u64);
}
