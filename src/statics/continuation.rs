//! The next equilibrium from the last one (docs/model.md §10): a warm solve that knows where
//! its guess was in equilibrium, and so starts on the tangent of the solution path (§12).
//!
//! A guess that was the equilibrium at the drive `from` is moved before Newton starts:
//! - by the change of azimuth, exactly: gravity is vertical and every machine point turns with
//!   the boom, so the whole equilibrium turns rigidly about the world z axis;
//! - by the change of the reeled lengths, to first order: dz = −J⁻¹·(∂r/∂s) along the straight
//!   path from the old lengths to the new (s from 0 to 1), J the Jacobian at the old
//!   equilibrium and ∂r/∂s a central difference of two residuals there, as `sensitivities`
//!   finds its rates.
//!
//! Then `solve` from the moved guess, and from the unmoved one if that fails. A 0.5 ft drag
//! step of the reference rig leaves a plain warm guess 44 times the rig weight out of balance
//! (its drag rope stretched by 0.15 m) and the solve takes 15 iterations shortening, 30 paying
//! out, by way of the robust path; moved, Newton alone converges in 11 and 7.

use super::equations::{Config, Equations};
use super::linear::Structure;
use super::matrix::{BlockMatrix, Sink};
use super::sensitivity::LENGTH_STEP_M;
use super::solver::{check_guess, solve, StaticError, StaticOptions, StaticSolution};
use crate::model::{Drive, System};
use nalgebra::{UnitQuaternion, Vector3};

/// The static equilibrium of `sys` under `to`, from `y`, the equilibrium under `from` (a
/// previous solve's or settle's state): `y` moved along the solution path to `to`, then
/// `solve`. If `y` is no equilibrium the move is still Newton's first step, and a failure
/// from the moved guess falls back to `solve` from `y` itself.
pub fn solve_from(
    sys: &System,
    from: &Drive,
    y: &[f64],
    to: &Drive,
    opts: &StaticOptions,
) -> Result<StaticSolution, StaticError> {
    check_guess(sys, y)?;
    match predict(sys, from, y, to) {
        Some(guess) => solve(sys, to, &guess, opts).or_else(|_| solve(sys, to, y, opts)),
        None => solve(sys, to, y, opts),
    }
}

/// `y`, an equilibrium under `from`, moved to its first-order prediction under `to`; `None`
/// if nothing moves (the same lengths and azimuth: `y` is the guess as it is, and a failed
/// solve from it need not be tried twice) or the Jacobian at `y` is singular.
pub fn predict(sys: &System, from: &Drive, y: &[f64], to: &Drive) -> Option<Vec<f64>> {
    let (dh, dd) = (
        to.hoist_free_m - from.hoist_free_m,
        to.drag_free_m - from.drag_free_m,
    );
    let turn = to.azimuth_rad - from.azimuth_rad;
    let reeled = dh.hypot(dd);
    if reeled == 0.0 && turn == 0.0 {
        return None;
    }
    let free = Equations::new(sys, from);
    let cfg = free.read(y);
    let moved = if reeled > 0.0 {
        let eq = Equations::new(sys, from).holding(&free.resting_splits(&cfg));
        let mut jac = BlockMatrix::zeros(eq.layout);
        eq.evaluate(&cfg, Some(&mut jac as &mut dyn Sink));
        let structure = Structure::new(sys, eq.layout);
        let factors = structure.factor(&jac)?;
        let h = LENGTH_STEP_M / reeled;
        let at = |s: f64| {
            let mut d = *from;
            d.hoist_free_m += s * dh;
            d.drag_free_m += s * dd;
            Equations::new(sys, &d)
                .holding(&eq.held_splits)
                .evaluate(&cfg, None)
                .0
        };
        let dr = (at(h) - at(-h)) / (2.0 * h);
        let dz = -factors.solve(&dr)?;
        if dz.iter().any(|x| !x.is_finite()) {
            return None;
        }
        eq.retract(&cfg, dz.as_slice())
    } else {
        cfg
    };
    Some(Equations::new(sys, to).state(&turned(moved, turn)))
}

/// A configuration turned rigidly by `angle_rad` about the world z axis.
fn turned(mut cfg: Config, angle_rad: f64) -> Config {
    if angle_rad == 0.0 {
        return cfg;
    }
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle_rad);
    for p in cfg.beads_m.iter_mut().chain(cfg.body_cg_m.iter_mut()) {
        *p = q * *p;
    }
    for r in &mut cfg.world_from_body {
        *r = q * *r;
    }
    cfg
}
