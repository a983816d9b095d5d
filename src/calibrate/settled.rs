//! The check of a calibrated rig by the paper's method: the dynamic settle from a slack start at
//! every measured pose (in parallel), compared with the measurements and the static solves.

use super::fit::Rms;
use super::observe::{command, observations, Noise, Prediction};
use crate::measured::MeasuredPose;
use crate::rig::RigSpec;
use crate::settle::{find_preset, CommandError, SimError, Simulator};
use serde::Serialize;

/// Why the dynamic check of a calibrated rig could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettleAllError {
    /// The rig's default preset cannot be used.
    #[error(transparent)]
    Preset(SimError),
    /// A simulator cannot be started at the pose of CSV line `line`.
    #[error("line {line}: {source}")]
    Start {
        /// The pose's line in the measurements file.
        line: usize,
        /// The simulator's reason.
        source: SimError,
    },
    /// The command of the pose of CSV line `line` is refused.
    #[error("line {line}: {source}")]
    Command {
        /// The pose's line in the measurements file.
        line: usize,
        /// Why the command was refused.
        source: CommandError,
    },
    /// A settle thread panicked (a bug).
    #[error("a settle thread panicked")]
    Panicked,
    /// A pose was left out of every cycle (a bug).
    #[error("a pose was not settled")]
    Missing,
}

/// The dynamic settle at one measured pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Settled {
    pub line: usize,
    pub converged: bool,
    /// Why the rig refuses the pose (bucket below ground, slack hoist), if it does.
    pub unreachable: Option<String>,
    /// Segments with a slack element.
    pub slack: Vec<String>,
    pub cg_m: [f64; 3],
    pub carry_angle_deg: f64,
}

impl Settled {
    /// Usable as an equilibrium: at rest, reachable, every segment taut.
    pub fn ok(&self) -> bool {
        self.converged && self.unreachable.is_none() && self.slack.is_empty()
    }
}

/// Settle `rig` (its default preset) at every pose the way the paper's manoeuvre does: poses
/// sharing a hoist length and azimuth form a cycle, settled from a slack start at the longest
/// drag, then reeled in pose by pose (each settle starting from the last equilibrium). Cycles run
/// in parallel on up to `threads` threads. Results are in the order of `poses`.
pub fn settle_all(
    rig: &RigSpec,
    poses: &[MeasuredPose],
    threads: usize,
) -> Result<Vec<Settled>, SettleAllError> {
    let preset = find_preset(rig, None).map_err(SettleAllError::Preset)?;
    let mut cycles: Vec<Vec<usize>> = Vec::new();
    for (i, p) in poses.iter().enumerate() {
        let same = |c: &Vec<usize>| {
            let q = &poses[c[0]];
            q.hoist_m == p.hoist_m && q.azimuth_rad == p.azimuth_rad
        };
        match cycles.iter_mut().find(|c| same(c)) {
            Some(c) => c.push(i),
            None => cycles.push(vec![i]),
        }
    }
    for c in &mut cycles {
        c.sort_by(|a, b| poses[*b].drag_m.total_cmp(&poses[*a].drag_m));
    }
    let cycle = |c: &[usize]| -> Result<Vec<(usize, Settled)>, SettleAllError> {
        let mut sim: Option<Simulator> = None;
        let mut out = Vec::new();
        for &i in c {
            let p = &poses[i];
            let cmd = command(p);
            let s = match sim.as_mut() {
                Some(s) => {
                    s.command(&cmd).map_err(|source| SettleAllError::Command {
                        line: p.line,
                        source,
                    })?;
                    s
                }
                None => sim.insert(Simulator::new(rig.clone(), preset.clone(), &cmd).map_err(
                    |source| SettleAllError::Start {
                        line: p.line,
                        source,
                    },
                )?),
            };
            let report = s.settle();
            let eq = s.equilibrium();
            out.push((
                i,
                Settled {
                    line: p.line,
                    converged: report.converged,
                    unreachable: eq.unreachable.map(|u| u.reason),
                    slack: eq
                        .pose
                        .segments
                        .iter()
                        .filter(|s| s.slack)
                        .map(|s| s.name.clone())
                        .collect(),
                    cg_m: eq.pose.bucket_or_nan().cg_m,
                    carry_angle_deg: eq.pose.carry_or_nan_deg(),
                },
            ));
        }
        Ok(out)
    };
    let threads = threads.clamp(1, cycles.len().max(1));
    let per = cycles.len().div_ceil(threads).max(1);
    let results: Vec<Result<Vec<(usize, Settled)>, SettleAllError>> = std::thread::scope(|s| {
        let handles: Vec<_> = cycles
            .chunks(per)
            .map(|group| {
                let cycle = &cycle;
                s.spawn(move || {
                    let mut all = Vec::new();
                    for c in group {
                        all.extend(cycle(c)?);
                    }
                    Ok(all)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or(Err(SettleAllError::Panicked)))
            .collect()
    });
    let mut out: Vec<Option<Settled>> = vec![None; poses.len()];
    for r in results {
        for (i, s) in r? {
            out[i] = Some(s);
        }
    }
    out.into_iter()
        .map(|s| s.ok_or(SettleAllError::Missing))
        .collect()
}

/// The settled poses as predictions (for residuals against the measurements).
pub fn as_predictions(settled: &[Settled]) -> Vec<Prediction> {
    settled
        .iter()
        .map(|s| Prediction {
            cg_m: s.cg_m,
            carry_angle_rad: s.carry_angle_deg.to_radians(),
            slack: s.slack.clone(),
        })
        .collect()
}

/// RMS errors of settled poses against the measurements (m, deg).
pub fn settled_rms(poses: &[MeasuredPose], settled: &[Settled]) -> Rms {
    let noise = Noise {
        position_m: 1.0,
        angle_rad: 1.0,
    };
    super::fit::rms(&observations(poses, noise), &as_predictions(settled))
}

/// Largest differences between settled and static poses: (CG distance m, carry angle deg).
pub fn largest_difference(settled: &[Settled], statics: &[Prediction]) -> (f64, f64) {
    settled
        .iter()
        .zip(statics)
        .fold((0.0, 0.0), |(dp, da), (s, p)| {
            let d = (0..3)
                .map(|k| (s.cg_m[k] - p.cg_m[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            let a = (s.carry_angle_deg - p.carry_angle_rad.to_degrees()).abs();
            (f64::max(dp, d), f64::max(da, a))
        })
}
