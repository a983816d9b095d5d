//! Dynamic relaxation (`statics::relax`, docs/model.md §10) against the static solver on the
//! reference rig: the paper example's 0.5 ft drag step (hoist 26.25 ft, drag 14.6 → 14.1 ft).

use dragline::model::{Drive, System};
use dragline::rig::reference_rig;
use dragline::statics::relax::fictitious_masses;
use dragline::statics::{
    relax, relax_cold, relax_then_solve, solve, solve_cold, Config, Damping, Equations, Placement,
    RelaxOptions, StaticError, StaticOptions, StaticSolution,
};
use nalgebra::DMatrix;
use std::time::Instant;

const FT: f64 = 0.3048;
const HOIST_FT: f64 = 26.25;

/// The rig held at the hoist length and drag `drag_ft`, azimuth 0.
fn drive(sys: &System, drag_ft: f64) -> Drive {
    sys.held(HOIST_FT * FT, drag_ft * FT, 0.0)
}

/// Largest distance (m) between the same point of a body in two configurations, over every
/// point within the body's radius (|Δcg| + angle·radius bounds it), and largest sheave split
/// difference (m).
fn gap(sys: &System, a: &Config, b: &Config) -> (f64, f64) {
    let mut pos: f64 = 0.0;
    for (k, body) in sys.bodies.iter().enumerate() {
        let moved = (a.body_cg_m[k] - b.body_cg_m[k]).norm()
            + a.world_from_body[k].angle_to(&b.world_from_body[k]) * body.radius_m;
        pos = pos.max(moved);
    }
    let split = a
        .sheave_split_m
        .iter()
        .zip(&b.sheave_split_m)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    (pos, split)
}

/// The equilibria at 14.6 ft (cold) and at 14.1 ft (warm from it), by the static solver.
fn step(sys: &System) -> (StaticSolution, StaticSolution) {
    let opts = StaticOptions::default();
    let long = solve_cold(sys, &drive(sys, 14.6), &opts).expect("cold solve");
    let short = solve(sys, &drive(sys, 14.1), &long.state, &opts).expect("warm solve");
    (long, short)
}

/// Relaxed to 1e-7 of the weight (the static equations' residual, and the dynamic model's own
/// loads below the rest criterion, 1e-6), every point of every body sits within 1e-6 m of the
/// static solution.
/// The softest mode of the rig is about 25 N/m against a weight of 77 N, so 1e-6 of the
/// weight alone would leave them up to about 3e-6 m off.
#[test]
fn warm_step_relaxes_to_the_static_solution() {
    let sys = System::new(&reference_rig(), None);
    let (long, short) = step(&sys);
    let d = drive(&sys, 14.1);
    let opts = RelaxOptions {
        tolerance: 1e-7,
        ..RelaxOptions::default()
    };
    let t = Instant::now();
    let dr = relax(&sys, &d, &long.state, &opts).expect("relaxation");
    let (pos, split) = gap(&sys, &dr.config, &short.config);
    println!(
        "{} steps, {} peaks, residual {:.1e} at {}, {:.0} ms; off by {pos:.1e} m, split \
         {split:.1e} m",
        dr.steps,
        dr.peaks,
        dr.residual,
        dr.worst_mass,
        t.elapsed().as_secs_f64() * 1e3
    );
    assert!(dr.residual <= 1e-7, "residual {:e}", dr.residual);
    let mut sc = sys.scratch();
    sys.pose(&d, &dr.state, &mut sc);
    let loads = sys.motion(&dr.state, &sc).force_residual;
    assert!(loads < 1e-6, "System::motion residual {loads:e}");
    assert!(
        pos < 1e-6 && split < 1e-6,
        "off by {pos:e} m, split {split:e} m"
    );
    assert!(!dr.at_stop.iter().any(|&s| s));
    assert_eq!(dr.history.len(), dr.peaks + 1);
}

/// Relaxed loosely (1e-3 of the weight), Newton finishes in a few iterations on the exact
/// static solution.
#[test]
fn loose_relaxation_then_newton_gives_the_static_solution() {
    let sys = System::new(&reference_rig(), None);
    let (long, short) = step(&sys);
    let opts = RelaxOptions {
        tolerance: 1e-3,
        ..RelaxOptions::default()
    };
    let (dr, sol) = relax_then_solve(
        &sys,
        &drive(&sys, 14.1),
        &long.state,
        &opts,
        &StaticOptions::default(),
    )
    .expect("relaxation and Newton");
    println!(
        "{} steps, then {} Newton iterations {:?}",
        dr.steps, sol.iterations, sol.phases
    );
    assert!(dr.residual <= 1e-3);
    assert!(sol.residual <= StaticOptions::default().tolerance);
    let (pos, split) = gap(&sys, &sol.config, &short.config);
    assert!(pos < 1e-9 && split < 1e-9, "{pos:e} m, split {split:e} m");
}

/// The other damping and placements reach rest too (a loose tolerance, to keep the test short).
#[test]
fn every_damping_and_placement_reaches_rest() {
    let sys = System::new(&reference_rig(), None);
    let (long, _) = step(&sys);
    let d = drive(&sys, 14.1);
    for damping in [Damping::Kinetic, Damping::Viscous] {
        for placement in [Placement::Never, Placement::AtPeaks, Placement::EveryStep] {
            let opts = RelaxOptions {
                tolerance: 1e-2,
                damping,
                placement,
                ..RelaxOptions::default()
            };
            let dr = relax(&sys, &d, &long.state, &opts).expect("relaxation");
            println!("{damping:?} {placement:?}: {} steps", dr.steps);
            assert!(dr.residual <= 1e-2);
        }
    }
}

/// From the slack start (loosely: the cold path is the longest).
#[test]
fn cold_relaxation_falls_taut() {
    let sys = System::new(&reference_rig(), None);
    let d = drive(&sys, 14.6);
    let opts = RelaxOptions {
        tolerance: 1e-2,
        ..RelaxOptions::default()
    };
    let dr = relax_cold(&sys, &d, &opts).expect("cold relaxation");
    let sol = solve(&sys, &d, &dr.state, &StaticOptions::default()).expect("Newton");
    let cold = solve_cold(&sys, &d, &StaticOptions::default()).expect("cold solve");
    println!("{} steps; Newton {:?}", dr.steps, sol.phases);
    assert!(gap(&sys, &sol.config, &cold.config).0 < 1e-9);
}

/// The Gershgorin masses bound every mode: the eigenvalues of M⁻¹K (K = −J) at the
/// equilibrium are real and within (0, 2] for λ = 1, so leapfrog with Δt = 1 is stable. The
/// slowest mode is what makes the relaxation long.
#[test]
fn fictitious_masses_bound_every_mode() {
    let sys = System::new(&reference_rig(), None);
    let (_, short) = step(&sys);
    let eq = Equations::new(&sys, &drive(&sys, 14.1));
    let m = fictitious_masses(&eq, &short.config, &RelaxOptions::default());
    let j = eq.jacobian(&short.config);
    let n = j.nrows();
    let a = DMatrix::from_fn(n, n, |r, c| -j[(r, c)] / m[r]);
    let ev = a.complex_eigenvalues();
    let imag = ev.iter().map(|c| c.im.abs()).fold(0.0, f64::max);
    let lo = ev.iter().map(|c| c.re).fold(f64::INFINITY, f64::min);
    let hi = ev.iter().map(|c| c.re).fold(0.0, f64::max);
    println!(
        "M⁻¹K: {n} modes, eigenvalues {lo:.2e} to {hi:.3} (ratio {:.1e}), slowest period {:.0} \
         steps",
        hi / lo,
        2.0 * std::f64::consts::PI / lo.sqrt()
    );
    assert!(imag < 1e-9 * hi, "complex modes: {imag:e}");
    assert!(lo > 0.0 && hi <= 2.0, "{lo:e} to {hi:e}");
}

#[test]
fn bad_guesses_are_refused() {
    let sys = System::new(&reference_rig(), None);
    let d = drive(&sys, 14.6);
    let opts = RelaxOptions::default();
    assert!(matches!(
        relax(&sys, &d, &[0.0; 3], &opts),
        Err(StaticError::GuessLength { .. })
    ));
    let mut y = dragline::model::initial::slack_state(&sys, &d);
    y[0] = f64::NAN;
    assert!(matches!(
        relax(&sys, &d, &y, &opts),
        Err(StaticError::NonFiniteGuess { .. })
    ));
    let few = RelaxOptions {
        max_steps: 10,
        ..opts
    };
    assert!(matches!(
        relax_cold(&sys, &d, &few),
        Err(StaticError::NotConverged { .. })
    ));
}
