//! A small bounded Levenberg–Marquardt (Marquardt's diagonal scaling, Nielsen's damping update,
//! steps clamped to the bounds) over a residual function that may refuse a point.
//!
//! Own code rather than a crate: the residuals are static solves that can fail (a slack rope, no
//! equilibrium), which must reject a step rather than end the fit, and the parameters need
//! bounds; the `levenberg-marquardt` crate has neither.

use nalgebra::{DMatrix, DVector};

/// A least-squares problem: residuals r(p) and their Jacobian; either may refuse `p`.
pub trait Problem {
    /// Why a point is refused: the problem's own error type (its text goes into
    /// [`LmResult::refused`]).
    type Error: std::fmt::Display;
    /// Residuals at `p`, or why `p` is unacceptable.
    fn residuals(&mut self, p: &[f64]) -> Result<Vec<f64>, Self::Error>;
    /// Jacobian ∂r/∂p at `p` (rows: residuals), `r` the residuals there.
    fn jacobian(&mut self, p: &[f64], r: &[f64]) -> Result<DMatrix<f64>, Self::Error>;
    /// `p` (last passed to `residuals`) was accepted as the new iterate.
    fn accept(&mut self);
}

/// Where the iteration is, for a caller that shows progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Steps tried so far, accepted or rejected (at most [`LmOptions::max_iterations`]).
    pub iteration: usize,
    /// Half the sum of squared residuals at the current iterate.
    pub cost: f64,
}

/// Limits of the iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Most accepted-or-rejected steps.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction.
    pub cost_tolerance: f64,
    /// Stop when every step component is below this fraction of its parameter's range.
    pub step_tolerance: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iterations: 60,
            cost_tolerance: 1e-10,
            step_tolerance: 1e-9,
        }
    }
}

/// Where the iteration ended.
#[derive(Debug, Clone, PartialEq)]
pub struct LmResult {
    pub p: Vec<f64>,
    pub residuals: Vec<f64>,
    /// Jacobian at `p`.
    pub jacobian: DMatrix<f64>,
    /// ½ Σ r² at the start and at the end.
    pub cost_start: f64,
    pub cost: f64,
    /// Steps tried (accepted and rejected) and Jacobians formed.
    pub iterations: usize,
    pub jacobians: usize,
    /// Why it stopped.
    pub stop: String,
    /// Reasons of rejected trial points (the last few), for the report.
    pub refused: Vec<String>,
}

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

/// Minimise ½|r(p)|² from `p0` within `bounds`; `r0` the residuals at `p0`. Fails with the
/// problem's error only where a Jacobian cannot be formed (a refused trial point is recorded in
/// [`LmResult::refused`] and the step rejected).
pub fn minimise<P: Problem + ?Sized>(
    prob: &mut P,
    p0: &[f64],
    r0: Vec<f64>,
    bounds: &[[f64; 2]],
    opts: &LmOptions,
    progress: &dyn Fn(Step),
) -> Result<LmResult, P::Error> {
    let n = p0.len();
    let mut p = p0.to_vec();
    let mut r = r0;
    let mut j = prob.jacobian(&p, &r)?;
    let mut jacobians = 1;
    let cost_start = cost(&r);
    let mut c = cost_start;
    let mut lambda = 1e-3;
    let mut nu = 2.0;
    let mut refused = Vec::new();
    let mut stop = format!("{} steps, the most allowed", opts.max_iterations);
    let mut it = 0;
    while it < opts.max_iterations {
        it += 1;
        let a = j.transpose() * &j;
        let g = j.transpose() * DVector::from_column_slice(&r);
        if g.amax() < 1e-14 {
            stop = "gradient zero".into();
            break;
        }
        let mut m = a.clone();
        for k in 0..n {
            m[(k, k)] += lambda * a[(k, k)].max(1e-12);
        }
        let Some(chol) = m.cholesky() else {
            lambda *= nu;
            nu *= 2.0;
            continue;
        };
        let delta = chol.solve(&(-&g));
        let trial: Vec<f64> = (0..n)
            .map(|k| (p[k] + delta[k]).clamp(bounds[k][0], bounds[k][1]))
            .collect();
        let step: Vec<f64> = (0..n).map(|k| trial[k] - p[k]).collect();
        let small = (0..n).all(|k| {
            step[k].abs() <= opts.step_tolerance * (bounds[k][1] - bounds[k][0]).max(1e-12)
        });
        if small {
            stop = "step below tolerance".into();
            break;
        }
        match prob.residuals(&trial) {
            Ok(rt) => {
                let ct = cost(&rt);
                let s = DVector::from_column_slice(&step);
                // Predicted reduction of the linear model: −gᵀs − ½ sᵀAs.
                let pred = -(g.dot(&s)) - 0.5 * s.dot(&(&a * &s));
                if ct < c {
                    let rho = if pred > 0.0 { (c - ct) / pred } else { 1.0 };
                    prob.accept();
                    let rel = (c - ct) / c.max(1e-300);
                    p = trial;
                    r = rt;
                    c = ct;
                    lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                    nu = 2.0;
                    j = prob.jacobian(&p, &r)?;
                    jacobians += 1;
                    if rel < opts.cost_tolerance {
                        stop = "cost change below tolerance".into();
                        break;
                    }
                } else {
                    lambda *= nu;
                    nu *= 2.0;
                }
            }
            Err(why) => {
                if refused.len() >= 5 {
                    refused.remove(0);
                }
                refused.push(why.to_string());
                lambda *= nu;
                nu *= 2.0;
            }
        }
        if lambda > 1e12 {
            stop = "no step lowers the cost (damping at its limit)".into();
            break;
        }
        progress(Step {
            iteration: it,
            cost: c,
        });
    }
    Ok(LmResult {
        p,
        residuals: r,
        jacobian: j,
        cost_start,
        cost: c,
        iterations: it,
        jacobians,
        stop,
        refused,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as least squares, with a bound and a refused region.
    struct Rosen;
    impl Problem for Rosen {
        type Error = &'static str;
        fn residuals(&mut self, p: &[f64]) -> Result<Vec<f64>, &'static str> {
            if p[0] < -1.5 {
                return Err("refused");
            }
            Ok(vec![10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]])
        }
        fn jacobian(&mut self, p: &[f64], _r: &[f64]) -> Result<DMatrix<f64>, &'static str> {
            Ok(DMatrix::from_row_slice(
                2,
                2,
                &[-20.0 * p[0], 10.0, -1.0, 0.0],
            ))
        }
        fn accept(&mut self) {}
    }

    #[test]
    fn finds_rosenbrock_minimum() {
        let fit = |bounds: &[[f64; 2]]| {
            let mut pr = Rosen;
            let p0 = [-1.2, 1.0];
            let r0 = pr.residuals(&p0).expect("start");
            let seen = std::cell::RefCell::new(Vec::new());
            let res = minimise(&mut pr, &p0, r0, bounds, &LmOptions::default(), &|s| {
                seen.borrow_mut().push(s)
            })
            .expect("runs");
            let seen = seen.into_inner();
            // Progress: steps in increasing order up to the last one, the cost never rising.
            assert!(!seen.is_empty(), "no progress reported");
            assert!(seen.windows(2).all(|w| w[0].iteration < w[1].iteration));
            assert!(seen.windows(2).all(|w| w[1].cost <= w[0].cost), "{seen:?}");
            assert!(seen.iter().all(|s| s.iteration <= res.iterations));
            res
        };
        let res = fit(&[[-2.0, 2.0], [-2.0, 2.0]]);
        assert!(
            (res.p[0] - 1.0).abs() < 1e-6 && (res.p[1] - 1.0).abs() < 1e-6,
            "{res:?}"
        );
        // A bound that excludes the minimum: the fit ends on it.
        let res = fit(&[[-2.0, 0.5], [-2.0, 2.0]]);
        assert!((res.p[0] - 0.5).abs() < 1e-9, "{res:?}");
    }
}
