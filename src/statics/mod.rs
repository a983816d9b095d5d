//! Static equilibrium of the discrete model solved directly, independently of the settle loop:
//! a check of the settled states and a fast path of its own.
//!
//! - `equations`: the static content of `System::real_loads`, written separately: net force zero on
//!   every bead, net force and moment zero on every body, equal side tensions at every sheave,
//!   with the static element law T = K_s·max(0, e), K_s = EA_static/L_e; analytic Jacobian.
//! - `matrix`, `linear`: the Jacobian stored by its structure (per strand a block-tridiagonal
//!   chain of beads, a dense border of body and sheave unknowns) and solved by block
//!   elimination and a Schur complement.
//! - `strand`: the discrete elastic catenary of one strand between its ends, by shooting; the
//!   solver places every strand's beads on it after each step.
//! - `relax`: dynamic relaxation in fictitious time (mass-scaled, kinetic or viscous damping),
//!   for comparison with the solver.
//! - `sensitivity`: the rates of an equilibrium with respect to a reeled length or the payload,
//!   from its own Jacobian (the tangent of the solution path).
//! - `certificate`: `certify`, the rest certificate of a configuration: residual within the
//!   rest tolerance and the reduced tangent stiffness positive definite (a stable equilibrium).
//! - `solver`: `solve` (Newton from a guess such as a settled state or a previous equilibrium,
//!   with a robust fallback) and `solve_cold` (from the slack start: softened energy
//!   minimisations, then Newton).
//! - `continuation`: `solve_from`, the next equilibrium from the last one: its guess moved along
//!   the solution path (the tangent for the reeled lengths, a rigid turn for the azimuth)
//!   before `solve`.
//!
//! ```no_run
//! use dragline::model::{Drive, System};
//! use dragline::statics::{solve_cold, StaticOptions};
//! let sys = System::new(&dragline::rig::reference_rig(), None);
//! let drive = Drive { hoist_free_m: 1.143, drag_free_m: 4.206, ..Drive::default() };
//! let eq = solve_cold(&sys, &drive, &StaticOptions::default()).expect("equilibrium");
//! println!("{} iterations, residual {:.1e} of the weight", eq.iterations, eq.residual);
//! ```

pub mod certificate;
pub mod continuation;
pub mod equations;
pub mod linear;
pub mod matrix;
pub mod relax;
pub mod sensitivity;
pub mod solver;
pub mod strand;

pub use certificate::{certify, tangent, Certificate, Tangent};
pub use continuation::{predict, solve_from};
pub use equations::{Config, Equations, Residual};
pub use linear::{Factors, Structure};
pub use matrix::{BlockMatrix, Layout, Sink};
pub use relax::{
    relax, relax_cold, relax_then_solve, Damping, Placement, RelaxOptions, Relaxation,
};
pub use sensitivity::{
    element_tensions, segment_tensions, sensitivities, Parameter, SegmentTension, Sensitivity,
};
pub use solver::{
    solve, solve_cold, Phases, StaticError, StaticOptions, StaticSolution, SOFT_STIFFNESS_FACTORS,
};
