//! The validated rig: every number in SI units (m, kg, s, N, rad), every reference resolved.
//!
//! A `RigSpec` is plain data: it is what a rig file says, checked. `model::System` is built from it.

use crate::ranges::{
    OutOfRange, Range, MAX_TIME, REEL_SPEED, REST_ANGULAR_RATE, REST_FORCE_RESIDUAL, REST_HOLD,
    REST_SPEED, SWING_SPEED, TIME_STEP_SAFETY,
};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// A 3-vector in metres (or whatever the field's doc says).
pub type Vec3 = Vector3<f64>;

/// One of the two reeled ropes: its commanded length is measured from the drum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reel {
    Hoist,
    Drag,
}

impl Reel {
    /// `hoist` or `drag`, as a rig file's `length: {reeled: ...}` names it.
    pub fn word(self) -> &'static str {
        match self {
            Reel::Hoist => "hoist",
            Reel::Drag => "drag",
        }
    }
}

/// Where a rope end is attached.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Anchor {
    /// A point fixed to the machine (boom point, fairlead), index into `MachineSpec::points`.
    Machine { point: usize },
    /// A point of a body, index into `RigSpec::bodies` and that body's `points`.
    Body { body: usize, point: usize },
}

/// A point fixed to the machine, given at boom azimuth 0 (world frame, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachinePoint {
    pub name: String,
    pub position_m: Vec3,
}

/// The machine: prescribed points and the reel offsets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachineSpec {
    pub points: Vec<MachinePoint>,
    /// Rope inside the machine for the hoist reel: free length = commanded - offset (m).
    pub hoist_reel_offset_m: f64,
    /// Same for the drag reel (m).
    pub drag_reel_offset_m: f64,
}

/// A named attachment point of a body, in body-reference coordinates (m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyPoint {
    pub name: String,
    pub position_m: Vec3,
}

/// A rigid body (docs/model.md §4).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodySpec {
    pub name: String,
    pub mass_kg: f64,
    /// Centre of mass in body-reference coordinates (m).
    pub cg_m: Vec3,
    /// Inertia about the CG in body axes (kg·m²), symmetric positive definite.
    pub inertia_kg_m2: Matrix3<f64>,
    pub points: Vec<BodyPoint>,
}

/// How a rope segment's unstretched length is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RopeLength {
    /// A fixed unstretched length (m).
    Fixed { length_m: f64 },
    /// Reeled: free length = commanded length - reel offset.
    Reeled { reel: Reel },
}

/// A frictionless sheave the rope runs over: the rope is one piece, free to slide.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SheaveSpec {
    /// The body the sheave belongs to and its point there.
    pub body: usize,
    pub point: usize,
    /// Particles on the from→sheave side and on the sheave→to side.
    pub particles_split: [usize; 2],
}

/// A rope or chain segment (docs/model.md §3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RopeSpec {
    pub name: String,
    pub from: Anchor,
    pub to: Anchor,
    pub via: Option<SheaveSpec>,
    /// Number of particles (beads) in the whole segment.
    pub particles: usize,
    pub mass_per_length_kg_m: f64,
    pub length: RopeLength,
    /// Static axial stiffness EA (N): at rest the tension is EA·strain.
    pub ea_static_n: f64,
    /// Stiffness of the Maxwell arm (N).
    pub ea_dynamic_arm_n: f64,
    /// Relaxation time of the Maxwell arm, C/K_v (s).
    pub relaxation_time_s: f64,
    /// The largest tension the segment is rated to carry (N), if the rig file gives one:
    /// `tight_line` reports each load's ratio to it and the margin before it is reached.
    pub rated_load_n: Option<f64>,
}

/// One artificial-load law (docs/model.md §6, extended by a mass-proportional linear term and a
/// crossing term): |F| = f_T·(clamp(factor·V², min, max) + (rate + crossing·w)·m·V), opposite
/// to the velocity, where w = V⁸/(V⁸ + (|a|·τ)⁸) is near 1 only while the mass moves fast for
/// the real acceleration |a| it has, i.e. as it passes through its own equilibrium. The bounds
/// apply to the paper's quadratic term only, so the linear terms decay with no floor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct LoadLaw {
    /// Mass- (or inertia-) proportional linear damping rate (1/s); 0 in the paper's preset.
    pub rate_per_s: f64,
    /// Quadratic factor: kg/m for forces, kg·m² for moments.
    pub factor: f64,
    /// Lower bound of the magnitude (N or N·m), acts like dry friction.
    pub min: f64,
    /// Upper bound of the magnitude (N or N·m).
    pub max: f64,
    /// Extra linear rate applied as the mass crosses its equilibrium (1/s); 0 = off.
    pub crossing_rate_per_s: f64,
    /// Time scale τ of the crossing test (s): the crossing rate takes over once the speed
    /// exceeds |a|·τ (half of it at equality).
    pub crossing_time_s: f64,
}

impl LoadLaw {
    /// No artificial load at all.
    pub const NONE: LoadLaw = LoadLaw {
        rate_per_s: 0.0,
        factor: 0.0,
        min: 0.0,
        max: f64::INFINITY,
        crossing_rate_per_s: 0.0,
        crossing_time_s: 0.0,
    };
}

/// The artificial loads of one member (rope particles or a body).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct MemberLoads {
    /// On particles (ropes) or on the body's CG translation.
    pub force: LoadLaw,
    /// On the body's rotation (bodies only).
    pub moment: LoadLaw,
}

/// A named preset of artificial loads: one entry per rope and per body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArtificialPreset {
    pub name: String,
    /// Indexed like `RigSpec::ropes`.
    pub ropes: Vec<MemberLoads>,
    /// Indexed like `RigSpec::bodies`.
    pub bodies: Vec<MemberLoads>,
    /// Time to raise f_T from 0 to 1 once the ropes hold (s).
    pub ramp_up_s: f64,
    /// Time to lower f_T from 1 to 0 before the state is checked (s).
    pub ramp_down_s: f64,
    /// How f_T falls over `ramp_down_s` (for [`RampShape::Tracking`], at most that long).
    pub ramp_down_shape: RampShape,
    /// f_T while the ropes are reeling (0 in the paper).
    pub while_moving: f64,
}

/// The shape of f_T's fall from 1 to 0 (docs/model.md §6, paper Figure 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RampShape {
    /// 1 − smoothstep: C¹, the whole fall in the middle of the ramp.
    Smooth,
    /// Geometric: f_T = 10⁻⁴ˣ over the ramp (x from 0 to 1), then 0. A dry-friction floor
    /// (f_T·min) then falls by the same fraction per second all the way down, slowly enough for
    /// a stuck mass to creep after it onto its equilibrium instead of being let go at once.
    Exponential,
    /// Feedback for presets with a dry-friction floor: f_T is set so that the largest floor
    /// stays a fixed fraction under the recent peak of the force residual, so the floors never
    /// hold the state off its equilibrium but brake every swing as it passes; f_T falls as the
    /// residual does, and is set to 0 once the floors are under half the rest tolerance (or
    /// after `ramp_down_s`, the longest this may take).
    Tracking,
}

impl ArtificialPreset {
    /// The preset with no artificial load (f_T has nothing to scale).
    pub fn none(ropes: usize, bodies: usize) -> ArtificialPreset {
        ArtificialPreset {
            name: "none".into(),
            ropes: vec![MemberLoads::default_none(); ropes],
            bodies: vec![MemberLoads::default_none(); bodies],
            ramp_up_s: 0.0,
            ramp_down_s: 0.0,
            ramp_down_shape: RampShape::Smooth,
            while_moving: 0.0,
        }
    }

    /// The largest dry-friction floor (`min`) on any rope's or body's force (N); 0 if none.
    pub fn largest_force_floor_n(&self) -> f64 {
        self.ropes
            .iter()
            .chain(&self.bodies)
            .map(|m| m.force.min)
            .fold(0.0, f64::max)
    }
}

impl MemberLoads {
    pub fn default_none() -> MemberLoads {
        MemberLoads {
            force: LoadLaw::NONE,
            moment: LoadLaw::NONE,
        }
    }
}

/// What the rig can reach: commands outside these are refused before any settle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Commanded hoist length range (m); the maximum is what the drum holds. `None` on a rig
    /// that reels no hoist rope (a line between fixed points): its commanded length is unused.
    pub hoist_length_m: Option<[f64; 2]>,
    /// Commanded drag length range (m); `None` as for the hoist.
    pub drag_length_m: Option<[f64; 2]>,
    /// Boom azimuth range (rad).
    pub boom_azimuth_rad: [f64; 2],
    /// Height of the ground (world z, m): no bucket point may settle below it.
    pub ground_z_m: f64,
    /// A hoist rope whose largest tension falls below this fraction of the rig weight is slack.
    pub min_hoist_tension_fraction: f64,
    /// Largest payload mass (kg).
    pub max_payload_kg: f64,
    /// The rig is tight-lined where its largest segment load exceeds this many times its
    /// weight (dimensionless; `tight_line`, the chart's tight-line region).
    pub tight_line_load_factor: f64,
}

/// The settle criterion (docs/model.md §7) and the manoeuvre speeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettleSpec {
    /// Every particle and body speed below this (m/s).
    pub rest_speed_m_s: f64,
    /// Every body angular rate below this (rad/s).
    pub rest_angular_rate_rad_s: f64,
    /// Largest net real force on any mass, relative to the rig's weight.
    pub rest_force_residual: f64,
    /// How long the rest conditions must hold with f_T = 0 (s).
    pub rest_hold_s: f64,
    /// Give up after this much simulated time since the last command (s).
    pub max_time_s: f64,
    /// Reel speed used to turn a length command into a payout table (m/s).
    pub reel_speed_m_s: f64,
    /// Swing speed used for an azimuth command (rad/s).
    pub swing_speed_rad_s: f64,
    /// RK4 step as a fraction of its stability limit for the stiffest element.
    pub time_step_safety: f64,
}

impl SettleSpec {
    /// Each field checked against its range; the error names the field (its rig-file key).
    pub fn check(&self) -> Result<(), (&'static str, OutOfRange)> {
        let fields: [(&'static str, f64, Range); 8] = [
            ("rest_speed", self.rest_speed_m_s, REST_SPEED),
            (
                "rest_angular_rate",
                self.rest_angular_rate_rad_s,
                REST_ANGULAR_RATE,
            ),
            (
                "rest_force_residual",
                self.rest_force_residual,
                REST_FORCE_RESIDUAL,
            ),
            ("rest_hold", self.rest_hold_s, REST_HOLD),
            ("max_time", self.max_time_s, MAX_TIME),
            ("reel_speed", self.reel_speed_m_s, REEL_SPEED),
            ("swing_speed", self.swing_speed_rad_s, SWING_SPEED),
            ("time_step_safety", self.time_step_safety, TIME_STEP_SAFETY),
        ];
        for (key, v, range) in fields {
            range.check(v).map_err(|e| (key, e))?;
        }
        Ok(())
    }
}

/// A payload carried in the bucket: a point mass at a bucket-frame position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct Payload {
    pub mass_kg: f64,
    /// Body-reference coordinates in the bucket frame (m).
    pub cg_m: Vec3,
}

impl Default for Payload {
    fn default() -> Self {
        Payload {
            mass_kg: 0.0,
            cg_m: Vec3::zeros(),
        }
    }
}

/// The whole rig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigSpec {
    pub name: String,
    /// Gravity (m/s²), acting along -z.
    pub gravity_m_s2: f64,
    pub machine: MachineSpec,
    pub bodies: Vec<BodySpec>,
    pub ropes: Vec<RopeSpec>,
    /// Named presets; `default_preset` indexes the one used unless told otherwise.
    pub presets: Vec<ArtificialPreset>,
    pub default_preset: usize,
    pub limits: Limits,
    pub settle: SettleSpec,
    pub payload: Payload,
    /// Index of the bucket among `bodies`; `None` on a rig with no bodies (a line between
    /// fixed machine points, docs/rig.md).
    pub bucket: Option<usize>,
    /// Where the machine measures the hoist and drag rope tensions (load pins, motor
    /// current), for `payload::estimate`.
    pub measurements: Measurements,
}

/// Which end of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentEnd {
    /// The segment's `from` end.
    From,
    /// The segment's `to` end.
    To,
}

/// A rope tension the machine measures: the tension of one segment at one of its ends.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuringPoint {
    /// Index into `RigSpec::ropes`.
    pub rope: usize,
    pub end: SegmentEnd,
    /// 1σ of the measurement (N), used when the caller gives none.
    pub sigma_n: Option<f64>,
}

/// The machine's tension measurements, each optional (`measurements:` in a rig file).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Measurements {
    pub hoist_tension: Option<MeasuringPoint>,
    pub drag_tension: Option<MeasuringPoint>,
}

impl RigSpec {
    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// The bucket's index, or why `what` (a command such as `dragline chart`) cannot use this
    /// rig: it has no bodies, so there is no bucket pose to report.
    pub fn require_bucket(&self, what: &str) -> Result<usize, super::RigError> {
        self.bucket.ok_or_else(|| super::RigError::NoBucket {
            needed_by: what.to_string(),
        })
    }

    /// Whether some rope is reeled on `reel` (its length follows the commanded one).
    pub fn reels(&self, reel: Reel) -> bool {
        self.ropes
            .iter()
            .any(|r| r.length == RopeLength::Reeled { reel })
    }

    /// Index of a rope by name.
    pub fn rope_index(&self, name: &str) -> Option<usize> {
        let name = super::names::segment_name(name);
        self.ropes.iter().position(|r| r.name == name)
    }

    /// A preset by name.
    pub fn preset(&self, name: &str) -> Option<&ArtificialPreset> {
        self.presets.iter().find(|p| p.name == name)
    }

    /// Total mass of bodies, payload and ropes at the given free reeled lengths (kg).
    pub fn total_mass_kg(&self, hoist_free_m: f64, drag_free_m: f64, payload: &Payload) -> f64 {
        let bodies: f64 = self.bodies.iter().map(|b| b.mass_kg).sum();
        let ropes: f64 = self
            .ropes
            .iter()
            .map(|r| {
                let l = match r.length {
                    RopeLength::Fixed { length_m } => length_m,
                    RopeLength::Reeled { reel: Reel::Hoist } => hoist_free_m,
                    RopeLength::Reeled { reel: Reel::Drag } => drag_free_m,
                };
                r.mass_per_length_kg_m * l
            })
            .sum();
        bodies + ropes + payload.mass_kg
    }
}
