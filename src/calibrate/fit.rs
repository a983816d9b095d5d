//! The fit: weighted nonlinear least squares of rig parameters against measured poses, with an
//! identifiability check before it, the covariance after it, and a dynamic-settle check of the
//! result.

use super::lm::{minimise, LmOptions, Problem, Step};
use super::observe::{
    observations, weighted, EvalError, Evaluator, Noise, Observation, Prediction, QUANTITY,
};
use super::params::{get, set, Parameter};
use crate::measured::MeasuredPose;
use crate::rig::RigSpec;
use nalgebra::DMatrix;
use serde::Serialize;

/// Below this, moving a parameter across its whole plausible range changes the weighted
/// residuals by less than this many sigma (to first order): the data cannot see it.
pub const MIN_SENSITIVITY_SIGMA: f64 = 0.01;
/// Condition number of the column-normalised weighted Jacobian above which the fit is refused:
/// parameters so nearly collinear that the data see only a combination (the covariance grows
/// as its square). Measured: the paper fit 26, the synthetic recovery of four parameters 3.0, a
/// left/right pair fitted separately from in-plane data 1.2e4.
pub const MAX_CONDITION: f64 = 1e3;
/// Condition number above which the report warns.
pub const WARN_CONDITION: f64 = 1e2;
/// Correlation magnitude above which the report warns.
pub const WARN_CORRELATION: f64 = 0.95;

/// How the fit is weighted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Noise of rows that state none.
    pub noise: Noise,
    /// Whether the noise was stated (flags or columns): the covariance is then absolute;
    /// otherwise it is scaled by the reduced chi-square.
    pub noise_stated: bool,
    pub lm: LmOptions,
}

/// A fitted parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitted {
    pub name: String,
    pub unit: &'static str,
    pub initial: f64,
    pub value: f64,
    /// 1-sigma uncertainty (same unit); `None` when there are no degrees of freedom to scale.
    pub sigma: Option<f64>,
    /// The 1-sigma scaled by the square root of the reduced chi-square (the uncertainty the
    /// scatter of the residuals implies); `None` without degrees of freedom.
    pub sigma_scaled: Option<f64>,
    pub bounds: [f64; 2],
    pub at_bound: bool,
}

/// One observation before and after.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointResidual {
    pub line: usize,
    pub hoist_m: f64,
    pub drag_m: f64,
    pub azimuth_rad: f64,
    /// `bucket_cg_x_m`, `bucket_cg_y_m`, `bucket_cg_z_m` or `carry_angle_deg`.
    pub quantity: String,
    /// Measured value, model before and after (m or deg).
    pub measured: f64,
    pub model_before: f64,
    pub model_after: f64,
    /// 1-sigma noise used (m or deg).
    pub sigma: f64,
}

/// Root mean square errors (m, deg) over the observations of each kind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rms {
    pub position_m: Option<f64>,
    pub carry_angle_deg: Option<f64>,
}

/// The fit's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitReport {
    pub parameters: Vec<Fitted>,
    /// Pairs with |correlation| above `WARN_CORRELATION`.
    pub correlations: Vec<(String, String, f64)>,
    pub warnings: Vec<String>,
    pub residuals: Vec<PointResidual>,
    pub rms_before: Rms,
    pub rms_after: Rms,
    /// Σ (residual/sigma)² before and after, observations, degrees of freedom.
    pub chi2_before: f64,
    pub chi2_after: f64,
    pub observations: usize,
    pub dof: usize,
    pub reduced_chi2: Option<f64>,
    pub covariance_scaled_by_reduced_chi2: bool,
    /// Condition number of the column-normalised weighted Jacobian at the start and the end.
    pub condition_start: f64,
    pub condition_end: f64,
    pub iterations: usize,
    pub jacobians: usize,
    pub stop: String,
}

/// Why no fit was made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("{observations} observation(s) for {parameters} parameter(s): measure more poses or fit fewer parameters")]
    TooFew {
        observations: usize,
        parameters: usize,
    },
    #[error(
        "the starting rig cannot be used at measured {0}: fix the rig or the measured lengths"
    )]
    Start(EvalError),
    #[error("not identifiable: {0}")]
    NotIdentifiable(String),
    #[error("{0}")]
    Failed(StepError),
}

/// Why the fit could not evaluate the model at a parameter set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The static model refused the parameter set at some measured pose.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// Neither side of a finite-difference step has an equilibrium.
    #[error("{name}: the model has no usable equilibrium {step} {unit} either side of {at}")]
    NoEquilibrium {
        /// The parameter's name.
        name: String,
        /// The finite-difference step, in `unit`.
        step: f64,
        /// The parameter's unit (`m` or `kg`).
        unit: &'static str,
        /// The parameter's value the step was taken from, in `unit`.
        at: f64,
    },
}

struct Fit<'a> {
    rig: RigSpec,
    params: &'a [Parameter],
    obs: &'a [Observation],
    eval: Evaluator,
    pending: Option<Vec<Vec<f64>>>,
}

impl Fit<'_> {
    fn rig_at(&self, p: &[f64]) -> RigSpec {
        let mut rig = self.rig.clone();
        for (k, par) in self.params.iter().enumerate() {
            set(&mut rig, &par.target, p[k]);
        }
        rig
    }

    fn predict(&self, p: &[f64]) -> Result<(Vec<Prediction>, Vec<Vec<f64>>), EvalError> {
        self.eval.predict(&self.rig_at(p))
    }
}

impl Problem for Fit<'_> {
    type Error = StepError;

    fn residuals(&mut self, p: &[f64]) -> Result<Vec<f64>, StepError> {
        let (preds, states) = self.predict(p)?;
        self.pending = Some(states);
        Ok(weighted(self.obs, &preds))
    }

    /// Central differences (one-sided at a bound or where one side is refused).
    fn jacobian(&mut self, p: &[f64], r: &[f64]) -> Result<DMatrix<f64>, StepError> {
        let mut j = DMatrix::zeros(r.len(), p.len());
        for (k, par) in self.params.iter().enumerate() {
            let h = par.step;
            let at = |x: f64| {
                let mut q = p.to_vec();
                q[k] = x;
                q
            };
            let plus = (p[k] + h <= par.bounds[1])
                .then(|| self.predict(&at(p[k] + h)))
                .and_then(Result::ok);
            let minus = (p[k] - h >= par.bounds[0])
                .then(|| self.predict(&at(p[k] - h)))
                .and_then(Result::ok);
            let col: Vec<f64> = match (plus, minus) {
                (Some((a, _)), Some((b, _))) => {
                    let (ra, rb) = (weighted(self.obs, &a), weighted(self.obs, &b));
                    ra.iter()
                        .zip(&rb)
                        .map(|(x, y)| (x - y) / (2.0 * h))
                        .collect()
                }
                (Some((a, _)), None) => weighted(self.obs, &a)
                    .iter()
                    .zip(r)
                    .map(|(x, y)| (x - y) / h)
                    .collect(),
                (None, Some((b, _))) => r
                    .iter()
                    .zip(&weighted(self.obs, &b))
                    .map(|(x, y)| (x - y) / h)
                    .collect(),
                (None, None) => {
                    return Err(StepError::NoEquilibrium {
                        name: par.name.clone(),
                        step: h,
                        unit: par.unit,
                        at: p[k],
                    })
                }
            };
            for (i, v) in col.into_iter().enumerate() {
                j[(i, k)] = v;
            }
        }
        Ok(j)
    }

    fn accept(&mut self) {
        if let Some(s) = self.pending.take() {
            self.eval.accept(s);
        }
    }
}

/// Column norms of `j` and the condition number of `j` with unit columns.
fn conditioning(j: &DMatrix<f64>) -> (Vec<f64>, f64, DMatrix<f64>) {
    let norms: Vec<f64> = (0..j.ncols()).map(|k| j.column(k).norm()).collect();
    let mut jn = j.clone();
    for (k, n) in norms.iter().enumerate() {
        if *n > 0.0 {
            jn.column_mut(k).scale_mut(1.0 / n);
        }
    }
    let svd = jn.clone().svd(false, true);
    let s = &svd.singular_values;
    let cond = if s.min() > 0.0 {
        s.max() / s.min()
    } else {
        f64::INFINITY
    };
    let v_t = svd.v_t.unwrap_or_else(|| DMatrix::zeros(0, 0));
    // The right singular vector of the smallest singular value (a row of Vᵀ).
    let weakest = s.imin();
    let v = if v_t.nrows() > weakest {
        v_t.rows(weakest, 1).into_owned()
    } else {
        DMatrix::zeros(1, j.ncols())
    };
    (norms, cond, v)
}

/// Refuse a fit the data cannot determine, naming the parameter(s).
fn check_identifiable(j: &DMatrix<f64>, params: &[Parameter]) -> Result<f64, FitError> {
    let (norms, cond, v) = conditioning(j);
    let blind: Vec<String> = params
        .iter()
        .zip(&norms)
        .filter(|(p, n)| *n * 0.5 * (p.plausible[1] - p.plausible[0]) < MIN_SENSITIVITY_SIGMA)
        .map(|(p, n)| {
            format!(
                "{} (moving it across its plausible range [{:.4}, {:.4}] {} changes the weighted residuals by {:.2e} sigma to first order)",
                p.name,
                p.plausible[0],
                p.plausible[1],
                p.unit,
                n * 0.5 * (p.plausible[1] - p.plausible[0])
            )
        })
        .collect();
    if !blind.is_empty() {
        return Err(FitError::NotIdentifiable(format!(
            "the measured poses cannot see {}; measure what it moves (positions as well as carry angles, other lengths) or leave it out of --fit",
            blind.join("; ")
        )));
    }
    if cond > MAX_CONDITION {
        let mixed: Vec<String> = params
            .iter()
            .enumerate()
            .filter(|(k, _)| v[(0, *k)].abs() > 0.2)
            .map(|(k, p)| format!("{:+.2} x {}", v[(0, k)], p.name))
            .collect();
        return Err(FitError::NotIdentifiable(format!(
            "condition number {cond:.2e} (above {MAX_CONDITION:.0e}): the data cannot see the combination {} of these parameters (in units of each one's own sensitivity); fit fewer of them (tie left/right points with `*`) or measure poses that separate them",
            mixed.join(", ")
        )));
    }
    Ok(cond)
}

pub fn rms(obs: &[Observation], preds: &[Prediction]) -> Rms {
    let mut sums = [(0.0, 0usize), (0.0, 0usize)];
    for o in obs {
        let e = o.predicted(&preds[o.pose]) - o.value;
        let (k, e) = if o.quantity == 3 {
            (1, e.to_degrees())
        } else {
            (0, e)
        };
        sums[k].0 += e * e;
        sums[k].1 += 1;
    }
    let f = |(s, n): (f64, usize)| (n > 0).then(|| (s / n as f64).sqrt());
    Rms {
        position_m: f(sums[0]),
        carry_angle_deg: f(sums[1]),
    }
}

/// Fit `params` of `rig` to `poses`, calling `progress` after every step of the iteration.
/// Returns the calibrated rig and the report.
pub fn fit(
    rig: &RigSpec,
    params: &[Parameter],
    poses: Vec<MeasuredPose>,
    opts: &FitOptions,
    progress: &dyn Fn(Step),
) -> Result<(RigSpec, FitReport), FitError> {
    let obs = observations(&poses, opts.noise);
    let (m, n) = (obs.len(), params.len());
    if m < n || n == 0 {
        return Err(FitError::TooFew {
            observations: m,
            parameters: n,
        });
    }
    let mut f = Fit {
        rig: rig.clone(),
        params,
        obs: &obs,
        eval: Evaluator::new(poses.clone()),
        pending: None,
    };
    let p0: Vec<f64> = params.iter().map(|p| get(rig, &p.target)).collect();
    let (pred0, states0) = f.predict(&p0).map_err(FitError::Start)?;
    f.eval.accept(states0);
    let r0 = weighted(&obs, &pred0);
    let j0 = f.jacobian(&p0, &r0).map_err(FitError::Failed)?;
    let condition_start = check_identifiable(&j0, params)?;
    let bounds: Vec<[f64; 2]> = params.iter().map(|p| p.bounds).collect();
    let res =
        minimise(&mut f, &p0, r0.clone(), &bounds, &opts.lm, progress).map_err(FitError::Failed)?;
    let fitted_rig = f.rig_at(&res.p);
    let (pred1, _) = f.predict(&res.p).map_err(|e| FitError::Failed(e.into()))?;
    let (_, condition_end, _) = conditioning(&res.jacobian);
    let chi2_before: f64 = r0.iter().map(|x| x * x).sum();
    let chi2_after: f64 = res.residuals.iter().map(|x| x * x).sum();
    let dof = m - n;
    let reduced = (dof > 0).then(|| chi2_after / dof as f64);
    let scale = if opts.noise_stated {
        Some(1.0)
    } else {
        reduced
    };
    let mut warnings = Vec::new();
    let cov = (res.jacobian.transpose() * &res.jacobian).try_inverse();
    if cov.is_none() {
        warnings
            .push("the weighted normal matrix is singular at the solution: no uncertainty".into());
    }
    let sig = |k: usize, scale: Option<f64>| -> Option<f64> {
        let c = cov.as_ref()?;
        Some((c[(k, k)] * scale?).sqrt())
    };
    let parameters: Vec<Fitted> = params
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let v = res.p[k];
            let tol = 1e-9 * (p.bounds[1] - p.bounds[0]);
            Fitted {
                name: p.name.clone(),
                unit: p.unit,
                initial: p0[k],
                value: v,
                sigma: sig(k, scale),
                sigma_scaled: sig(k, reduced),
                bounds: p.bounds,
                at_bound: v <= p.bounds[0] + tol || v >= p.bounds[1] - tol,
            }
        })
        .collect();
    let loose: Vec<String> = params
        .iter()
        .zip(&parameters)
        .filter(|(q, p)| {
            p.sigma
                .is_some_and(|s| s > 0.5 * (q.plausible[1] - q.plausible[0]))
        })
        .map(|(q, p)| {
            format!(
                "{} (1 sigma {:.3e} {} exceeds half its plausible range [{:.4}, {:.4}])",
                p.name,
                p.sigma.unwrap_or(f64::NAN),
                p.unit,
                q.plausible[0],
                q.plausible[1]
            )
        })
        .collect();
    if !loose.is_empty() {
        return Err(FitError::NotIdentifiable(format!(
            "the measured poses do not constrain {}; fit fewer parameters or measure more",
            loose.join("; ")
        )));
    }
    let mut correlations = Vec::new();
    if let Some(c) = &cov {
        for a in 0..n {
            for b in a + 1..n {
                let rho = c[(a, b)] / (c[(a, a)] * c[(b, b)]).sqrt();
                if rho.abs() > WARN_CORRELATION {
                    warnings.push(format!(
                        "{} and {} are correlated ({rho:+.3}): the data constrain mainly their combination",
                        params[a].name, params[b].name
                    ));
                    correlations.push((params[a].name.clone(), params[b].name.clone(), rho));
                }
            }
        }
    }
    for p in parameters.iter().filter(|p| p.at_bound) {
        warnings.push(format!(
            "{} ended on its bound [{:.4}, {:.4}] {}: its uncertainty is not meaningful, the data pull it further",
            p.name, p.bounds[0], p.bounds[1], p.unit
        ));
    }
    if condition_end > WARN_CONDITION {
        warnings.push(format!(
            "condition number {condition_end:.2e} at the solution: the parameters are poorly separated by these poses"
        ));
    }
    if scale.is_none() {
        warnings.push(
            "no degrees of freedom and no stated noise: uncertainties cannot be estimated".into(),
        );
    }
    if let (true, Some(rc)) = (opts.noise_stated, reduced) {
        if rc > 4.0 {
            warnings.push(format!(
                "reduced chi-square {rc:.2}: the residuals are larger than the stated noise (the model cannot match these poses, or the noise is understated); the uncertainties are absolute, from the stated noise"
            ));
        }
    }
    let residuals = obs
        .iter()
        .map(|o| {
            let pose = &poses[o.pose];
            let unit = |x: f64| if o.quantity == 3 { x.to_degrees() } else { x };
            PointResidual {
                line: pose.line,
                hoist_m: pose.hoist_m,
                drag_m: pose.drag_m,
                azimuth_rad: pose.azimuth_rad,
                quantity: if o.quantity == 3 {
                    "carry_angle_deg".into()
                } else {
                    QUANTITY[o.quantity].into()
                },
                measured: unit(o.value),
                model_before: unit(o.predicted(&pred0[o.pose])),
                model_after: unit(o.predicted(&pred1[o.pose])),
                sigma: unit(o.sigma),
            }
        })
        .collect();
    let report = FitReport {
        parameters,
        correlations,
        warnings,
        residuals,
        rms_before: rms(&obs, &pred0),
        rms_after: rms(&obs, &pred1),
        chi2_before,
        chi2_after,
        observations: m,
        dof,
        reduced_chi2: reduced,
        covariance_scaled_by_reduced_chi2: !opts.noise_stated,
        condition_start,
        condition_end,
        iterations: res.iterations,
        jacobians: res.jacobians,
        stop: res.stop,
    };
    Ok((fitted_rig, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calibrate::params::resolve;
    use crate::rig::reference_rig;

    fn params() -> Vec<Parameter> {
        let rig = reference_rig();
        ["machine.drag_reel_offset", "bodies.bucket.points.arch.x"]
            .iter()
            .map(|n| resolve(&rig, n).expect("name"))
            .collect()
    }

    #[test]
    fn identifiability() {
        let p = params();
        let good = DMatrix::from_row_slice(3, 2, &[10.0, 1.0, 2.0, 30.0, 5.0, -4.0]);
        assert!(check_identifiable(&good, &p).is_ok_and(|c| c < 10.0));
        // A blind column: named, the other not.
        let blind = DMatrix::from_row_slice(3, 2, &[10.0, 0.0, 2.0, 1e-9, 5.0, 0.0]);
        let e = check_identifiable(&blind, &p)
            .expect_err("blind")
            .to_string();
        assert!(e.contains("cannot see bodies.bucket.points.arch.x"), "{e}");
        assert!(!e.contains("machine.drag_reel_offset ("), "{e}");
        // Collinear columns: both named as a combination.
        let col = DMatrix::from_row_slice(3, 2, &[10.0, 20.0, 2.0, 4.0 + 1e-6, 5.0, 10.0]);
        let e = check_identifiable(&col, &p)
            .expect_err("collinear")
            .to_string();
        assert!(
            e.contains("condition number") && e.contains("combination"),
            "{e}"
        );
        assert!(
            e.contains("machine.drag_reel_offset") && e.contains("arch.x"),
            "{e}"
        );
    }
}
