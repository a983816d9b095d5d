//! The payload estimated from measured rope tensions (docs/model.md §13): the mass (and, where
//! the data allow, its CG along the bucket) whose equilibrium puts the measured tensions at the
//! rig's measuring points (`measurements:` in the rig file).
//!
//! Gauss–Newton on the weighted least squares Σ((T_model − T_measured)/σ)²: each iteration is
//! one warm static solve at the current estimate and the tensions' rates with respect to the
//! payload from that equilibrium's own Jacobian (`statics::sensitivities`). The tensions are
//! nearly linear in the mass, so it converges in two or three iterations. 1σ comes from the
//! normal matrix at the answer, (JᵀWJ)⁻¹. The mass is fitted alone first; the CG along the
//! bucket's x is fitted too when the data determine it to within [`CG_DETERMINED`] of the
//! bucket's radius.

use crate::model::unreachable;
use crate::model::System;
use crate::rig::{MeasuringPoint, Payload, RigSpec, SegmentEnd};
use crate::settle::Command;
use crate::statics::{
    element_tensions, segment_tensions, sensitivities, solve, solve_cold, Equations, Parameter,
    SegmentTension, StaticOptions,
};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// The CG is estimated when its 1σ is at most this fraction of the bucket's radius.
pub const CG_DETERMINED: f64 = 0.1;
/// Most Gauss–Newton iterations per fit.
const MAX_ITERATIONS: usize = 30;
/// Converged when the mass moves less than this (kg) and the CG less than [`CG_SETTLED_M`]:
/// well above the noise of warm solves (tensions to about 1e-8 N, masses to 1e-9 kg), far
/// below any σ.
const MASS_SETTLED_KG: f64 = 1e-7;
const CG_SETTLED_M: f64 = 1e-8;

/// Measured tensions (N) and their 1σ (N; `None`: each measuring point's own `sigma`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    pub hoist_tension_n: f64,
    pub drag_tension_n: f64,
    pub sigma_n: Option<f64>,
}

/// The estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadEstimate {
    /// Payload mass (kg) and its 1σ (kg).
    pub mass_kg: f64,
    pub mass_sigma_kg: f64,
    /// Payload CG along the bucket's body x (m) and its 1σ, when the data determine it;
    /// otherwise the rig's payload CG was assumed.
    pub cg_x_m: Option<f64>,
    pub cg_x_sigma_m: Option<f64>,
    /// The CG used for the answer (bucket body frame, m).
    pub cg_m: [f64; 3],
    /// Model tensions at the measuring points at the estimate (N): hoist, drag.
    pub predicted_n: [f64; 2],
    /// The measurements (N) and the 1σ each was weighed with (N).
    pub measured_n: [f64; 2],
    pub sigma_n: [f64; 2],
    /// √Σ(T_model − T_measured)² (N).
    pub residual_n: f64,
    /// Whether Gauss–Newton settled (mass steps below 1e-7 kg) within its iterations.
    pub converged: bool,
    /// Whether the mass was held at 0: the tensions are lighter than an empty bucket's.
    pub at_zero: bool,
    pub iterations: usize,
}

/// Why an estimate cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimateError {
    #[error(
        "the rig file has no measuring point for the {0} tension: add `measurements: \
         {{{0}_tension: {{rope: <segment>, end: from|to, sigma: <N>}}}}` to it"
    )]
    NoMeasuringPoint(&'static str),
    #[error(
        "no 1σ for the {0} tension: give --sigma N, or a `sigma` for the measuring point in \
         the rig file"
    )]
    NoSigma(&'static str),
    #[error("{0}")]
    BadInput(String),
    #[error("cannot estimate the payload: {0}")]
    NotDetermined(String),
}

/// The two measuring points and the sigmas to weigh them with.
fn points(rig: &RigSpec, m: &Measured) -> Result<[(MeasuringPoint, f64); 2], EstimateError> {
    let pick = |p: &Option<MeasuringPoint>, which: &'static str| {
        let p = p.clone().ok_or(EstimateError::NoMeasuringPoint(which))?;
        let sigma = m
            .sigma_n
            .or(p.sigma_n)
            .ok_or(EstimateError::NoSigma(which))?;
        Ok((p, sigma))
    };
    Ok([
        pick(&rig.measurements.hoist_tension, "hoist")?,
        pick(&rig.measurements.drag_tension, "drag")?,
    ])
}

fn check_input(rig: &RigSpec, m: &Measured) -> Result<(), EstimateError> {
    for (name, v) in [
        ("hoist tension", m.hoist_tension_n),
        ("drag tension", m.drag_tension_n),
    ] {
        if !v.is_finite() || v < 0.0 {
            return Err(EstimateError::BadInput(format!(
                "the measured {name} is {v} N: a rope tension is a finite number ≥ 0 N"
            )));
        }
    }
    if let Some(s) = m.sigma_n {
        crate::ranges::TENSION_SIGMA
            .check(s)
            .map_err(|e| EstimateError::BadInput(format!("--sigma = {e}")))?;
    }
    rig.require_bucket("a payload estimate")
        .map_err(|e| EstimateError::BadInput(e.to_string()))?;
    Ok(())
}

/// The tension a measuring point reads, from the tensions (or their rates) by segment.
fn reading(sys: &System, rig: &RigSpec, by_segment: &[SegmentTension], p: &MeasuringPoint) -> f64 {
    let name = &rig.ropes[p.rope].name;
    let t = sys
        .segments
        .iter()
        .position(|s| &s.name == name)
        .map_or_else(SegmentTension::default, |i| by_segment[i]);
    match p.end {
        SegmentEnd::From => t.start_n,
        SegmentEnd::To => t.end_n,
    }
}

/// One fit's state: the system at the current payload and its equilibrium.
struct Fit<'a> {
    rig: &'a RigSpec,
    sys: System,
    cmd: Command,
    y: Vec<f64>,
    points: [(MeasuringPoint, f64); 2],
    measured: [f64; 2],
    iterations: usize,
}

impl Fit<'_> {
    fn drive(&self) -> crate::model::Drive {
        self.sys.held(
            self.cmd.hoist_length_m,
            self.cmd.drag_length_m,
            self.cmd.boom_azimuth_rad,
        )
    }

    /// Settle the current payload (warm from the last equilibrium).
    fn settle(&mut self) -> Result<(), EstimateError> {
        let d = self.drive();
        let opts = StaticOptions::default();
        let sol = solve(&self.sys, &d, &self.y, &opts)
            .or_else(|_| solve_cold(&self.sys, &d, &opts))
            .map_err(|e| EstimateError::NotDetermined(e.to_string()))?;
        let pose = self.sys.pose(&d, &sol.state, &mut self.sys.scratch());
        if let Some(u) = unreachable(self.rig, &pose) {
            return Err(EstimateError::NotDetermined(format!(
                "at {:.3} kg, {}",
                self.sys.payload.mass_kg, u.reason
            )));
        }
        self.y = sol.state;
        Ok(())
    }

    /// Model tensions at the measuring points and their rates with respect to `params`:
    /// (T, J), J row per measuring point.
    fn model(&self, params: &[Parameter]) -> Result<(DVector<f64>, DMatrix<f64>), EstimateError> {
        let d = self.drive();
        let eq = Equations::new(&self.sys, &d);
        let tensions = segment_tensions(&element_tensions(&eq, &eq.read(&self.y)));
        let rates = sensitivities(&self.sys, self.rig, &d, &self.y, params)
            .map_err(|e| EstimateError::NotDetermined(e.to_string()))?;
        let mut t = DVector::zeros(2);
        let mut j = DMatrix::zeros(2, params.len());
        for (r, (p, _)) in self.points.iter().enumerate() {
            t[r] = reading(&self.sys, self.rig, &tensions, p);
            for (c, s) in rates.iter().enumerate() {
                j[(r, c)] = reading(&self.sys, self.rig, &s.tension_rate, p);
            }
        }
        Ok((t, j))
    }

    fn weights(&self) -> DVector<f64> {
        DVector::from_iterator(2, self.points.iter().map(|(_, s)| 1.0 / (s * s)))
    }

    /// (JᵀWJ)⁻¹, if J has full column rank.
    fn covariance(&self, j: &DMatrix<f64>) -> Option<DMatrix<f64>> {
        let w = DMatrix::from_diagonal(&self.weights());
        (j.transpose() * w * j).try_inverse()
    }

    fn set(&mut self, mass_kg: f64, cg_x_m: f64) {
        let mut p: Payload = self.sys.payload;
        p.mass_kg = mass_kg;
        p.cg_m.x = cg_x_m;
        self.sys.set_payload(&p, self.rig);
    }

    /// Gauss–Newton over `params` (mass, then CG x if given) from the current payload.
    /// Returns whether it settled and whether the mass was held at 0.
    fn run(&mut self, params: &[Parameter]) -> Result<(bool, bool), EstimateError> {
        let meas = DVector::from_row_slice(&self.measured);
        let w = DMatrix::from_diagonal(&self.weights());
        let mut at_zero = false;
        for _ in 0..MAX_ITERATIONS {
            self.iterations += 1;
            self.settle()?;
            let (t, j) = self.model(params)?;
            let normal = j.transpose() * &w * &j;
            let step = normal
                .clone()
                .lu()
                .solve(&(j.transpose() * &w * (&meas - &t)))
                .ok_or_else(|| {
                    EstimateError::NotDetermined(
                        "the measured tensions do not change with the payload here".into(),
                    )
                })?;
            let (m0, x0) = (self.sys.payload.mass_kg, self.sys.payload.cg_m.x);
            let mut m = m0 + step[0];
            at_zero = m < 0.0;
            m = m.max(0.0);
            let x = if params.len() > 1 { x0 + step[1] } else { x0 };
            self.set(m, x);
            if (m - m0).abs() < MASS_SETTLED_KG && (x - x0).abs() < CG_SETTLED_M {
                self.settle()?;
                return Ok((true, at_zero));
            }
        }
        self.settle()?;
        Ok((false, at_zero))
    }
}

/// Estimate the payload of `rig` at the command `cmd` (its payload, if any, is the start)
/// from the measured tensions. `warm` is an equilibrium of the rig near the command (the
/// node's current state) to start the solves from; without one the first solve is cold.
pub fn estimate(
    rig: &RigSpec,
    cmd: &Command,
    measured: &Measured,
    warm: Option<&[f64]>,
) -> Result<PayloadEstimate, EstimateError> {
    check_input(rig, measured)?;
    let points = points(rig, measured)?;
    cmd.validate(&rig.limits)
        .map_err(|e| EstimateError::BadInput(format!("bad command: {e}")))?;
    let mut sys = System::new(rig, None);
    let start = cmd.payload.unwrap_or(rig.payload);
    sys.set_payload(&start, rig);
    let y = match warm.filter(|w| w.len() == sys.n_states) {
        Some(w) => w.to_vec(),
        None => {
            let d = sys.held(cmd.hoist_length_m, cmd.drag_length_m, cmd.boom_azimuth_rad);
            solve_cold(&sys, &d, &StaticOptions::default())
                .map_err(|e| EstimateError::NotDetermined(e.to_string()))?
                .state
        }
    };
    let mut fit = Fit {
        rig,
        sys,
        cmd: *cmd,
        y,
        points,
        measured: [measured.hoist_tension_n, measured.drag_tension_n],
        iterations: 0,
    };
    let mass = [Parameter::PayloadMass];
    let both = [Parameter::PayloadMass, Parameter::PayloadCgX];
    let (mut converged, mut at_zero) = fit.run(&mass)?;
    let start_x = fit.sys.payload.cg_m.x;
    let radius = fit.sys.bucket.map_or(0.0, |b| fit.sys.bodies[b].radius_m);
    let cg_sigma = |fit: &Fit, c: &DMatrix<f64>| -> Option<f64> {
        let s = c[(1, 1)].sqrt();
        (s.is_finite() && s <= CG_DETERMINED * radius && fit.sys.payload.mass_kg > 0.0).then_some(s)
    };
    let mut fit_cg = false;
    if !at_zero {
        let (_, j) = fit.model(&both)?;
        if fit
            .covariance(&j)
            .is_some_and(|c| cg_sigma(&fit, &c).is_some())
        {
            let mass_only = (fit.sys.payload, fit.y.clone(), converged);
            let (c2, z2) = fit.run(&both)?;
            let (_, j) = fit.model(&both)?;
            let sane = (fit.sys.payload.cg_m.x - start_x).abs() <= radius;
            if !z2
                && sane
                && fit
                    .covariance(&j)
                    .is_some_and(|c| cg_sigma(&fit, &c).is_some())
            {
                fit_cg = true;
                converged = c2;
            } else {
                // The CG wandered off the bucket or the data stopped determining it: keep the
                // mass-only answer.
                fit.sys.set_payload(&mass_only.0, rig);
                fit.y = mass_only.1;
                converged = mass_only.2;
                at_zero = false;
            }
        }
    }
    let params: &[Parameter] = if fit_cg { &both } else { &mass };
    let (t, j) = fit.model(params)?;
    let cov = fit.covariance(&j).ok_or_else(|| {
        EstimateError::NotDetermined(
            "the measured tensions do not change with the payload at this command".into(),
        )
    })?;
    let mass_sigma_kg = cov[(0, 0)].sqrt();
    let range = rig.limits.max_payload_kg.max(1e-3);
    if mass_sigma_kg.is_nan() || mass_sigma_kg > range {
        return Err(EstimateError::NotDetermined(format!(
            "the data determine the mass only to ±{mass_sigma_kg:.3} kg (1σ), more than the \
             rig's largest payload ({} kg): the tensions change by {:.3} N (hoist) and {:.3} N \
             (drag) per kg here against a sigma of {} N; measure more precisely, or at a pose \
             where the bucket hangs",
            rig.limits.max_payload_kg,
            j[(0, 0)],
            j[(1, 0)],
            fit.points[0].1
        )));
    }
    let residual_n = (DVector::from_row_slice(&fit.measured) - &t).norm();
    let p = fit.sys.payload;
    Ok(PayloadEstimate {
        mass_kg: p.mass_kg,
        mass_sigma_kg,
        cg_x_m: fit_cg.then_some(p.cg_m.x),
        cg_x_sigma_m: fit_cg.then(|| cov[(1, 1)].sqrt()),
        cg_m: [p.cg_m.x, p.cg_m.y, p.cg_m.z],
        predicted_n: [t[0], t[1]],
        measured_n: fit.measured,
        sigma_n: [fit.points[0].1, fit.points[1].1],
        residual_n,
        converged,
        at_zero,
        iterations: fit.iterations,
    })
}
