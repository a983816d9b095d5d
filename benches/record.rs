//! Recording throughput to a local file: messages/s and MB/s for typical ~100 B and ~2 KB
//! messages, through the bare [`BagWriter`] and end to end through the [`Recorder`] (handle,
//! queue, writer thread, zstd, disk), plus the cost of one `record()` call on the calling side.
//!
//! A plain harness: each case runs `RUNS` times and the median is printed.
//! `cargo bench --bench record` (add `-- quick` for fewer runs).

mod common;

use common::median;
use std::sync::Arc;
use std::time::{Duration, Instant};

use dragline::record::{
    offered_qos_profiles_yaml, BagWriteOptions, BagWriter, QosProfile, QosYamlStyle, Recorder,
    RecorderConfig, TopicInfo,
};

fn topic(name: &str) -> Arc<TopicInfo> {
    TopicInfo::new(
        name,
        "std_msgs/msg/Float64MultiArray",
        "float64[] data\n",
        offered_qos_profiles_yaml(&[QosProfile::reliable(10)], QosYamlStyle::Names),
    )
}

/// A message of `len` bytes like the node's: CDR header, then slowly varying f64 values
/// (positions, tensions), which compress the way real state messages do.
fn structured(i: u64, len: usize) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    let mut k = 0u64;
    while out.len() + 8 <= len {
        let v = 100.0 * ((i as f64) * 1e-3 + (k as f64) * 0.37).sin();
        out.extend_from_slice(&v.to_le_bytes());
        k += 1;
    }
    out.resize(len, 0);
    out
}

/// Incompressible bytes: the worst case for zstd.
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

struct Case {
    name: &'static str,
    messages: u64,
    payloads: Vec<Vec<u8>>,
}

impl Case {
    fn new(name: &'static str, messages: u64, len: usize, make: fn(u64, usize) -> Vec<u8>) -> Self {
        // A pool of distinct payloads, reused round robin so generation is not timed, larger
        // than a chunk (2 MiB > 1 MiB) so zstd cannot profit from the repetition.
        let pool = (2 * 1024 * 1024 / len).max(256) as u64;
        Case {
            name,
            messages,
            payloads: (0..pool).map(|i| make(i, len)).collect(),
        }
    }
    fn payload(&self, i: u64) -> &[u8] {
        &self.payloads[(i % self.payloads.len() as u64) as usize]
    }
    fn bytes(&self) -> u64 {
        (0..self.messages)
            .map(|i| self.payload(i).len() as u64)
            .sum()
    }
}

/// Seconds to write the case with a bare BagWriter (one thread, summary included).
fn run_writer(case: &Case, dir: &std::path::Path, run: usize) -> (f64, u64) {
    let path = dir.join(format!("writer_{}_{run}.mcap", case.name));
    let t = topic("/bench");
    let start = Instant::now();
    let mut w = BagWriter::create(&path, &BagWriteOptions::default()).expect("create");
    let c = w.add_topic(&t).expect("topic");
    for i in 0..case.messages {
        w.write(c, i as u32, i * 1000, i * 1000, case.payload(i))
            .expect("write");
    }
    let file = w.finish().expect("finish");
    (start.elapsed().as_secs_f64(), file.size_bytes)
}

/// Seconds from the first `record()` to `finish()` returning, and the median ns of one
/// `record()` call. The producer waits (yields) when the queue is full, so nothing is dropped.
fn run_recorder(case: &Case, dir: &std::path::Path, run: usize) -> (f64, f64, u64) {
    let recorder = Recorder::start(RecorderConfig {
        directory: dir.join(format!("rec_{}_{run}", case.name)),
        ..RecorderConfig::default()
    })
    .expect("start");
    let handle = recorder.handle();
    let t = topic("/bench");
    let mut call_ns = Vec::with_capacity(case.messages as usize / 16 + 1);
    let start = Instant::now();
    for i in 0..case.messages {
        loop {
            let data = case.payload(i).to_vec();
            let sample = i % 16 == 0;
            let t0 = Instant::now();
            let result = handle.record(&t, i * 1000, i * 1000, data);
            if sample && result.is_ok() {
                call_ns.push(t0.elapsed().as_nanos() as f64);
            }
            if result.is_ok() {
                break;
            }
            std::thread::yield_now();
        }
    }
    let status = recorder.finish().expect("finish");
    let secs = start.elapsed().as_secs_f64();
    assert_eq!(status.messages_written, case.messages, "nothing dropped");
    (secs, median(call_ns), status.bytes_written)
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let runs = if quick { 3 } else { 7 };
    // Under `cargo test --benches` (argument `--bench` absent), run one tiny round only.
    let scale = if std::env::args().any(|a| a == "--bench") {
        1
    } else {
        100
    };
    let dir = tempfile::tempdir_in(env!("CARGO_TARGET_TMPDIR")).expect("tempdir");
    let cases = [
        Case::new("100B", 200_000 / scale, 100, structured),
        Case::new("2KB", 50_000 / scale, 2048, structured),
        Case::new("2KB-random", 50_000 / scale, 2048, noise),
    ];
    println!(
        "recording throughput to {} (median of {runs} runs; zstd default level, 1 MiB chunks)",
        dir.path().display()
    );
    println!(
        "{:<12} {:>8} {:>26} {:>26} {:>12} {:>10}",
        "message", "count", "BagWriter msg/s  MB/s", "Recorder msg/s  MB/s", "record() ns", "ratio"
    );
    for case in &cases {
        let mut w_secs = Vec::new();
        let mut r_secs = Vec::new();
        let mut call = Vec::new();
        let mut file_bytes = 0;
        for run in 0..runs {
            let (s, size) = run_writer(case, dir.path(), run);
            w_secs.push(s);
            file_bytes = size;
            let (s, ns, _) = run_recorder(case, dir.path(), run);
            r_secs.push(s);
            call.push(ns);
        }
        let (w, r) = (median(w_secs), median(r_secs));
        let n = case.messages as f64;
        let mb = case.bytes() as f64 / 1e6;
        println!(
            "{:<12} {:>8} {:>14.0} {:>10.1} {:>14.0} {:>10.1} {:>12.0} {:>9.2}x",
            case.name,
            case.messages,
            n / w,
            mb / w,
            n / r,
            mb / r,
            median(call),
            case.bytes() as f64 / file_bytes.max(1) as f64,
        );
        // Keep the disk use of the bench small.
        for entry in std::fs::read_dir(dir.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            let p = entry.path();
            let _ = if p.is_dir() {
                std::fs::remove_dir_all(&p)
            } else {
                std::fs::remove_file(&p)
            };
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    println!("MB = 10^6 bytes of message payload; ratio = payload bytes / file bytes (zstd).");
}
