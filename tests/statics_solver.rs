//! The static solver on its own (no dynamic settle): the cold path, warm starts along a sweep,
//! the symmetries and balances any equilibrium must show, the sheave stops, and the errors.

use dragline::model::{Drive, System};
use dragline::rig::{reference_rig, Payload, RigSpec, RopeLength};
use dragline::settle::{Command, Simulator};
use dragline::statics::{
    solve, solve_cold, solve_from, StaticError, StaticOptions, StaticSolution,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::time::Instant;

const HOIST_OFFSET_M: f64 = 6.858;
const DRAG_OFFSET_M: f64 = 0.24384;
const FT: f64 = 0.3048;

fn drive(hoist_m: f64, drag_m: f64, azimuth_rad: f64) -> Drive {
    Drive {
        hoist_free_m: hoist_m - HOIST_OFFSET_M,
        drag_free_m: drag_m - DRAG_OFFSET_M,
        azimuth_rad,
        ..Drive::default()
    }
}

/// Residual (System::loads), vertical and horizontal balance (System::pose) of a state.
fn independent(sys: &System, d: &Drive, y: &[f64]) -> (f64, f64, f64) {
    let mut sc = sys.scratch();
    let pose = sys.pose(d, y, &mut sc);
    (
        sys.motion(y, &sc).force_residual,
        pose.balance.vertical_error.abs(),
        pose.balance.horizontal_error,
    )
}

fn assert_equilibrium(sys: &System, d: &Drive, sol: &StaticSolution, what: &str) {
    let (r, v, h) = independent(sys, d, &sol.state);
    assert!(sol.residual < 1e-9, "{what}: residual {:e}", sol.residual);
    assert!(r < 1e-9, "{what}: System::loads residual {r:e}");
    assert!(
        v < 1e-9 && h < 1e-9,
        "{what}: balance {v:e} vertical, {h:e} horizontal"
    );
}

/// Largest position (m) and attitude (deg) difference of two states.
fn difference(sys: &System, a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut pos: f64 = 0.0;
    let mut ang: f64 = 0.0;
    for s in &sys.strands {
        for i in 0..s.particles {
            let o = s.bead_offset + 6 * i;
            pos = pos.max(Vector3::from_fn(|c, _| a[o + c] - b[o + c]).norm());
        }
    }
    for k in 0..sys.bodies.len() {
        let o = sys.body_offset + 13 * k;
        pos = pos.max(Vector3::from_fn(|c, _| a[o + c] - b[o + c]).norm());
        let q = |y: &[f64]| {
            UnitQuaternion::from_quaternion(Quaternion::new(y[o + 6], y[o + 7], y[o + 8], y[o + 9]))
        };
        ang = ang.max(q(a).angle_to(&q(b)).to_degrees());
    }
    (pos, ang)
}

#[test]
fn cold_solves_of_the_paper_example_are_equilibria() {
    let sys = System::new(&reference_rig(), None);
    let opts = StaticOptions::default();
    for drag in [4.60248, 4.45008, 4.29768, 4.14528, 3.99288] {
        let d = drive(8.001, drag, 0.0);
        let t = Instant::now();
        let sol = solve_cold(&sys, &d, &opts).expect("cold solve");
        println!(
            "drag {drag} m: {} iterations {:?}, residual {:.2e} at {}, {:.2} ms",
            sol.iterations,
            sol.phases,
            sol.residual,
            sol.worst_mass,
            t.elapsed().as_secs_f64() * 1e3
        );
        assert!(sol.phases.robust);
        assert_equilibrium(&sys, &d, &sol, &format!("drag {drag}"));
        // The weight the solution reports is the rig's (beads, bodies, half-elements).
        let mut sc = sys.scratch();
        sys.real_loads(&d, &sol.state, &mut sc, None);
        assert!((sol.weight_n - sys.total_weight(&sc)).abs() < 1e-12 * sol.weight_n);
        let pull: Vector3<f64> = sol.machine_force_n.iter().sum();
        assert!((-pull.z - sol.weight_n).abs() < 1e-9 * sol.weight_n);
        assert!(pull.xy().norm() < 1e-9 * sol.weight_n);
    }
}

#[test]
fn warm_half_foot_steps_reach_the_cold_solution() {
    let sys = System::new(&reference_rig(), None);
    let opts = StaticOptions::default();
    for hoist in [9.4488, 8.19912] {
        for step_ft in [-0.5, 0.5] {
            let mut drag = if step_ft < 0.0 { 15.0 * FT } else { 11.0 * FT };
            let mut prev = solve_cold(&sys, &drive(hoist, drag, 0.0), &opts).expect("cold");
            let mut line = format!("hoist {hoist} m, steps of {step_ft} ft:");
            for _ in 0..8 {
                drag += step_ft * FT;
                let d = drive(hoist, drag, 0.0);
                let t = Instant::now();
                let warm = solve(&sys, &d, &prev.state, &opts).expect("warm solve");
                let ms = t.elapsed().as_secs_f64() * 1e3;
                let cold = solve_cold(&sys, &d, &opts).expect("cold solve");
                let (dp, da) = difference(&sys, &warm.state, &cold.state);
                line += &format!(" [{} it {ms:.1} ms]", warm.iterations);
                assert_equilibrium(&sys, &d, &warm, &format!("hoist {hoist} drag {drag}"));
                assert!(
                    dp < 1e-6 && da < 1e-4,
                    "hoist {hoist} drag {drag}: warm and cold differ by {dp:e} m, {da:e}°"
                );
                prev = warm;
            }
            println!("{line}");
        }
    }
}

#[test]
fn from_a_solution_newton_alone_converges_at_once() {
    let sys = System::new(&reference_rig(), None);
    let d = drive(8.001, 4.45008, 0.0);
    let sol = solve_cold(&sys, &d, &StaticOptions::default()).expect("cold");
    let again = solve(&sys, &d, &sol.state, &StaticOptions::default()).expect("again");
    assert!(
        !again.phases.robust && again.iterations <= 1,
        "{:?}",
        again.phases
    );
    assert!(difference(&sys, &sol.state, &again.state).0 < 1e-12);
}

/// Small drag steps from an equilibrium (shortening up to 0.1 ft, paying out 0.01 ft): Newton alone (with each
/// strand placed on its discrete catenary after every step) converges quadratically. Without
/// the placement Newton stalls near 1e-3 of the weight on the first of these steps (0.01 ft)
/// and the robust path takes about 40 iterations.
#[test]
fn small_steps_from_an_equilibrium_take_newton_alone() {
    let sys = System::new(&reference_rig(), None);
    let (hoist, drag) = (26.25 * FT, 14.6 * FT);
    let from = solve_cold(&sys, &drive(hoist, drag, 0.0), &StaticOptions::default()).expect("cold");
    for step_ft in [-0.01, -0.03, -0.1, 0.01] {
        let d = drive(hoist, drag + step_ft * FT, 0.0);
        let sol = solve(&sys, &d, &from.state, &StaticOptions::default()).expect("warm");
        assert!(
            !sol.phases.robust && sol.iterations <= 9,
            "{step_ft} ft: {} iterations, {:?}",
            sol.iterations,
            sol.phases
        );
        assert_equilibrium(&sys, &d, &sol, &format!("{step_ft} ft"));
    }
}

/// The next equilibrium from the last one (`solve_from`): the guess moved along the solution
/// path reaches the cold solution by Newton alone, where the unmoved guess needs the robust
/// path, on the paper's 0.5 ft drag step both ways, a step of both ropes, and a turn of the
/// boom (which moves the equilibrium rigidly: nothing is left for Newton to do).
#[test]
fn the_next_equilibrium_from_the_last_takes_newton_alone() {
    let sys = System::new(&reference_rig(), None);
    let opts = StaticOptions::default();
    let (h, l) = (26.25 * FT, 14.6 * FT);
    // (what, from, to, most Newton iterations): a turn is exact, nothing is left to do.
    let cases = [
        (
            "drag 14.6 -> 14.1 ft",
            drive(h, l, 0.0),
            drive(h, 14.1 * FT, 0.0),
            11,
        ),
        (
            "drag 14.1 -> 14.6 ft",
            drive(h, 14.1 * FT, 0.0),
            drive(h, l, 0.0),
            11,
        ),
        (
            "hoist +0.5 ft, drag -0.3 ft",
            drive(h, l, 0.0),
            drive(h + 0.5 * FT, l - 0.3 * FT, 0.0),
            11,
        ),
        (
            "azimuth 0 -> 0.3 rad",
            drive(h, l, 0.0),
            drive(h, l, 0.3),
            0,
        ),
    ];
    for (what, from, to, most) in cases {
        let last = solve_cold(&sys, &from, &opts).expect("cold at the start");
        let next = solve_from(&sys, &from, &last.state, &to, &opts).expect("solve_from");
        let plain = solve(&sys, &to, &last.state, &opts).expect("plain warm solve");
        let cold = solve_cold(&sys, &to, &opts).expect("cold at the end");
        println!(
            "{what}: {} iterations moved, {} unmoved ({:?})",
            next.iterations, plain.iterations, plain.phases
        );
        assert_equilibrium(&sys, &to, &next, what);
        let (dp, da) = difference(&sys, &next.state, &cold.state);
        assert!(
            dp < 1e-6 && da < 1e-4,
            "{what}: {dp:e} m, {da:e}° from cold"
        );
        assert!(
            !next.phases.robust && next.iterations <= most,
            "{what}: {} iterations (at most {most}), {:?}, {:?}",
            next.iterations,
            next.phases,
            next.history
        );
        assert!(
            next.iterations < plain.iterations,
            "{what}: no faster than unmoved"
        );
    }
}

#[test]
fn turning_the_boom_turns_the_equilibrium() {
    let sys = System::new(&reference_rig(), None);
    let opts = StaticOptions::default();
    let a = 0.7;
    let d0 = drive(8.77824, 4.1148, 0.0);
    let da = drive(8.77824, 4.1148, a);
    let s0 = solve_cold(&sys, &d0, &opts).expect("azimuth 0");
    let sa = solve_cold(&sys, &da, &opts).expect("azimuth 0.7");
    assert_equilibrium(&sys, &da, &sa, "azimuth 0.7");
    // Rotate the azimuth-0 solution about world z and compare.
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a);
    let mut turned = s0.state.clone();
    for s in &sys.strands {
        for i in 0..s.particles {
            let o = s.bead_offset + 6 * i;
            let p = rz * Vector3::new(turned[o], turned[o + 1], turned[o + 2]);
            turned[o..o + 3].copy_from_slice(p.as_slice());
        }
    }
    for k in 0..sys.bodies.len() {
        let o = sys.body_offset + 13 * k;
        let p = rz * Vector3::new(turned[o], turned[o + 1], turned[o + 2]);
        turned[o..o + 3].copy_from_slice(p.as_slice());
        let q = rz
            * UnitQuaternion::from_quaternion(Quaternion::new(
                turned[o + 6],
                turned[o + 7],
                turned[o + 8],
                turned[o + 9],
            ));
        turned[o + 6..o + 10].copy_from_slice(&[q.w, q.i, q.j, q.k]);
    }
    let (dp, dang) = difference(&sys, &turned, &sa.state);
    println!("azimuth {a} rad vs the azimuth-0 solution turned: {dp:.2e} m, {dang:.2e}°");
    assert!(dp < 1e-8 && dang < 1e-6, "{dp:e} m, {dang:e}°");
}

#[test]
fn a_payload_is_carried_by_the_machine() {
    let rig = reference_rig();
    let mut sys = System::new(&rig, None);
    let d = drive(8.001, 4.29768, 0.0);
    let empty = solve_cold(&sys, &d, &StaticOptions::default()).expect("empty");
    let payload = Payload {
        mass_kg: 4.0,
        cg_m: Vector3::new(0.15, 0.02, 0.0),
    };
    sys.set_payload(&payload, &rig);
    let full = solve(&sys, &d, &empty.state, &StaticOptions::default()).expect("loaded");
    assert_equilibrium(&sys, &d, &full, "payload");
    let g = rig.gravity_m_s2;
    assert!((full.weight_n - empty.weight_n - payload.mass_kg * g).abs() < 1e-9 * full.weight_n);
    let bucket = |s: &StaticSolution| s.config.body_cg_m[sys.bucket.expect("bucket")];
    println!(
        "a 4 kg payload moves the bucket CG by {:.4} m",
        (bucket(&full) - bucket(&empty)).norm()
    );
}

#[test]
fn the_solution_is_at_rest_for_the_simulator() {
    let cmd = Command {
        hoist_length_m: 8.001,
        drag_length_m: 4.45008,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let mut sim = Simulator::with_preset_name(reference_rig(), None, &cmd).expect("simulator");
    let d = sim.current_drive();
    assert_eq!(
        (d.hoist_free_m, d.drag_free_m),
        (
            drive(8.001, 4.45008, 0.0).hoist_free_m,
            drive(8.001, 4.45008, 0.0).drag_free_m
        ),
        "the simulator starts at the command"
    );
    let sol = solve_cold(&sim.sys, &d, &StaticOptions::default()).expect("cold");
    // The state derivative of the model at the static state: accelerations of about
    // residual × weight / mass, tension rates of round-off.
    let mut dy = vec![0.0; sim.sys.n_states];
    let mut sc = sim.sys.scratch();
    sim.sys.derivative(&d, &sol.state, &mut dy, &mut sc);
    let largest = dy.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    println!("largest state derivative at the static state: {largest:.2e}");
    assert!(largest < 1e-3, "{largest:e}");
    sim.set_state(&sol.state);
    assert!(sim.run_for(0.5), "diverged");
    let (dp, da) = difference(&sim.sys, sim.state(), &sol.state);
    println!("after 0.5 s of simulation from the static state: moved {dp:.2e} m, {da:.2e}°");
    assert!(dp < 1e-7 && da < 1e-5, "{dp:e} m, {da:e}°");
}

/// The reference rig with a shorter dump rope, whose split runs to its stop.
fn short_dump_rope_rig() -> RigSpec {
    let mut rig = reference_rig();
    let i = rig.rope_index("dump_rope").expect("dump rope");
    rig.ropes[i].length = RopeLength::Fixed { length_m: 0.8 };
    rig
}

#[test]
fn a_split_beyond_its_stop_is_held_there() {
    let sys = System::new(&short_dump_rope_rig(), None);
    let d = drive(8.001, 4.2, 0.0);
    let sol = solve_cold(&sys, &d, &StaticOptions::default()).expect("cold");
    let sh = &sys.sheaves[0];
    let (_, hi) = sh.stops();
    let u = sol.config.sheave_split_m[0];
    assert!(sol.at_stop[0], "split {u} m of {} m", sh.total_length_m);
    assert!((u - hi).abs() < 1e-12, "split {u} m, stop {hi} m");
    // Forces balance on every mass; the stop takes the tension difference, which pushes the
    // rope onto it (side 0 pulls harder at the upper stop).
    assert!(sol.residual < 1e-9, "residual {:e}", sol.residual);
    let [a, b] = sh.strands;
    let (sa, sb) = (&sys.strands[a], &sys.strands[b]);
    let t0 = sol.state[sa.tension_offset + sa.particles];
    let t1 = sol.state[sb.tension_offset];
    println!("at the stop: tension {t0:.4} N on side 0, {t1:.4} N on side 1");
    assert!(t0 > t1, "side 0 {t0} N, side 1 {t1} N");
}

#[test]
fn errors_say_what_went_wrong() {
    let sys = System::new(&reference_rig(), None);
    let d = drive(8.001, 4.29768, 0.0);
    let few = StaticOptions {
        max_iterations: 5,
        ..StaticOptions::default()
    };
    match solve_cold(&sys, &d, &few) {
        Err(e @ StaticError::NotConverged { .. }) => {
            let StaticError::NotConverged {
                iterations,
                residual,
                ref worst_mass,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(iterations, 5);
            assert!(residual.is_finite() && residual > 1e-9);
            assert!(!worst_mass.is_empty());
            let msg = e.to_string();
            assert!(msg.contains("best residual"), "{msg}");
            println!("{msg}");
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let short = vec![0.0; 3];
    assert_eq!(
        solve(&sys, &d, &short, &StaticOptions::default()).err(),
        Some(StaticError::GuessLength {
            expected: sys.n_states,
            found: 3
        })
    );
    let mut bad = vec![0.0; sys.n_states];
    bad[7] = f64::NAN;
    assert_eq!(
        solve(&sys, &d, &bad, &StaticOptions::default()).err(),
        Some(StaticError::NonFiniteGuess { index: 7 })
    );
}
