//! The real node, driven from a separate process by a ros2-client peer (this test process):
//!
//! - the latched outputs (`state`, `bucket_pose`, `carry_angle`, `tension/<segment>`,
//!   `~/markers`, `/tf`, `/diagnostics`) agree with each other;
//! - `drag_length_cmd` changes the drag length and keeps the hoist, `hoist_length_cmd` the
//!   reverse, `command` sets all three (azimuth swings the bucket about world z); while
//!   settling `~/transient` streams non-converged states;
//! - the parameters are listed, read and set through the standard `rcl_interfaces` services,
//!   bad values are refused with a reason, and a preset change takes effect on the next command;
//! - extreme values of every double parameter (5e-324, 1e308, ±inf, NaN, -1, 0) and a
//!   100,000-byte frame prefix are refused, and after each a normal command is answered right;
//! - `--ros-args -r __ns:= -r __node:= -r from:=to --params-file` rename and configure the node.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::io::Write;
use std::time::Duration;

use common::node::*;
use common::paper::ft;
use dragline::node::interface::STREAM_QOS;
use dragline::node::msgs::{
    Command as CommandMsg, DiagnosticArray, EquilibriumState, Float64, MarkerArray, PoseStamped,
    TFMessage,
};
use dragline::node::params::PARAMETERS;
use ros2_client::parameters::raw;
use ros2_client::rcl_interfaces::{
    GetParametersRequest, GetParametersResponse, ListParametersRequest, ListParametersResponse,
    SetParametersRequest, SetParametersResponse,
};
use ros2_client::{ParameterValue, ServiceMapping, ServiceTypeName};

const T: Duration = Duration::from_secs(60);

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// Awaits `f`, failing the test after [`T`].
async fn within<F: std::future::Future>(what: &str, f: F) -> F::Output {
    tokio::time::timeout(T, f)
        .await
        .unwrap_or_else(|_| panic!("{what}: no answer within {T:?}"))
}

/// A `set_parameters` client of the node at `base` (its fully qualified name).
fn set_parameters_client(
    peer: &mut Peer,
    base: &str,
) -> ros2_client::Client<SetParametersRequest, SetParametersResponse> {
    let qos = dragline::node::interface::SERVICE_QOS.ros2_client();
    let name = ros2_client::Name::parse(&format!("{base}/set_parameters")).expect("name");
    peer.node
        .create_client::<SetParametersRequest, SetParametersResponse>(
            ServiceMapping::Enhanced,
            &name,
            &ServiceTypeName::new("rcl_interfaces", "SetParameters"),
            qos.clone(),
            qos,
        )
        .expect("set client")
}

async fn initial_state(peer: &mut Peer, ns: &str) -> EquilibriumState {
    let state = peer.latched::<EquilibriumState>(&format!("{ns}/state"));
    wait_for(&state, T, |s| s.report.converged)
        .await
        .expect("the latched startup state")
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn ros2_client_peer_commands_and_watches() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    let domain = 42;
    // The paper's engine, whose settles stream ~/transient.
    let node = NodeProcess::start(
        domain,
        &[
            "node",
            "--ros-args",
            "-p",
            "engine:=dynamic",
            "-p",
            "transient_rate:=10.0",
        ],
    );
    let mut peer = Peer::new(domain, "watcher");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let carry = peer.latched::<Float64>("/dragline/carry_angle");
    let bucket = peer.latched::<PoseStamped>("/dragline/bucket_pose");
    let hoist_t = peer.latched::<Float64>("/dragline/tension/hoist_rope");
    let chain_t = peer.latched::<Float64>("/dragline/tension/left_drag_chain");
    let markers = peer.latched::<MarkerArray>("/dragline/dragline_equilibrium/markers");
    let tf = peer.latched::<TFMessage>("/tf");
    let diagnostics = peer.latched::<DiagnosticArray>("/diagnostics");
    let transient = peer
        .subscription::<EquilibriumState>("/dragline/dragline_equilibrium/transient", STREAM_QOS);

    let s0 = wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    assert!(near(s0.command.hoist_length, ft(26.25)) && near(s0.command.drag_length, ft(15.1)));
    assert_eq!(s0.header.frame_id, "world");
    let c0 = wait_for(&carry, T, |_| true).await.expect("carry_angle");
    assert_eq!(c0.data, s0.carry_angle);
    let b0 = wait_for(&bucket, T, |_| true).await.expect("bucket_pose");
    assert_eq!(b0.header.frame_id, "world");
    assert_eq!(b0.pose.position.x, s0.bucket_pose.position.x);
    let seg = |s: &EquilibriumState, n: &str| {
        s.segments
            .iter()
            .find(|x| x.name == n)
            .map(|x| x.tension_max)
            .unwrap_or(f64::NAN)
    };
    let h0 = wait_for(&hoist_t, T, |_| true)
        .await
        .expect("tension/hoist_rope");
    assert_eq!(h0.data, seg(&s0, "hoist_rope"));
    assert!(
        h0.data > 10.0,
        "the hoist rope carries the bucket: {} N",
        h0.data
    );
    let l0 = wait_for(&chain_t, T, |_| true)
        .await
        .expect("tension/left_drag_chain");
    assert_eq!(l0.data, seg(&s0, "left_drag_chain"));
    let m0 = wait_for(&markers, T, |_| true).await.expect("markers");
    assert_eq!(
        m0.markers
            .iter()
            .filter(|m| m.r#type == 4 && m.ns == "ropes")
            .count(),
        9,
        "one LINE_STRIP per segment"
    );
    assert_eq!(m0.markers.iter().filter(|m| m.ns == "bodies").count(), 4);
    let t0 = wait_for(&tf, T, |t| t.transforms.len() == 4)
        .await
        .expect("/tf");
    assert!(t0.transforms.iter().all(|t| t.header.frame_id == "world"));
    assert!(t0.transforms.iter().any(|t| t.child_frame_id == "bucket"));
    let d0 = wait_for(&diagnostics, T, |d| {
        d.status
            .iter()
            .any(|s| s.name == "dragline_equilibrium: settle" && s.message == "at rest")
    })
    .await;
    assert!(d0.is_some(), "diagnostics never said 'at rest'");

    // drag_length_cmd: the drag moves, the hoist is kept; transients while settling.
    let _ = drain(&transient);
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let d1 = ft(14.6);
    peer.publish_matched(&drag, Float64 { data: d1 }, T).await;
    let s1 = wait_for(&state, T, |s| near(s.command.drag_length, d1))
        .await
        .expect("state for the drag command");
    assert!(s1.report.converged, "{}", s1.report.message);
    assert_eq!(s1.report.method, "dynamic");
    assert_eq!(s1.report.static_iterations, 0);
    assert!(
        s1.report.stiffness_positive_definite && s1.report.smallest_omega_squared > 0.0,
        "the dynamic settle's rest is certified when its hold completes: {:?}",
        s1.report
    );
    assert!(near(s1.command.hoist_length, ft(26.25)), "hoist kept");
    assert!(s1.carry_angle > s0.carry_angle, "shorter drag, lip up");
    let streamed = drain(&transient);
    assert!(
        streamed.len() >= 3,
        "~/transient at 10 Hz while settling: got {}",
        streamed.len()
    );
    assert!(streamed.iter().all(|t| !t.report.converged));
    assert!(streamed
        .iter()
        .all(|t| near(t.command.drag_length, d1) && t.report.message.starts_with("settling")));
    let c1 = drain(&carry);
    assert_eq!(c1.last().map(|c| c.data), Some(s1.carry_angle));

    // hoist_length_cmd: the hoist moves, the drag is kept.
    let hoist = peer.publisher::<Float64>("/dragline/hoist_length_cmd");
    let h2 = 8.1;
    peer.publish_matched(&hoist, Float64 { data: h2 }, T).await;
    let s2 = wait_for(&state, T, |s| near(s.command.hoist_length, h2))
        .await
        .expect("state for the hoist command");
    assert!(s2.report.converged);
    assert!(near(s2.command.drag_length, d1), "drag kept");

    // command: all three; the azimuth swings the rigging about world z.
    let command = peer.publisher::<CommandMsg>("/dragline/command");
    let (h3, d3, a3) = (ft(26.25), ft(15.1), 0.05);
    peer.publish_matched(
        &command,
        CommandMsg {
            hoist_length: h3,
            drag_length: d3,
            boom_azimuth: a3,
            ..Default::default()
        },
        T,
    )
    .await;
    let s3 = wait_for(&state, T, |s| near(s.command.boom_azimuth, a3))
        .await
        .expect("state for the full command");
    assert!(s3.report.converged);
    assert!(near(s3.command.hoist_length, h3) && near(s3.command.drag_length, d3));
    let p = &s3.bucket_pose.position;
    assert!(
        (p.y.atan2(p.x) - a3).abs() < 0.01,
        "bucket at azimuth {} rad, boom at {a3}",
        p.y.atan2(p.x)
    );
    assert!(
        (s3.carry_angle - s0.carry_angle).abs() < 0.5f64.to_radians(),
        "same lengths, same carry angle after a swing"
    );
    let mut node = node;
    assert!(node.running(), "{}", node.stderr_text());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn parameters_are_listed_and_set_through_the_standard_services() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    let domain = 43;
    // The paper's engine: a settle under the paper preset runs out of budget.
    let node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=dynamic"]);
    let mut peer = Peer::new(domain, "param_client");
    let base = "/dragline/dragline_equilibrium";
    let qos = dragline::node::interface::SERVICE_QOS.ros2_client();
    let svc = |n: &str| ros2_client::Name::parse(&format!("{base}/{n}")).expect("name");
    let list = peer
        .node
        .create_client::<ListParametersRequest, ListParametersResponse>(
            ServiceMapping::Enhanced,
            &svc("list_parameters"),
            &ServiceTypeName::new("rcl_interfaces", "ListParameters"),
            qos.clone(),
            qos.clone(),
        )
        .expect("list client");
    let get = peer
        .node
        .create_client::<GetParametersRequest, GetParametersResponse>(
            ServiceMapping::Enhanced,
            &svc("get_parameters"),
            &ServiceTypeName::new("rcl_interfaces", "GetParameters"),
            qos.clone(),
            qos.clone(),
        )
        .expect("get client");
    let set = set_parameters_client(&mut peer, base);
    service_ready(&list, &peer, T).await;
    service_ready(&set, &peer, T).await;
    service_ready(&get, &peer, T).await;
    // Settle parameters set during a settle restart it (see the last test): let the startup
    // settle finish first, so that the changes below meet the next command.
    initial_state(&mut peer, "/dragline").await;

    let names = within(
        "list_parameters",
        list.async_call_service(ListParametersRequest {
            prefixes: vec![],
            depth: 0,
        }),
    )
    .await
    .expect("list_parameters call")
    .result
    .names;
    for p in PARAMETERS {
        assert!(
            names.iter().any(|n| n == p.name),
            "{} not in {names:?}",
            p.name
        );
    }
    assert!(names.iter().any(|n| n == "use_sim_time"));

    let values = within(
        "get_parameters",
        get.async_call_service(GetParametersRequest {
            names: vec![
                "transient_rate".into(),
                "world_frame".into(),
                "reel_speed".into(),
            ],
        }),
    )
    .await
    .expect("get_parameters call")
    .values;
    let values: Vec<ParameterValue> = values.into_iter().map(ParameterValue::from).collect();
    assert_eq!(values[0], ParameterValue::Double(20.0));
    assert_eq!(values[1], ParameterValue::String("world".into()));
    assert_eq!(values[2], ParameterValue::Double(0.1524));

    let set_one = |name: &str, v: ParameterValue| SetParametersRequest {
        parameter: vec![raw::Parameter {
            name: name.into(),
            value: v.into(),
        }],
    };
    let answer = |req| {
        let set = &set;
        async move {
            let r = tokio::time::timeout(T, set.async_call_service(req))
                .await
                .expect("set_parameters answer")
                .expect("set_parameters call");
            r.results[0].clone()
        }
    };
    let bad = answer(set_one("reel_speed", ParameterValue::Double(-1.0))).await;
    assert!(
        !bad.successful && bad.reason.contains("reel_speed"),
        "{bad:?}"
    );
    let bad = answer(set_one("initial.hoist_length", ParameterValue::Double(8.0))).await;
    assert!(
        !bad.successful && bad.reason.contains("read-only"),
        "{bad:?}"
    );
    let bad = answer(set_one(
        "rig_file",
        ParameterValue::String("/no/such/rig.yaml".into()),
    ))
    .await;
    assert!(
        !bad.successful && bad.reason.contains("/no/such/rig.yaml"),
        "{bad:?}"
    );
    let bad = answer(set_one("preset", ParameterValue::String("nope".into()))).await;
    assert!(!bad.successful && bad.reason.contains("nope"), "{bad:?}");
    let ok = answer(set_one("preset", ParameterValue::String("paper".into()))).await;
    assert!(ok.successful, "{ok:?}");
    let ok = answer(set_one("settle.max_time", ParameterValue::Double(1.0))).await;
    assert!(ok.successful, "{ok:?}");
    let ok = answer(set_one("transient_rate", ParameterValue::Double(5.0))).await;
    assert!(ok.successful, "{ok:?}");

    let values = within(
        "get_parameters",
        get.async_call_service(GetParametersRequest {
            names: vec![
                "transient_rate".into(),
                "preset".into(),
                "settle.max_time".into(),
            ],
        }),
    )
    .await
    .expect("get_parameters call")
    .values;
    let values: Vec<ParameterValue> = values.into_iter().map(ParameterValue::from).collect();
    assert_eq!(values[0], ParameterValue::Double(5.0));
    assert_eq!(values[1], ParameterValue::String("paper".into()));
    assert_eq!(values[2], ParameterValue::Double(1.0));

    // Preset and tolerances take effect on the next command: 1 s of simulated time is too
    // short to come to rest, and the node says so instead of publishing a converged state.
    let s0 = initial_state(&mut peer, "/dragline").await;
    assert!(
        s0.report.message.contains("preset project"),
        "{}",
        s0.report.message
    );
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let carry = peer.latched::<Float64>("/dragline/carry_angle");
    let diagnostics = peer.latched::<DiagnosticArray>("/diagnostics");
    let c0 = wait_for(&carry, T, |_| true)
        .await
        .expect("latched carry angle");
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let d = ft(14.6);
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    let s1 = wait_for(&state, T, |s| near(s.command.drag_length, d))
        .await
        .unwrap_or_else(|| panic!("no state for the drag command:\n{}", node.stderr_text()));
    assert!(!s1.report.converged, "{}", s1.report.message);
    assert!(
        s1.report.message.contains("NOT CONVERGED") && s1.report.message.contains("preset paper"),
        "{}",
        s1.report.message
    );
    let d1 = wait_for(&diagnostics, T, |d| {
        d.status
            .iter()
            .any(|s| s.message == "not converged" && s.level == 2)
    })
    .await;
    assert!(d1.is_some(), "no 'not converged' diagnostics entry");
    assert!(
        drain(&carry).iter().all(|c| c.data == c0.data),
        "a non-converged settle must not reach the latched carry angle"
    );

    // Back to the project preset and a normal time limit: converged again.
    for (n, v) in [
        ("preset", ParameterValue::String(String::new())),
        ("settle.max_time", ParameterValue::Double(60.0)),
    ] {
        let ok = answer(set_one(n, v)).await;
        assert!(ok.successful, "{ok:?}");
    }
    let d2 = ft(14.1);
    publish(&drag, Float64 { data: d2 }).await;
    let s2 = wait_for(&state, T, |s| near(s.command.drag_length, d2))
        .await
        .unwrap_or_else(|| {
            panic!(
                "no state for the second drag command:\n{}",
                node.stderr_text()
            )
        });
    assert!(s2.report.converged, "{}", s2.report.message);
    assert!(
        s2.report.message.contains("preset project"),
        "{}",
        s2.report.message
    );

    // A new rig file: the next command cold-starts on it.
    let rosout = peer.rosout();
    let rig = format!("{}/config/reference-rig.yaml", env!("CARGO_MANIFEST_DIR"));
    let ok = answer(set_one("rig_file", ParameterValue::String(rig.clone()))).await;
    assert!(ok.successful, "{ok:?}");
    let d3 = ft(14.6);
    publish(&drag, Float64 { data: d3 }).await;
    let s3 = wait_for(&state, T, |s| near(s.command.drag_length, d3))
        .await
        .unwrap_or_else(|| panic!("no state on the new rig:\n{}", node.stderr_text()));
    assert!(s3.report.converged, "{}", s3.report.message);
    let changed = wait_for(&rosout, T, |l: &dragline::node::msgs::Log| {
        l.msg.contains("rig changed") && l.msg.contains(&rig)
    })
    .await;
    assert!(changed.is_some(), "no 'rig changed' log line");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn ros_arguments_rename_remap_and_configure_the_node() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    let domain = 44;
    let mut params = tempfile::Builder::new()
        .suffix(".yaml")
        .tempfile()
        .expect("temp file");
    writeln!(
        params,
        "/**:\n  ros__parameters:\n    frame_prefix: rig2/\n    world_frame: ignored\n/rig2/eq2:\n  ros__parameters:\n    world_frame: site"
    )
    .expect("write params");
    let path = params.path().to_string_lossy().into_owned();
    let node = NodeProcess::start(
        domain,
        &[
            "--ros-args",
            "-r",
            "__ns:=/rig2",
            "-r",
            "__node:=eq2",
            "-r",
            "drag_length_cmd:=drag_in",
            "--params-file",
            &path,
            "--",
        ],
    );
    let mut peer = Peer::new(domain, "renamed_watcher");
    let state = peer.latched::<EquilibriumState>("/rig2/state");
    let s0 = wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no /rig2/state:\n{}", node.stderr_text()));
    assert_eq!(s0.header.frame_id, "site");
    let tf = peer.latched::<TFMessage>("/tf");
    let t0 = wait_for(&tf, T, |t| !t.transforms.is_empty())
        .await
        .expect("/tf");
    assert!(t0.transforms.iter().all(|t| t.header.frame_id == "site"));
    assert!(t0
        .transforms
        .iter()
        .any(|t| t.child_frame_id == "rig2/bucket"));
    let drag = peer.publisher::<Float64>("/rig2/drag_in");
    let d = ft(14.6);
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    let s1 = wait_for(&state, T, |s| near(s.command.drag_length, d)).await;
    assert!(
        s1.is_some_and(|s| s.report.converged),
        "remapped drag topic"
    );
    assert!(
        node.stdout_text().contains("/rig2/eq2 up on DDS domain 44"),
        "{}",
        node.stdout_text()
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn discovery_range_comes_from_the_environment() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    // LOCALHOST: a peer on this host still finds the node.
    let bin = env!("CARGO_BIN_EXE_dragline");
    let node = NodeProcess::start_program(
        bin,
        51,
        &[],
        &[("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")],
    );
    let mut peer = Peer::new(51, "local_watcher");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let s = wait_for(&state, T, |s| s.report.converged).await;
    assert!(s.is_some(), "LOCALHOST: no state:\n{}", node.stderr_text());
    drop(node);
    // OFF: nobody finds it, even on the same host and domain.
    let node =
        NodeProcess::start_program(bin, 52, &[], &[("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF")]);
    assert!(
        node.wait_stderr("at rest", T),
        "OFF: the node still settles:\n{}",
        node.stderr_text()
    );
    let mut peer = Peer::new(52, "off_watcher");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let s = wait_for(&state, Duration::from_secs(4), |_| true).await;
    assert!(s.is_none(), "OFF: the node was discovered");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn extreme_parameter_values_never_wedge_the_node() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    let domain = 84;
    let node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=static"]);
    let mut peer = Peer::new(domain, "param_sweeper");
    let base = "/dragline/dragline_equilibrium";
    let set = set_parameters_client(&mut peer, base);
    service_ready(&set, &peer, T).await;
    initial_state(&mut peer, "/dragline").await;
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    let set_one = |name: &str, v: ParameterValue| {
        let req = SetParametersRequest {
            parameter: vec![raw::Parameter {
                name: name.into(),
                value: v.into(),
            }],
        };
        let set = &set;
        async move {
            within("set_parameters", set.async_call_service(req))
                .await
                .expect("set_parameters call")
                .results[0]
                .clone()
        }
    };
    // Two drag lengths to alternate between, each answered converged at its own length.
    let lengths = [ft(14.6), ft(14.1)];
    let (mut tried, mut refused, mut answered) = (0, 0, 0);
    let doubles = PARAMETERS
        .iter()
        .filter(|p| !p.read_only && p.kind == dragline::node::params::ParamKind::Double);
    let extremes = [
        5e-324,
        1e308,
        -1.0,
        0.0,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for (i, p) in doubles.enumerate() {
        for v in extremes {
            tried += 1;
            let r = set_one(p.name, ParameterValue::Double(v)).await;
            // 0 is allowed for the rates (off), the rest hold (a one-step check) and the
            // tight-line warning margin (off: only the load factor warns).
            let rate_off = v == 0.0
                && [
                    "transient_rate",
                    "tf_rate",
                    "settle.rest_hold",
                    "tight_line_warn_margin",
                ]
                .contains(&p.name);
            assert_eq!(r.successful, rate_off, "{} = {v}: {r:?}", p.name);
            if !r.successful {
                refused += 1;
                assert!(r.reason.contains(p.name) && r.reason.len() < 400, "{r:?}");
            }
        }
        // Rates back on for the next parameter's command.
        for rate in ["transient_rate", "tf_rate"] {
            assert!(set_one(rate, ParameterValue::Double(10.0)).await.successful);
        }
        let d = lengths[i % 2];
        publish(&drag, Float64 { data: d }).await;
        let s = wait_for(&state, T, |s| near(s.command.drag_length, d))
            .await
            .unwrap_or_else(|| panic!("after {}: no answer:\n{}", p.name, node.stderr_text()));
        assert!(s.report.converged, "after {}: {}", p.name, s.report.message);
        answered += 1;
    }
    tried += 1;
    let r = set_one("frame_prefix", ParameterValue::String("x".repeat(100_000))).await;
    assert!(
        !r.successful && r.reason.contains("at most 256"),
        "{}",
        r.reason
    );
    refused += 1;
    eprintln!(
        "parameter sweep: {tried} values tried, {refused} refused, {answered} commands answered"
    );
    assert!(answered >= 9, "{answered} double parameters swept");
    assert!(
        !node.stderr_text().contains("panicked"),
        "{}",
        node.stderr_text()
    );
}

/// A parameter change reaches a settle in progress at once: the settle restarts with it.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_parameter_change_restarts_the_settle_in_progress() {
    if !preflight("node_ros2_client", false) {
        return;
    }
    let _serial = serial();
    let domain = 88;
    // The paper's engine: its settle lasts long enough to be interrupted.
    let node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=dynamic"]);
    let mut peer = Peer::new(domain, "param_interrupter");
    let set = set_parameters_client(&mut peer, "/dragline/dragline_equilibrium");
    service_ready(&set, &peer, T).await;
    initial_state(&mut peer, "/dragline").await;
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let transient = peer
        .subscription::<EquilibriumState>("/dragline/dragline_equilibrium/transient", STREAM_QOS);
    let drag = peer.publisher::<Float64>("/dragline/drag_length_cmd");
    // A 0.5 ft drag step: the paper's dynamic settle takes seconds of wall time.
    let d = ft(14.6);
    peer.publish_matched(&drag, Float64 { data: d }, T).await;
    wait_for(&transient, T, |s| near(s.command.drag_length, d))
        .await
        .expect("the settle is under way");
    // Mid-settle, 0.5 s of simulated time: the restarted settle cannot rest in it.
    let req = SetParametersRequest {
        parameter: vec![raw::Parameter {
            name: "settle.max_time".into(),
            value: ParameterValue::Double(0.5).into(),
        }],
    };
    let r = within("set_parameters", set.async_call_service(req))
        .await
        .expect("set_parameters call");
    assert!(r.results[0].successful, "{:?}", r.results[0]);
    let s = wait_for(&state, T, |s| near(s.command.drag_length, d))
        .await
        .unwrap_or_else(|| panic!("no answer:\n{}", node.stderr_text()));
    assert!(!s.report.converged, "{}", s.report.message);
    assert!(
        s.report.message.contains("settle.max_time"),
        "{}",
        s.report.message
    );
}
