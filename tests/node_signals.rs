//! The real node shuts down cleanly (exit status 0) within a second of SIGINT or SIGTERM,
//! whether it is settling, at rest, or answering a `~/settle` request; and it refuses bad
//! ROS arguments and parameter values with exit status 2 and a message, before opening DDS.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::time::{Duration, Instant};

use common::node::*;
use common::paper::ft;
use dragline::node::interface::SERVICE_QOS;
use dragline::node::msgs::{settle_service_type_name, SettleRequest, SettleResponse};
use ros2_client::ServiceMapping;

const LIMIT: Duration = Duration::from_secs(1);

fn stop_within_a_second(node: &mut NodeProcess, sig: &str) -> Duration {
    let t = Instant::now();
    node.signal(sig);
    let status = node
        .wait_exit(Duration::from_secs(5))
        .unwrap_or_else(|| panic!("still running 5 s after SIG{sig}:\n{}", node.stderr_text()));
    let took = t.elapsed();
    assert!(
        status.success(),
        "exit status {status} after SIG{sig}:\n{}",
        node.stderr_text()
    );
    assert!(
        took < LIMIT,
        "SIG{sig}: took {took:?} to exit:\n{}",
        node.stderr_text()
    );
    assert!(
        node.stderr_text()
            .contains(&format!("SIG{sig}: shutting down")),
        "{}",
        node.stderr_text()
    );
    took
}

#[test]
fn sigint_while_settling_and_sigterm_at_rest() {
    if !preflight("node_signals", false) {
        return;
    }
    let _serial = serial();
    // The paper's engine, so that the startup settle is still running at the first signal.
    let mut node = NodeProcess::start(47, &["--ros-args", "-p", "engine:=dynamic"]);
    assert!(node.wait_stdout("up on DDS domain 47", Duration::from_secs(20)));
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(
        node.count_stderr("at rest"),
        0,
        "the startup settle is still running"
    );
    let took = stop_within_a_second(&mut node, "INT");
    eprintln!("SIGINT while settling: exit after {took:?}");

    let mut node = NodeProcess::start(47, &["node"]);
    assert!(
        node.wait_stderr("at rest", Duration::from_secs(60)),
        "{}",
        node.stderr_text()
    );
    let took = stop_within_a_second(&mut node, "TERM");
    eprintln!("SIGTERM at rest: exit after {took:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sigterm_while_answering_a_service_request() {
    if !preflight("node_signals", false) {
        return;
    }
    let _serial = serial();
    let mut node = NodeProcess::start(48, &[]);
    assert!(
        node.wait_stderr("at rest", Duration::from_secs(60)),
        "{}",
        node.stderr_text()
    );
    let mut peer = Peer::new(48, "asker");
    let client = peer
        .node
        .create_client::<SettleRequest, SettleResponse>(
            ServiceMapping::Cyclone,
            &ros2_client::Name::parse("/dragline/dragline_equilibrium/settle").expect("name"),
            &settle_service_type_name(),
            SERVICE_QOS.ros2_client(),
            SERVICE_QOS.ros2_client(),
        )
        .expect("client");
    service_ready(&client, &peer, Duration::from_secs(30)).await;
    // A long question: the hoist 1.5 m out takes ~10 s of simulated reeling.
    client
        .async_send_request(SettleRequest {
            hoist_length: 9.5,
            drag_length: ft(15.1),
            boom_azimuth: 0.0,
        })
        .await
        .expect("request sent");
    tokio::time::sleep(Duration::from_millis(700)).await;
    let took = stop_within_a_second(&mut node, "TERM");
    eprintln!("SIGTERM while answering ~/settle: exit after {took:?}");
}

#[test]
fn bad_ros_arguments_and_parameters_exit_2_before_dds() {
    // These exit before any DDS participant exists; still run them only where DDS would be safe.
    if !preflight("node_signals", false) {
        return;
    }
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_dragline"))
            .args(args)
            .output()
            .expect("run dragline")
    };
    for (args, needle) in [
        (
            vec!["node", "--ros-args", "--bogus"],
            "unknown ROS argument '--bogus'",
        ),
        (
            vec!["--ros-args", "-p", "reel_speed:=-1.0"],
            "parameter 'reel_speed'",
        ),
        (
            vec!["node", "--ros-args", "-p", "initial.drag_length:=99.0"],
            "drag_length",
        ),
        (
            vec!["node", "--rig", "/no/such/rig.yaml"],
            "/no/such/rig.yaml",
        ),
        (
            vec!["node", "--ros-args", "-r", "__ns:=not/absolute"],
            "namespace",
        ),
        (vec!["node", "--preset", "nope"], "nope"),
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected '{needle}' in: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
