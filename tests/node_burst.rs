//! A burst of 1,000 commands in one second against the real node: commands coalesce (latest
//! wins), so the node ends at the last command's equilibrium within about its normal settle
//! time, publishes one answer for the burst rather than a queue of them, its memory (VmRSS)
//! stays flat from one burst to the next, `~/transient` and `/tf` keep to their rates (20 Hz
//! by default) however fast commands come, and nothing crashes. With the static engine, which
//! answers a command in milliseconds, a burst gives hundreds of answers, and `/tf` still keeps
//! to its rate, the newest frames sent last.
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
    // The paper's engine: the burst lands during its seconds-long settles, which must coalesce
    // it and stream transients meanwhile (the static engine's burst is the test below).
    let mut node = NodeProcess::start(domain, &["--ros-args", "-p", "engine:=dynamic"]);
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

/// The static engine answers each command of a burst in milliseconds, so answers come at
/// tens of hertz; every `/tf` passes one gate at the higher of `transient_rate` and `tf_rate`
/// (5 Hz and 2 Hz here), and the gate holds back the newest frames rather than
/// dropping them: the last `/tf` is the last answer's pose. (Before the gate: one `/tf` per
/// answer, 500 to 800 Hz in the storm.)
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn with_the_static_engine_a_burst_of_answers_keeps_tf_to_its_rate() {
    if !preflight("node_burst", false) {
        return;
    }
    let _serial = serial();
    let domain = 89;
    // A 5 Hz gate (transient_rate 5 Hz, tf_rate 2 Hz), well below the answer rate.
    let args = [
        "--ros-args",
        "-p",
        "engine:=static",
        "-p",
        "transient_rate:=5.0",
        "-p",
        "tf_rate:=2.0",
    ];
    let node = NodeProcess::start(domain, &args);
    let mut peer = Peer::new(domain, "tf_burster");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    wait_for(&state, T, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    let command = peer.publisher::<CommandMsg>("/dragline/command");
    let tf = peer.subscription::<TFMessage>("/tf", STREAM_QOS);
    peer.publish_matched(&command, cmd(ft(14.6)), T).await;
    wait_for(&state, T, |s| near(s.command.drag_length, ft(14.6)))
        .await
        .expect("a first command answered");
    tokio::time::sleep(Duration::from_millis(300)).await;
    drain(&tf);
    drain(&state);

    let last = 4.38;
    let began = Instant::now();
    burst(&peer, &command, last).await;
    let mut answers = Vec::new();
    let mut tfs = Vec::new();
    let end = Instant::now() + Duration::from_secs(20);
    while Instant::now() < end {
        answers.extend(drain(&state));
        tfs.extend(drain(&tf));
        if answers.iter().any(|s| near(s.command.drag_length, last)) {
            break;
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    // The gate's last held-back /tf goes out within one 200 ms gap of the last answer.
    tokio::time::sleep(Duration::from_millis(400)).await;
    tfs.extend(drain(&tf));
    let window = began.elapsed().as_secs_f64();
    eprintln!(
        "static burst: {} answers, {} /tf in {window:.2} s",
        answers.len(),
        tfs.len()
    );
    let fin = answers
        .iter()
        .rev()
        .find(|s| near(s.command.drag_length, last))
        .unwrap_or_else(|| panic!("the last command unanswered:\n{}", node.stderr_text()));
    assert!(fin.report.converged, "{}", fin.report.message);
    // Many answers: the burst really did outrun the /tf rate (else this test shows nothing).
    let allowed = 5.0 * window + 2.0;
    assert!(
        answers.len() as f64 >= 2.0 * allowed,
        "only {} answers in {window:.2} s: the static engine answers a burst at tens of hertz",
        answers.len()
    );
    assert!(
        (tfs.len() as f64) <= allowed,
        "{} /tf in {window:.2} s: more than the 5 Hz gate allows",
        tfs.len()
    );
    // The newest frames were not dropped: the last /tf is the final answer's bucket.
    let bucket = tfs
        .last()
        .and_then(|m| {
            m.transforms
                .iter()
                .find(|t| t.child_frame_id.ends_with("bucket"))
        })
        .expect("a /tf with the bucket frame");
    let p = &fin.bucket_pose.position;
    let t = &bucket.transform.translation;
    let gap = ((t.x - p.x).powi(2) + (t.y - p.y).powi(2) + (t.z - p.z).powi(2)).sqrt();
    assert!(
        gap < 1e-9,
        "last /tf bucket is {gap} m from the last answer's"
    );
    assert!(!node.stderr_text().contains("panicked"));
}
