//! The rest certificate of a configuration (docs/model.md §11): the static residual of every
//! bead, body and sheave within a fraction of the rig weight, and the equilibrium stable, the
//! tangent stiffness reduced to the free unknowns positive definite. It takes microseconds
//! where the settle loop's rest hold takes a tenth of a second of simulated time, and it
//! refuses what a short hold cannot see: an equilibrium that is balanced but unstable (a
//! saddle), from which the real rig would fall away.
//!
//! - Stiffness: K = −½(J + Jᵀ), J = ∂r/∂z the analytic Jacobian of `Equations` with each free
//!   sheave split's row taken from the potential energy (`Equations::energy_split_rows`): the
//!   energy's Hessian. A split resting on a stop is not free: its row and column are dropped. Positive
//!   definiteness is decided by the structured Cholesky factorisation
//!   (`Structure::factor_positive_definite`).
//! - Smallest eigenvalue: of K x = λ M x, M the lumped mass matrix, so λ = ω² (1/s²) is the
//!   square of the slowest natural frequency of the undamped real-mass rig about the
//!   equilibrium. Estimated by inverse iteration with the Cholesky factors; a Rayleigh
//!   quotient, so never below the true value.

use super::equations::{Equations, Residual};
use super::linear::Structure;
use super::matrix::{BlockMatrix, Sink};
use super::solver::{check_guess, StaticError};
use crate::model::{Drive, System};
use nalgebra::DVector;
use serde::Serialize;

/// Most inverse iterations for the smallest eigenvalue estimate.
const INVERSE_ITERATIONS: usize = 100;
/// The inverse iteration stops once the Rayleigh quotient changes by less than this fraction.
const EIGENVALUE_SETTLED: f64 = 1e-10;

/// The verdict on one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Certificate {
    /// Largest static residual of any bead, body (moments at the body radius) or sheave,
    /// relative to the rig weight. A split on a stop counts only if its tensions pull it off.
    pub residual: f64,
    /// The mass with that residual ("bead 3 of drag_rope", "body bucket", ...).
    pub worst_mass: String,
    /// The residual bound it was judged by (fraction of the rig weight).
    pub tolerance: f64,
    /// Whether the reduced tangent stiffness passed the Cholesky test.
    pub positive_definite: bool,
    /// Estimate (an upper bound) of the smallest ω² = λ of K x = λ M x (1/s²), when the
    /// Cholesky test passed.
    pub smallest_eigenvalue_s2: Option<f64>,
}

impl Certificate {
    /// Balanced within the tolerance and stable.
    pub fn at_rest(&self) -> bool {
        self.residual <= self.tolerance && self.positive_definite
    }
}

/// The tangent problem of a configuration: its reduced stiffness and mass, and its residual.
#[derive(Debug, Clone)]
pub struct Tangent {
    /// K = −½(J + Jᵀ) over the static unknowns (N/m, N/rad, N·m/rad), the free splits' rows
    /// the energy's, the row and column of every split held on a stop replaced by a positive
    /// diagonal.
    pub stiffness: BlockMatrix,
    /// The lumped mass matrix (kg, kg·m²), zero in the row and column of a held split.
    pub mass: BlockMatrix,
    /// The residual by mass, splits on a stop held there.
    pub residual: Residual,
    /// Relative residual (as `Residual::worst`), counting a held split whose tensions pull it
    /// off its stop, and the mass it is at.
    pub worst: (String, f64),
    /// Per sheave: whether its split rests on a stop.
    pub held: Vec<bool>,
}

/// Drop border unknown `c` from a symmetric matrix, leaving `diag` on its diagonal.
fn drop_border(k: &mut BlockMatrix, c: usize, diag: f64) {
    k.bead_border.column_mut(c).fill(0.0);
    k.border_bead.row_mut(c).fill(0.0);
    k.border.column_mut(c).fill(0.0);
    k.border.row_mut(c).fill(0.0);
    k.border[(c, c)] = diag;
}

/// The tangent problem of state `y` of `sys` under `drive` (lengths and azimuth; velocities
/// and tension states of `y` are ignored).
pub fn tangent(sys: &System, drive: &Drive, y: &[f64]) -> Result<Tangent, StaticError> {
    check_guess(sys, y)?;
    let free = Equations::new(sys, drive);
    let cfg = free.read(y);
    let held = free.resting_splits(&cfg);
    let eq = free.clone().holding(&held);
    let l = eq.layout;
    let mut jac = BlockMatrix::zeros(l);
    let (_, residual) = eq.evaluate(&cfg, Some(&mut jac as &mut dyn Sink));
    let mut worst = residual.worst(sys);
    if held.iter().any(Option::is_some) {
        // A split on a stop is held only while its tensions push it into the stop.
        let pulls = free.residual(&cfg).sheave_force_n;
        for (k, (h, sh)) in held.iter().zip(&sys.sheaves).enumerate() {
            let Some(stop) = h else { continue };
            let f = pulls[k];
            let into = if *stop <= sh.stops().0 {
                f <= 0.0
            } else {
                f >= 0.0
            };
            let r = f.abs() / residual.weight_n;
            if !into && r > worst.1 {
                worst = (sys.mass_name(sys.n_beads + sys.bodies.len() + k), r);
            }
        }
    }
    // The sheave equation (equal tensions at the sheave) is not an energy derivative: its row is
    // replaced by the energy's, so that K is the energy's Hessian throughout.
    eq.energy_split_rows(&cfg, &mut jac);
    let mut stiffness = jac.negative_symmetric_part();
    let mut mass = eq.mass_matrix(&cfg);
    for (k, h) in held.iter().enumerate() {
        if h.is_some() {
            let c = l.sheave(k) - 3 * l.beads;
            let diag = stiffness.border[(c, c)].abs().max(1.0);
            drop_border(&mut stiffness, c, diag);
            drop_border(&mut mass, c, 0.0);
        }
    }
    Ok(Tangent {
        stiffness,
        mass,
        residual,
        worst,
        held: held.iter().map(Option::is_some).collect(),
    })
}

/// Certify state `y` of `sys` under `drive` (lengths and azimuth; its velocities and tension
/// states are ignored) at rest: residual at most `tolerance` of the rig weight, and stable.
pub fn certify(
    sys: &System,
    drive: &Drive,
    y: &[f64],
    tolerance: f64,
) -> Result<Certificate, StaticError> {
    let t = tangent(sys, drive, y)?;
    let (k, mass) = (&t.stiffness, &t.mass);
    let st = Structure::new(sys, k.layout);
    let smallest = st.factor_positive_definite(k).map(|f| {
        // Inverse iteration on K⁻¹M from a uniform start, normalised in the M norm; λ is the
        // Rayleigh quotient xᵀKx / xᵀMx.
        let mut x = DVector::from_element(k.layout.len(), 1.0);
        let mut lambda = f64::INFINITY;
        for _ in 0..INVERSE_ITERATIONS {
            let Some(next) = f.solve(&mass.mul_vec(&x)) else {
                break;
            };
            let norm = next.dot(&mass.mul_vec(&next)).sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            x = next / norm;
            let last = lambda;
            lambda = x.dot(&k.mul_vec(&x));
            if (last - lambda).abs() <= EIGENVALUE_SETTLED * lambda.abs() {
                break;
            }
        }
        lambda
    });
    let (worst_mass, residual) = t.worst;
    Ok(Certificate {
        residual,
        worst_mass,
        tolerance,
        positive_definite: smallest.is_some(),
        smallest_eigenvalue_s2: smallest.filter(|v| v.is_finite()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::reference_rig;
    use crate::statics::{solve_cold, StaticOptions};
    use nalgebra::DMatrix;

    /// The smallest λ of K x = λ M x by a dense symmetric eigensolve (M positive definite).
    fn dense_smallest(k: &DMatrix<f64>, m: &DMatrix<f64>) -> f64 {
        let l = m.clone().cholesky().expect("M positive definite").unpack();
        let li = l.try_inverse().expect("L invertible");
        let a = &li * k * li.transpose();
        let a = 0.5 * (&a + a.transpose());
        a.symmetric_eigenvalues().min()
    }

    fn paper_drive(sys: &System, drag_m: f64) -> Drive {
        Drive {
            hoist_free_m: 8.001 - sys.hoist_reel_offset_m,
            drag_free_m: drag_m - sys.drag_reel_offset_m,
            ..Drive::default()
        }
    }

    /// At a static solution of the paper's example: certified, and the inverse iteration's ω²
    /// is the dense eigensolve's to 1e-6 (relative; the dense solve's own round-off is about
    /// 1e-16 of the largest ω², some 1e9 1/s² for a chain link).
    #[test]
    fn a_static_solution_is_certified_with_the_dense_smallest_eigenvalue() {
        let sys = System::new(&reference_rig(), None);
        let d = paper_drive(&sys, 4.45008);
        let sol = solve_cold(&sys, &d, &StaticOptions::default()).expect("cold solve");
        assert!(!sol.at_stop.iter().any(|s| *s), "a split on a stop");
        let c = certify(&sys, &d, &sol.state, 1e-6).expect("certify");
        let t = tangent(&sys, &d, &sol.state).expect("tangent");
        let want = dense_smallest(&t.stiffness.to_dense(), &t.mass.to_dense());
        let eig = t.stiffness.to_dense().symmetric_eigen();
        let i = eig.eigenvalues.imin();
        let v = eig.eigenvectors.column(i);
        println!(
            "dense ω²min {want:.4e} 1/s²; smallest eigenvalue of K {:.4e} (largest component \
             at unknown {} of {}), certificate {c:?}",
            eig.eigenvalues[i],
            v.iamax(),
            v.len()
        );
        assert!(c.at_rest(), "{c:?}");
        assert!(c.residual <= 2e-10, "{c:?}");
        let got = c.smallest_eigenvalue_s2.expect("an estimate");
        assert!(want > 0.0, "dense smallest ω² {want}");
        assert!(
            (got - want).abs() <= 1e-6 * want,
            "inverse iteration {got} vs dense {want} 1/s²"
        );
    }

    /// Off balance (the drag rope 1 cm shorter than the solution's) the residual exceeds the
    /// tolerance and the certificate refuses, whatever the stiffness; a state of the wrong
    /// length is an error.
    #[test]
    fn off_balance_and_malformed_states_are_refused() {
        let sys = System::new(&reference_rig(), None);
        let d = paper_drive(&sys, 4.45008);
        let sol = solve_cold(&sys, &d, &StaticOptions::default()).expect("cold solve");
        let shorter = paper_drive(&sys, 4.44008);
        let c = certify(&sys, &shorter, &sol.state, 1e-6).expect("certify");
        assert!(!c.at_rest() && c.residual > 1e-3, "{c:?}");
        let e = certify(&sys, &d, &sol.state[1..], 1e-6).expect_err("short state");
        assert!(matches!(e, StaticError::GuessLength { .. }), "{e}");
    }
}
