//! `dragline bag-info` on real MCAP files: a bag written by the recorder, a truncated one and a
//! file that is not MCAP, through the real binary.
#![cfg(all(feature = "cli", feature = "node"))]

use dragline::record::{BagWriteOptions, BagWriter, TopicInfo};
use std::path::Path;
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_dragline")
}

fn write_bag(path: &Path, n: u32) {
    let mut w = BagWriter::create(path, &BagWriteOptions::default()).expect("create bag");
    let topic = TopicInfo::new(
        "/dragline/carry_angle",
        "std_msgs/msg/Float64",
        "float64 data\n",
        "",
    );
    let ch = w.add_topic(&topic).expect("topic");
    for i in 0..n {
        let mut cdr = vec![0u8, 1, 0, 0];
        cdr.extend_from_slice(&(-0.5f64 + f64::from(i) * 1e-3).to_le_bytes());
        let t = 1_765_550_000_000_000_000u64 + u64::from(i) * 10_000_000;
        w.write(ch, i, t, t, &cdr).expect("write");
        if i % 100 == 99 {
            w.flush().expect("flush");
        }
    }
    w.finish().expect("finish");
}

#[test]
fn bag_info_lists_topics_counts_and_span() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("run.mcap");
    write_bag(&bag, 250);
    let out = Command::new(bin())
        .arg("bag-info")
        .arg(&bag)
        .output()
        .expect("run dragline");
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("/dragline/carry_angle"), "topic missing");
    assert!(text.contains("std_msgs/msg/Float64"), "type missing");
    assert!(text.contains("Messages:          250"), "count missing");
    assert!(
        text.contains("Duration:          2.490000000s"),
        "span missing"
    );
}

#[test]
fn bag_info_recovers_a_truncated_bag_and_refuses_a_non_mcap_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("cut.mcap");
    write_bag(&bag, 250);
    let bytes = std::fs::read(&bag).expect("read");
    std::fs::write(&bag, &bytes[..bytes.len() * 2 / 3]).expect("truncate");
    let out = Command::new(bin())
        .arg("bag-info")
        .arg(&bag)
        .output()
        .expect("run dragline");
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{all}");
    assert!(
        out.status.success(),
        "a truncated bag is read up to its last complete chunk"
    );
    assert!(!all.contains("panicked"));
    assert!(
        all.contains("Complete:          no"),
        "the cut is not reported"
    );
    assert!(all.contains("Warnings:"), "no warning about the cut");
    // Three chunks of 100 messages were written; the cut at 2/3 keeps the first two whole.
    assert!(
        all.contains("Messages:          200"),
        "not recovered up to the last complete chunk"
    );

    let junk = dir.path().join("junk.mcap");
    std::fs::write(&junk, b"SQLite format 3\0not a bag at all").expect("write");
    let out = Command::new(bin())
        .arg("bag-info")
        .arg(&junk)
        .output()
        .expect("run dragline");
    let err = String::from_utf8_lossy(&out.stderr);
    println!("{err}");
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.starts_with("error: ") && err.contains("junk.mcap"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}
