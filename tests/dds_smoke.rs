//! DDS interoperability between ros2-client (this crate's message types and names) and an
//! independent implementation, Eclipse Cyclone DDS through its Python binding
//! (tests/python/cyclone_peer.py), exactly as ROS 2 tools see it on the wire:
//!
//! - ros2-client publishes `std_msgs/msg/Float64` on `/dragline/drag_length_cmd` (reliable,
//!   volatile, keep-last 10) and Cyclone reads `rt/dragline/drag_length_cmd`,
//!   `std_msgs::msg::dds_::Float64_`;
//! - Cyclone publishes, ros2-client subscribes;
//! - a transient-local keep-last-1 publication reaches a Cyclone reader created afterwards, and
//!   only its latest sample does;
//! - a Cyclone client built like rmw_cyclonedds_cpp (request header {u64 client id, i64 seq}
//!   in the payload) calls a ros2-client server created with `ServiceMapping::Cyclone` on
//!   `rq/dragline/dragline_equilibrium/settleRequest` / `rr/…/settleReply`.
//!
//! SAFETY: these tests open DDS, so they refuse to run unless the process is in a network
//! namespace whose only interface is loopback (`.ci/netns-run cargo test --release`). Outside one
//! they skip with a message, or fail when `CI` is set; so do they when `cyclonedds` is missing.
//! Each test uses its own domain id so they can run in parallel.
#![cfg(feature = "node")]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use dragline::node::context::RosEnvironment;
use dragline::node::msgs::{
    settle_service_type_name, BodyPose, Command as DragCommand, EquilibriumState, Float64, RosType,
    SegmentTension, SettleReport, SettleRequest, SettleResponse,
};
use dragline::node::names::{dds_service_topic_names, dds_topic_name, to_ros2_client_name};
use ros2_client::{
    qos::{Durability, History, WhenFull},
    Context, Node, NodeName, NodeOptions, QosProfile, ServiceMapping,
};
use serde_json::Value;

fn in_ci() -> bool {
    std::env::var_os("CI").is_some_and(|v| !v.is_empty())
}

/// Interfaces of this process's network namespace (/proc/net/dev is per namespace).
fn interfaces() -> Vec<String> {
    std::fs::read_to_string("/proc/net/dev")
        .unwrap_or_default()
        .lines()
        .skip(2)
        .filter_map(|l| l.split(':').next())
        .map(|s| s.trim().to_owned())
        .collect()
}

/// `true` when it is safe and possible to run; `false` to skip (outside CI). Panics under CI.
fn preflight(test: &str) -> bool {
    let ifaces = interfaces();
    if ifaces != ["lo"] {
        let msg = format!(
            "{test}: not inside a loopback-only network namespace (interfaces: {ifaces:?}); \
             refusing to open DDS. Run: .ci/netns-run cargo test --release"
        );
        if in_ci() {
            panic!("{msg}");
        }
        eprintln!("SKIPPED {msg}");
        return false;
    }
    let ok = Command::new("python3")
        .args(["-c", "import cyclonedds.domain, cyclonedds.idl"])
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        let msg = format!(
            "{test}: the Cyclone DDS Python binding is not importable by python3 (pip install cyclonedds)"
        );
        if in_ci() {
            panic!("{msg}");
        }
        eprintln!("SKIPPED {msg}");
        return false;
    }
    true
}

/// A running cyclone_peer.py, its stdout lines arriving on a channel. Killed on drop.
struct Peer {
    child: Child,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl Peer {
    fn start(domain: u16, args: &[&str]) -> Peer {
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/cyclone_peer.py");
        let mut child = Command::new("python3")
            .arg(script)
            .args(args)
            .env("ROS_DOMAIN_ID", domain.to_string())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start python3 cyclone_peer.py");
        let stdout = child.stdout.take().expect("piped stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let mut p = Peer {
            child,
            lines: rx,
            seen: Vec::new(),
        };
        p.expect(|l| l == "\"READY\"", Duration::from_secs(20), "READY");
        p
    }

    /// Waits for a line matching `pred`; returns it parsed as JSON.
    fn wait_for(&mut self, pred: impl Fn(&Value) -> bool, timeout: Duration) -> Option<Value> {
        let end = Instant::now() + timeout;
        loop {
            let left = end.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) => {
                    self.seen.push(line.clone());
                    if let Ok(v) = serde_json::from_str::<Value>(&line) {
                        if pred(&v) {
                            return Some(v);
                        }
                    }
                }
                Err(RecvTimeoutError::Timeout) | Err(RecvTimeoutError::Disconnected) => {
                    return None
                }
            }
        }
    }

    fn expect(&mut self, pred: impl Fn(&str) -> bool, timeout: Duration, what: &str) {
        let end = Instant::now() + timeout;
        while let Ok(line) = self
            .lines
            .recv_timeout(end.saturating_duration_since(Instant::now()))
        {
            self.seen.push(line.clone());
            if pred(&line) {
                return;
            }
        }
        panic!(
            "cyclone peer never printed {what}; it printed {:?}",
            self.seen
        );
    }

    /// Waits for the peer to exit; its status code.
    fn finish(&mut self, timeout: Duration) -> Option<i32> {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if let Ok(Some(s)) = self.child.try_wait() {
                // Drain what is left.
                while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
                    self.seen.push(l);
                }
                return s.code();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }

    fn values(&self, key: &str) -> Vec<f64> {
        self.seen
            .iter()
            .filter_map(|l| serde_json::from_str::<Value>(l).ok())
            .filter_map(|v| v.get(key).and_then(Value::as_f64))
            .collect()
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn context(domain: u16) -> Context {
    context_with(domain, "")
}

/// A context as `ROS_DOMAIN_ID=domain ROS_AUTOMATIC_DISCOVERY_RANGE=range` would give.
fn context_with(domain: u16, range: &str) -> Context {
    let d = domain.to_string();
    let range = range.to_owned();
    let env = RosEnvironment::from_vars(|k| match k {
        "ROS_DOMAIN_ID" => Some(d.clone()),
        "ROS_AUTOMATIC_DISCOVERY_RANGE" => Some(range.clone()),
        _ => None,
    })
    .expect("environment");
    env.create_context().expect("DDS context")
}

/// A node in `/dragline` with its spinner running on the tokio runtime.
fn node(ctx: &Context, name: &str) -> Node {
    let mut node = ctx
        .new_node(
            NodeName::new("/dragline", name).expect("node name"),
            NodeOptions::new().enable_rosout(false),
        )
        .expect("node");
    let spinner = node.spinner().expect("spinner");
    tokio::spawn(async move {
        if let Err(e) = spinner.spin().await {
            eprintln!("spinner stopped: {e:?}");
        }
    });
    node
}

/// What `ros2 topic pub` offers and what the node's command subscriptions use.
fn command_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(Duration::from_millis(100)))
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

/// The node's latched outputs.
fn latched_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Wait(Duration::from_millis(100)))
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

const DRAG_CMD: &str = "/dragline/drag_length_cmd";

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn ros2_client_publishes_cyclone_subscribes() {
    if !preflight("ros2_client_publishes_cyclone_subscribes") {
        return;
    }
    let domain = 21;
    let mut peer = Peer::start(domain, &["sub", &dds_topic_name(DRAG_CMD), "3", "15"]);
    // LOCALHOST (RustDDS limited to 127.0.0.1) must still reach a peer on this host.
    let ctx = context_with(domain, "LOCALHOST");
    let mut node = node(&ctx, "smoke_pub");
    let topic = node
        .create_topic(
            &to_ros2_client_name(DRAG_CMD).expect("name"),
            Float64::message_type_name(),
            &command_qos(),
        )
        .expect("topic");
    let publisher = node
        .create_publisher::<Float64>(&topic, None)
        .expect("publisher");
    // Volatile: samples before discovery are lost, so keep publishing until 3 arrived.
    let mut published = Vec::new();
    let end = Instant::now() + Duration::from_secs(15);
    while Instant::now() < end && peer.child.try_wait().ok().flatten().is_none() {
        let v = 4.3 + published.len() as f64 * 0.1;
        if publisher.publish(Float64 { data: v }).is_ok() {
            published.push(v);
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    assert_eq!(
        peer.finish(Duration::from_secs(5)),
        Some(0),
        "peer output: {:?}",
        peer.seen
    );
    let got = peer.values("data");
    assert_eq!(got.len(), 3, "peer output: {:?}", peer.seen);
    assert!(
        got.iter().all(|v| published.contains(v)),
        "{got:?} not among {published:?}"
    );
    assert!(
        got.windows(2).all(|w| w[0] < w[1]),
        "reliable samples out of order: {got:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cyclone_publishes_ros2_client_subscribes() {
    if !preflight("cyclone_publishes_ros2_client_subscribes") {
        return;
    }
    let domain = 22;
    let ctx = context(domain);
    let mut node = node(&ctx, "smoke_sub");
    let topic = node
        .create_topic(
            &to_ros2_client_name(DRAG_CMD).expect("name"),
            Float64::message_type_name(),
            &command_qos(),
        )
        .expect("topic");
    let sub = node
        .create_subscription::<Float64>(&topic, None)
        .expect("subscription");
    let mut peer = Peer::start(
        domain,
        &["pub", &dds_topic_name(DRAG_CMD), "15", "4.3,4.4,4.5"],
    );
    let mut got = Vec::new();
    let end = Instant::now() + Duration::from_secs(15);
    while got.len() < 3 && Instant::now() < end {
        match sub.take() {
            Ok(Some((msg, _info))) => got.push(msg.data),
            Ok(None) => tokio::time::sleep(Duration::from_millis(10)).await,
            Err(e) => panic!("take failed: {e:?}"),
        }
    }
    let _ = peer.wait_for(|_| false, Duration::from_millis(100));
    assert_eq!(got, vec![4.3, 4.4, 4.5], "peer output: {:?}", peer.seen);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn latched_sample_reaches_late_cyclone_reader() {
    if !preflight("latched_sample_reaches_late_cyclone_reader") {
        return;
    }
    let domain = 23;
    let ctx = context(domain);
    let mut node = node(&ctx, "smoke_latched");
    let name = "/dragline/carry_angle";
    let topic = node
        .create_topic(
            &to_ros2_client_name(name).expect("name"),
            Float64::message_type_name(),
            &latched_qos(),
        )
        .expect("topic");
    let publisher = node
        .create_publisher::<Float64>(&topic, None)
        .expect("publisher");
    for v in [-1.0, -0.75, -0.5] {
        publisher
            .publish(Float64 { data: v })
            .expect("publish with no reader never blocks");
    }
    // The reader joins after the last write.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let mut peer = Peer::start(domain, &["late_sub", &dds_topic_name(name), "15"]);
    let done = tokio::task::spawn_blocking(move || {
        let code = peer.finish(Duration::from_secs(20));
        (code, peer.values("data"), peer.seen.clone())
    });
    let (code, got, seen) = done.await.expect("join");
    assert_eq!(code, Some(0), "late joiner got nothing: {seen:?}");
    assert_eq!(
        got,
        vec![-0.5],
        "keep-last 1 must deliver only the latest sample: {seen:?}"
    );
}

fn sample_state(req: &SettleRequest) -> EquilibriumState {
    EquilibriumState {
        command: DragCommand {
            hoist_length: req.hoist_length,
            drag_length: req.drag_length,
            boom_azimuth: req.boom_azimuth,
            ..Default::default()
        },
        carry_angle: -0.3,
        bodies: ["bucket", "spreader_bar", "hoist_cluster", "drag_cluster"]
            .iter()
            .map(|n| BodyPose {
                name: (*n).into(),
                ..Default::default()
            })
            .collect(),
        segments: ["hoist_rope", "drag_rope", "dump_rope"]
            .iter()
            .map(|n| SegmentTension {
                name: (*n).into(),
                tension_max: 10.0,
                ..Default::default()
            })
            .collect(),
        report: SettleReport {
            converged: true,
            steps: 1234,
            message: "smoke".into(),
            ..Default::default()
        },
        ..Default::default()
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn cyclone_client_calls_ros2_client_service() {
    if !preflight("cyclone_client_calls_ros2_client_service") {
        return;
    }
    let domain = 24;
    let ctx = context(domain);
    let mut node = node(&ctx, "dragline_equilibrium");
    let service = "/dragline/dragline_equilibrium/settle";
    let (rq, rr) = dds_service_topic_names(service);
    assert_eq!(rq, "rq/dragline/dragline_equilibrium/settleRequest");
    assert_eq!(rr, "rr/dragline/dragline_equilibrium/settleReply");
    let server = node
        .create_server::<SettleRequest, SettleResponse>(
            ServiceMapping::Cyclone,
            &to_ros2_client_name(service).expect("name"),
            &settle_service_type_name(),
            command_qos(),
            command_qos(),
        )
        .expect("server");
    let serve = tokio::spawn(async move {
        let mut served = 0;
        while served < 1 {
            match server.async_receive_request().await {
                Ok((id, req)) => {
                    let resp = SettleResponse {
                        success: true,
                        message: "smoke".into(),
                        state: sample_state(&req),
                    };
                    server
                        .async_send_response(id, resp)
                        .await
                        .expect("send response");
                    served += 1;
                }
                Err(e) => panic!("receive request: {e:?}"),
            }
        }
        server
    });
    let mut peer = Peer::start(domain, &["settle", service, "15", "8.0", "4.3", "0.1"]);
    let reply = tokio::task::spawn_blocking(move || {
        let r = peer.wait_for(
            |v| v.get("reply").is_some_and(|r| r["mine"] == true),
            Duration::from_secs(20),
        );
        (r, peer.seen.clone())
    })
    .await
    .expect("join");
    let (reply, seen) = reply;
    let reply = reply.unwrap_or_else(|| panic!("no reply for our request; peer printed {seen:?}"));
    let r = &reply["reply"];
    assert_eq!(r["success"], true);
    assert_eq!(r["message"], "smoke");
    assert_eq!(r["hoist_length"], 8.0);
    assert_eq!(r["drag_length"], 4.3);
    assert_eq!(r["boom_azimuth"], 0.1);
    assert_eq!(r["carry_angle"], -0.3);
    assert_eq!(r["converged"], true);
    assert_eq!(r["bodies"].as_array().map(Vec::len), Some(4));
    let _server = tokio::time::timeout(Duration::from_secs(5), serve)
        .await
        .expect("served")
        .expect("join");
}
