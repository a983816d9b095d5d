//! How an equilibrium moves when a parameter changes (docs/model.md §12): the tangent of the
//! solution path, from the equilibrium's own Jacobian, not by solving again.
//!
//! At an equilibrium r(z, p) = 0. A change dp of a parameter (a reeled length, the payload)
//! moves it by dz = −J⁻¹·(∂r/∂p)·dp, J = ∂r/∂z the analytic Jacobian of `Equations` (splits
//! resting on a stop held there). ∂r/∂p is a difference of two residual evaluations at the
//! fixed configuration (the residual is smooth, and linear in the payload); the rates of the
//! element tensions are their exact first-order derivatives along the tangent
//! (`Equations::tension_rates`). Nothing is solved again: one factorisation, and a refined
//! back substitution per parameter.

use super::equations::{Config, Equations};
use super::linear::Structure;
use super::matrix::{BlockMatrix, Sink};
use super::solver::{check_guess, StaticError};
use crate::model::{Drive, System};
use crate::rig::RigSpec;
use nalgebra::DVector;

/// Step of the reeled lengths and the payload CG for ∂r/∂p (m), by central differences:
/// truncation is of order (h/L_e)² ≈ 1e-7 for the reeled ropes' elements (L_e ≥ 0.05 m; the
/// residual is linear in the CG), and round-off (about 1e-9 N in a residual) is 5e-6 N/m.
pub(crate) const LENGTH_STEP_M: f64 = 1e-4;
/// Step of the payload mass (kg) for ∂r/∂m. The residual is linear in the mass, so a forward
/// difference is exact to round-off (a backward one would cross an empty bucket's zero).
const MASS_STEP_KG: f64 = 1e-3;

/// A parameter an equilibrium depends on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameter {
    /// The free (and so the commanded) hoist length (m).
    HoistLength,
    /// The free (and so the commanded) drag length (m).
    DragLength,
    /// The payload mass (kg).
    PayloadMass,
    /// The payload CG along the bucket's body x (m).
    PayloadCgX,
}

/// The tensions of one segment (N), or their rates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentTension {
    /// At the segment's `from` end.
    pub start_n: f64,
    /// At its `to` end.
    pub end_n: f64,
    /// Its largest element tension.
    pub max_n: f64,
}

/// The equilibrium's rates with respect to one parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    pub parameter: Parameter,
    /// dz/dp: the move of the static unknowns per unit of the parameter (layout of
    /// `Equations`).
    pub config_rate: DVector<f64>,
    /// Per segment (the system's segment order), the rate of its tensions (N per unit). The
    /// rate of `max_n` is that of the element largest at the equilibrium.
    pub tension_rate: Vec<SegmentTension>,
}

/// The static problem at a changed parameter: the system (cloned only for the payload) and
/// the drive.
struct Perturbed {
    sys: Option<System>,
    drive: Drive,
}

impl Perturbed {
    fn new(sys: &System, rig: &RigSpec, drive: &Drive, p: Parameter, dp: f64) -> Perturbed {
        let mut drive = *drive;
        let mut payload = sys.payload;
        match p {
            Parameter::HoistLength => drive.hoist_free_m += dp,
            Parameter::DragLength => drive.drag_free_m += dp,
            Parameter::PayloadMass => payload.mass_kg += dp,
            Parameter::PayloadCgX => payload.cg_m.x += dp,
        }
        let sys = matches!(p, Parameter::PayloadMass | Parameter::PayloadCgX).then(|| {
            let mut s = sys.clone();
            s.set_payload(&payload, rig);
            s
        });
        Perturbed { sys, drive }
    }

    fn equations<'a>(&'a self, base: &'a System, held: &[Option<f64>]) -> Equations<'a> {
        Equations::new(self.sys.as_ref().unwrap_or(base), &self.drive).holding(held)
    }
}

/// Every element tension of every segment at `cfg` (N), segment by segment in the system's
/// order, strands of a segment end to end.
pub fn element_tensions(eq: &Equations, cfg: &Config) -> Vec<Vec<f64>> {
    let y = eq.state(cfg);
    let by_strand: Vec<Vec<f64>> = eq
        .sys
        .strands
        .iter()
        .map(|s| y[s.tension_offset..s.tension_offset + s.elements()].to_vec())
        .collect();
    by_segment(eq.sys, &by_strand)
}

/// Per-strand element values joined end to end into per-segment ones.
fn by_segment(sys: &System, by_strand: &[Vec<f64>]) -> Vec<Vec<f64>> {
    sys.segments
        .iter()
        .map(|seg| {
            seg.strands
                .iter()
                .flat_map(|&k| by_strand[k].iter().copied())
                .collect()
        })
        .collect()
}

/// The start, end and largest tension of each segment from its element tensions.
pub fn segment_tensions(elements: &[Vec<f64>]) -> Vec<SegmentTension> {
    elements
        .iter()
        .map(|t| SegmentTension {
            start_n: t.first().copied().unwrap_or(0.0),
            end_n: t.last().copied().unwrap_or(0.0),
            max_n: t.iter().copied().fold(0.0, f64::max),
        })
        .collect()
}

/// Index of the largest of `t` (the first of equals).
fn argmax(t: &[f64]) -> usize {
    t.iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, &v)| {
            if v > best.1 {
                (i, v)
            } else {
                best
            }
        })
        .0
}

/// Steps of iterative refinement of the tangent solve. The Jacobian spans chain links of
/// 10⁷ N/m and pendulum modes of 10 N/m; one block elimination leaves a relative error of
/// about 4e-4 in the soft modes' share of dz, which two refinements take to round-off.
const REFINEMENTS: usize = 2;

/// dz = −J⁻¹·dr, refined against J itself.
fn refined(
    factors: &super::linear::Factors,
    jac: &BlockMatrix,
    dr: &DVector<f64>,
) -> Result<DVector<f64>, StaticError> {
    let mut dz = -factors.solve(dr).ok_or(StaticError::Singular)?;
    for _ in 0..REFINEMENTS {
        let r = jac.mul_vec(&dz) + dr;
        dz -= factors.solve(&r).ok_or(StaticError::Singular)?;
    }
    Ok(dz)
}

/// The rates of the equilibrium `y` of `sys` under `drive` with respect to each of `params`.
/// `y` should be an equilibrium (a converged settle or static solve): away from one the
/// tangent means nothing. Fails if `y` does not fit `sys` or the Jacobian is singular there
/// (a rig hanging from fully slack ropes).
pub fn sensitivities(
    sys: &System,
    rig: &RigSpec,
    drive: &Drive,
    y: &[f64],
    params: &[Parameter],
) -> Result<Vec<Sensitivity>, StaticError> {
    check_guess(sys, y)?;
    let free = Equations::new(sys, drive);
    let cfg = free.read(y);
    let held = free.resting_splits(&cfg);
    let eq = free.holding(&held);
    let mut jac = BlockMatrix::zeros(eq.layout);
    eq.evaluate(&cfg, Some(&mut jac as &mut dyn Sink));
    let structure = Structure::new(sys, eq.layout);
    let factors = structure.factor(&jac).ok_or(StaticError::Singular)?;
    let base = element_tensions(&eq, &cfg);
    params
        .iter()
        .map(|&p| {
            let (lo, hi) = match p {
                Parameter::PayloadMass => (0.0, MASS_STEP_KG),
                _ => (-LENGTH_STEP_M, LENGTH_STEP_M),
            };
            let (minus, plus) = (
                Perturbed::new(sys, rig, drive, p, lo),
                Perturbed::new(sys, rig, drive, p, hi),
            );
            let (eq_lo, eq_hi) = (minus.equations(sys, &held), plus.equations(sys, &held));
            let dr = (eq_hi.evaluate(&cfg, None).0 - eq_lo.evaluate(&cfg, None).0) / (hi - lo);
            let dz = refined(&factors, &jac, &dr)?;
            let (hoist_rate, drag_rate) = match p {
                Parameter::HoistLength => (1.0, 0.0),
                Parameter::DragLength => (0.0, 1.0),
                _ => (0.0, 0.0),
            };
            let by_strand = eq.tension_rates(&cfg, dz.as_slice(), hoist_rate, drag_rate);
            let tension_rate = by_segment(sys, &by_strand)
                .iter()
                .zip(&base)
                .map(|(r, b)| SegmentTension {
                    start_n: r.first().copied().unwrap_or(0.0),
                    end_n: r.last().copied().unwrap_or(0.0),
                    max_n: r.get(argmax(b)).copied().unwrap_or(0.0),
                })
                .collect();
            Ok(Sensitivity {
                parameter: p,
                config_rate: dz,
                tension_rate,
            })
        })
        .collect()
}
