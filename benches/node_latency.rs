//! Command-to-converged-state latency of the real node over DDS, for a 0.5 ft drag step (the
//! paper's step: 15.1 ft ↔ 14.6 ft, hoist 26.25 ft), and how much of it is not the engine.
//!
//! A plain harness. The node runs as its own process (`target/release/dragline`); a ros2-client
//! peer in this process publishes `std_msgs/Float64` on `/dragline/drag_length_cmd` and awaits
//! the `state` answering it (`report.converged`). Per run:
//! - `latency`: publish → converged `state` received;
//! - `node engine`: the node's own settle wall time (`state.report.wall_time`);
//! - `beyond engine`: latency − node engine (DDS both ways, inbox pickup, building and
//!   publishing the answer).
//!
//! After each run the same settle is repeated in this process on a `Simulator` (same rig,
//! preset and command sequence, the node idle meanwhile): the engine's own time without DDS,
//! paired in time with the node's run (the machine's load drifts).
//!
//! `.ci/netns-run cargo bench --bench node_latency` (`-- quick` for 4 runs instead of 12;
//! `NODE_LATENCY_RUNS=N` to choose). Refuses to open DDS outside a loopback-only namespace.

use std::time::{Duration, Instant};

use dragline::node::context::RosEnvironment;
use dragline::node::interface::{COMMAND_QOS, LATCHED_QOS};
use dragline::node::msgs::{EquilibriumState, Float64, RosType};
use dragline::node::names::to_ros2_client_name;
use dragline::node::params::PAPER_INITIAL;
use dragline::rig::reference_rig;
use dragline::settle::{Command, Simulator};
use futures::StreamExt;
use ros2_client::{NodeName, NodeOptions};

const DOMAIN: u16 = 49;

fn ft(x: f64) -> f64 {
    x * 0.3048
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

fn targets(runs: usize) -> Vec<f64> {
    (0..runs)
        .map(|i| if i % 2 == 0 { ft(14.6) } else { ft(15.1) })
        .collect()
}

/// The in-process engine: cold-started and settled at the node's startup command, then one
/// settle per target, timed.
struct Local(Simulator);

impl Local {
    fn new() -> Local {
        let mut sim =
            Simulator::with_preset_name(reference_rig(), None, &PAPER_INITIAL).expect("simulator");
        sim.settle();
        Local(sim)
    }

    fn settle(&mut self, drag: f64) -> f64 {
        let cmd = Command {
            drag_length_m: drag,
            ..PAPER_INITIAL
        };
        let t0 = Instant::now();
        self.0.command(&cmd).expect("command");
        let r = self.0.settle();
        let _ = self.0.equilibrium();
        assert!(r.converged);
        t0.elapsed().as_secs_f64()
    }
}

async fn over_dds(runs: usize, local: &mut Local) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let _node = Child(
        std::process::Command::new(env!("CARGO_BIN_EXE_dragline"))
            .arg("node")
            .env("ROS_DOMAIN_ID", DOMAIN.to_string())
            .env("RUST_LOG", "error")
            .stdin(std::process::Stdio::null())
            .spawn()
            .expect("start target/release/dragline"),
    );
    let d = DOMAIN.to_string();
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
    let state_topic = node
        .create_topic(
            &to_ros2_client_name("/dragline/state").expect("name"),
            EquilibriumState::message_type_name(),
            &LATCHED_QOS.ros2_client(),
        )
        .expect("topic");
    let state = node
        .create_subscription::<EquilibriumState>(&state_topic, Some(LATCHED_QOS.ros2_client()))
        .expect("subscription");
    let cmd_topic = node
        .create_topic(
            &to_ros2_client_name("/dragline/drag_length_cmd").expect("name"),
            Float64::message_type_name(),
            &COMMAND_QOS.ros2_client(),
        )
        .expect("topic");
    let drag = node
        .create_publisher::<Float64>(&cmd_topic, Some(COMMAND_QOS.ros2_client()))
        .expect("publisher");
    let mut states = Box::pin(state.async_stream());
    // The startup settle (cold start) first.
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
    while drag.get_subscription_count(&node) == 0 {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let (mut latency, mut engine, mut own) = (Vec::new(), Vec::new(), Vec::new());
    for (i, target) in targets(runs).into_iter().enumerate() {
        let t0 = Instant::now();
        drag.async_publish(Float64 { data: target })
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
        // Let the node's follow-up publications (diagnostics, rosout) go out, then the same
        // settle here while the node is idle.
        tokio::time::sleep(Duration::from_millis(200)).await;
        let here = tokio::task::block_in_place(|| local.settle(target));
        println!(
            "run {i:>2}: drag -> {target:.5} m   latency {:>8.2} ms   node engine {:>8.2} ms   beyond {:>6.2} ms   in-process {:>8.2} ms",
            dt * 1e3,
            s.report.wall_time * 1e3,
            (dt - s.report.wall_time) * 1e3,
            here * 1e3
        );
        latency.push(dt);
        engine.push(s.report.wall_time);
        own.push(here);
    }
    (latency, engine, own)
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
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    println!("node_latency: {runs} runs of a 0.5 ft drag step (15.1 <-> 14.6 ft, hoist 26.25 ft) over DDS on loopback");
    let mut local = Local::new();
    let (latency, node_engine, engine) = rt.block_on(over_dds(runs, &mut local));
    rt.shutdown_timeout(Duration::from_millis(500));
    let diff = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
    println!();
    row("command -> converged state", &latency);
    row("node engine (report)", &node_engine);
    row("beyond node engine", &diff(&latency, &node_engine));
    row("in-process engine", &engine);
    row("latency - in-process (paired)", &diff(&latency, &engine));
}
