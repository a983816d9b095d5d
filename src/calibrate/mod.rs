//! Calibration: fit named rig parameters to measured bucket poses by weighted nonlinear least
//! squares over the static equilibria.
//!
//! - `params`: the fit parameters, dotted paths into the rig file, with plausibility bounds.
//! - `observe`: the model at each measured pose (warm-started `statics::solve`), weighted
//!   residuals (model − measured)/sigma of the CG coordinates and the carry angle.
//! - `lm`: a bounded Levenberg–Marquardt that lets a trial point be refused (slack segment,
//!   no equilibrium).
//! - `fit`: identifiability check (blind or collinear parameters refused, by name), the fit,
//!   covariance (JᵀJ)⁻¹ of the weighted Jacobian, correlations, residuals before and after.
//! - `settled`: the result checked by the dynamic settle at every pose.
//! - `rigfile`: the calibrated rig file, written over the input's text.

pub mod fit;
pub mod lm;
pub mod observe;
pub mod params;
pub mod rigfile;
pub mod settled;

pub use fit::{fit, FitError, FitOptions, FitReport, Fitted, PointResidual, Rms, StepError};
pub use lm::Step as FitStep;
pub use observe::{EvalError, Evaluator, Noise, Prediction};
pub use params::{resolve, resolve_spec, ParamError, Parameter};
pub use settled::{largest_difference, settle_all, settled_rms, SettleAllError, Settled};
