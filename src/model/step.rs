//! The RK4 time step from the stiffest element (docs/model.md §7).
//!
//! The largest eigenvalue λ of M⁻¹K is bounded Gershgorin-style: each element of high-frequency
//! stiffness k = K_s + K_v between nodes of inverse masses w_a, w_b adds k·(w_a + √(w_a w_b)) to
//! node a's row (and symmetrically to b's). A body point's inverse mass is 1/M plus the largest
//! rotational term of [p]×ᵀ I⁻¹ [p]×. RK4 is stable for ω·dt ≤ 2√2 on the imaginary axis.
//!
//! The simulator re-checks the bound every 200 steps while a sheave split slides; it does so
//! in rows it holds ([`StepScratch`]) and names the limiting member only when a report asks
//! ([`StepBound::time_step`]), so the check allocates nothing.

use super::rope::{self, End};
use super::system::{Drive, System};
use super::Vec3;
use serde::Serialize;

/// RK4's stability limit on the imaginary axis (ω·dt).
pub const RK4_LIMIT: f64 = 2.828_427_124_746_19;

/// The chosen step and what bounds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeStep {
    /// The step (s): `safety · 2√2 / ω_max`.
    pub dt_s: f64,
    /// Highest natural frequency estimate (rad/s).
    pub omega_max_rad_s: f64,
    /// The segment (or body) whose row gave ω_max.
    pub limited_by: String,
}

/// The member whose row gave ω_max.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limiter {
    /// A segment, by its index in `System::segments` (the last to add to a bead's row).
    Segment(usize),
    /// A body, by its index in `System::bodies`.
    Body(usize),
}

/// The step bound as computed, the limiting member by index (no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepBound {
    /// The step (s): `safety · 2√2 / ω_max`.
    pub dt_s: f64,
    /// Highest natural frequency estimate (rad/s).
    pub omega_max_rad_s: f64,
    pub limited_by: Limiter,
}

impl StepBound {
    /// The bound as reported, with the limiting member named.
    pub fn time_step(&self, sys: &System) -> TimeStep {
        let name = match self.limited_by {
            Limiter::Segment(i) => sys.segments.get(i).map(|s| s.name.clone()),
            Limiter::Body(b) => sys.bodies.get(b).map(|b| format!("body {}", b.name)),
        };
        TimeStep {
            dt_s: self.dt_s,
            omega_max_rad_s: self.omega_max_rad_s,
            limited_by: name.unwrap_or_default(),
        }
    }
}

/// The Gershgorin rows of the bound, one per bead and one per body, and the segment that last
/// added to each: preallocated for one system by its caller.
#[derive(Debug, Clone, PartialEq)]
pub struct StepScratch {
    rows: Vec<f64>,
    owner: Vec<usize>,
}

impl StepScratch {
    /// Rows for `sys`.
    pub fn new(sys: &System) -> StepScratch {
        let n = sys.n_beads + sys.bodies.len();
        StepScratch {
            rows: vec![0.0; n],
            owner: vec![0; n],
        }
    }
}

fn point_inv_mass(sys: &System, body: usize, rel: &Vec3) -> f64 {
    let b = &sys.bodies[body];
    let inv_i = b
        .inertia_kg_m2
        .try_inverse()
        .unwrap_or_else(nalgebra::Matrix3::zeros);
    let px = rel.cross_matrix();
    let rot = px.transpose() * inv_i * px;
    let eig = rot.symmetric_eigenvalues().max();
    1.0 / b.mass_kg + eig.max(0.0)
}

/// The stable step for the lengths in `drive` and state `y` (sheave splits), in the rows of
/// `sc` (made for `sys`): allocates nothing.
pub fn step_bound(
    sys: &System,
    drive: &Drive,
    y: &[f64],
    safety: f64,
    sc: &mut StepScratch,
) -> StepBound {
    // Rows: beads first, then one per body.
    let n = sys.n_beads + sys.bodies.len();
    sc.rows.resize(n, 0.0);
    sc.owner.resize(n, 0);
    sc.rows.fill(0.0);
    let (rows, owner) = (&mut sc.rows, &mut sc.owner);
    for s in &sys.strands {
        // A sheave side is sized as it is now; the simulator re-checks as the split slides.
        let l0 = sys.strand_length(s, drive, y).0;
        let le = s.element_length(l0);
        let (ks, kv) = rope::stiffness(&s.material, le);
        let k = ks + kv;
        let wb = 1.0 / s.bead_mass(l0);
        let node = |e: &End| -> (Option<usize>, f64) {
            match e {
                End::Machine(_) => (None, 0.0),
                End::Body { body, rel_m } => {
                    (Some(sys.n_beads + body), point_inv_mass(sys, *body, rel_m))
                }
            }
        };
        for j in 0..=s.particles {
            let a = if j == 0 {
                node(&s.start)
            } else {
                (Some(s.bead_index + j - 1), wb)
            };
            let b = if j == s.particles {
                node(&s.end)
            } else {
                (Some(s.bead_index + j), wb)
            };
            let cross = (a.1 * b.1).sqrt();
            for (me, w) in [a, b] {
                if let Some(r) = me {
                    rows[r] += k * (w + cross);
                    owner[r] = s.segment;
                }
            }
        }
    }
    let (imax, lam) = rows.iter().enumerate().fold(
        (0, 0.0),
        |acc, (i, &l)| if l > acc.1 { (i, l) } else { acc },
    );
    let omega = lam.sqrt().max(1e-9);
    let limited_by = if imax >= sys.n_beads {
        Limiter::Body(imax - sys.n_beads)
    } else {
        Limiter::Segment(owner.get(imax).copied().unwrap_or(0))
    };
    StepBound {
        dt_s: safety * RK4_LIMIT / omega,
        omega_max_rad_s: omega,
        limited_by,
    }
}

/// [`step_bound`] with rows of its own, named: for a one-off bound (it allocates).
pub fn stable_time_step(sys: &System, drive: &Drive, y: &[f64], safety: f64) -> TimeStep {
    step_bound(sys, drive, y, safety, &mut StepScratch::new(sys)).time_step(sys)
}
