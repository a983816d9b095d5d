//! `dragline replay` against the real node and a real DDS peer:
//! - the node records the paper's manoeuvre (driven over DDS by the Cyclone DDS peer of
//!   tests/python/node_cyclone_peer.py), is stopped with SIGTERM, and `dragline replay` on its
//!   bag reproduces every recorded equilibrium exactly (the replay follows the node's own path);
//! - `dragline replay --publish --rate 2` plays a bag onto DDS: a Cyclone DDS subscriber
//!   (tests/python/replay_listen.py) gets every played value, at the recorded spacing halved,
//!   and, joining late, the latched `state`;
//! - the bag of a run with no command (started, settled, SIGINT) replays its startup settle.
//!
//! Run inside `.ci/netns-run` (the tests refuse to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::path::{Path, PathBuf};
use std::process::Command as Process;
use std::time::Duration;

use common::node::*;
use common::paper::{ft, PAPER_HOIST_FT};
use common::peer::{paper_manoeuvre_peer, PyPeer};
use dragline::node::interface::{COMMAND_QOS, LATCHED_QOS};
use dragline::node::msgs::{to_cdr, EquilibriumState, Float64, Time};
use dragline::node::publish;
use dragline::node::settings::Settings;
use dragline::node::tap::{Direction, TapTopic};
use dragline::record::{BagWriteOptions, BagWriter, TopicInfo};
use dragline::settle::maneuver::paper_start;
use dragline::settle::Simulator;
use serde_json::Value;

/// The run's `.mcap` files under the node's bag directory, in roll-over order.
fn bags_in(dir: &Path) -> Vec<PathBuf> {
    common::run_files(dir)
}

#[test]
fn the_nodes_bag_of_the_paper_manoeuvre_replays_with_every_equilibrium_matching() {
    if !preflight("node_replay", true) {
        return;
    }
    let _serial = serial();
    let domain = 73;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = NodeProcess::start_settled(domain, &["node", "--ros-args", "-p", &bag_param]);
    std::thread::sleep(Duration::from_millis(300));
    let mut peer = paper_manoeuvre_peer(domain);
    let code = peer.finish(Duration::from_secs(300));
    assert_eq!(
        code,
        Some(0),
        "cyclone peer failed:\n{}",
        peer.seen.join("\n")
    );
    let carries: Vec<f64> = peer
        .values("step")
        .iter()
        .map(|s| s["carry_angle"].as_f64().unwrap_or(f64::NAN))
        .collect();
    assert_eq!(carries.len(), 5);
    node.signal("TERM");
    let status = node
        .wait_exit(Duration::from_secs(10))
        .expect("exit after SIGTERM");
    assert!(status.success(), "{status:?}:\n{}", node.stderr_text());

    let bags = bags_in(dir.path());
    assert_eq!(bags.len(), 1, "{bags:?}");
    // The run's bag directory, as a user names it (`dragline replay bags/dragline_<start>`).
    let run_dir = bags[0].parent().expect("run directory");
    let out = Process::new(env!("CARGO_BIN_EXE_dragline"))
        .arg("replay")
        .arg(run_dir)
        .arg("--json")
        .output()
        .expect("run dragline replay");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let j: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "no JSON ({e}): {}\n{stderr}",
            String::from_utf8_lossy(&out.stdout)
        )
    });
    assert_eq!(out.status.code(), Some(0), "{j:#}\n{stderr}");
    assert_eq!(j["status"], "match");
    assert_eq!(j["namespace"], "/dragline");
    assert!(
        j["rig"]
            .as_str()
            .is_some_and(|r| r.starts_with("bag metadata")),
        "{}",
        j["rig"]
    );
    // The startup settle and the five drag steps.
    assert_eq!(j["commands"]["messages"], 5, "{:#}", j["commands"]);
    assert_eq!(j["commands"]["superseded"], 0);
    assert_eq!(j["run"]["compared"], 6);
    assert_eq!(j["run"]["matched"], 6);
    let settles = j["run"]["settles"].as_array().expect("settles");
    for (i, s) in settles.iter().enumerate() {
        let c = &s["comparison"];
        println!(
            "settle {i}: drag {} m, replayed {} in {:.2} s wall: deviations {} m, {} deg, {} rel",
            s["step"]["command"]["drag_length_m"],
            s["replayed_outcome"],
            s["wall_time_s"].as_f64().unwrap_or(0.0),
            c["max_position_m"],
            c["max_carry_angle_deg"],
            c["max_tension_rel"]
        );
        // Along the node's own path the engine gives the same numbers, bit for bit.
        assert_eq!(c["max_position_m"], 0.0, "{s:#}");
        assert_eq!(c["max_carry_angle_deg"], 0.0, "{s:#}");
        assert_eq!(c["max_tension_rel"], 0.0, "{s:#}");
    }
    // And they are the carry angles the peer saw over DDS.
    for (s, seen) in settles[1..].iter().zip(&carries) {
        let checks = s["comparison"]["checks"].as_array().expect("checks");
        let topic = checks
            .iter()
            .find(|c| c["quantity"] == "carry_angle")
            .expect("carry_angle compared");
        let recorded = topic["recorded"][0].as_f64().unwrap_or(f64::NAN);
        // (Through two JSON texts: equal to the last digits a JSON parser keeps.)
        assert!(
            (recorded - seen.to_degrees()).abs() < 1e-12,
            "{recorded} vs {seen} rad"
        );
    }
}

#[test]
fn the_bag_of_a_run_with_no_command_replays_its_startup_equilibrium() {
    if !preflight("node_replay", false) {
        return;
    }
    let _serial = serial();
    let dir = tempfile::tempdir().expect("tempdir");
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = NodeProcess::start_settled(76, &["node", "--ros-args", "-p", &bag_param]);
    node.signal("INT");
    let status = node
        .wait_exit(Duration::from_secs(10))
        .expect("exit after SIGINT");
    assert!(status.success(), "{status:?}:\n{}", node.stderr_text());
    let bags = bags_in(dir.path());
    assert_eq!(bags.len(), 1, "{bags:?}");
    let (code, j) = replay_json(&bags[0]);
    assert_eq!(code, Some(0), "{j:#}");
    assert_eq!(j["status"], "match");
    // No command topic names the namespace: it comes from the node's metadata record.
    assert_eq!(j["namespace"], "/dragline");
    assert_eq!(j["commands"]["messages"], 0);
    assert_eq!(j["run"]["compared"], 1);
    assert_eq!(j["run"]["matched"], 1);
    let c = &j["run"]["settles"][0]["comparison"];
    assert_eq!(c["max_position_m"], 0.0, "{c:#}");
    assert_eq!(c["max_carry_angle_deg"], 0.0, "{c:#}");
}

/// How the Python peer prints a double: the hex of its little-endian bytes.
fn bits(x: f64) -> String {
    x.to_le_bytes().iter().map(|b| format!("{b:02x}")).collect()
}

/// A bag with a latched `state` first, then `n` carry angles `gap_ns` apart, and a command
/// (an input, not to be played). Returns the state's drag length, carry angle and tensions.
fn playback_bag(path: &Path, n: u32, gap_ns: u64) -> (f64, f64, Vec<(String, f64)>) {
    let settings = Settings::defaults("").expect("defaults");
    let mut sim =
        Simulator::with_preset_name((*settings.rig).clone(), None, &paper_start()).expect("sim");
    sim.run_for(0.002);
    let eq = sim.equilibrium();
    let t0 = 1_765_550_000_000_000_000u64;
    let state = publish::state(
        &eq.command,
        Time::from_nanos(t0 as i64),
        &eq.pose,
        &eq.report,
        &settings,
        Time::from_nanos(t0 as i64),
    );
    let mut w = BagWriter::create(path, &BagWriteOptions::default()).expect("bag");
    let put = |w: &mut BagWriter, info: std::sync::Arc<TopicInfo>, t: u64, cdr: &[u8]| {
        let ch = w.add_topic(&info).expect("topic");
        w.write(ch, 0, t, t, cdr).expect("write");
    };
    let state_info =
        TapTopic::new::<EquilibriumState>("/dragline/state", LATCHED_QOS, Direction::Published)
            .info;
    put(&mut w, state_info, t0, &to_cdr(&state).expect("cdr"));
    let carry_info =
        TapTopic::new::<Float64>("/dragline/carry_angle", LATCHED_QOS, Direction::Published).info;
    for i in 0..n {
        let v = Float64 {
            data: -0.5 + f64::from(i) * 1e-3,
        };
        put(
            &mut w,
            carry_info.clone(),
            t0 + u64::from(i + 1) * gap_ns,
            &to_cdr(&v).expect("cdr"),
        );
    }
    // A command input: not played.
    let cmd_info = TapTopic::new::<Float64>(
        "/dragline/drag_length_cmd",
        COMMAND_QOS,
        Direction::Received,
    )
    .info;
    put(
        &mut w,
        cmd_info,
        t0 + 5,
        &to_cdr(&Float64 { data: 4.4 }).expect("cdr"),
    );
    w.finish().expect("finish");
    let tensions = state
        .segments
        .iter()
        .map(|g| (g.name.clone(), g.tension_max))
        .collect();
    (state.command.drag_length, state.carry_angle, tensions)
}

#[test]
fn publish_plays_the_recorded_outputs_at_recorded_timing_scaled_by_the_rate() {
    if !preflight("node_replay", true) {
        return;
    }
    let _serial = serial();
    let domain = 74;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = dir.path().join("play.mcap");
    let n = 30u32;
    let gap_ns = 100_000_000u64;
    let (drag, carry, tensions) = playback_bag(&bag, n, gap_ns);
    let mut peer = PyPeer::start(
        "replay_listen.py",
        domain,
        &["listen", "30", "/dragline", &n.to_string()],
    );
    assert!(
        peer.wait_for(Duration::from_secs(20), |v| v == "READY")
            .is_some(),
        "{}",
        peer.seen.join("\n")
    );
    let out = Process::new(env!("CARGO_BIN_EXE_dragline"))
        .args([
            "replay",
            "--publish",
            "--rate",
            "2",
            "--delay",
            "1.5",
            "--linger",
            "5",
            "--json",
        ])
        .arg(&bag)
        .env("ROS_DOMAIN_ID", domain.to_string())
        .output()
        .expect("run dragline replay --publish");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let j: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    println!("{j:#}");
    let topics = j["report"]["topics"].as_array().expect("topics");
    let names: Vec<&str> = topics.iter().filter_map(|t| t["topic"].as_str()).collect();
    assert_eq!(
        names,
        ["/dragline/carry_angle", "/dragline/state"],
        "inputs are not played"
    );
    assert!(topics
        .iter()
        .all(|t| t["transient_local"] == true && t["depth"] == 1));
    assert_eq!(j["report"]["published"], n + 1);

    let code = peer.finish(Duration::from_secs(30));
    assert_eq!(code, Some(0), "{}", peer.seen.join("\n"));
    let got = peer.values("carry");
    let got = got[0].as_array().expect("carry samples");
    assert_eq!(got.len(), n as usize);
    for (i, s) in got.iter().enumerate() {
        assert_eq!(
            s[1].as_str(),
            Some(bits(-0.5 + i as f64 * 1e-3).as_str()),
            "sample {i}"
        );
    }
    let times: Vec<f64> = got
        .iter()
        .map(|s| s[0].as_f64().unwrap_or(f64::NAN))
        .collect();
    let mut gaps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let expected = gap_ns as f64 * 1e-9 / 2.0;
    let span = times[times.len() - 1] - times[0];
    let expected_span = expected * f64::from(n - 1);
    gaps.sort_by(f64::total_cmp);
    let median = gaps[gaps.len() / 2];
    println!(
        "played at rate 2: median gap {:.2} ms (expected {:.2} ms), smallest {:.2} ms, largest {:.2} ms; span {:.1} ms (expected {:.1} ms)",
        median * 1e3,
        expected * 1e3,
        gaps[0] * 1e3,
        gaps[gaps.len() - 1] * 1e3,
        span * 1e3,
        expected_span * 1e3
    );
    // The pace over the whole run, robust to a few samples the loaded receiver took in late
    // (seen once: the first one 96 ms late, shortening the first-to-last span by 7 %): the
    // median of the slopes between every pair of samples (Theil-Sen), s per sample.
    let mut slopes = Vec::new();
    for i in 0..times.len() {
        for j in i + 1..times.len() {
            slopes.push((times[j] - times[i]) / (j - i) as f64);
        }
    }
    slopes.sort_by(f64::total_cmp);
    let pace = slopes[slopes.len() / 2];
    println!(
        "pace {:.2} ms per sample (expected {:.2} ms)",
        pace * 1e3,
        expected * 1e3
    );
    // Stated tolerance: median gap within 5 ms, the pace within 2 %, the whole span within
    // 10 % + 50 ms (rate 1 would double all three).
    assert!((median - expected).abs() < 0.005, "median gap {median}");
    assert!((pace - expected).abs() < 0.02 * expected, "pace {pace}");
    assert!(
        (span - expected_span).abs() < 0.1 * expected_span + 0.05,
        "span {span}"
    );

    let late = &peer.values("late_state")[0];
    assert_eq!(late["drag_length"].as_str(), Some(bits(drag).as_str()));
    assert_eq!(late["carry_angle"].as_str(), Some(bits(carry).as_str()));
    let segments = late["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 9);
    for (g, t) in segments.iter().zip(&tensions) {
        assert_eq!(g[0].as_str(), Some(t.0.as_str()));
        assert_eq!(g[1].as_str(), Some(bits(t.1).as_str()), "{}", t.0);
    }
}

/// `dragline replay BAG --json`, parsed.
fn replay_json(bag: &Path) -> (Option<i32>, Value) {
    let out = Process::new(env!("CARGO_BIN_EXE_dragline"))
        .arg("replay")
        .arg(bag)
        .arg("--json")
        .output()
        .expect("run dragline replay");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let j: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "no JSON ({e}): {}\n{stderr}",
            String::from_utf8_lossy(&out.stdout)
        )
    });
    (out.status.code(), j)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_burst_the_node_coalesced_replays_by_the_same_latest_wins_rule() {
    use dragline::node::msgs::Command as CommandMsg;
    if !preflight("node_replay", false) {
        return;
    }
    let _serial = serial();
    let domain = 75;
    let dir = tempfile::tempdir().expect("tempdir");
    let bag_param = format!("bag_directory:={}", dir.path().display());
    // The paper's engine: commands arriving during its seconds-long settles coalesce.
    let mut node = NodeProcess::start(
        domain,
        &[
            "node",
            "--ros-args",
            "-p",
            &bag_param,
            "-p",
            "engine:=dynamic",
        ],
    );
    let mut peer = Peer::new(domain, "replay_burster");
    let t = Duration::from_secs(60);
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    wait_for(&state, t, |s| s.report.converged)
        .await
        .unwrap_or_else(|| panic!("no startup state:\n{}", node.stderr_text()));
    let command = peer.publisher::<CommandMsg>("/dragline/command");
    let cmd = |drag: f64| CommandMsg {
        hoist_length: ft(PAPER_HOIST_FT),
        drag_length: drag,
        boom_azimuth: 0.0,
        ..Default::default()
    };
    let last = ft(14.1);
    peer.publish_matched(&command, cmd(4.40), t).await;
    // 100 commands in 0.5 s, each superseding the last mid-settle, ending at 14.1 ft.
    for i in 1..100u32 {
        let d = if i == 99 {
            last
        } else {
            4.40 + 0.1 * (f64::from(i) * 0.37).sin()
        };
        publish(&command, cmd(d)).await;
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    let answer = wait_for(&state, t, |s| (s.command.drag_length - last).abs() < 1e-12)
        .await
        .unwrap_or_else(|| panic!("no answer to the last command:\n{}", node.stderr_text()));
    assert!(answer.report.converged, "{}", answer.report.message);
    node.signal("TERM");
    let status = node
        .wait_exit(Duration::from_secs(10))
        .expect("exit after SIGTERM");
    assert!(status.success(), "{status:?}:\n{}", node.stderr_text());

    let bags = bags_in(dir.path());
    assert_eq!(bags.len(), 1, "{bags:?}");
    let (code, j) = replay_json(&bags[0]);
    assert_eq!(code, Some(0), "{j:#}");
    let c = &j["commands"];
    println!("burst: {c}");
    assert_eq!(c["messages"], 100, "every command is in the bag");
    let answers = c["answers"].as_u64().unwrap_or(0);
    let superseded = c["superseded"].as_u64().unwrap_or(0);
    // Every command is either answered or superseded; the node answered few of them.
    assert_eq!(superseded + answers - 1, 100, "{c}");
    assert!(superseded >= 90, "{c}");
    for s in j["run"]["settles"].as_array().expect("settles") {
        let k = &s["comparison"];
        println!(
            "drag {} m: verdict {}, deviations {} m, {} deg, {} rel",
            s["step"]["command"]["drag_length_m"],
            s["verdict"],
            k["max_position_m"],
            k["max_carry_angle_deg"],
            k["max_tension_rel"]
        );
        assert_eq!(s["verdict"], "match");
    }
}
