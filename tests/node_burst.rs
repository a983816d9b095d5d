//! A burst of 1,000 commands in one second against the real node: commands coalesce (latest
//! wins), so the node ends at the last command's equilibrium within about its normal settle
//! time, publishes one answer for the burst rather than a queue of them, its memory (VmRSS)
//! stays flat from one burst to the next, `~/transient` and `/tf` keep to their rates (20 Hz
//! by default) however fast commands come, and nothing crashes.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::time::{Duration, Instant};

use common::node::*;
use common::paper::ft;
use dragline::node::interface::STREAM_QOS;
use dragline::node::msgs::{Command as CommandMsg, EquilibriumState, TFMessage};

const T: Duration = Duration::from_secs(60);

fn near(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

fn cmd(drag: f64) -> CommandMsg {
    CommandMsg {
        hoist_length: ft(26.25),
        drag_length: drag,
        boom_azimuth: 0.0,
        ..Default::default()
    }
}

/// Sends 1,000 commands over one second (10 every 10 ms), the last one `last`; returns when
/// the last was sent.
async fn burst(peer: &Peer, p: &ros2_client::Publisher<CommandMsg>, last: f64) -> Instant {
    let start = Instant::now();
    for i in 0..1000u32 {
        let d = if i == 999 {
            last
        } else {
            4.40 + 0.1 * (f64::from(i) * 0.37).sin()
        };
        publish(p, cmd(d)).await;
        if i % 10 == 9 {
            let due = start + Duration::from_millis(u64::from(i + 1));
            tokio::time::sleep_until(tokio::time::Instant::from_std(due)).await;
        }
    }
    let _ = peer;
    Instant::now()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_burst_of_1000_commands_ends_at_the_last_one() {
    if !preflight("node_burst", false) {
        return;
    }
    let _serial = serial();
    let domain = 46;
    let mut node = NodeProcess::start(domain, &[]);
    let mut peer = Peer::new(domain, "burster");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    let command = peer.publisher::<CommandMsg>("/dragline/command");
    let transient = peer
        .subscription::<EquilibriumState>("/dragline/dragline_equilibrium/transient", STREAM_QOS);
    let tf = peer.subscription::<TFMessage>("/tf", STREAM_QOS);

    // The normal settle time of one command of this size (a 0.5 ft drag step).
    let single = ft(14.6);
    let t = Instant::now();
    peer.publish_matched(&command, cmd(single), T).await;
    let s = wait_for(&state, T, |s| near(s.command.drag_length, single))
        .await
        .expect("single command answered");
    assert!(s.report.converged);
    let normal = t.elapsed();
    let rss0 = node.vm_rss_kb();
    eprintln!(
        "single 0.5 ft step: {normal:?} (engine {:.3} s), VmRSS {rss0} kB",
        s.report.wall_time
    );

    let mut rss = vec![rss0];
    for (round, last) in [(1, 4.35), (2, 4.42)] {
        drain(&transient);
        drain(&tf);
        let began = Instant::now();
        let sent = burst(&peer, &command, last).await;
        // During the burst (1,000 commands in about a second) at most the rates' worth, with
        // one period of slack at each end: 20 Hz `transient_rate`; `/tf` at that rate while
        // settling, besides the `tf_rate` (10 Hz) re-sends and the equilibria.
        let window = began.elapsed().as_secs_f64();
        let (n_transient, n_tf) = (drain(&transient).len(), drain(&tf).len());
        eprintln!("burst {round}: {n_transient} transients, {n_tf} /tf in {window:.2} s");
        assert!(
            (n_transient as f64) <= 20.0 * window + 2.0,
            "burst {round}: {n_transient} transients in {window:.2} s at a 20 Hz rate"
        );
        assert!(
            (n_tf as f64) <= 30.0 * window + 4.0,
            "burst {round}: {n_tf} /tf in {window:.2} s at 20 Hz + 10 Hz"
        );
        let answers: Vec<EquilibriumState> = {
            let mut v = Vec::new();
            let end = Instant::now() + 3 * normal + Duration::from_secs(10);
            while Instant::now() < end {
                v.extend(drain(&state));
                if v.iter().any(|s| near(s.command.drag_length, last)) {
                    break;
                }
                tokio::time::sleep(Duration::from_millis(5)).await;
            }
            v
        };
        let took = sent.elapsed();
        let fin = answers
            .iter()
            .find(|s| near(s.command.drag_length, last))
            .unwrap_or_else(|| {
                panic!(
                    "burst {round}: no answer for the last command within {took:?}:\n{}",
                    node.stderr_text()
                )
            });
        assert!(fin.report.converged, "{}", fin.report.message);
        assert!(
            answers.len() <= 2,
            "burst {round}: {} answers published; commands must coalesce",
            answers.len()
        );
        assert!(
            took <= 2 * normal + Duration::from_secs(3),
            "burst {round}: the last command took {took:?} after the burst, normal is {normal:?}"
        );
        tokio::time::sleep(Duration::from_millis(300)).await;
        let r = node.vm_rss_kb();
        eprintln!(
            "burst {round}: answered {took:?} after the last command ({} answers), VmRSS {r} kB",
            answers.len()
        );
        rss.push(r);
        assert!(node.running(), "{}", node.stderr_text());
    }
    assert!(
        rss[2] <= rss[1] + 4 * 1024,
        "VmRSS grew from {} kB to {} kB between bursts",
        rss[1],
        rss[2]
    );
    assert!(
        rss[1] <= rss[0] + 16 * 1024,
        "VmRSS grew from {} kB to {} kB in the first burst",
        rss[0],
        rss[1]
    );
    assert!(!node.stderr_text().contains("panicked"));
}
