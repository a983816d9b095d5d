//! Command-to-converged-state latency of the real node over DDS, for a 0.5 ft drag step (the
//! paper's step: 15.1 ft ↔ 14.6 ft, hoist 26.25 ft), with recording on and off, and how much
//! of it is not the engine.
//!
//! A plain harness. Two nodes run as their own processes (`target/release/dragline`) on two
//! DDS domains: one recording (the default, to a temporary `bag_directory`), one with
//! `-p record:=false`. A ros2-client peer in this process publishes `std_msgs/Float64` on each
//! one's `/dragline/drag_length_cmd` and awaits the `state` answering it (`report.converged`),
//! alternating between the two nodes (and swapping which goes first every round, as the
//! machine's load drifts); only one settles at a time. Per run:
//! - `latency`: publish → converged `state` received;
//! - `node engine`: the node's own settle wall time (`state.report.wall_time`);
//! - `beyond engine`: latency − node engine (DDS both ways, inbox pickup, building, tapping,
//!   recording and publishing the answer).
//!
//! Printed: medians and p99 of each, per variant, and the ratios on / off of the medians.
//!
//! `.ci/netns-run cargo bench --bench node_latency` (`-- quick` for 4 runs of each instead of
//! 12; `NODE_LATENCY_RUNS=N` to choose; `NODE_LATENCY_ENGINE=static` for the static fast path,
//! `-p engine:=static`, on both nodes). Refuses to open DDS outside a loopback-only namespace.

use std::time::{Duration, Instant};

use dragline::node::context::RosEnvironment;
use dragline::node::interface::{Qos, COMMAND_QOS, LATCHED_QOS};
use dragline::node::msgs::{EquilibriumState, Float64, RosType};
use dragline::node::names::to_ros2_client_name;
use futures::StreamExt;
use ros2_client::{Node, NodeName, NodeOptions, Publisher};

/// The recording node's domain; the other one is on the next.
const DOMAIN: u16 = 49;

fn ft(x: f64) -> f64 {
    x * 0.3048
}

/// The DDS topic `name` (ROS name) of type `M` with `qos`.
fn topic<M: RosType>(node: &Node, name: &str, qos: Qos) -> rustdds::Topic {
    node.create_topic(
        &to_ros2_client_name(name).expect("name"),
        M::message_type_name(),
        &qos.ros2_client(),
    )
    .expect("topic")
}

fn percentile(v: &[f64], p: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    if s.is_empty() {
        return f64::NAN;
    }
    // Nearest rank: with few runs p99 is the largest value.
    let rank = ((p / 100.0) * s.len() as f64).ceil().max(1.0) as usize;
    s[rank.min(s.len()) - 1]
}

fn row(name: &str, v: &[f64]) {
    println!(
        "{name:<28} median {:>9.2} ms   p99 {:>9.2} ms   min {:>9.2} ms   max {:>9.2} ms",
        percentile(v, 50.0) * 1e3,
        percentile(v, 99.0) * 1e3,
        v.iter().copied().fold(f64::INFINITY, f64::min) * 1e3,
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max) * 1e3,
    );
}

fn in_loopback_namespace() -> bool {
    let ifaces: Vec<String> = std::fs::read_to_string("/proc/net/dev")
        .unwrap_or_default()
        .lines()
        .skip(2)
        .filter_map(|l| l.split(':').next())
        .map(|s| s.trim().to_owned())
        .collect();
    ifaces == ["lo"]
}

struct Child(std::process::Child);

impl Drop for Child {
    fn drop(&mut self) {
        let _ = std::process::Command::new("kill")
            .arg("-INT")
            .arg(self.0.id().to_string())
            .status();
        std::thread::sleep(Duration::from_millis(200));
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// One node under test and this process's endpoints on its domain.
struct Target {
    label: &'static str,
    _child: Child,
    _ctx: ros2_client::Context,
    node: ros2_client::Node,
    drag: Publisher<Float64>,
    state: ros2_client::Subscription<EquilibriumState>,
    next_drag: f64,
    latency: Vec<f64>,
    engine: Vec<f64>,
}

impl Target {
    async fn start(label: &'static str, domain: u16, params: &[&str]) -> Target {
        let child = Child(
            std::process::Command::new(env!("CARGO_BIN_EXE_dragline"))
                .arg("node")
                .arg("--ros-args")
                .args(params.iter().flat_map(|p| ["-p", p]))
                .env("ROS_DOMAIN_ID", domain.to_string())
                .env("RUST_LOG", "error")
                .stdin(std::process::Stdio::null())
                .spawn()
                .expect("start target/release/dragline"),
        );
        let d = domain.to_string();
        let ctx = RosEnvironment::from_vars(|k| (k == "ROS_DOMAIN_ID").then(|| d.clone()))
            .expect("environment")
            .create_context()
            .expect("DDS context");
        let mut node = ctx
            .new_node(
                NodeName::new("/bench", "latency").expect("name"),
                NodeOptions::new().enable_rosout(false),
            )
            .expect("node");
        let spinner = node.spinner().expect("spinner");
        tokio::spawn(spinner.spin());
        let state_topic = topic::<EquilibriumState>(&node, "/dragline/state", LATCHED_QOS);
        let state = node
            .create_subscription::<EquilibriumState>(&state_topic, Some(LATCHED_QOS.ros2_client()))
            .expect("subscription");
        let cmd_topic = topic::<Float64>(&node, "/dragline/drag_length_cmd", COMMAND_QOS);
        let drag = node
            .create_publisher::<Float64>(&cmd_topic, Some(COMMAND_QOS.ros2_client()))
            .expect("publisher");
        Target {
            label,
            _child: child,
            _ctx: ctx,
            node,
            drag,
            state,
            next_drag: ft(14.6),
            latency: Vec::new(),
            engine: Vec::new(),
        }
    }

    /// Waits for the startup settle (cold start) and the command reader.
    async fn ready(&mut self) {
        let mut states = Box::pin(self.state.async_stream());
        loop {
            let next = tokio::time::timeout(Duration::from_secs(120), states.next())
                .await
                .expect("no startup state within 120 s");
            if let Some(Ok((s, _))) = next {
                if s.report.converged {
                    break;
                }
            }
        }
        while self.drag.get_subscription_count(&self.node) == 0 {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }

    /// One 0.5 ft step, timed.
    async fn step(&mut self, i: usize) {
        let target = self.next_drag;
        self.next_drag = if target == ft(14.6) {
            ft(15.1)
        } else {
            ft(14.6)
        };
        let mut states = Box::pin(self.state.async_stream());
        let t0 = Instant::now();
        self.drag
            .async_publish(Float64 { data: target })
            .await
            .expect("publish");
        let s = loop {
            let next = tokio::time::timeout(Duration::from_secs(60), states.next())
                .await
                .expect("no answer within 60 s");
            if let Some(Ok((s, _))) = next {
                if (s.command.drag_length - target).abs() < 1e-12 {
                    break s;
                }
            }
        };
        let dt = t0.elapsed().as_secs_f64();
        assert!(s.report.converged, "run {i}: {}", s.report.message);
        println!(
            "run {i:>2} {:<13} drag -> {target:.5} m   latency {:>8.2} ms   node engine {:>8.2} ms   beyond {:>6.2} ms",
            self.label,
            dt * 1e3,
            s.report.wall_time * 1e3,
            (dt - s.report.wall_time) * 1e3,
        );
        self.latency.push(dt);
        self.engine.push(s.report.wall_time);
        // Let the node's follow-up publications (diagnostics, rosout) go out.
        tokio::time::sleep(Duration::from_millis(200)).await;
    }

    fn beyond(&self) -> Vec<f64> {
        self.latency
            .iter()
            .zip(&self.engine)
            .map(|(x, y)| x - y)
            .collect()
    }
}

/// Both nodes run the settle method `engine` (the `engine` parameter: `dynamic` or `static`).
async fn on_and_off(runs: usize, bag_dir: &str, engine: &str) -> (Target, Target) {
    let bag_param = format!("bag_directory:={bag_dir}");
    let engine_param = format!("engine:={engine}");
    let mut on = Target::start("recording on", DOMAIN, &[&bag_param, &engine_param]).await;
    let mut off = Target::start(
        "recording off",
        DOMAIN + 1,
        &["record:=false", &engine_param],
    )
    .await;
    on.ready().await;
    off.ready().await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    for i in 0..runs {
        if i % 2 == 0 {
            on.step(i).await;
            off.step(i).await;
        } else {
            off.step(i).await;
            on.step(i).await;
        }
    }
    (on, off)
}

fn main() {
    if !in_loopback_namespace() {
        let msg =
            "node_latency: not inside a loopback-only network namespace; refusing to open DDS. \
                   Run: .ci/netns-run cargo bench --bench node_latency";
        if std::env::var_os("CI").is_some_and(|v| !v.is_empty()) {
            eprintln!("{msg}");
            std::process::exit(1);
        }
        eprintln!("SKIPPED {msg}");
        return;
    }
    let quick = std::env::args().any(|a| a == "quick");
    let runs = std::env::var("NODE_LATENCY_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(if quick { 4 } else { 12 });
    // NODE_LATENCY_ENGINE=static measures the static fast path instead of the dynamic settle.
    let engine = std::env::var("NODE_LATENCY_ENGINE").unwrap_or_else(|_| "dynamic".into());
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    println!(
        "node_latency: {runs} runs each of a 0.5 ft drag step (15.1 <-> 14.6 ft, hoist 26.25 ft) \
         over DDS on loopback, recording on and off, alternating, engine {engine}"
    );
    let bags = tempfile::Builder::new()
        .prefix("node_latency_bags")
        .tempdir()
        .expect("temporary bag directory");
    let (on, off) = rt.block_on(on_and_off(
        runs,
        &bags.path().display().to_string(),
        &engine,
    ));
    println!();
    for t in [&on, &off] {
        println!("{}:", t.label);
        row("  command -> converged state", &t.latency);
        row("  node engine (report)", &t.engine);
        row("  beyond node engine", &t.beyond());
    }
    let median = |v: &[f64]| percentile(v, 50.0);
    println!();
    println!(
        "on / off, median latency: {:.4}   median beyond engine: {:.2} ms on, {:.2} ms off ({:+.2} ms)",
        median(&on.latency) / median(&off.latency),
        median(&on.beyond()) * 1e3,
        median(&off.beyond()) * 1e3,
        (median(&on.beyond()) - median(&off.beyond())) * 1e3,
    );
    let paired: Vec<f64> = on
        .latency
        .iter()
        .zip(&off.latency)
        .map(|(a, b)| a / b)
        .collect();
    println!(
        "on / off, median of the per-round ratios: {:.4} (min {:.4}, max {:.4}); the engine's own \
         settle time varies this much from run to run on a loaded machine: {:.4}",
        median(&paired),
        paired.iter().copied().fold(f64::INFINITY, f64::min),
        paired.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        median(&on.engine) / median(&off.engine),
    );
    println!(
        "recording's share beyond the engine, of the median latency: {:.3} %",
        (median(&on.beyond()) - median(&off.beyond())) / median(&off.latency) * 100.0
    );
    let bag_bytes: u64 = std::fs::read_dir(bags.path())
        .map(|r| {
            r.filter_map(Result::ok)
                .filter_map(|e| e.metadata().ok())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0);
    drop(on);
    drop(off);
    rt.shutdown_timeout(Duration::from_millis(500));
    println!("bag written by the recording node: {bag_bytes} bytes");
}
