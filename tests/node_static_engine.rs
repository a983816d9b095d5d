//! The node with `-p engine:=static` (the static solve, certified at rest: docs/model.md §11)
//! against a Cyclone DDS peer driving the paper's five drag steps: every answer converged,
//! and each carry angle equal to the paper's dynamic settle (the library's `Simulator`, warm
//! from step to step, run here in-process) within the rest criterion's resolution, and each
//! answer's rest certificate in `state.report` (method `static`, stiffness positive definite, its
//! smallest ω² equal to the same solve's in process). The node's own engine time per step is
//! printed (speed is measured by `benches/node_latency.rs` with `NODE_LATENCY_ENGINE=static`).
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::time::Duration;

use common::node::*;
use common::paper::{ft, PAPER_DRAG_FT, PAPER_HOIST_FT};
use common::peer::paper_manoeuvre_peer;
use dragline::rig::reference_rig;
use dragline::settle::{find_preset, Command, RestCheck, Simulator};
use dragline::statics::StaticOptions;
use serde_json::Value;

/// Static vs dynamic equilibrium: both meet the same rest criterion; measured 1.3e-4° at most over
/// the chart points (`tests/statics_chart.rs`).
const SAME_CARRY_DEG: f64 = 0.01;

/// The paper's hoist length, drag `d` ft, azimuth 0.
fn paper_cmd(d: f64) -> Command {
    Command {
        hoist_length_m: ft(PAPER_HOIST_FT),
        drag_length_m: ft(d),
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

/// The paper's steps settled by the dynamic engine, warm from one to the next (deg).
fn dynamic_carries() -> Vec<f64> {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("preset");
    let cmd = paper_cmd;
    let mut sim = Simulator::new(rig, preset, &cmd(PAPER_DRAG_FT[0])).expect("simulator");
    PAPER_DRAG_FT
        .iter()
        .map(|&d| {
            sim.command(&cmd(d)).expect("command");
            assert!(sim.settle().converged, "dynamic settle at {d} ft");
            sim.equilibrium().pose.carry_or_nan_deg()
        })
        .collect()
}

/// The certificate's smallest ω² in `state` against the same solve in process (relative): the
/// node's warm path starts from its own first settle, so the two answers differ by their residuals
/// (about 1e-10 of the weight), and the inverse-iteration estimate by its stopping rule.
const SAME_OMEGA2: f64 = 1e-3;

/// The paper's steps solved statically and certified, warm from one to the next: each answer's
/// smallest ω² (1/s²).
fn static_omegas() -> Vec<f64> {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("preset");
    let mut sim = Simulator::new(rig, preset, &paper_cmd(PAPER_DRAG_FT[0])).expect("simulator");
    PAPER_DRAG_FT
        .iter()
        .map(|&d| {
            sim.command(&paper_cmd(d)).expect("command");
            let r = sim.settle_static_reporting(
                &StaticOptions::default(),
                RestCheck::Certificate,
                &|_| true,
            );
            assert!(r.converged, "static settle at {d} ft: {r:?}");
            r.certificate
                .and_then(|c| c.smallest_eigenvalue_s2)
                .expect("a certified answer has its smallest omega^2")
        })
        .collect()
}

#[test]
fn static_engine_answers_the_paper_manoeuvre_like_the_dynamic_one() {
    if !preflight("node_static_engine", true) {
        return;
    }
    let _serial = serial();
    let domain = 68;
    let _node = NodeProcess::start_settled(domain, &["node", "--ros-args", "-p", "engine:=static"]);
    let mut peer = paper_manoeuvre_peer(domain);
    let code = peer.finish(Duration::from_secs(120));
    let seen = peer.seen.join("\n");
    assert_eq!(code, Some(0), "cyclone peer failed:\n{seen}");
    let steps: Vec<Value> = peer.values("step");
    assert_eq!(steps.len(), 5, "{seen}");
    let expected = dynamic_carries();
    let omegas = static_omegas();
    let answers = steps.iter().zip(PAPER_DRAG_FT).zip(&expected).zip(&omegas);
    for (k, (((s, d), want), omega2)) in answers.enumerate() {
        assert_eq!(s["state"]["converged"], true, "{s}");
        assert_eq!(s["state"]["method"], "static", "{s}");
        assert_eq!(s["state"]["stiffness_positive_definite"], true, "{s}");
        // The first step commands the lengths the node started settled at: nothing to solve.
        let iterations = s["state"]["static_iterations"].as_u64();
        assert!(iterations.is_some_and(|n| n > 0 || k == 0), "{s}");
        let got2 = s["state"]["smallest_omega_squared"]
            .as_f64()
            .unwrap_or(f64::NAN);
        assert!(
            (got2 - omega2).abs() <= SAME_OMEGA2 * omega2,
            "smallest omega^2 at {d} ft: {got2} 1/s^2 in state, {omega2} in process"
        );
        assert!((s["drag"].as_f64().unwrap_or(0.0) - ft(d)).abs() < 1e-12);
        let got = s["carry_angle"].as_f64().unwrap_or(f64::NAN).to_degrees();
        assert!(
            (got - want).abs() < SAME_CARRY_DEG,
            "carry at {d} ft: static engine {got}°, dynamic {want}°"
        );
        eprintln!(
            "{d} ft: carry {got:.6}° (dynamic {want:.6}°, difference {:.1e}°), engine {:.1} ms, \
             peer latency {:.1} ms",
            (got - want).abs(),
            s["state"]["wall_time"].as_f64().unwrap_or(f64::NAN) * 1e3,
            s["latency"].as_f64().unwrap_or(f64::NAN) * 1e3
        );
    }
    let reply = &peer.values("reply")[0];
    assert_eq!(reply["state"]["converged"], true, "{seen}");
    let asked = reply["state"]["carry_angle"].as_f64().unwrap_or(f64::NAN);
    assert!(
        (asked.to_degrees() - expected[2]).abs() < SAME_CARRY_DEG,
        "~/settle at 14.1 ft: {}° vs {}°",
        asked.to_degrees(),
        expected[2]
    );
}
