//! `launch_scripts/`: the params file is what the node accepts (rcl's key rule, every declared
//! parameter, the built-in defaults), the launch file and the shell scripts are well formed and
//! carry the paper's manoeuvre, and `run_node.sh` really starts the node (inside
//! `.ci/netns-run`) and passes SIGINT on to it.
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::node::*;
use common::paper::{ft, PAPER_DRAG_FT, PAPER_HOIST_FT};
use dragline::node::params::{startup_settings, PARAMETERS};
use dragline::node::rcl::RosArgs;
use dragline::node::settings::Settings;

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("launch_scripts")
        .join(name)
}

#[test]
fn params_file_sets_every_parameter_to_its_default_for_the_node_in_dragline() {
    let path = script("params.yaml");
    let ros = RosArgs::parse(&["--params-file", &path.to_string_lossy()])
        .unwrap_or_else(|e| panic!("{e}"));
    let overrides = ros.parameter_overrides("/dragline/dragline_equilibrium");
    for p in PARAMETERS {
        assert!(
            overrides.contains_key(p.name),
            "{} missing from params.yaml",
            p.name
        );
    }
    let (from_file, unknown) = startup_settings(None, None, &overrides).expect("valid values");
    assert!(
        unknown.is_empty(),
        "unknown parameters in params.yaml: {unknown:?}"
    );
    let defaults = Settings::defaults("").expect("embedded rig");
    for p in PARAMETERS {
        match (from_file.get(p.name), defaults.get(p.name)) {
            (
                Some(ros2_client::ParameterValue::Double(a)),
                Some(ros2_client::ParameterValue::Double(b)),
            ) => {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "{}: {a} vs default {b}",
                    p.name
                )
            }
            (a, b) => assert_eq!(a, b, "{}", p.name),
        }
    }
    // rcl's rule: the key names /dragline/dragline_equilibrium, not a node in the root
    // namespace, nor the same node renamed.
    assert!(ros.parameter_overrides("/dragline_equilibrium").is_empty());
    assert!(ros.parameter_overrides("/dragline/other").is_empty());
}

#[test]
fn launch_file_and_scripts_are_well_formed() {
    let launch = script("dragline.launch.py");
    let ok = Command::new("python3")
        .args(["-c", "import ast,sys; ast.parse(open(sys.argv[1]).read())"])
        .arg(&launch)
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "{} does not parse", launch.display());
    let text = std::fs::read_to_string(&launch).expect("launch file");
    for needle in [
        "generate_launch_description",
        "params.yaml",
        "\"node\"",
        "/dragline",
        "dragline_equilibrium",
    ] {
        assert!(text.contains(needle), "launch file lacks {needle}");
    }
    for sh in ["run_node.sh", "paper_manoeuvre.sh"] {
        let ok = Command::new("sh")
            .arg("-n")
            .arg(script(sh))
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "{sh} has a syntax error");
    }
    let m = std::fs::read_to_string(script("paper_manoeuvre.sh")).expect("manoeuvre script");
    assert!(
        m.contains(&format!("{{data: {:.3}}}", ft(PAPER_HOIST_FT))),
        "hoist 8.001 m"
    );
    for d in PAPER_DRAG_FT {
        let pair = format!("\"{d} {:.5}\"", ft(d));
        assert!(m.contains(&pair), "paper_manoeuvre.sh lacks {pair}");
    }
    assert!(m.contains("std_msgs/msg/Float64") && m.contains("/drag_length_cmd"));
}

#[test]
fn run_node_sh_starts_the_node_and_forwards_sigint() {
    if !preflight("node_launch", false) {
        return;
    }
    let _serial = serial();
    let sh = script("run_node.sh");
    let mut node = NodeProcess::start_program(
        &sh.to_string_lossy(),
        50,
        &["-p", "transient_rate:=0.0"],
        &[("DRAGLINE_BIN", env!("CARGO_BIN_EXE_dragline"))],
    );
    assert!(
        node.wait_stderr("at rest", Duration::from_secs(60)),
        "{}",
        node.stderr_text()
    );
    assert!(
        node.stdout_text()
            .contains("/dragline/dragline_equilibrium up on DDS domain 50"),
        "{}",
        node.stdout_text()
    );
    let t = Instant::now();
    node.signal("INT");
    let status = node.wait_exit(Duration::from_secs(5)).expect("exited");
    assert!(status.success(), "{status}: {}", node.stderr_text());
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
}

/// Two nodes launched with the same fully qualified name on one domain each warn about the
/// other (from `ros_discovery_info`), once; a third under another name warns about neither.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_second_node_with_the_same_name_is_warned_about() {
    if !preflight("node_launch", false) {
        return;
    }
    let _serial = serial();
    let domain = 86;
    let args = ["--ros-args", "-p", "record:=false", "-p", "engine:=static"];
    let first = NodeProcess::start(domain, &args);
    let other = NodeProcess::start(domain, &[&args[..], &["-r", "__node:=spare"]].concat());
    let second = NodeProcess::start(domain, &args);
    let needle = "another node named /dragline/dragline_equilibrium runs on ROS domain 86";
    let t = Duration::from_secs(30);
    assert!(
        first.wait_stderr(needle, t),
        "first:\n{}",
        first.stderr_text()
    );
    assert!(
        second.wait_stderr(needle, t),
        "second:\n{}",
        second.stderr_text()
    );
    // Discovery repeats its announcements; the warning is not repeated.
    tokio::time::sleep(Duration::from_secs(3)).await;
    assert_eq!(first.count_stderr(needle), 1, "{}", first.stderr_text());
    assert_eq!(
        other.count_stderr("another node named"),
        0,
        "{}",
        other.stderr_text()
    );
}
