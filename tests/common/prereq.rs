//! What a test does when it cannot run: a DDS test outside a loopback-only network namespace,
//! a Python package or ROS 2's parser missing, a tmpfs that needs root. The one place that
//! decides, so that a green run always means the tests ran.
//!
//! Such a test fails, saying what is missing and how to make it run, unless the run asks to
//! skip them with `DRAGLINE_SKIP_DDS=1`: then it prints `SKIPPED <reason>` and passes. Nothing
//! else (no `CI` variable) changes that.

use std::io::Write as _;
use std::process::Command;

/// The variable that lets a run skip the tests that cannot run here (value `1`).
pub const SKIP_VAR: &str = "DRAGLINE_SKIP_DDS";

/// `true` when the run asked to skip the tests that cannot run (`DRAGLINE_SKIP_DDS=1`).
pub fn skip_requested() -> bool {
    std::env::var(SKIP_VAR).is_ok_and(|v| v == "1")
}

/// A test cannot run: `reason` says what is missing, `recovery` how to make it run (a
/// sentence without its full stop, "Run it as ..."). Panics
/// with both, unless [`skip_requested`]: then prints `SKIPPED reason` (on the real stderr,
/// past the test harness's capture) and returns `false`, for the test to return.
pub fn cannot_run(reason: &str, recovery: &str) -> bool {
    if skip_requested() {
        let _ = writeln!(std::io::stderr(), "SKIPPED {reason}");
        return false;
    }
    panic!("{reason}.\n{recovery}, or set {SKIP_VAR}=1 to skip it.");
}

/// `.ci/netns-run cargo test --release --test NAME` for the test binary this is built into.
pub fn netns_command() -> String {
    format!(
        ".ci/netns-run cargo test --release --test {}",
        env!("CARGO_CRATE_NAME")
    )
}

/// Where `.ci/run` installs the Python packages the tests use.
const VENV_HINT: &str = ".ci/run installs them into .ci/venv; put .ci/venv/bin first on PATH";

/// Interfaces of this process's network namespace (/proc/net/dev is per namespace).
pub fn interfaces() -> Vec<String> {
    std::fs::read_to_string("/proc/net/dev")
        .unwrap_or_default()
        .lines()
        .skip(2)
        .filter_map(|l| l.split(':').next())
        .map(|s| s.trim().to_owned())
        .collect()
}

/// `true` inside a network namespace whose only interface is loopback, where a test may open
/// DDS; otherwise [`cannot_run`] (a DDS test refuses before opening anything).
pub fn loopback_namespace(test: &str) -> bool {
    let ifaces = interfaces();
    if ifaces == ["lo"] {
        return true;
    }
    cannot_run(
        &format!(
            "{test}: not inside a loopback-only network namespace (interfaces: {ifaces:?}); \
             refusing to open DDS"
        ),
        &format!("Run it as {}", netns_command()),
    )
}

/// `true` when `python3 -c "import MODULES"` works; otherwise [`cannot_run`], naming what
/// is missing (`what`) and the pip packages that bring it (`pip`).
pub fn python_imports(test: &str, modules: &str, what: &str, pip: &str) -> bool {
    let ok = Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .status()
        .is_ok_and(|s| s.success());
    ok || cannot_run(
        &format!("{test}: {what} is not importable by python3"),
        &format!("Install it with pip install {pip} ({VENV_HINT})"),
    )
}

/// `true` when python3 has the Eclipse Cyclone DDS binding; otherwise [`cannot_run`].
pub fn cyclone_python(test: &str) -> bool {
    python_imports(
        test,
        "cyclonedds.domain, cyclonedds.idl",
        "the Cyclone DDS Python binding",
        "cyclonedds",
    )
}

/// `true` when python3 has the `mcap` and `mcap-ros2-support` readers; otherwise
/// [`cannot_run`].
pub fn mcap_python(test: &str) -> bool {
    python_imports(
        test,
        "mcap, mcap_ros2.decoder",
        "mcap / mcap_ros2",
        "mcap mcap-ros2-support",
    )
}

/// A Python package the test's script found missing (`why`, as the script said it).
pub fn python_missing(why: &str, pip: &str) -> bool {
    cannot_run(
        why,
        &format!("Install it with pip install {pip} ({VENV_HINT})"),
    )
}

/// `true` when Node.js and Foxglove's libraries in tests/js (`@mcap/core`, `@mcap/support`,
/// `@foxglove/rosmsg`, `@foxglove/rosmsg2-serialization`) are there; otherwise [`cannot_run`].
pub fn foxglove_js(test: &str) -> bool {
    let node = Command::new("node")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let modules = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/js/node_modules");
    let libs = [
        "@foxglove/rosmsg2-serialization",
        "@foxglove/ros2idl-parser",
    ]
    .iter()
    .all(|m| modules.join(m).is_dir());
    if node && libs {
        return true;
    }
    let what = if node {
        "Foxglove's libraries are not installed in tests/js/node_modules"
    } else {
        "Node.js (node) is not on PATH"
    };
    cannot_run(
        &format!("{test}: {what}"),
        "Install them with npm ci --prefix tests/js (.ci/run does; Node.js 20 or later)",
    )
}

/// The Fast DDS C++ peer that tests/fastdds/build.sh builds (`target/fastdds/fastdds_peer`).
pub fn fastdds_peer_path() -> std::path::PathBuf {
    // CARGO_BIN_EXE_dragline is target/release/dragline: the peer sits beside release/.
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_dragline"));
    let target = bin
        .parent()
        .and_then(std::path::Path::parent)
        .unwrap_or(std::path::Path::new("target"));
    target.join("fastdds/fastdds_peer")
}

/// `true` when the Fast DDS peer is built; otherwise [`cannot_run`].
pub fn fastdds_peer(test: &str) -> bool {
    let path = fastdds_peer_path();
    if path.is_file() {
        return true;
    }
    cannot_run(
        &format!("{test}: the Fast DDS peer {} is missing", path.display()),
        "Build it with bash tests/fastdds/build.sh (needs fastddsgen, libfastrtps-dev, \
         libfastcdr-dev and g++; .ci/run installs them and builds it)",
    )
}
