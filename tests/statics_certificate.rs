//! The rest certificate (`statics::certify`, docs/model.md §11) against the settle loop's
//! real-mass rest hold, on the reference rig.
//!
//! - At every point of the paper's example (hoist 26.25 ft, at azimuth 0 and 0.7 rad) and of
//!   the pose chart's three cycles (hoist 31, 28.8, 26.9 ft; drag 11 to 15 ft by 0.25 ft), each
//!   solved by the static path warm along its sweep: the rig's 0.1 s hold (f_T = 0) and the
//!   certificate give the same verdict on the solved state, and an accepted one has a positive
//!   smallest ω² (1/s²). The certificate's wall time is printed.
//!
//! The certificate's eigenvalue is checked against a dense eigensolve in
//! `src/statics/certificate.rs`.

mod common;

use common::paper::{ft, PAPER_DRAG_FT, PAPER_HOIST_FT};
use dragline::rig::reference_rig;
use dragline::settle::{Command, RestCheck, Simulator};
use dragline::statics::{certify, StaticOptions};
use std::time::Instant;

fn cmd(hoist_m: f64, drag_m: f64, azimuth_rad: f64) -> Command {
    Command {
        hoist_length_m: hoist_m,
        drag_length_m: drag_m,
        boom_azimuth_rad: azimuth_rad,
        payload: None,
    }
}

/// A sweep along `drags_m`, warm from point to point: at each, the static solution is held
/// for the rig's 0.1 s and certified. Returns the disagreements and the number of points.
fn sweep(hoist_m: f64, drags_m: &[f64], azimuth_rad: f64) -> (Vec<String>, usize) {
    let first = cmd(hoist_m, drags_m[0], azimuth_rad);
    let mut sim = Simulator::with_preset_name(reference_rig(), None, &first).expect("simulator");
    let opts = StaticOptions::default();
    let mut bad = Vec::new();
    let mut n = 0;
    for (k, &d) in drags_m.iter().enumerate() {
        let c = cmd(hoist_m, d, azimuth_rad);
        if k > 0 {
            sim.command(&c).expect("command");
        }
        let at = format!("hoist {hoist_m:.4} m drag {d:.4} m azimuth {azimuth_rad}");
        if !sim.place_static_with(&opts, RestCheck::Hold) {
            bad.push(format!("{at}: no static solution"));
            sim.settle();
            continue;
        }
        let solved = sim.state().to_vec();
        let tol = sim.settle_spec().rest_force_residual;
        let t = Instant::now();
        let cert = certify(&sim.sys, &sim.current_drive(), &solved, tol).expect("certify");
        let us = t.elapsed().as_secs_f64() * 1e6;
        let hold = sim.hold_rest();
        n += 1;
        println!(
            "{at}: hold {hold}, certificate {} (residual {:.1e} at {}, ω²min {:?} 1/s²) in \
             {us:.0} µs",
            cert.at_rest(),
            cert.residual,
            cert.worst_mass,
            cert.smallest_eigenvalue_s2
        );
        if hold != cert.at_rest() {
            bad.push(format!("{at}: hold {hold} but certificate {cert:?}"));
        }
        if cert.at_rest() && !cert.smallest_eigenvalue_s2.is_some_and(|w| w > 0.0) {
            bad.push(format!("{at}: no positive ω²: {cert:?}"));
        }
        if !hold {
            sim.settle();
        }
    }
    (bad, n)
}

fn check((bad, n): (Vec<String>, usize), want: usize) {
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert_eq!(n, want, "points compared");
}

fn chart_drags() -> Vec<f64> {
    (0..=16).map(|k| ft(11.0 + 0.25 * k as f64)).collect()
}

#[test]
fn certificate_agrees_with_the_hold_on_the_paper_example() {
    let drags: Vec<f64> = PAPER_DRAG_FT.iter().map(|&d| ft(d)).collect();
    check(sweep(ft(PAPER_HOIST_FT), &drags, 0.0), 5);
    check(sweep(ft(PAPER_HOIST_FT), &drags, 0.7), 5);
}

#[test]
fn certificate_agrees_with_the_hold_on_chart_cycle_i() {
    check(sweep(ft(31.0), &chart_drags(), 0.0), 17);
}

#[test]
fn certificate_agrees_with_the_hold_on_chart_cycle_ii() {
    check(sweep(ft(28.8), &chart_drags(), 0.0), 17);
}

#[test]
fn certificate_agrees_with_the_hold_on_chart_cycle_iii() {
    check(sweep(ft(26.9), &chart_drags(), 0.0), 17);
}
