//! The assembled model: bodies, strands and sheaves over one flat state vector (docs/model.md §2-§6),
//! its types and the geometry every part shares. Pure: state in, forces/derivatives out.
//!
//! - `build`: assembly from a rig (layout of the state vector, presets, payload, scratch).
//! - `forces`: the real loads of a state, the state derivative, the post-step constraints.
//! - `diagnostics`: speeds and residuals, mass names, energy.

mod build;
mod diagnostics;
mod forces;

use super::body::{Body, BodyKin, MassProps, BODY_STATES};
use super::rope::{LengthSource, Strand};
use super::Vec3;
use crate::rig::{LoadLaw, MemberLoads, Payload};
use nalgebra::Matrix3;

pub use diagnostics::Motion;

/// The prescribed inputs at one instant (docs/model.md §5): free reeled lengths, azimuth, their
/// rates, and the artificial-load time factor f_T.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    /// Free (unstretched, outside the machine) hoist rope length (m).
    pub hoist_free_m: f64,
    pub hoist_rate_m_s: f64,
    /// Free drag rope length (m).
    pub drag_free_m: f64,
    pub drag_rate_m_s: f64,
    /// Boom azimuth (rad) and its rate (rad/s).
    pub azimuth_rad: f64,
    pub azimuth_rate_rad_s: f64,
    /// Artificial-load time factor in [0, 1].
    pub f_t: f64,
}

/// A rope segment as reported: its name and the strands it is made of (1, or 2 over a sheave).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub name: String,
    pub strands: Vec<usize>,
}

/// A frictionless sheave on a body; the rope over it slides (state: split u, its rate w).
#[derive(Debug, Clone, PartialEq)]
pub struct Sheave {
    pub body: usize,
    /// Sheave point relative to the body's own CG, body frame (m).
    pub rel_m: Vec3,
    /// Total unstretched rope length over the sheave (m).
    pub total_length_m: f64,
    pub mass_per_length_kg_m: f64,
    /// Strand on the from→sheave side and on the sheave→to side.
    pub strands: [usize; 2],
    /// Offset of `[u, w]` in the state vector: u = unstretched length of side 0 (m).
    pub state_offset: usize,
}

/// Smallest share of a sheave rope's length either side may keep (the stops of the slide).
pub const SHEAVE_MIN_FRACTION: f64 = 0.1;

impl Sheave {
    /// The range the split u may take (m).
    pub fn stops(&self) -> (f64, f64) {
        (
            SHEAVE_MIN_FRACTION * self.total_length_m,
            (1.0 - SHEAVE_MIN_FRACTION) * self.total_length_m,
        )
    }
}

/// The artificial loads of a preset (docs/model.md §6), resolved per strand, body and sheave.
#[derive(Debug, Clone, PartialEq)]
pub struct ArtificialLoads {
    /// The preset's name.
    pub name: String,
    /// Force law on the beads of each strand.
    pub strands: Vec<LoadLaw>,
    /// Force and moment laws of each body.
    pub bodies: Vec<MemberLoads>,
    /// Force law on the slide of each sheave.
    pub sheaves: Vec<LoadLaw>,
}

/// The model of a rig, ready to be integrated.
#[derive(Debug, Clone)]
pub struct System {
    pub gravity: Vec3,
    /// Machine points at azimuth 0 (world, m).
    pub machine_points: Vec<Vec3>,
    pub machine_point_names: Vec<String>,
    pub bodies: Vec<Body>,
    pub strands: Vec<Strand>,
    pub segments: Vec<Segment>,
    pub sheaves: Vec<Sheave>,
    /// Index of the bucket among `bodies`; `None` on a rig with no bodies.
    pub bucket: Option<usize>,
    pub payload: Payload,
    /// Payload position relative to the bucket's own CG, body frame (m).
    payload_rel: Vec3,
    /// The artificial loads in use (see `set_preset`); the real loads are computed by
    /// `real_loads`.
    pub artificial: ArtificialLoads,
    pub hoist_reel_offset_m: f64,
    pub drag_reel_offset_m: f64,
    pub body_offset: usize,
    pub n_beads: usize,
    pub n_states: usize,
}

/// Real (not artificial) loads of a state, and what derivative and reports need: filled by
/// `System::real_loads`, sized once by `System::scratch` (the step allocates nothing).
#[derive(Debug, Clone)]
pub struct Scratch {
    pub kin: Vec<BodyKin>,
    pub props: Vec<MassProps>,
    /// Net real force on each body (world, N), gravity included.
    pub body_force: Vec<Vec3>,
    /// Net real moment about each body's own CG (world frame, N·m), gravity included.
    pub body_moment_w: Vec<Vec3>,
    /// Net real force on each bead (world, N), gravity included.
    pub bead_force: Vec<Vec3>,
    /// Mass of each bead (kg).
    pub bead_mass: Vec<f64>,
    /// Tension difference driving each sheave's slide (N): side 0 − side 1.
    pub sheave_force: Vec<f64>,
    /// Force the ropes exert on each machine point (world, N).
    pub machine_force: Vec<Vec3>,
    /// Applied tension of every element (N), all strands in one run (see `tension_n`).
    tension_n: Vec<f64>,
    /// Element extension (m), laid out as `tension_n`.
    extension_m: Vec<f64>,
    /// Where each strand's elements start in `tension_n` and `extension_m`; one entry more
    /// than strands, the last is the total element count.
    element_start: Vec<usize>,
}

impl Scratch {
    /// Applied tension of each element of strand `strand` (N), from the last `real_loads`.
    pub fn tension_n(&self, strand: usize) -> &[f64] {
        &self.tension_n[self.element_start[strand]..self.element_start[strand + 1]]
    }

    /// Extension of each element of strand `strand` (m), from the last `real_loads`.
    pub fn extension_m(&self, strand: usize) -> &[f64] {
        &self.extension_m[self.element_start[strand]..self.element_start[strand + 1]]
    }

    /// Applied tension of every element (N), strand by strand in one slice.
    pub fn tensions_n(&self) -> &[f64] {
        &self.tension_n
    }
}

const PI: f64 = std::f64::consts::PI;

/// Rotation about world z by `a` (rad).
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl System {
    /// The drive that holds the ropes at commanded (drum-measured) lengths `hoist_m`, `drag_m`
    /// (m) and the boom at `azimuth_rad`: free lengths are the commanded ones minus the reel
    /// offsets (§5), every rate and f_T zero.
    pub fn held(&self, hoist_m: f64, drag_m: f64, azimuth_rad: f64) -> Drive {
        Drive {
            hoist_free_m: hoist_m - self.hoist_reel_offset_m,
            drag_free_m: drag_m - self.drag_reel_offset_m,
            azimuth_rad,
            ..Drive::default()
        }
    }

    /// Position and velocity of a machine point at the drive's azimuth (world).
    pub fn machine_point(&self, i: usize, drive: &Drive) -> (Vec3, Vec3) {
        self.machine_point_turned(i, &rot_z(drive.azimuth_rad), drive.azimuth_rate_rad_s)
    }

    /// `machine_point` with the azimuth's rotation `turn` (`rot_z`) and rate (rad/s) at hand:
    /// the derivative computes the rotation once, not once per strand end.
    pub(crate) fn machine_point_turned(
        &self,
        i: usize,
        turn: &Matrix3<f64>,
        rate_rad_s: f64,
    ) -> (Vec3, Vec3) {
        let p = turn * self.machine_points[i];
        let v = Vec3::new(-p.y, p.x, 0.0) * rate_rad_s;
        (p, v)
    }

    /// Unstretched length of a strand and its rate (m, m/s).
    pub fn strand_length(&self, s: &Strand, drive: &Drive, y: &[f64]) -> (f64, f64) {
        match s.length {
            LengthSource::Fixed(l) => (l, 0.0),
            LengthSource::Hoist => (drive.hoist_free_m, drive.hoist_rate_m_s),
            LengthSource::Drag => (drive.drag_free_m, drive.drag_rate_m_s),
            LengthSource::Sheave { sheave, side } => {
                let sh = &self.sheaves[sheave];
                let u = y[sh.state_offset];
                let w = y[sh.state_offset + 1];
                if side == 0 {
                    (u, w)
                } else {
                    (sh.total_length_m - u, -w)
                }
            }
        }
    }

    /// Mass of the rope sliding over a sheave (kg).
    pub fn sheave_mass(&self, sh: &Sheave) -> f64 {
        sh.mass_per_length_kg_m * sh.total_length_m
    }

    /// Add `rate_rad_s` to every body's angular velocity about its own x and y axes in state
    /// `y` (a nudge off an unstable equilibrium: every mode of the bodies gets some of it).
    pub fn nudge_bodies(&self, y: &mut [f64], rate_rad_s: f64) {
        for b in 0..self.bodies.len() {
            let o = self.body_offset + BODY_STATES * b;
            y[o + 10] += rate_rad_s;
            y[o + 11] += rate_rad_s;
        }
    }

    fn body_state<'a>(&self, y: &'a [f64], b: usize) -> &'a [f64] {
        let o = self.body_offset + BODY_STATES * b;
        &y[o..o + BODY_STATES]
    }

    /// Whether every number of the state is finite.
    pub fn is_finite(y: &[f64]) -> bool {
        y.iter().all(|x| x.is_finite())
    }

    /// The body attitude a body has when it hangs level facing the machine at azimuth `a`.
    pub fn facing(a: f64) -> nalgebra::UnitQuaternion<f64> {
        nalgebra::UnitQuaternion::from_axis_angle(&Vec3::z_axis(), a + PI)
    }
}
