//! Rated loads and the tight line on the reference rig, against independent truth:
//! - the load rates from the equilibrium's tangent against central differences of two warm
//!   static solves 0.1 mm either side (relative 1e-3 of the rate, or 1e-3 N/m);
//! - the margin by continuation against a brute-force sweep of static settles along the length
//!   in 5 mm steps (the crossing within one step of the sweep's first point past the rating);
//! - a command past a rating says which segment, with margin 0.

use dragline::model::System;
use dragline::rig::{reference_rig, Reel, RigSpec};
use dragline::statics::{
    element_tensions, segment_tensions, solve, solve_cold, Equations, StaticOptions,
};
use dragline::tight_line::{assess, margin, MarginEnd, MarginOptions};
use std::time::Instant;

mod common;
use common::paper::ft;

/// Static equilibrium at commanded (hoist, drag) from a guess (cold without).
fn equilibrium(sys: &System, hoist_m: f64, drag_m: f64, guess: Option<&[f64]>) -> Vec<f64> {
    let d = sys.held(hoist_m, drag_m, 0.0);
    let o = StaticOptions::default();
    match guess {
        Some(g) => solve(sys, &d, g, &o),
        None => solve_cold(sys, &d, &o),
    }
    .expect("static solve")
    .state
}

/// Largest element tension of each segment (N).
fn loads(sys: &System, hoist_m: f64, drag_m: f64, y: &[f64]) -> Vec<f64> {
    let d = sys.held(hoist_m, drag_m, 0.0);
    let eq = Equations::new(sys, &d);
    segment_tensions(&element_tensions(&eq, &eq.read(y)))
        .iter()
        .map(|t| t.max_n)
        .collect()
}

/// Highest ratio of load to rating at an equilibrium.
fn highest_ratio(rig: &RigSpec, sys: &System, hoist_m: f64, drag_m: f64, y: &[f64]) -> f64 {
    loads(sys, hoist_m, drag_m, y)
        .iter()
        .zip(&sys.segments)
        .filter_map(|(l, s)| {
            let r = rig.ropes[rig.rope_index(&s.name)?].rated_load_n?;
            Some(l / r)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn load_rates_agree_with_differences_of_two_solves() {
    let rig = reference_rig();
    let sys = System::new(&rig, None);
    let h = 1e-4;
    for (hoist, drag) in [
        (ft(26.9), ft(12.0)),
        (ft(26.25), ft(14.6)),
        (ft(31.0), ft(13.0)),
    ] {
        let y = equilibrium(&sys, hoist, drag, None);
        let t = assess(&rig, &sys, &sys.held(hoist, drag, 0.0), &y).expect("assess");
        let fd = |dh: f64, dd: f64| {
            let yp = equilibrium(&sys, hoist + dh, drag + dd, Some(&y));
            let ym = equilibrium(&sys, hoist - dh, drag - dd, Some(&y));
            let (lp, lm) = (
                loads(&sys, hoist + dh, drag + dd, &yp),
                loads(&sys, hoist - dh, drag - dd, &ym),
            );
            lp.iter()
                .zip(&lm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect::<Vec<f64>>()
        };
        let (fd_hoist, fd_drag) = (fd(h, 0.0), fd(0.0, h));
        for (i, s) in t.segments.iter().enumerate() {
            for (what, got, want) in [
                ("hoist", s.rate_hoist_n_per_m, fd_hoist[i]),
                ("drag", s.rate_drag_n_per_m, fd_drag[i]),
            ] {
                assert!(
                    (got - want).abs() <= 1e-3 * want.abs() + 1e-3,
                    "{} at hoist {hoist} drag {drag}: d load/d {what} {got} N/m by the tangent, \
                     {want} N/m by two solves",
                    s.name
                );
            }
        }
        println!(
            "hoist {hoist:.4} drag {drag:.4}: largest {} {:.1} N ({:.2}× weight), d/dhoist {:.1} \
             N/m, d/ddrag {:.1} N/m",
            t.largest_segment,
            t.largest_load_n,
            t.load_factor,
            t.largest_rate_hoist_n_per_m,
            t.largest_rate_drag_n_per_m
        );
    }
}

/// The first commanded length (reeling in from `from_m` by `step_m`) whose equilibrium passes
/// a rating, by a sweep of static solves each warm from the last.
fn sweep_first_over(rig: &RigSpec, sys: &System, reel: Reel, hoist: f64, drag: f64) -> f64 {
    let step = 0.005;
    let mut y = equilibrium(sys, hoist, drag, None);
    for k in 1..2000 {
        let s = k as f64 * step;
        let (h, d) = match reel {
            Reel::Hoist => (hoist - s, drag),
            Reel::Drag => (hoist, drag - s),
        };
        y = equilibrium(sys, h, d, Some(&y));
        if highest_ratio(rig, sys, h, d, &y) >= 1.0 {
            return s;
        }
    }
    panic!("no rating reached");
}

#[test]
fn margin_matches_a_sweep_of_settles() {
    let rig = reference_rig();
    let sys = System::new(&rig, None);
    for (reel, hoist, drag) in [
        (Reel::Drag, ft(26.9), ft(13.0)),
        (Reel::Drag, ft(28.8), ft(14.0)),
        (Reel::Hoist, ft(27.5), ft(11.5)),
    ] {
        let y = equilibrium(&sys, hoist, drag, None);
        let t0 = Instant::now();
        let m = margin(
            &rig,
            &sys,
            (hoist, drag, 0.0),
            &y,
            reel,
            &MarginOptions::default(),
        );
        let took = t0.elapsed().as_secs_f64();
        let swept = sweep_first_over(&rig, &sys, reel, hoist, drag);
        println!(
            "{reel:?} from hoist {hoist:.4} drag {drag:.4}: margin {:.5} m ({:?}, {:?}, {} \
             solves, {:.1} ms), sweep passes the rating at {swept:.3} m",
            m.margin_m,
            m.end,
            m.segment,
            m.solves,
            took * 1e3
        );
        assert_eq!(m.end, MarginEnd::Rating, "{m:?}");
        assert!(
            m.margin_m <= swept && m.margin_m > swept - 0.005,
            "margin {} m, sweep {swept} m",
            m.margin_m
        );
        // At the crossing the highest ratio is 1.
        let (h, d) = match reel {
            Reel::Hoist => (m.to_length_m, drag),
            Reel::Drag => (hoist, m.to_length_m),
        };
        let yc = equilibrium(&sys, h, d, None);
        let r = highest_ratio(&rig, &sys, h, d, &yc);
        assert!((r - 1.0).abs() < 1e-5, "ratio {r} at the crossing");
    }
}

#[test]
fn past_a_rating_is_named_with_no_margin() {
    let rig = reference_rig();
    let sys = System::new(&rig, None);
    let (hoist, drag) = (ft(26.9), ft(11.0));
    let y = equilibrium(&sys, hoist, drag, None);
    let t = assess(&rig, &sys, &sys.held(hoist, drag, 0.0), &y).expect("assess");
    let over = t.over_rating().expect("over a rating");
    assert_eq!(over.segment, "hoist_rope");
    assert!(
        over.load_n > 3000.0 && over.rated_load_n == 1500.0,
        "{over:?}"
    );
    assert!(t.tight && t.load_factor > 30.0, "{t:?}");
    let m = margin(
        &rig,
        &sys,
        (hoist, drag, 0.0),
        &y,
        Reel::Drag,
        &MarginOptions::default(),
    );
    assert_eq!(m.end, MarginEnd::OverNow);
    assert_eq!(m.margin_m, 0.0);
    assert_eq!(m.segment.as_deref(), Some("hoist_rope"));
    // Hanging: far from the tight line.
    let (hoist, drag) = (ft(26.25), ft(15.1));
    let y = equilibrium(&sys, hoist, drag, None);
    let t = assess(&rig, &sys, &sys.held(hoist, drag, 0.0), &y).expect("assess");
    assert!(!t.tight && t.load_factor < 2.0, "{t:?}");
    assert!(t.over_rating().is_none());
}

/// With ratings no load reaches, the drag margin runs to where the rig stops: its lower limit,
/// or a state it cannot take; an unrated rig has no margin.
#[test]
fn without_a_reachable_rating_the_margin_ends_at_the_limit_or_the_rig() {
    let mut rig = reference_rig();
    for r in &mut rig.ropes {
        r.rated_load_n = r.rated_load_n.map(|x| x * 1e4);
    }
    let sys = System::new(&rig, None);
    let (hoist, drag) = (ft(31.0), ft(13.0));
    let y = equilibrium(&sys, hoist, drag, None);
    let m = margin(
        &rig,
        &sys,
        (hoist, drag, 0.0),
        &y,
        Reel::Drag,
        &MarginOptions::default(),
    );
    println!("{m:?}");
    let lo = rig.limits.drag_length_m.expect("drag limits")[0];
    match m.end {
        MarginEnd::Limit => assert!((m.to_length_m - lo).abs() < 1e-12, "{m:?}"),
        MarginEnd::Unreachable => {
            let why = m.reason.as_deref().unwrap_or("");
            assert!(why.contains("unreachable"), "{m:?}");
            assert!(m.to_length_m > lo && m.margin_m > 0.0, "{m:?}");
        }
        _ => panic!("expected the limit or the rig's end: {m:?}"),
    }
    for r in &mut rig.ropes {
        r.rated_load_n = None;
    }
    let m = margin(
        &rig,
        &sys,
        (hoist, drag, 0.0),
        &y,
        Reel::Drag,
        &MarginOptions::default(),
    );
    assert_eq!(m.end, MarginEnd::Unrated);
    assert!(
        m.reason.as_deref().unwrap_or("").contains("rated_load"),
        "{m:?}"
    );
}
