//! One point of a chart: what the rig does at one hoist and drag length.

use super::nulls;
use crate::settle::{Equilibrium, Method};
use serde::{Deserialize, Serialize};

/// How a point ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// At rest (docs/model.md §7) and a state the rig can take.
    Converged,
    /// At rest, but the rig cannot take it (slack hoist, bucket below the ground).
    Unreachable,
    /// Not at rest: the pose is the last one reached, not an equilibrium.
    NotConverged,
}

impl Status {
    /// The name used in the CSV and JSON outputs.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Unreachable => "unreachable",
            Status::NotConverged => "not_converged",
        }
    }
}

/// One segment's loads at a point (N).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentPoint {
    pub name: String,
    /// Tension of the first element, at the segment's `from` end (N).
    #[serde(deserialize_with = "nulls::number")]
    pub tension_start_n: f64,
    /// Tension of the last element, at the `to` end (N).
    #[serde(deserialize_with = "nulls::number")]
    pub tension_end_n: f64,
    /// Largest element tension (N).
    #[serde(deserialize_with = "nulls::number")]
    pub tension_max_n: f64,
    /// Some element is not stretched.
    pub slack: bool,
    /// The lowest tension is below the segment's own weight (it hangs rather than pulls).
    pub sagging: bool,
    /// Largest tension over the segment's rated load (NaN: no rating, or no equilibrium).
    #[serde(deserialize_with = "nulls::number")]
    pub load_ratio: f64,
}

/// The equilibrium at one hoist and drag length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartPoint {
    /// Commanded hoist rope length from the drum (m).
    #[serde(deserialize_with = "nulls::number")]
    pub hoist_m: f64,
    /// Commanded drag rope length from the drum (m).
    #[serde(deserialize_with = "nulls::number")]
    pub drag_m: f64,
    /// Boom azimuth (rad).
    #[serde(deserialize_with = "nulls::number")]
    pub azimuth_rad: f64,
    pub status: Status,
    /// Why a point is unreachable or not converged.
    pub message: Option<String>,
    /// Bucket CG (world, m).
    #[serde(deserialize_with = "nulls::numbers3")]
    pub bucket_cg_m: [f64; 3],
    /// Bucket reference point (world, m).
    #[serde(deserialize_with = "nulls::numbers3")]
    pub bucket_reference_m: [f64; 3],
    /// Carry angle, lip up positive (deg).
    #[serde(deserialize_with = "nulls::number")]
    pub carry_angle_deg: f64,
    /// Bucket attitude in the paper's sequence (deg; pitch with the carry-angle sign).
    #[serde(deserialize_with = "nulls::number")]
    pub pitch_deg: f64,
    #[serde(deserialize_with = "nulls::number")]
    pub roll_deg: f64,
    #[serde(deserialize_with = "nulls::number")]
    pub yaw_deg: f64,
    /// Every segment, in the rig's order.
    pub segments: Vec<SegmentPoint>,
    /// Largest segment load over the rig weight (NaN where the point did not converge).
    #[serde(deserialize_with = "nulls::number")]
    pub load_factor: f64,
    /// Whether `load_factor` is at least the rig's `limits.tight_line_load_factor`.
    pub tight_line: bool,
    /// The rated segment nearest its rating, and its load over the rating (NaN: none rated).
    pub highest_ratio_segment: Option<String>,
    #[serde(deserialize_with = "nulls::number")]
    pub highest_ratio: f64,
    /// Rates of the largest load with respect to the commanded hoist and drag lengths (N/m).
    #[serde(deserialize_with = "nulls::number")]
    pub largest_rate_hoist_n_per_m: f64,
    #[serde(deserialize_with = "nulls::number")]
    pub largest_rate_drag_n_per_m: f64,
    /// Largest net force on any mass at the end, relative to the rig weight.
    #[serde(deserialize_with = "nulls::number")]
    pub force_residual: f64,
    /// `static` or `dynamic`.
    pub method: Method,
    /// Iterations of the static solve (static method).
    pub static_iterations: Option<usize>,
    /// RK4 steps of the settle loop (for the static method, those of the rest check).
    pub steps: u64,
}

impl ChartPoint {
    /// The point as an equilibrium answer reports it.
    pub fn from_equilibrium(eq: &Equilibrium) -> ChartPoint {
        let r = &eq.report;
        let (status, message) = if !r.converged {
            (
                Status::NotConverged,
                Some(format!(
                    "not at rest ({:?} after {:.2} s simulated; residual {:.2e} of the weight)",
                    r.outcome, r.simulated_time_s, r.motion.force_residual
                )),
            )
        } else if let Some(u) = &eq.unreachable {
            (Status::Unreachable, Some(u.reason.clone()))
        } else {
            (Status::Converged, None)
        };
        let b = &eq.pose.bucket_or_nan();
        let t = eq.tight_line.as_ref();
        let ratio_of = |name: &str| {
            t.and_then(|t| t.segments.iter().find(|s| s.name == name))
                .and_then(|s| s.ratio)
                .unwrap_or(f64::NAN)
        };
        let highest = t.and_then(|t| t.highest_ratio.as_ref());
        ChartPoint {
            hoist_m: eq.command.hoist_length_m,
            drag_m: eq.command.drag_length_m,
            azimuth_rad: eq.command.boom_azimuth_rad,
            status,
            message,
            bucket_cg_m: b.cg_m,
            bucket_reference_m: b.reference_point_m,
            carry_angle_deg: eq.pose.carry_or_nan_deg(),
            pitch_deg: b.attitude.pitch_rad.to_degrees(),
            roll_deg: b.attitude.roll_rad.to_degrees(),
            yaw_deg: b.attitude.yaw_rad.to_degrees(),
            segments: eq
                .pose
                .segments
                .iter()
                .map(|s| SegmentPoint {
                    name: s.name.clone(),
                    tension_start_n: s.tension_start_n,
                    tension_end_n: s.tension_end_n,
                    tension_max_n: s.tension_max_n,
                    slack: s.slack,
                    sagging: s.sagging,
                    load_ratio: ratio_of(&s.name),
                })
                .collect(),
            load_factor: t.map_or(f64::NAN, |t| t.load_factor),
            tight_line: t.is_some_and(|t| t.tight),
            highest_ratio_segment: highest.map(|h| h.segment.clone()),
            highest_ratio: highest.map_or(f64::NAN, |h| h.ratio),
            largest_rate_hoist_n_per_m: t.map_or(f64::NAN, |t| t.largest_rate_hoist_n_per_m),
            largest_rate_drag_n_per_m: t.map_or(f64::NAN, |t| t.largest_rate_drag_n_per_m),
            force_residual: r.motion.force_residual,
            method: r.method,
            static_iterations: r.static_iterations,
            steps: r.steps,
        }
    }
}
