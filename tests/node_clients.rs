//! The startup banner and the ROS-free clients (`dragline cmd`, `watch`, `call-settle`) against
//! the real node: the real binary on both sides, real DDS on loopback, DDS domains 81-83.
//!
//! - the banner on the node's stdout names every topic with its type and QoS, the service,
//!   the bag file (which exists), and two commands; the `dragline cmd` line it prints works
//!   when run as printed; the banner is on `/rosout` once;
//! - `cmd` at rest matches `dragline settle` for the same lengths (cold settle on the
//!   command-line side, warm one in the node): bucket reference point within 5 mm, carry angle
//!   within 0.1 deg, hoist rope tension within 0.5 %;
//! - `cmd` out of range: the node's refusal, exit 2; unreachable (the bucket below the
//!   ground): exit 3; `watch --count`; `call-settle`;
//! - a node in another namespace is reached with `--ros-args` (and not without);
//! - no node at all: the message names the node, the topic and ROS_DOMAIN_ID, exit 5, within
//!   the timeout.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::cli::{text, BIN};
use common::node::*;
use common::paper::{ft, PAPER_HOIST_FT};
use dragline::node::msgs::Log;
use serde_json::Value;

/// `dragline ARGS` with `ROS_DOMAIN_ID=domain`, printed (shown when a test fails).
fn client(domain: u16, args: &[&str]) -> Output {
    let out = Command::new(BIN)
        .args(args)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .env_remove("ROS_AUTOMATIC_DISCOVERY_RANGE")
        .env_remove("ROS_LOCALHOST_ONLY")
        .output()
        .expect("the dragline binary runs");
    println!(
        "$ ROS_DOMAIN_ID={domain} dragline {}\n{}",
        args.join(" "),
        text(&out)
    );
    out
}

/// Runs a line the banner printed (`[VAR=value ...] dragline ARGS...`) as a shell would.
fn run_line(line: &str) -> Output {
    let mut words = line.split_whitespace().peekable();
    let mut cmd = Command::new(BIN);
    cmd.env_remove("ROS_DOMAIN_ID");
    while let Some((k, v)) = words.peek().and_then(|w| w.split_once('=')) {
        cmd.env(k, v);
        words.next();
    }
    assert_eq!(words.next(), Some("dragline"), "{line}");
    let out = cmd.args(words).output().expect("the dragline binary runs");
    println!("$ {line}\n{}", text(&out));
    out
}

fn code(o: &Output) -> Option<i32> {
    o.status.code()
}

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("not one JSON document ({e}):\n{}", text(o)))
}

fn f(v: &Value, pointer: &str) -> f64 {
    v.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no number at {pointer} in {v}"))
}

/// The banner's line that contains `needle`.
fn banner_line(node: &NodeProcess, needle: &str) -> String {
    node.stdout()
        .into_iter()
        .find(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no '{needle}' in the banner:\n{}", node.stdout_text()))
}

#[test]
fn banner_and_clients_against_the_node() {
    if !preflight("node_clients", false) {
        return;
    }
    let _serial = serial();
    let domain = 81;
    let runtime = tokio::runtime::Runtime::new().expect("tokio runtime");
    let _guard = runtime.enter();
    let mut peer = Peer::new(domain, "banner_reader");
    let rosout = peer.rosout();
    let node = NodeProcess::start_settled(domain, &[]);

    // The banner: topics with types and QoS, the service, the bag, the two commands.
    assert!(
        node.wait_stdout("dragline cmd", Duration::from_secs(5)),
        "{}",
        node.stdout_text()
    );
    let banner = node.stdout_text();
    assert!(
        banner.starts_with("/dragline/dragline_equilibrium up on DDS domain 81: rig '"),
        "{banner}"
    );
    for (topic, ty, qos) in [
        (
            "/dragline/state ",
            "dragline_msgs/msg/EquilibriumState",
            "latched",
        ),
        (
            "/dragline/bucket_pose ",
            "geometry_msgs/msg/PoseStamped",
            "latched",
        ),
        ("/dragline/carry_angle ", "std_msgs/msg/Float64", "latched"),
        (
            "/dragline/tension/hoist_rope ",
            "std_msgs/msg/Float64",
            "latched",
        ),
        (
            "/diagnostics ",
            "diagnostic_msgs/msg/DiagnosticArray",
            "latched",
        ),
        ("/rosout ", "rcl_interfaces/msg/Log", "latched"),
        (
            "/dragline/drag_length_cmd ",
            "std_msgs/msg/Float64",
            "stream",
        ),
        ("/dragline/command ", "dragline_msgs/msg/Command", "stream"),
    ] {
        let l = banner_line(&node, topic);
        assert!(l.contains(ty) && l.trim_end().ends_with(qos), "{l}");
    }
    assert!(banner_line(&node, "/dragline/dragline_equilibrium/settle")
        .contains("dragline_msgs/srv/Settle"));
    let bag = banner_line(&node, "recording to ");
    let bag = bag.trim().trim_start_matches("recording to ");
    let bag_path = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("node-cwd")
        .join(bag);
    assert!(bag_path.is_file(), "{} is not a file", bag_path.display());
    let pub_line = banner_line(&node, "ros2 topic pub --once");
    assert!(
        pub_line.trim().starts_with(
            "ROS_DOMAIN_ID=81 ros2 topic pub --once /dragline/drag_length_cmd std_msgs/msg/Float64 \"{data: "
        ),
        "{pub_line}"
    );

    // ... on /rosout, once, as one INFO line.
    let banners = runtime.block_on(async {
        let mut seen = Vec::new();
        let end = Instant::now() + Duration::from_secs(5);
        while Instant::now() < end {
            seen.extend(drain(&rosout).into_iter().filter(|l: &Log| {
                l.msg.contains("up on DDS domain 81") && l.msg.contains("dragline cmd")
            }));
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        seen
    });
    assert_eq!(banners.len(), 1, "banner lines on /rosout: {banners:?}");
    assert_eq!(banners[0].level, Log::INFO);
    assert_eq!(banners[0].msg, banner.trim_end());

    // The `dragline cmd` line of the banner, run as printed.
    let cmd_line = banner_line(&node, "dragline cmd ");
    let cmd_line = cmd_line.trim();
    assert!(
        cmd_line.starts_with("ROS_DOMAIN_ID=81 dragline cmd --hoist "),
        "{cmd_line}"
    );
    assert!(!cmd_line.contains("--ros-args"), "{cmd_line}");
    let out = run_line(cmd_line);
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.starts_with("/dragline/dragline_equilibrium: at rest: hoist "),
        "{said}"
    );
    for word in [
        "bucket:  reference point",
        "carry angle",
        "hoist_rope",
        "settle:",
    ] {
        assert!(said.contains(word), "{word}: {said}");
    }

    // `cmd` at rest against `dragline settle` for the same lengths.
    let (hoist, drag) = (format!("{PAPER_HOIST_FT}ft"), "14.6ft");
    let t0 = Instant::now();
    let out = client(
        domain,
        &["cmd", "--hoist", &hoist, "--drag", drag, "--json"],
    );
    println!("cmd took {:.2} s", t0.elapsed().as_secs_f64());
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    let answer = json(&out);
    assert_eq!(answer["schema"], "dragline-client/1");
    assert_eq!(answer["status"], "converged");
    assert_eq!(answer["node"], "/dragline/dragline_equilibrium");
    assert!((f(&answer, "/state/command/drag_length") - ft(14.6)).abs() < 1e-12);
    assert!((f(&answer, "/state/command/hoist_length") - ft(PAPER_HOIST_FT)).abs() < 1e-12);
    let cold = client(0, &["settle", "--hoist", &hoist, "--drag", drag, "--json"]);
    assert_eq!(code(&cold), Some(0), "{}", text(&cold));
    let cold = json(&cold);
    let mut worst_mm: f64 = 0.0;
    for (axis, i) in [("x", 0), ("y", 1), ("z", 2)] {
        let node_m = f(&answer, &format!("/state/bucket_pose/position/{axis}"));
        let cli_m = f(
            &cold,
            &format!("/equilibrium/pose/bucket/reference_point_m/{i}"),
        );
        worst_mm = worst_mm.max((node_m - cli_m).abs() * 1e3);
    }
    let carry_diff_deg = (f(&answer, "/state/carry_angle").to_degrees()
        - f(&cold, "/equilibrium/pose/carry_angle_deg"))
    .abs();
    let hoist_rope = |segments: &Value, key: &str| {
        segments
            .as_array()
            .and_then(|a| a.iter().find(|s| s["name"] == "hoist_rope"))
            .and_then(|s| s[key].as_f64())
            .unwrap_or_else(|| panic!("no hoist_rope {key} in {segments}"))
    };
    let t_node = hoist_rope(&answer["state"]["segments"], "tension_max");
    let t_cli = hoist_rope(&cold["equilibrium"]["pose"]["segments"], "tension_max_n");
    let t_rel = (t_node - t_cli).abs() / t_cli;
    println!(
        "node vs settle: bucket {worst_mm:.3} mm, carry angle {carry_diff_deg:.4} deg, hoist rope tension {:.4} %",
        t_rel * 100.0
    );
    assert!(worst_mm < 5.0, "bucket {worst_mm} mm apart");
    assert!(
        carry_diff_deg < 0.1,
        "carry angle {carry_diff_deg} deg apart"
    );
    assert!(t_rel < 0.005, "hoist rope tension {t_node} N vs {t_cli} N");

    // Out of range: the node's refusal, exit 2, in text and JSON.
    let out = client(domain, &["cmd", "--hoist", "26.25", "--drag", drag]);
    assert_eq!(code(&out), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("/dragline/dragline_equilibrium refused the command")
            && err.contains("hoist_length"),
        "{err}"
    );
    let out = client(
        domain,
        &["cmd", "--hoist", "26.25", "--drag", drag, "--json"],
    );
    assert_eq!(code(&out), Some(2), "{}", text(&out));
    let refused = json(&out);
    assert_eq!(refused["status"], "invalid");
    assert!(refused["state"].is_null());
    assert!(
        refused["message"]
            .as_str()
            .is_some_and(|m| m.contains("26.25")),
        "{refused}"
    );

    // watch: the latched state (the last answer), then a new one.
    let out = client(
        domain,
        &["watch", "--count", "1", "--timeout", "20", "--json"],
    );
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    let latched = json(&out);
    assert_eq!(latched["status"], "converged");
    assert!((f(&latched, "/state/command/drag_length") - ft(14.6)).abs() < 1e-12);
    let watcher = std::thread::spawn(move || {
        Command::new(BIN)
            .args(["watch", "--count", "2", "--timeout", "60"])
            .env("ROS_DOMAIN_ID", domain.to_string())
            .output()
    });
    // The watcher is a process of its own: give it time to discover the node first.
    std::thread::sleep(Duration::from_secs(3));
    let out = client(domain, &["cmd", "--hoist", &hoist, "--drag", "14.1ft"]);
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    let watched = watcher.join().expect("watch thread").expect("watch runs");
    println!("$ dragline watch --count 2\n{}", text(&watched));
    assert_eq!(code(&watched), Some(0), "{}", text(&watched));
    let w = String::from_utf8_lossy(&watched.stdout);
    assert_eq!(w.matches("---\n").count(), 2, "{w}");
    assert!(
        w.contains("drag 4.4501 m") && w.contains("drag 4.2977 m"),
        "{w}"
    );

    // call-settle: the service's answer; out of range refused with exit 2.
    let out = client(
        domain,
        &[
            "call-settle",
            "--hoist",
            &hoist,
            "--drag",
            "13.6ft",
            "--json",
        ],
    );
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    let served = json(&out);
    assert_eq!(served["status"], "converged");
    assert!((f(&served, "/state/command/drag_length") - ft(13.6)).abs() < 1e-12);
    let out = client(domain, &["call-settle", "--hoist", &hoist, "--drag", "30"]);
    assert_eq!(code(&out), Some(2), "{}", text(&out));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("drag_length"),
        "{}",
        text(&out)
    );
}

#[test]
fn a_node_in_a_namespace_is_reached_with_ros_args() {
    if !preflight("node_clients", false) {
        return;
    }
    let _serial = serial();
    let domain = 82;
    let node = NodeProcess::start_settled(
        domain,
        &[
            "node",
            "--ros-args",
            "-r",
            "__ns:=/x",
            "-r",
            "__node:=eq",
            "-p",
            "record:=false",
        ],
    );
    assert!(
        node.wait_stdout("dragline cmd", Duration::from_secs(5)),
        "{}",
        node.stdout_text()
    );
    assert!(node.stdout_text().contains("not recording (record:=false)"));
    assert!(banner_line(&node, "/x/state ").contains("dragline_msgs/msg/EquilibriumState"));
    assert!(banner_line(&node, "/x/eq/settle").contains("dragline_msgs/srv/Settle"));
    let cmd_line = banner_line(&node, "dragline cmd ");
    assert!(
        cmd_line
            .trim_end()
            .ends_with("--ros-args -r __ns:=/x -r __node:=eq"),
        "{cmd_line}"
    );
    let out = run_line(cmd_line.trim());
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("/x/eq: at rest"));

    let ros = ["--ros-args", "-r", "__ns:=/x", "-r", "__node:=eq"];
    let args: Vec<&str> = ["watch", "--count", "1", "--timeout", "20"]
        .into_iter()
        .chain(ros)
        .collect();
    let out = client(domain, &args);
    assert_eq!(code(&out), Some(0), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("/x/eq: at rest"));
    let hoist = format!("{PAPER_HOIST_FT}ft");
    let args: Vec<&str> = ["call-settle", "--hoist", &hoist, "--drag", "14.6ft"]
        .into_iter()
        .chain(ros)
        .collect();
    let out = client(domain, &args);
    assert_eq!(code(&out), Some(0), "{}", text(&out));

    // Within the limits, but the settled bucket would be below the ground: exit 3.
    let args: Vec<&str> = [
        "cmd",
        "--hoist",
        "9.6",
        "--drag",
        "15.1ft",
        "--timeout",
        "120",
    ]
    .into_iter()
    .chain(ros)
    .collect();
    let out = client(domain, &args);
    assert_eq!(code(&out), Some(3), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("/x/eq refused the command as unreachable")
            && err.contains("below the ground"),
        "{err}"
    );

    // Without the node's names the client looks in /dragline and says so.
    let out = client(
        domain,
        &[
            "cmd",
            "--hoist",
            &hoist,
            "--drag",
            "14.6ft",
            "--timeout",
            "3",
        ],
    );
    assert_eq!(code(&out), Some(5), "{}", text(&out));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("/dragline/dragline_equilibrium"),
        "{}",
        text(&out)
    );
}

#[test]
fn no_node_is_a_clear_message_within_the_timeout() {
    if !preflight("node_clients", false) {
        return;
    }
    let _serial = serial();
    let domain = 83;
    let hoist = format!("{PAPER_HOIST_FT}ft");
    for (args, topic) in [
        (
            vec![
                "cmd",
                "--hoist",
                &hoist,
                "--drag",
                "14.6ft",
                "--timeout",
                "2",
            ],
            "/dragline/command",
        ),
        (
            vec![
                "call-settle",
                "--hoist",
                &hoist,
                "--drag",
                "14.6ft",
                "--timeout",
                "2",
            ],
            "/dragline/dragline_equilibrium/settle",
        ),
        (vec!["watch", "--timeout", "2"], "/dragline/state"),
    ] {
        let t0 = Instant::now();
        let out = client(domain, &args);
        let took = t0.elapsed();
        assert_eq!(code(&out), Some(5), "{}", text(&out));
        assert!(took < Duration::from_secs(5), "{args:?} took {took:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        for needle in [
            topic,
            "/dragline/dragline_equilibrium",
            "ROS_DOMAIN_ID 83",
            "--ros-args -r __ns:=",
        ] {
            assert!(err.contains(needle), "{needle}: {err}");
        }
    }
}
