//! The static solve against the damped dynamic settle, on the reference rig, at the paper's
//! example (hoist 8.001 m; drag 4.60248 … 3.99288 m) and along the pose chart's three cycles
//! (hoist 9.4488, 8.77824, 8.19912 m; drag 3.3528 … 4.572 m by 0.0762 m = 11 … 15 ft by 0.25 ft).
//!
//! Each sweep is one `Simulator`, warm-started along the sweep (`command`, then `settle`).
//! At every point the settle reaches (rest, and not `unreachable`):
//! - the static solution started from the settled state agrees with it to 0.1 mm in every
//!   bead and body CG position and 0.01° in every body attitude;
//! - the static solution from the slack cold start reaches the same (to 0.1 mm and 0.01° of the
//!   settle, and to 1 µm and 1e-4° of the warm static solution);
//! - both solutions' residuals are below 1e-9 of the rig weight, by the solver's own measure and
//!   by `System::loads` (an independent implementation of the same forces);
//! - global balance: the vertical pulls on boom point and fairlead add up to the weight and the
//!   horizontal ones cancel, to 1e-9 of the weight.
//!
//! Points the settle cannot reach are skipped and listed. The sweeps run as four tests (in
//! parallel under the test harness); each prints its wall time.

use dragline::model::{Drive, System};
use dragline::rig::reference_rig;
use dragline::settle::{Command, Simulator};
use dragline::statics::{solve, solve_cold, StaticOptions, StaticSolution};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::time::Instant;

/// Agreement of the static solution with the settled state.
const SETTLE_POSITION_M: f64 = 1e-4;
const SETTLE_ANGLE_DEG: f64 = 0.01;
/// Agreement of the cold and warm static solutions.
const STATIC_POSITION_M: f64 = 1e-6;
const STATIC_ANGLE_DEG: f64 = 1e-4;
/// Residuals and global balance, relative to the rig weight.
const RESIDUAL: f64 = 1e-9;
const BALANCE: f64 = 1e-9;

/// Largest bead or body-CG position difference (m) and largest body attitude difference (deg)
/// between two states of `sys`.
fn difference(sys: &System, a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut pos: f64 = 0.0;
    for s in &sys.strands {
        for i in 0..s.particles {
            let o = s.bead_offset + 6 * i;
            let d = Vector3::new(a[o] - b[o], a[o + 1] - b[o + 1], a[o + 2] - b[o + 2]);
            pos = pos.max(d.norm());
        }
    }
    let mut ang: f64 = 0.0;
    for k in 0..sys.bodies.len() {
        let o = sys.body_offset + 13 * k;
        let d = Vector3::new(a[o] - b[o], a[o + 1] - b[o + 1], a[o + 2] - b[o + 2]);
        pos = pos.max(d.norm());
        let q = |y: &[f64]| {
            UnitQuaternion::from_quaternion(Quaternion::new(y[o + 6], y[o + 7], y[o + 8], y[o + 9]))
        };
        ang = ang.max(q(a).angle_to(&q(b)).to_degrees());
    }
    (pos, ang)
}

/// The residual of `y` as `System::loads` measures it, and the global balance of its pose.
fn independent_check(sys: &System, drive: &Drive, y: &[f64]) -> (f64, f64, f64) {
    let mut sc = sys.scratch();
    let pose = sys.pose(drive, y, &mut sc);
    let motion = sys.motion(y, &sc);
    (
        motion.force_residual,
        pose.balance.vertical_error.abs(),
        pose.balance.horizontal_error,
    )
}

/// Global balance of a solution from its own machine forces.
fn own_balance(sol: &StaticSolution) -> (f64, f64) {
    let pull: Vector3<f64> = sol.machine_force_n.iter().sum();
    (
        (-pull.z - sol.weight_n).abs() / sol.weight_n,
        (pull.x * pull.x + pull.y * pull.y).sqrt() / sol.weight_n,
    )
}

#[derive(Default)]
struct Summary {
    lines: Vec<String>,
    failures: Vec<String>,
    skipped: Vec<String>,
    worst_settle: (f64, f64),
    worst_static: (f64, f64),
    worst_residual: f64,
    worst_balance: f64,
}

fn sweep(name: &str, hoist_m: f64, drags_m: &[f64]) -> Summary {
    let wall = Instant::now();
    let rig = reference_rig();
    let cmd = |d: f64| Command {
        hoist_length_m: hoist_m,
        drag_length_m: d,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let mut sim = Simulator::with_preset_name(rig, None, &cmd(drags_m[0])).expect("simulator");
    let opts = StaticOptions::default();
    let mut out = Summary::default();
    let mut settle_wall = 0.0;
    let mut static_wall = 0.0;
    for (k, &d) in drags_m.iter().enumerate() {
        let t = Instant::now();
        if k > 0 {
            sim.command(&cmd(d)).expect("command");
        }
        let report = sim.settle();
        let eqm = sim.equilibrium();
        settle_wall += t.elapsed().as_secs_f64();
        let at = format!("{name} hoist {hoist_m} m drag {d:.5} m");
        if !report.converged {
            out.skipped
                .push(format!("{at}: settle {:?}", report.outcome));
            continue;
        }
        if let Some(u) = &eqm.unreachable {
            out.skipped
                .push(format!("{at}: unreachable ({})", u.reason));
            continue;
        }
        let sys = &sim.sys;
        let drive = sim.current_drive();
        let settled = sim.state().to_vec();
        let t = Instant::now();
        let warm = solve(sys, &drive, &settled, &opts);
        let t_warm = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let cold = solve_cold(sys, &drive, &opts);
        let t_cold = t.elapsed().as_secs_f64();
        static_wall += t_warm + t_cold;
        let (warm, cold) = match (warm, cold) {
            (Ok(w), Ok(c)) => (w, c),
            (w, c) => {
                out.failures.push(format!(
                    "{at}: static solve failed: warm {:?}, cold {:?}",
                    w.err(),
                    c.err()
                ));
                continue;
            }
        };
        let (dp, da) = difference(sys, &warm.state, &settled);
        let (cp, ca) = difference(sys, &cold.state, &settled);
        let (sp, sa) = difference(sys, &warm.state, &cold.state);
        let (lw, vw, hw) = independent_check(sys, &drive, &warm.state);
        let (lc, vc, hc) = independent_check(sys, &drive, &cold.state);
        let (ov, oh) = own_balance(&warm);
        let residual = warm.residual.max(cold.residual).max(lw).max(lc);
        let balance = vw.max(hw).max(vc).max(hc).max(ov).max(oh);
        out.worst_settle.0 = out.worst_settle.0.max(dp).max(cp);
        out.worst_settle.1 = out.worst_settle.1.max(da).max(ca);
        out.worst_static.0 = out.worst_static.0.max(sp);
        out.worst_static.1 = out.worst_static.1.max(sa);
        out.worst_residual = out.worst_residual.max(residual);
        out.worst_balance = out.worst_balance.max(balance);
        out.lines.push(format!(
            "{at}: carry {:7.2}° settle res {:.1e} | warm {} it {:.2} ms, cold {} it {:.2} ms | \
             settle−static {:.2e} m {:.2e}° | cold−warm {:.1e} m {:.1e}° | residual {:.1e} \
             balance {:.1e}",
            eqm.pose.carry_or_nan_deg(),
            report.motion.force_residual,
            warm.iterations,
            t_warm * 1e3,
            cold.iterations,
            t_cold * 1e3,
            dp.max(cp),
            da.max(ca),
            sp,
            sa,
            residual,
            balance
        ));
        let mut fail = |what: String| out.failures.push(format!("{at}: {what}"));
        if dp > SETTLE_POSITION_M || da > SETTLE_ANGLE_DEG {
            fail(format!("warm static vs settle: {dp:.3e} m, {da:.3e}°"));
        }
        if cp > SETTLE_POSITION_M || ca > SETTLE_ANGLE_DEG {
            fail(format!("cold static vs settle: {cp:.3e} m, {ca:.3e}°"));
        }
        if sp > STATIC_POSITION_M || sa > STATIC_ANGLE_DEG {
            fail(format!("cold vs warm static: {sp:.3e} m, {sa:.3e}°"));
        }
        if residual > RESIDUAL {
            fail(format!(
                "residual: warm {:.2e} (loads {lw:.2e}), cold {:.2e} (loads {lc:.2e})",
                warm.residual, cold.residual
            ));
        }
        if balance > BALANCE {
            fail(format!(
                "balance: vertical {vw:.2e}/{vc:.2e}/{ov:.2e}, horizontal {hw:.2e}/{hc:.2e}/{oh:.2e}"
            ));
        }
    }
    println!(
        "=== {name} (hoist {hoist_m} m): {} points compared, {} skipped; wall {:.1} s \
         (settles {:.1} s, static solves {:.3} s)",
        out.lines.len(),
        out.skipped.len(),
        wall.elapsed().as_secs_f64(),
        settle_wall,
        static_wall
    );
    for l in &out.lines {
        println!("  {l}");
    }
    for s in &out.skipped {
        println!("  skipped: {s}");
    }
    println!(
        "  worst: settle−static {:.3e} m {:.3e}°, cold−warm {:.3e} m {:.3e}°, residual {:.2e}, \
         balance {:.2e}",
        out.worst_settle.0,
        out.worst_settle.1,
        out.worst_static.0,
        out.worst_static.1,
        out.worst_residual,
        out.worst_balance
    );
    out
}

fn check(s: Summary) {
    assert!(
        s.failures.is_empty(),
        "{} failures:\n{}",
        s.failures.len(),
        s.failures.join("\n")
    );
    assert!(
        !s.lines.is_empty(),
        "no point of the sweep could be compared"
    );
}

/// Drag lengths of the pose chart: 11 ft to 15 ft by 0.25 ft (m).
fn chart_drags() -> Vec<f64> {
    (0..=16)
        .map(|k| (11.0 + 0.25 * k as f64) * 0.3048)
        .collect()
}

#[test]
fn paper_example_static_matches_settle() {
    check(sweep(
        "example",
        8.001,
        &[4.60248, 4.45008, 4.29768, 4.14528, 3.99288],
    ));
}

#[test]
fn chart_cycle_i_static_matches_settle() {
    check(sweep("cycle I", 9.4488, &chart_drags()));
}

#[test]
fn chart_cycle_ii_static_matches_settle() {
    check(sweep("cycle II", 8.77824, &chart_drags()));
}

#[test]
fn chart_cycle_iii_static_matches_settle() {
    check(sweep("cycle III", 8.19912, &chart_drags()));
}
