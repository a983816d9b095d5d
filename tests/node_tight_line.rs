//! The node's rated loads, tight line and payload estimate, over DDS from an Eclipse Cyclone DDS
//! peer (tests/python/node_tight_line_peer.py) as a supervisory stack sees them:
//! - a hanging command (hoist 26.25 ft, drag 14.6 ft), a near-tight one (hoist 26.9 ft, drag
//!   3.81 m) and one closer to the rating than the warning margin (drag 3.55 m): `state.load`
//!   and every segment's rating, ratio and rates, the latched `~/tight_line` with both margins,
//!   the `<node>: tight line` diagnostics entry (OK, OK, WARN);
//! - a command past the hoist rope's rating (hoist 26.9 ft, drag 11 ft) is refused, the
//!   `<node>: command` entry and `/rosout` naming the segment, its load and its rating, the last
//!   good state still latched, and `~/settle` refuses it too; with `-p over_rating:=warn` the
//!   same command is accepted and the tight-line entry goes ERROR;
//! - a pair of tensions measured for a known payload gives a `payload_estimate` whose mass is
//!   within 3σ of it; a NaN tension gives a `/rosout` warning and no estimate;
//! - the bag holds `~/tight_line`, `payload_estimate` and both measured tensions.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::time::Duration;

use common::node::*;
use common::peer::PyPeer;
use common::tensions::measured_tensions;
use dragline::rig::{reference_rig, Payload};
use serde_json::Value;

/// Hoist 26.25 ft, drag 14.6 ft: the rig hangs (load factor about 1.06).
const HANGING: (f64, f64) = (8.001, 4.45008);
/// Hoist 26.9 ft, drag 3.81 m: under every rating, 0.34 m of drag from the hoist rope's.
const NEAR: (f64, f64) = (8.19912, 3.81);
/// Hoist 26.9 ft, drag 3.55 m: closer to the rating than `tight_line_warn_margin` (0.15 m).
const CLOSE: (f64, f64) = (8.19912, 3.55);
/// Hoist 26.9 ft, drag 11 ft: the hoist rope past its rating (about 3698 N of 1500 N).
const OVER: (f64, f64) = (8.19912, 3.3528);

fn pair(c: (f64, f64)) -> String {
    format!("{},{}", c.0, c.1)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// The node's default name's diagnostics entry level (diagnostic_msgs: 0 OK, 1 WARN, 2 ERROR).
const OK: u64 = 0;
const WARN: u64 = 1;
const ERROR: u64 = 2;

#[test]
fn loads_margins_and_a_refusal_past_a_rating() {
    if !preflight("node_tight_line", true) {
        return;
    }
    let _serial = serial();
    let domain = 92;
    let node = NodeProcess::start_settled(domain, &["node", "--ros-args", "-p", "record:=false"]);
    let mut peer = PyPeer::start(
        "node_tight_line_peer.py",
        domain,
        &[
            "commands",
            "60",
            "/dragline",
            &pair(HANGING),
            &pair(NEAR),
            &pair(CLOSE),
        ],
    );
    let code = peer.finish(Duration::from_secs(150));
    let seen = peer.seen.join("\n");
    assert_eq!(
        code,
        Some(0),
        "peer failed:\n{seen}\n{}",
        node.stderr_text()
    );
    let answers = peer.values("answer");
    assert_eq!(answers.len(), 3, "{seen}");
    for a in &answers {
        let s = &a["state"];
        let load = &s["load"];
        assert_eq!(s["converged"], true, "{a}");
        assert_eq!(load["assessed"], true, "{a}");
        // Every segment carries its rating from the rig file, its ratio and its rates.
        let segments = s["segments"].as_array().expect("segments");
        assert_eq!(segments.len(), 9, "{a}");
        for g in segments {
            let name = g["name"].as_str().unwrap_or_default();
            let rated = if name.ends_with("_rope") && name != "dump_rope" {
                1500.0
            } else {
                750.0
            };
            assert_eq!(f(&g["rated_load"]), rated, "{g}");
            let ratio = f(&g["load_ratio"]);
            assert!((ratio - f(&g["tension_max"]) / rated).abs() < 1e-12, "{g}");
            assert!(
                f(&g["rate_hoist"]).is_finite() && f(&g["rate_drag"]).is_finite(),
                "{g}"
            );
        }
        // The rig's figures agree with the segments'.
        let largest = segments
            .iter()
            .map(|g| f(&g["tension_max"]))
            .fold(f64::MIN, f64::max);
        assert!((f(&load["largest_load"]) - largest).abs() < 1e-9, "{a}");
        assert!(
            (f(&load["load_factor"]) - largest / f(&load["weight"])).abs() < 1e-9,
            "{a}"
        );
        assert_eq!(f(&load["tight_line_load_factor"]), 3.0);
        assert!(f(&load["highest_ratio"]) < 1.0, "{a}");
        // `~/tight_line` for the same command, its loads as `state`'s, both margins.
        let t = &a["tight_line"];
        assert_eq!(t["load"], s["load"], "{a}");
        for m in [&t["drag_margin"], &t["hoist_margin"]] {
            let end = m["end"].as_str().unwrap_or_default();
            assert!(
                ["rating", "limit", "unreachable"].contains(&end),
                "margin ended {end}: {m}"
            );
            assert!(
                (f(&m["from_length"]) - f(&m["to_length"]) - f(&m["margin"])).abs() < 1e-9,
                "{m}"
            );
            if end == "rating" {
                assert!(!m["segment"].as_str().unwrap_or_default().is_empty(), "{m}");
                assert!(f(&m["margin"]) > 0.0, "{m}");
            }
        }
        assert_eq!(t["drag_margin"]["reel"], "drag");
        assert_eq!(t["hoist_margin"]["reel"], "hoist");
        assert!((f(&t["drag_margin"]["from_length"]) - f(&a["drag"])).abs() < 1e-12);
        eprintln!(
            "hoist {} drag {}: load factor {:.3}, highest ratio {:.3} ({}), drag margin {:.4} m \
             ({}), hoist margin {:.4} m ({}); diagnostics {}",
            a["hoist"],
            a["drag"],
            f(&load["load_factor"]),
            f(&load["highest_ratio"]),
            load["highest_ratio_segment"],
            f(&t["drag_margin"]["margin"]),
            t["drag_margin"]["end"],
            f(&t["hoist_margin"]["margin"]),
            t["hoist_margin"]["end"],
            a["diagnostic"]
        );
    }
    // Hanging: about the weight, not tight, OK.
    let hanging = &answers[0];
    let lf = f(&hanging["state"]["load"]["load_factor"]);
    assert!((1.0..1.2).contains(&lf), "load factor {lf}");
    assert_eq!(hanging["state"]["load"]["tight_line"], false);
    assert_eq!(
        hanging["diagnostic"]["level"].as_u64(),
        Some(OK),
        "{hanging}"
    );
    // Nearer the rating: the hoist rope's is 0.34 m of drag (or hoist) away; the rating is
    // crossed between 12 ft of drag (under every rating) and 11 ft (past the hoist rope's).
    let near = &answers[1];
    assert_eq!(near["diagnostic"]["level"].as_u64(), Some(OK), "{near}");
    let drag_margin = &near["tight_line"]["drag_margin"];
    assert_eq!(drag_margin["end"], "rating", "{near}");
    assert_eq!(drag_margin["segment"], "hoist_rope", "{near}");
    let crossing = f(&drag_margin["to_length"]);
    assert!(
        crossing > OVER.1 && crossing < 3.6576,
        "the rating crossed at {crossing} m of drag"
    );
    // Within the warning margin: WARN, saying how far.
    let close = &answers[2];
    assert_eq!(close["diagnostic"]["level"].as_u64(), Some(WARN), "{close}");
    assert!(
        close["diagnostic"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("near a rated load") || m.contains("tight line")),
        "{close}"
    );
    let m = f(&close["tight_line"]["drag_margin"]["margin"]);
    assert!(m < 0.15, "drag margin {m} m at {CLOSE:?}");

    // Past the hoist rope's rating: refused, named, the near state kept.
    let mut peer = PyPeer::start(
        "node_tight_line_peer.py",
        domain,
        &[
            "refused",
            "60",
            "/dragline",
            &OVER.0.to_string(),
            &OVER.1.to_string(),
        ],
    );
    let code = peer.finish(Duration::from_secs(120));
    let seen = peer.seen.join("\n");
    assert_eq!(
        code,
        Some(0),
        "peer failed:\n{seen}\n{}",
        node.stderr_text()
    );
    let refused = &peer.values("refused")[0];
    let diag = &refused["diagnostic"];
    assert_eq!(diag["level"].as_u64(), Some(WARN), "{refused}");
    let msg = diag["message"].as_str().unwrap_or_default();
    assert!(
        msg.contains("the hoist_rope would carry") && msg.contains("past its rated load of 1500 N"),
        "{msg}"
    );
    assert_eq!(diag["values"]["segment"], "hoist_rope");
    assert_eq!(diag["values"]["rated_load_n"], "1500");
    let load = diag["values"]["load_n"]
        .as_str()
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(f64::NAN);
    assert!((3650.0..3750.0).contains(&load), "hoist rope load {load} N");
    let log = &refused["rosout"];
    assert_eq!(log["level"].as_u64(), Some(30), "a WARN log: {log}");
    assert!(
        log["msg"]
            .as_str()
            .is_some_and(|m| m.contains("hoist_rope")),
        "{log}"
    );
    assert_eq!(refused["states_for_it"], 0, "a state went out: {refused}");
    let kept = &refused["latched_after"];
    assert!((f(&kept["drag_length"]) - CLOSE.1).abs() < 1e-12, "{kept}");
    let reply = &peer.values("reply")[0];
    assert_eq!(reply["success"], false, "{reply}");
    assert!(
        reply["message"]
            .as_str()
            .is_some_and(|m| m.contains("hoist_rope") && m.contains("rated load")),
        "{reply}"
    );
    eprintln!("refused: {msg}; ~/settle: {}", reply["message"]);
}

#[test]
fn warn_only_accepts_past_a_rating_and_the_payload_is_estimated() {
    if !preflight("node_tight_line", true) {
        return;
    }
    let _serial = serial();
    let domain = 93;
    let bags = tempfile::Builder::new()
        .prefix("node_tight_line")
        .tempdir()
        .expect("temporary directory");
    let bag_directory = format!("bag_directory:={}", bags.path().display());
    let mut node = NodeProcess::start_settled(
        domain,
        &[
            "node",
            "--ros-args",
            "-p",
            &bag_directory,
            "-p",
            "over_rating:=warn",
        ],
    );
    // Accepted past the rating: the state says so, the tight-line entry is ERROR.
    let mut peer = PyPeer::start(
        "node_tight_line_peer.py",
        domain,
        &["commands", "60", "/dragline", &pair(OVER), &pair(HANGING)],
    );
    let code = peer.finish(Duration::from_secs(150));
    let seen = peer.seen.join("\n");
    assert_eq!(
        code,
        Some(0),
        "peer failed:\n{seen}\n{}",
        node.stderr_text()
    );
    let answers = peer.values("answer");
    let over = &answers[0];
    let load = &over["state"]["load"];
    assert_eq!(load["highest_ratio_segment"], "hoist_rope", "{over}");
    assert!(f(&load["highest_ratio"]) > 2.0, "{over}");
    assert_eq!(f(&load["highest_ratio_rated_load"]), 1500.0);
    let diag = &over["diagnostic"];
    assert_eq!(diag["level"].as_u64(), Some(ERROR), "{over}");
    assert!(
        diag["message"]
            .as_str()
            .is_some_and(|m| m.contains("hoist_rope") && m.contains("1500 N")),
        "{diag}"
    );
    assert_eq!(
        over["tight_line"]["drag_margin"]["end"], "over_now",
        "{over}"
    );
    assert!(
        node.wait_stderr("accepted past a rated load", Duration::from_secs(5)),
        "no warning: {}",
        node.stderr_text()
    );
    assert_eq!(answers[1]["diagnostic"]["level"].as_u64(), Some(OK));

    // The node now rests at HANGING: tensions measured there with 6 kg in the bucket.
    let rig = reference_rig();
    let truth = Payload {
        mass_kg: 6.0,
        cg_m: rig.payload.cg_m,
    };
    let t = measured_tensions(&rig, (HANGING.0, HANGING.1, 0.0), &truth);
    let mut peer = PyPeer::start(
        "node_tight_line_peer.py",
        domain,
        &[
            "payload",
            "30",
            "/dragline",
            &t[0].to_string(),
            &t[1].to_string(),
        ],
    );
    let code = peer.finish(Duration::from_secs(90));
    let seen = peer.seen.join("\n");
    assert_eq!(
        code,
        Some(0),
        "peer failed:\n{seen}\n{}",
        node.stderr_text()
    );
    let e = &peer.values("estimate")[0];
    let (mass, sigma) = (f(&e["mass"]), f(&e["mass_sigma"]));
    assert!(sigma > 0.0 && sigma < 1.0, "{e}");
    assert!(
        (mass - truth.mass_kg).abs() <= 3.0 * sigma,
        "estimated {mass} kg ± {sigma} for {} kg",
        truth.mass_kg
    );
    assert_eq!(e["converged"], true);
    assert!(
        (f(&e["command"]["hoist_length"]) - HANGING.0).abs() < 1e-12,
        "{e}"
    );
    assert!(
        (f(&e["command"]["drag_length"]) - HANGING.1).abs() < 1e-12,
        "{e}"
    );
    assert_eq!(f(&e["hoist_tension_measured"]), t[0]);
    assert_eq!(f(&e["drag_tension_measured"]), t[1]);
    assert_eq!(
        f(&e["hoist_sigma"]),
        0.5,
        "the rig's measuring point's sigma"
    );
    assert!(f(&e["residual"]) < 1.5, "{e}");
    if e["cg_estimated"] == false {
        assert!(
            e["cg_x"].is_null() && e["cg_x_sigma"].is_null(),
            "NaN when not estimated: {e}"
        );
    }
    let nan = &peer.values("nan")[0];
    assert_eq!(nan["rosout"]["level"].as_u64(), Some(30), "{nan}");
    assert_eq!(nan["estimates_after"], 0, "{nan}");
    assert_eq!(nan["diagnostic"]["level"].as_u64(), Some(WARN), "{nan}");
    eprintln!(
        "payload from hoist {:.3} N, drag {:.3} N: {mass:.4} kg ± {sigma:.4} (1σ), truth {} kg; \
         NaN: {}",
        t[0], t[1], truth.mass_kg, nan["rosout"]["msg"]
    );

    // Everything new is in the bag, with its type.
    node.signal("INT");
    let status = node.wait_exit(Duration::from_secs(10)).expect("exited");
    assert!(status.success(), "{status}: {}", node.stderr_text());
    let info = bag_info(bags.path());
    for (topic, ty) in [
        (
            "/dragline/dragline_equilibrium/tight_line",
            "dragline_msgs/msg/TightLine",
        ),
        (
            "/dragline/payload_estimate",
            "dragline_msgs/msg/PayloadEstimate",
        ),
        ("/dragline/hoist_tension_measured", "std_msgs/msg/Float64"),
        ("/dragline/drag_tension_measured", "std_msgs/msg/Float64"),
    ] {
        assert!(
            info.lines().any(|l| l.contains(topic) && l.contains(ty)),
            "{topic} ({ty}) not in the bag:\n{info}"
        );
    }
}

/// `dragline bag-info` of the one MCAP file the node wrote under `dir`.
fn bag_info(dir: &std::path::Path) -> String {
    let mut files = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d)
            .expect("read the bag directory")
            .flatten()
        {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else if p.extension().is_some_and(|x| x == "mcap") {
                files.push(p);
            }
        }
    }
    assert_eq!(files.len(), 1, "{files:?}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_dragline"))
        .arg("bag-info")
        .arg(&files[0])
        .output()
        .expect("run dragline bag-info");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
