//! `dragline chart --shard K/N` and `dragline chart-merge` through the real binary: three shards
//! run as separate processes at once and merged in scrambled order give chart.csv, chart.json
//! and all six pictures byte for byte equal to one unsharded run; a set that is not one whole
//! chart is refused naming what is wrong, exit 2.
#![cfg(all(feature = "cli", feature = "node"))]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::cli::{dragline, text, BIN};

/// Five cycles, five drag lengths each: 25 points.
const GRID: [&str; 4] = [
    "--hoist",
    "31ft,30ft,28.8ft,27.8ft,26.9ft",
    "--drag",
    "11ft:15ft:1ft",
];

const FILES: [&str; 8] = [
    "chart.csv",
    "chart.json",
    "chart-pose.svg",
    "chart-pose.png",
    "chart-carry-angle.svg",
    "chart-carry-angle.png",
    "chart-tensions.svg",
    "chart-tensions.png",
];

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `dragline chart GRID EXTRA --out DIR`, not waited for.
fn start_chart(extra: &[&str], out: &Path) -> std::process::Child {
    Command::new(BIN)
        .arg("chart")
        .args(GRID)
        .args(extra)
        .args(["--out", s(out)])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the dragline binary starts")
}

fn finished(c: std::process::Child) -> Output {
    let out = c.wait_with_output().expect("the chart finishes");
    println!("{}", text(&out));
    assert!(out.status.success(), "exit {:?}", out.status);
    out
}

fn shard_file(dir: &Path, k: usize, n: usize) -> PathBuf {
    dir.join(format!("chart-shard-{k}-of-{n}.json"))
}

fn refused(args: &[&str], needle: &str) {
    let out = dragline(args);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    assert!(t.contains(needle), "expected `{needle}` in: {t}");
}

#[test]
fn merged_shards_are_the_unsharded_chart_byte_for_byte() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    // The whole chart and the three shards, all at once, one thread each.
    let whole = start_chart(&["--threads", "1"], &d.join("whole"));
    let shards: Vec<_> = (1..=3)
        .map(|k| {
            let spec = format!("{k}/3");
            start_chart(
                &["--threads", "1", "--shard", &spec],
                &d.join(format!("s{k}")),
            )
        })
        .collect();
    finished(whole);
    for (k, c) in (1..=3).zip(shards) {
        let out = finished(c);
        let t = String::from_utf8_lossy(&out.stdout).to_string();
        assert!(t.contains(&format!("shard {k}/3")), "{t}");
        // Only the shard file: the chart's files come from the merge.
        let names: Vec<String> = std::fs::read_dir(d.join(format!("s{k}")))
            .expect("shard dir")
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec![format!("chart-shard-{k}-of-3.json")]);
    }
    // 5 cycles in 3 shards: 1, 2 and 2 cycles of 5 points.
    for (k, points) in [(1, 5), (2, 10), (3, 10)] {
        let doc: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(shard_file(&d.join(format!("s{k}")), k, 3)).expect("read"),
        )
        .expect("shard JSON");
        let n: usize = doc["chart"]["cycles"]
            .as_array()
            .expect("cycles")
            .iter()
            .map(|c| c["points"].as_array().map_or(0, Vec::len))
            .sum();
        assert_eq!(n, points, "shard {k}/3");
    }
    // Merged from a file and two directories, out of order.
    let s3 = shard_file(&d.join("s3"), 3, 3);
    let merged = d.join("merged");
    let out = dragline(&[
        "chart-merge",
        s(&s3),
        s(&d.join("s1")),
        s(&d.join("s2")),
        "--out",
        s(&merged),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    for f in FILES {
        let a = std::fs::read(d.join("whole").join(f)).expect("whole chart file");
        let b = std::fs::read(merged.join(f)).expect("merged chart file");
        assert!(
            a == b,
            "{f} differs: {} bytes unsharded, {} merged",
            a.len(),
            b.len()
        );
    }
    let csv = std::fs::read_to_string(merged.join("chart.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 26, "a header and 25 points");

    // Not one whole chart.
    let s1 = shard_file(&d.join("s1"), 1, 3);
    let s2 = shard_file(&d.join("s2"), 2, 3);
    let x = d.join("x");
    refused(
        &["chart-merge", s(&s1), s(&s3), "--out", s(&x)],
        "shard(s) 2 of 3 missing",
    );
    refused(
        &[
            "chart-merge",
            s(&s1),
            s(&s2),
            s(&s2),
            s(&s3),
            "--out",
            s(&x),
        ],
        "shard 2/3 given twice",
    );
    // A shard of another grid (other drag lengths).
    let other = d.join("other");
    let o = Command::new(BIN)
        .args(["chart", "--hoist", GRID[1], "--drag", "11ft:15ft:2ft"])
        .args(["--shard", "2/3", "--out", s(&other)])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", text(&o));
    refused(
        &[
            "chart-merge",
            s(&s1),
            s(&shard_file(&other, 2, 3)),
            s(&s3),
            "--out",
            s(&x),
        ],
        "charts another grid, rig or preset",
    );
    refused(
        &["chart-merge", s(&merged.join("chart.json")), "--out", s(&x)],
        "not a chart shard file",
    );
    refused(
        &["chart-merge", s(&merged), "--out", s(&x)],
        "no chart-shard-K-of-N.json in this directory",
    );
    assert!(!x.exists(), "nothing is written for a refused merge");
}

#[test]
fn bad_shards_exit_2_naming_the_problem() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().to_str().expect("utf-8");
    let chart = |shard: &'static str| {
        vec![
            "chart", GRID[0], GRID[1], GRID[2], GRID[3], "--shard", shard, "--out", out,
        ]
    };
    refused(&chart("6/5"), "K within [1, N]");
    refused(&chart("0/5"), "K within [1, N]");
    refused(&chart("2"), "give the shard as K/N");
    refused(&chart("1/6"), "6 shards for 5 cycle(s)");
    let mut with_measured = chart("1/5");
    with_measured.extend(["--measured", "x.csv"]);
    refused(&with_measured, "give --measured to `dragline chart-merge`");
}
