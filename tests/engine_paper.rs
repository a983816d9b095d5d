//! The paper's example manoeuvre on the reference rig (docs/model.md §8): hoist 26.25 ft held, drag
//! 15.1 → 13.1 ft by 0.5 ft, each move in 1 s then held 10 s.

use dragline::rig::reference_rig;
use dragline::settle::maneuver::{
    paper_start, run_paper, HoldResult, PAPER_CARRY_DEG, PAPER_DRAG_M,
};
use dragline::settle::{find_preset, Simulator};
use std::sync::OnceLock;

/// Run the manoeuvre with `preset` (`None`: the rig's default), from a state settled with the
/// default preset. Returns the initial hold and the four after it.
fn run(preset: Option<&str>) -> (HoldResult, Vec<HoldResult>) {
    let rig = reference_rig();
    let chosen = find_preset(&rig, preset).expect("preset");
    let mut sim = Simulator::with_preset_name(rig, None, &paper_start()).expect("simulator");
    let first = sim.settle();
    assert!(first.converged, "initial settle: {first:?}");
    let eq = sim.equilibrium();
    let start = HoldResult::of(&eq, PAPER_DRAG_M[0], first.time_to_rest_after_move_s);
    sim.set_preset(chosen);
    let holds = run_paper(&mut sim, 1.0, |_, _| true).expect("manoeuvre");
    (start, holds)
}

/// The manoeuvre with the rig's default preset ([`run`]`(None)`), run once and shared by the
/// tests that need it.
fn default_run() -> &'static (HoldResult, Vec<HoldResult>) {
    static DEFAULT: OnceLock<(HoldResult, Vec<HoldResult>)> = OnceLock::new();
    DEFAULT.get_or_init(|| run(None))
}

fn boom_distance(cg: &[f64; 3]) -> f64 {
    let boom = reference_rig().machine.points[0].position_m;
    ((cg[0] - boom.x).powi(2) + (cg[1] - boom.y).powi(2) + (cg[2] - boom.z).powi(2)).sqrt()
}

fn table(name: &str, start: &HoldResult, holds: &[HoldResult]) {
    println!("{name}: drag (ft), carry (deg), paper (deg), CG x, z (m), |CG - boom point| (m), rest after move");
    for (i, h) in std::iter::once(start).chain(holds).enumerate() {
        println!(
            "  {:5.2}  {:8.2}  {:5.0}  {:.4}, {:.4}  {:.4}  {:?}",
            h.drag_m / 0.3048,
            h.carry_deg,
            PAPER_CARRY_DEG[i],
            h.bucket_cg_m[0],
            h.bucket_cg_m[2],
            boom_distance(&h.bucket_cg_m),
            h.time_to_rest_s
        );
    }
}

/// With the project's default preset: lip down at the longest drag, carry rising
/// monotonically, the bucket closer to the boom point at every step, lateral offset < 1 cm,
/// every rope taut, and at rest (strict criterion, f_T = 0) within 3 s after each move.
#[test]
fn default_preset_follows_the_paper() {
    let (start, holds) = default_run();
    table("project preset", start, holds);
    assert!(
        start.carry_deg < -45.0,
        "lip down at 15.1 ft: {}",
        start.carry_deg
    );
    let all: Vec<&HoldResult> = std::iter::once(start).chain(holds).collect();
    for w in all.windows(2) {
        assert!(
            w[1].carry_deg > w[0].carry_deg + 1.0,
            "carry must rise: {} then {}",
            w[0].carry_deg,
            w[1].carry_deg
        );
        assert!(
            boom_distance(&w[1].bucket_cg_m) < boom_distance(&w[0].bucket_cg_m),
            "the bucket must move toward the boom point"
        );
        assert!(
            w[1].bucket_cg_m[0] < w[0].bucket_cg_m[0],
            "the bucket CG must move in toward the machine"
        );
    }
    for h in &all {
        assert!(
            h.max_lateral_m < 0.01,
            "lateral offset {} m",
            h.max_lateral_m
        );
        assert!(
            h.min_tension_n > 0.0,
            "a rope went slack: min tension {} N",
            h.min_tension_n
        );
    }
    // The aim: at rest within 3 s of simulated time after each move. Measured 2.86,
    // 2.25, 2.31, 2.73 s with the project preset (the crossing term; 3.6-6.6 s with linear
    // damping alone, docs/results.md "Time to rest after the paper's moves"). (After the
    // accepted rest the hold goes on at f_T = 0, undamped: a residual just under the bound may
    // beat back above it, and the controller then damps again.)
    for (i, h) in holds.iter().enumerate() {
        let t = h.time_to_rest_s.expect("at rest within the hold");
        assert!(t < 3.0, "time to rest after move {} {t} s", i + 1);
    }
}

/// The paper's headline: with its Table 3 preset the bucket is at rest (the strict criterion,
/// f_T = 0) before each 10 s hold ends, on the equilibrium the project preset finds (0.1 mm,
/// 0.01 deg), and without artificial loads it is still swinging (off by more than 3 mm or
/// 0.3 deg, and not at rest). Table 3's friction floors (0.168 N on the bucket, 2e-3 of the rig
/// weight) would hold the bucket off its equilibrium at f_T = 1; the preset's `tracking`
/// release lowers f_T with the residual so no floor outlasts the swing it brakes (measured
/// 8.55, 7.64, 7.55, 7.73 s; docs/limitations.md).
#[test]
fn table3_settles_within_the_hold_and_no_load_does_not() {
    let (_, reference) = default_run();
    let (s1, paper) = run(Some("paper"));
    let (s2, none) = run(Some("none"));
    table("paper Table 3", &s1, &paper);
    table("no artificial load", &s2, &none);
    for ((r, p), n) in reference.iter().zip(&paper).zip(&none) {
        let dist = |a: &HoldResult| {
            ((a.bucket_cg_m[0] - r.bucket_cg_m[0]).powi(2)
                + (a.bucket_cg_m[2] - r.bucket_cg_m[2]).powi(2))
            .sqrt()
        };
        let dp = dist(p);
        let ap = (p.carry_deg - r.carry_deg).abs();
        let dn = dist(n);
        let an = (n.carry_deg - r.carry_deg).abs();
        println!("drag {:.4} m: Table 3 off by {dp:.2e} m, {ap:.2e} deg; none off by {dn:.2e} m, {an:.3} deg", r.drag_m);
        assert!(
            dp < 1e-4 && ap < 0.01,
            "Table 3 off the equilibrium at the end of the hold: {dp} m, {ap} deg"
        );
        let t = p.time_to_rest_s.expect("Table 3 at rest within the hold");
        assert!(t < 10.0, "Table 3 time to rest after the move {t} s");
        assert!(
            dn > 3e-3 || an > 0.3,
            "no-load case settled, contrary to the paper: {dn} m, {an} deg"
        );
        assert!(
            n.time_to_rest_s.is_none() && !n.at_rest_at_end,
            "no-load case at rest"
        );
    }
}
