//! The model's answer at each measured pose: static equilibria by `statics::solve`, warm-started
//! from the previous solution at the same pose, and the weighted residuals against the
//! measurements.

use crate::measured::MeasuredPose;
use crate::model::System;
use crate::rig::RigSpec;
use crate::settle::{Command, CommandError};
use crate::statics::{solve, solve_cold, StaticOptions};

/// The 1-sigma noise of one observation, resolved from the row, the flags or the defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// CG coordinate noise (m).
    pub position_m: f64,
    /// Carry-angle noise (rad).
    pub angle_rad: f64,
}

/// What the model predicts at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Bucket CG, world frame (m).
    pub cg_m: [f64; 3],
    /// Carry angle (rad).
    pub carry_angle_rad: f64,
    /// Segments with a slack element.
    pub slack: Vec<String>,
}

/// One observed quantity of one pose: which, measured value, its sigma.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Index of the pose.
    pub pose: usize,
    /// 0..2: CG x, y, z; 3: carry angle.
    pub quantity: usize,
    /// Measured value (m or rad).
    pub value: f64,
    /// 1-sigma noise (m or rad).
    pub sigma: f64,
}

/// Names of the observed quantities, for reports.
pub const QUANTITY: [&str; 4] = [
    "bucket_cg_x_m",
    "bucket_cg_y_m",
    "bucket_cg_z_m",
    "carry_angle",
];

impl Observation {
    /// The model's value of this quantity.
    pub fn predicted(&self, p: &Prediction) -> f64 {
        match self.quantity {
            3 => p.carry_angle_rad,
            q => p.cg_m[q],
        }
    }
}

/// Every observation of the measured poses, with its noise.
pub fn observations(poses: &[MeasuredPose], default: Noise) -> Vec<Observation> {
    let mut out = Vec::new();
    for (i, p) in poses.iter().enumerate() {
        let sp = p.sigma_position_m.unwrap_or(default.position_m);
        let sa = p.sigma_angle_rad.unwrap_or(default.angle_rad);
        let values = [p.cg_x_m, p.cg_y_m, p.cg_z_m, p.carry_angle_rad];
        for (q, v) in values.iter().enumerate() {
            if let Some(value) = v {
                out.push(Observation {
                    pose: i,
                    quantity: q,
                    value: *value,
                    sigma: if q == 3 { sa } else { sp },
                });
            }
        }
    }
    out
}

/// Why the model gives no acceptable answer for a parameter set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvalError {
    #[error("line {line}: {error}")]
    Command { line: usize, error: CommandError },
    #[error("line {line}: no static equilibrium ({reason})")]
    NoEquilibrium { line: usize, reason: String },
    #[error("line {line}: segment(s) {segments} slack at the equilibrium")]
    Slack { line: usize, segments: String },
}

/// The commanded lengths of one pose.
pub fn command(p: &MeasuredPose) -> Command {
    Command {
        hoist_length_m: p.hoist_m,
        drag_length_m: p.drag_m,
        boom_azimuth_rad: p.azimuth_rad,
        payload: None,
    }
}

/// Solves the rig at every measured pose, keeping each pose's last accepted state as the warm
/// start of the next solve there.
#[derive(Debug, Clone)]
pub struct Evaluator {
    pub poses: Vec<MeasuredPose>,
    warm: Vec<Option<Vec<f64>>>,
    opts: StaticOptions,
}

impl Evaluator {
    pub fn new(poses: Vec<MeasuredPose>) -> Evaluator {
        let n = poses.len();
        Evaluator {
            poses,
            warm: vec![None; n],
            opts: StaticOptions::default(),
        }
    }

    /// Predictions for `rig` at every pose, and the states found (to `accept` as warm starts).
    /// A slack segment or a pose outside the rig's limits is an error.
    pub fn predict(&self, rig: &RigSpec) -> Result<(Vec<Prediction>, Vec<Vec<f64>>), EvalError> {
        let sys = System::new(rig, None);
        let mut sc = sys.scratch();
        let mut preds = Vec::with_capacity(self.poses.len());
        let mut states = Vec::with_capacity(self.poses.len());
        for (i, p) in self.poses.iter().enumerate() {
            let cmd = command(p);
            cmd.validate(&rig.limits)
                .map_err(|error| EvalError::Command {
                    line: p.line,
                    error,
                })?;
            let drive = sys.held(p.hoist_m, p.drag_m, p.azimuth_rad);
            let warm = self.warm[i].as_ref().filter(|w| w.len() == sys.n_states);
            let sol = match warm {
                Some(w) => solve(&sys, &drive, w, &self.opts)
                    .or_else(|_| solve_cold(&sys, &drive, &self.opts)),
                None => solve_cold(&sys, &drive, &self.opts),
            }
            .map_err(|e| EvalError::NoEquilibrium {
                line: p.line,
                reason: e.to_string(),
            })?;
            let pose = sys.pose(&drive, &sol.state, &mut sc);
            let slack: Vec<String> = pose
                .segments
                .iter()
                .filter(|s| s.slack)
                .map(|s| s.name.clone())
                .collect();
            if !slack.is_empty() {
                return Err(EvalError::Slack {
                    line: p.line,
                    segments: slack.join(", "),
                });
            }
            preds.push(Prediction {
                cg_m: pose.bucket_or_nan().cg_m,
                carry_angle_rad: pose.carry_or_nan_rad(),
                slack,
            });
            states.push(sol.state);
        }
        Ok((preds, states))
    }

    /// Keep `states` as the warm starts of the next solves.
    pub fn accept(&mut self, states: Vec<Vec<f64>>) {
        self.warm = states.into_iter().map(Some).collect();
    }
}

/// Weighted residuals (model − measured) / sigma, one per observation.
pub fn weighted(obs: &[Observation], preds: &[Prediction]) -> Vec<f64> {
    obs.iter()
        .map(|o| (o.predicted(&preds[o.pose]) - o.value) / o.sigma)
        .collect()
}
