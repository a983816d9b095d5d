//! The shipped rig with no bodies, `config/hanging-line.yaml` (one 3.5 m line between (0, 0, 0)
//! and (3, 0, 1) m, EA 89 kN, 0.0675 kg/m, 20 beads), loaded from its file and settled by both
//! methods as `dragline settle` runs them (`answer::settle`), against Irvine's analytic elastic
//! catenary (`dragline::catenary`).
//!
//! The end tension of the bead model is the support load: the end element's force on the
//! machine point plus the half element's weight w·Le/2 that the machine carries, as a vector sum
//! (as in `tests/engine_catenary.rs`); that is what compares with Irvine's T_A and T_B.
//!
//! Tolerance: measured at 20 beads, both ends carry less than Irvine's, by 5.44e-4 (A, the low
//! end: 1.374210 N against 1.374959 N) and 4.63e-4 (B: 2.035952 N against 2.036895 N) relative,
//! the same to 1e-8 for both methods (7e-9 apart: the static solve's residual is 1e-10 of the
//! weight, the dynamic settle's rest tolerance 1e-8). That difference is the bead model's
//! lumping error, second order in the element length (it quarters as the beads double,
//! `tests/engine_catenary.rs`), not the solvers'. 6e-4 relative is asserted, just above the
//! larger of the two; the methods are held to each other at 1e-7.
//!
//! Run with `--nocapture` to see the figures.

use dragline::answer;
use dragline::catenary::{self, ElasticCatenary};
use dragline::rig::{load_rig_file, RigSpec};
use dragline::settle::{find_preset, Command, Equilibrium, Method};
use nalgebra::Vector3;
use std::path::Path;

/// Largest relative difference of either end tension from Irvine's at 20 beads.
const TOLERANCE: f64 = 6e-4;
/// Largest relative difference of either end tension between the two methods.
const METHODS_AGREE: f64 = 1e-7;

fn rig() -> RigSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("config/hanging-line.yaml");
    load_rig_file(&path).expect("config/hanging-line.yaml loads")
}

/// The line settled by `method` from its slack start, as `dragline settle` does.
fn settle(method: Method) -> Equilibrium {
    let rig = rig();
    let preset = find_preset(&rig, None).expect("the rig's default preset");
    // Nothing is reeled: the commanded lengths are not used (0 m, as the command line sends).
    let cmd = Command {
        hoist_length_m: 0.0,
        drag_length_m: 0.0,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let eq = answer::settle(rig, preset, &cmd, method, 60.0, &|_| {}).expect("a valid command");
    assert!(
        eq.report.converged,
        "{method:?}: not at rest: {:?}",
        eq.report
    );
    assert!(eq.unreachable.is_none(), "{method:?}: {:?}", eq.unreachable);
    assert!(eq.pose.bucket.is_none() && eq.pose.carry_angle_rad.is_none());
    eq
}

/// Irvine's catenary for the file's line.
fn irvine(rig: &RigSpec) -> ElasticCatenary {
    let (a, b) = (
        rig.machine.points[0].position_m,
        rig.machine.points[1].position_m,
    );
    let line = &rig.ropes[0];
    let dragline::rig::RopeLength::Fixed { length_m } = line.length else {
        panic!("the line has a fixed length");
    };
    let w = line.mass_per_length_kg_m * rig.gravity_m_s2;
    catenary::solve(
        (b - a).xy().norm(),
        b.z - a.z,
        length_m,
        line.ea_static_n,
        w,
    )
    .expect("Irvine's catenary solves")
}

/// The support loads at the two ends (N): each machine point's pull plus the half element's
/// weight it carries.
fn support_tensions(rig: &RigSpec, eq: &Equilibrium) -> [f64; 2] {
    let line = &rig.ropes[0];
    let le = eq.pose.segments[0].unstretched_length_m / (line.particles + 1) as f64;
    let half = Vector3::new(
        0.0,
        0.0,
        -0.5 * line.mass_per_length_kg_m * le * rig.gravity_m_s2,
    );
    let support = |i: usize| (Vector3::from(eq.pose.machine[i].force_n) + half).norm();
    [support(0), support(1)]
}

#[test]
fn both_methods_match_irvines_end_tensions_within_the_lumping_error() {
    let rig = rig();
    let c = irvine(&rig);
    let exact = [c.tension_a_n(), c.tension_b_n()];
    println!(
        "Irvine: H {:.9} N, T_A {:.9} N, T_B {:.9} N, sag {:.6} m",
        c.horizontal_tension_n,
        exact[0],
        exact[1],
        c.sag_at_midspan_m()
    );
    let mut found = Vec::new();
    for method in [Method::Static, Method::Dynamic] {
        let eq = settle(method);
        let t = support_tensions(&rig, &eq);
        let e = [0, 1].map(|i| (t[i] - exact[i]) / exact[i]);
        println!(
            "{method:?}: T_A {:.9} N ({:+.3e} rel), T_B {:.9} N ({:+.3e} rel); wall {:.4} s, \
             residual {:.2e} of the weight",
            t[0], e[0], t[1], e[1], eq.report.wall_time_s, eq.report.motion.force_residual
        );
        for (end, err) in ["A", "B"].iter().zip(e) {
            assert!(err.abs() < TOLERANCE, "{method:?}: T_{end} off by {err:e}");
        }
        found.push(t);
    }
    for i in 0..2 {
        let d = (found[0][i] - found[1][i]).abs() / exact[i];
        assert!(d < METHODS_AGREE, "the methods differ by {d:e} at end {i}");
    }
}
