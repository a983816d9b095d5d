//! Bad commands against the real node: NaN, infinite, negative and out-of-range values on the
//! single-length topics and on `command`, and a command whose settled state the rig cannot take
//! (the bucket below the ground). Each is rejected with a `/rosout` warning and a
//! `/diagnostics` entry naming the value and the limit; the node keeps its last good state (no
//! new `state`, the next single-length command composes with the last good lengths) and keeps
//! running.
//!
//! A sample that does not decode as its topic's type (a peer publishing another layout under
//! `std_msgs/msg/Float64`) is counted on `/diagnostics` (`<node>: inputs`) and logged once on
//! `/rosout`, and the node goes on answering. A publisher that announces another type on a
//! command topic (`std_msgs/msg/String` on a Float64 topic) has its samples refused the same
//! way, the announced type named, rather than its bytes read as a number.
//!
//! A settle that runs past `settle.max_wall` of wall time is stopped and reported not converged.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::time::Duration;

use common::node::*;
use dragline::node::msgs::{
    Command as CommandMsg, DiagnosticArray, EquilibriumState, Float64, Log,
};

const T: Duration = Duration::from_secs(60);

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_commands_are_rejected_and_the_last_good_state_kept() {
    if !preflight("node_bad_commands", false) {
        return;
    }
    let _serial = serial();
    let domain = 45;
    let mut node = NodeProcess::start(domain, &[]);
    let mut peer = Peer::new(domain, "bad_sender");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let rosout = peer.rosout();
    let diagnostics = peer.latched::<DiagnosticArray>("/diagnostics");
    let s0 = wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));

    let hoist = peer.publisher::<Float64>("/dragline/hoist_length_cmd");
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let azimuth = peer.publisher::<Float64>("/dragline/boom_azimuth_cmd");
    let command = peer.publisher::<CommandMsg>("/dragline/command");

    // (publisher, value, what the warning must name: field, value, limit)
    let cases: Vec<(&ros2_client::Publisher<Float64>, f64, [&str; 3])> = vec![
        (&drag, f64::NAN, ["drag_length", "NaN", "[1.2, 6.1] m"]),
        (&drag, -1.0, ["drag_length", "-1", "[1.2, 6.1] m"]),
        (&hoist, 100.0, ["hoist_length", "100", "[7.2, 10.4] m"]),
        (
            &azimuth,
            f64::INFINITY,
            ["boom_azimuth", "inf", "[-3.14159265, 3.14159265] rad"],
        ),
        (&hoist, 3.0, ["hoist_length", "3", "[7.2, 10.4] m"]),
    ];
    for (p, v, names) in cases {
        peer.publish_matched(p, Float64 { data: v }, T).await;
        let warn = wait_for(&rosout, T, |l: &Log| {
            l.level == Log::WARN && names.iter().all(|n| l.msg.contains(n))
        })
        .await
        .unwrap_or_else(|| {
            panic!(
                "no /rosout warning naming {names:?}:\n{}",
                node.stderr_text()
            )
        });
        assert_eq!(warn.name, "dragline.dragline_equilibrium");
        assert!(warn.msg.contains("rejected"), "{}", warn.msg);
        let diag = wait_for(&diagnostics, T, |d| {
            d.status.iter().any(|s| {
                s.name == "dragline_equilibrium: command"
                    && s.level == 1
                    && s.values
                        .iter()
                        .any(|kv| kv.key == "field" && kv.value == names[0])
                    && s.values
                        .iter()
                        .any(|kv| kv.key == "limit" && kv.value.contains(names[2]))
            })
        })
        .await;
        assert!(diag.is_some(), "no diagnostics entry for {names:?}");
    }
    // The full command: one bad field rejects all three.
    peer.publish_matched(
        &command,
        CommandMsg {
            hoist_length: 8.0,
            drag_length: f64::NAN,
            boom_azimuth: 0.0,
            ..Default::default()
        },
        T,
    )
    .await;
    let warn = wait_for(&rosout, T, |l: &Log| {
        l.level == Log::WARN && l.msg.contains("/dragline/command") && l.msg.contains("NaN")
    })
    .await;
    assert!(warn.is_some(), "no warning for the bad full command");

    // Nothing was settled, nothing published, the node still runs.
    tokio::time::sleep(Duration::from_millis(500)).await;
    assert!(
        drain(&state).is_empty(),
        "a rejected command produced a state"
    );
    assert!(node.running(), "{}", node.stderr_text());

    // A command within the limits whose settled bucket would be below the ground.
    peer.publish_matched(
        &command,
        CommandMsg {
            hoist_length: 9.6,
            drag_length: s0.command.drag_length,
            boom_azimuth: 0.0,
            ..Default::default()
        },
        T,
    )
    .await;
    let warn = wait_for(&rosout, Duration::from_secs(120), |l: &Log| {
        l.level == Log::WARN && l.msg.contains("below the ground")
    })
    .await
    .unwrap_or_else(|| panic!("no 'below the ground' warning:\n{}", node.stderr_text()));
    assert!(warn.msg.contains("9.6"), "{}", warn.msg);
    assert!(
        drain(&state)
            .iter()
            .all(|s| !near(s.command.hoist_length, 9.6)),
        "an unreachable command must not become a state"
    );
    let diag = wait_for(&diagnostics, T, |d| {
        d.status.iter().any(|s| {
            s.name == "dragline_equilibrium: command"
                && s.level == 1
                && s.values
                    .iter()
                    .any(|kv| kv.key == "reason" && kv.value.contains("ground"))
        })
    })
    .await;
    assert!(
        diag.is_some(),
        "no diagnostics entry for the unreachable command"
    );

    // The last good state is where the node went back to: a drag command keeps its hoist.
    let d = 4.45;
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    let s1 = wait_for(&state, T, |s| near(s.command.drag_length, d))
        .await
        .unwrap_or_else(|| panic!("no state after the rejections:\n{}", node.stderr_text()));
    assert!(s1.report.converged, "{}", s1.report.message);
    assert!(
        near(s1.command.hoist_length, s0.command.hoist_length),
        "the hoist went back to the last good {} m, not {} m",
        s0.command.hoist_length,
        s1.command.hoist_length
    );
    assert!(node.running());
    assert!(
        !node.stderr_text().contains("panicked"),
        "{}",
        node.stderr_text()
    );
}

/// A publisher on `drag_length_cmd` that announces the type `package/msg/name` and sends `M`.
fn drag_publisher_as<M: ros2_client::Message>(
    peer: &mut Peer,
    package: &str,
    name: &str,
) -> ros2_client::Publisher<M> {
    let qos = dragline::node::interface::COMMAND_QOS.ros2_client();
    let topic = peer
        .node
        .create_topic(
            &ros2_client::Name::parse("/dragline/drag_length_cmd").expect("name"),
            ros2_client::MessageTypeName::new(package, name),
            &qos,
        )
        .expect("topic");
    peer.node
        .create_publisher::<M>(&topic, Some(qos))
        .expect("publisher")
}

/// The value of `key` in the `<node>: inputs` diagnostics entry, if there is one.
fn inputs_value<'a>(d: &'a DiagnosticArray, key: &str) -> Option<&'a str> {
    d.status
        .iter()
        .find(|s| s.name.ends_with(": inputs"))?
        .values
        .iter()
        .find(|kv| kv.key == key)
        .map(|kv| kv.value.as_str())
}

/// One byte where `std_msgs/msg/Float64` has eight: a real DDS sample the node cannot decode.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct OneByte {
    b: u8,
}
impl ros2_client::Message for OneByte {}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn malformed_samples_are_counted_on_diagnostics_and_logged_once() {
    if !preflight("node_bad_commands", false) {
        return;
    }
    let _serial = serial();
    let domain = 85;
    let node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=static"]);
    let mut peer = Peer::new(domain, "garbler");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    let rosout = peer.rosout();
    let diagnostics = peer.latched::<DiagnosticArray>("/diagnostics");
    let garbage = drag_publisher_as::<OneByte>(&mut peer, "std_msgs", "Float64");
    peer.publish_matched(&garbage, OneByte { b: 7 }, T).await;
    for b in 0..4 {
        publish(&garbage, OneByte { b }).await;
    }
    let counted = |d: &DiagnosticArray| {
        inputs_value(d, "malformed_samples").and_then(|v| v.parse::<u64>().ok())
    };
    let d = wait_for(&diagnostics, T, |d| counted(d).is_some_and(|n| n >= 5))
        .await
        .unwrap_or_else(|| panic!("no inputs diagnostics:\n{}", node.stderr_text()));
    let inputs = d
        .status
        .iter()
        .find(|s| s.name.ends_with(": inputs"))
        .expect("entry");
    assert_eq!(inputs.level, 1, "WARN: {inputs:?}");
    assert!(
        inputs
            .values
            .iter()
            .any(|kv| kv.key == "topic" && kv.value == "/dragline/drag_length_cmd"),
        "{inputs:?}"
    );
    // The node still answers a good command, and logged the bad samples once.
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let d = 4.3;
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    let s = wait_for(&state, T, |s| near(s.command.drag_length, d))
        .await
        .unwrap_or_else(|| panic!("no answer after the garbage:\n{}", node.stderr_text()));
    assert!(s.report.converged, "{}", s.report.message);
    let lines: Vec<Log> = drain(&rosout)
        .into_iter()
        .filter(|l| l.msg.contains("not a valid std_msgs/msg/Float64"))
        .collect();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(!node.stderr_text().contains("panicked"));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_settle_past_its_wall_budget_is_stopped_not_converged() {
    if !preflight("node_bad_commands", false) {
        return;
    }
    let _serial = serial();
    let domain = 87;
    // The paper's dynamic settle from slack takes seconds of wall time; allow it 0.3 s.
    let node = NodeProcess::start(
        domain,
        &[
            "--ros-args",
            "-p",
            "engine:=dynamic",
            "-p",
            "settle.max_wall:=0.3",
        ],
    );
    let mut peer = Peer::new(domain, "impatient");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let s = wait_for(&state, T, |_| true)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    assert!(!s.report.converged, "{}", s.report.message);
    assert!(
        s.report
            .message
            .contains("NOT CONVERGED: not at rest within the work budget"),
        "{}",
        s.report.message
    );
    assert!(
        (0.3..3.0).contains(&s.report.wall_time),
        "stopped after {} s",
        s.report.wall_time
    );
    assert!(!node.stderr_text().contains("panicked"));
}

/// `std_msgs/msg/String`'s layout, published under its own type name.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Text {
    data: String,
}
impl ros2_client::Message for Text {}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_publisher_of_another_type_is_named_and_not_read() {
    if !preflight("node_bad_commands", false) {
        return;
    }
    let _serial = serial();
    let domain = 90;
    let node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=static"]);
    let mut peer = Peer::new(domain, "texter");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let first = wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    let rosout = peer.rosout();
    let diagnostics = peer.latched::<DiagnosticArray>("/diagnostics");
    let text = drag_publisher_as::<Text>(&mut peer, "std_msgs", "String");
    // Twelve bytes and more: each decodes as a Float64 if read as one.
    let words = Text {
        data: "four point four".into(),
    };
    peer.publish_matched(&text, words.clone(), T).await;
    for _ in 0..3 {
        publish(&text, words.clone()).await;
    }
    let counted = |d: &DiagnosticArray| {
        inputs_value(d, "last_error").is_some_and(|v| v.contains("std_msgs::msg::dds_::String_"))
    };
    wait_for(&diagnostics, T, counted).await.unwrap_or_else(|| {
        panic!(
            "no inputs diagnostics naming the type:\n{}",
            node.stderr_text()
        )
    });
    // A good command is still answered; the text never was (no answer between).
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let d = 4.3;
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    let s = wait_for(&state, T, |s| near(s.command.drag_length, d))
        .await
        .unwrap_or_else(|| panic!("no answer after the text:\n{}", node.stderr_text()));
    assert!(s.report.converged, "{}", s.report.message);
    let answered: Vec<f64> = drain(&state)
        .iter()
        .map(|s| s.command.drag_length)
        .collect();
    assert!(
        answered
            .iter()
            .all(|x| near(*x, d) || near(*x, first.command.drag_length)),
        "a text sample was answered as a length: {answered:?}"
    );
    let logs = drain(&rosout);
    let named: Vec<&Log> = logs
        .iter()
        .filter(|l| {
            l.msg
                .contains("announced the type `std_msgs::msg::dds_::String_`")
        })
        .collect();
    assert_eq!(named.len(), 1, "{logs:?}");
    eprintln!("{}", named[0].msg);
    assert!(
        !logs
            .iter()
            .any(|l| l.msg.contains("drag_length") && l.msg.contains("outside")),
        "the text was read as a number: {logs:?}"
    );
    assert!(!node.stderr_text().contains("panicked"));
}
