//! Helpers shared by the integration tests. Each test file that needs them says `mod common;`
//! and uses the submodules it needs; this folder is not a test binary of its own (cargo builds
//! only `tests/*.rs` as tests), so nothing here is compiled or run without a test using it.
//!
//! - [`prereq`]: what a test does when it cannot run (no loopback-only network namespace, a
//!   Python package or ROS 2's parser missing, no root for a tmpfs): it fails with the reason
//!   and the way to make it run, or skips when the run says so (`DRAGLINE_SKIP_DDS=1`). The
//!   one place that decides.
//! - [`node`]: the node harness (the real binary in a child process, a ros2-client peer).
//! - [`peer`]: a Python script (Eclipse Cyclone DDS) as a peer, its stdout lines JSON.
//! - [`paper`]: the paper's manoeuvre (lengths in feet, as the paper gives them).
//! - [`cli`]: running the `dragline` binary and collecting its output.
//! - [`tensions`]: the rope tensions a machine would measure for a known payload.
// Each test binary uses only part of this.
#![allow(dead_code)]

#[cfg(all(feature = "cli", feature = "node"))]
pub mod cli;
#[cfg(all(feature = "cli", feature = "node"))]
pub mod node;
pub mod paper;
pub mod peer;
pub mod prereq;
pub mod tensions;

#[cfg(feature = "node")]
/// The `.mcap` files of the one run the recorder wrote under `dir` (its bag directory
/// `dir/<prefix>_<UTC start>/`), in roll-over order; empty when there is no run directory.
pub fn run_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let runs: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map(|r| {
            r.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default();
    assert!(
        runs.len() <= 1,
        "more than one run directory in {}: {runs:?}",
        dir.display()
    );
    runs.first()
        .map(|r| dragline::record::rosbag2::bag_files(r).expect("list the run directory"))
        .unwrap_or_default()
}
