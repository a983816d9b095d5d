//! What a state means to a user: body poses in the paper's angles, the carry angle, every
//! segment's tensions, and the loads on the machine (docs/model.md §1, §7).

use super::body::BODY_STATES;
use super::rope::End;
use super::system::{rot_z, Drive, Scratch, System};
use super::Vec3;
use nalgebra::{Matrix3, UnitQuaternion};
use serde::Serialize;

/// Attitude angles in the paper's sequence, relative to the facing frame (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Attitude {
    /// Pitch about y, reported with the carry-angle sign (lip up positive).
    pub pitch_rad: f64,
    /// Roll about the new x.
    pub roll_rad: f64,
    /// Yaw about the new z.
    pub yaw_rad: f64,
}

/// A body's pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyPose {
    pub name: String,
    /// The body's reference point (world, m).
    pub reference_point_m: [f64; 3],
    /// The body's own CG (world, m).
    pub cg_m: [f64; 3],
    /// Body-to-world rotation as a unit quaternion `[w, x, y, z]`.
    pub quaternion_wxyz: [f64; 4],
    pub attitude: Attitude,
}

/// A rope segment's loads.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentLoads {
    pub name: String,
    /// Tension of the first element, at the `from` end (N).
    pub tension_start_n: f64,
    /// Tension of the last element, at the `to` end (N).
    pub tension_end_n: f64,
    /// Largest element tension (N).
    pub tension_max_n: f64,
    /// Smallest element tension (N).
    pub tension_min_n: f64,
    /// Some element is not stretched (extension ≤ 0).
    pub slack: bool,
    /// The lowest tension is below the segment's own weight: the rope hangs rather than pulls.
    pub sagging: bool,
    /// Unstretched length (m).
    pub unstretched_length_m: f64,
    /// Ends and beads in order (world, m), for drawing.
    pub polyline_m: Vec<[f64; 3]>,
}

/// The force a machine point carries (world, N): what the ropes pull on it with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MachineLoad {
    pub name: String,
    pub position_m: [f64; 3],
    pub force_n: [f64; 3],
}

/// Global balance (docs/model.md §7): machine-point reactions against the rig's weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Balance {
    /// Weight the model carries (N).
    pub total_weight_n: f64,
    /// (Σ vertical pull on machine points − weight) / weight.
    pub vertical_error: f64,
    /// |Σ horizontal pull on machine points| / weight.
    pub horizontal_error: f64,
}

/// The configuration of the rig at one state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pose {
    /// The bucket's pose; `None` on a rig with no bodies (a line between fixed points).
    pub bucket: Option<BodyPose>,
    /// Carry angle: angle of the bucket x axis above the horizontal, lip up positive (rad);
    /// `None` without a bucket.
    pub carry_angle_rad: Option<f64>,
    /// The carry angle in degrees.
    pub carry_angle_deg: Option<f64>,
    pub bodies: Vec<BodyPose>,
    pub segments: Vec<SegmentLoads>,
    pub machine: Vec<MachineLoad>,
    pub balance: Balance,
}

fn arr(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Paper-sequence angles of body-to-world rotation `r` at boom azimuth `a` (docs/model.md §1):
/// R_facing→body = Ry(θ)·Rx(φ)·Rz(ψ) with the facing frame Rz(a + π).
pub fn attitude(r: &Matrix3<f64>, a: f64) -> Attitude {
    let f = rot_z(a + std::f64::consts::PI).transpose() * r;
    let roll = (-f[(1, 2)]).clamp(-1.0, 1.0).asin();
    let theta = f[(0, 2)].atan2(f[(2, 2)]);
    let yaw = f[(1, 0)].atan2(f[(1, 1)]);
    Attitude {
        // Ry(θ) turns x toward −z: lip down is positive θ, so report −θ.
        pitch_rad: -theta,
        roll_rad: roll,
        yaw_rad: yaw,
    }
}

/// Carry angle of a body-to-world rotation: asin(x_body · z_world) (rad).
pub fn carry_angle(r: &Matrix3<f64>) -> f64 {
    r[(2, 0)].clamp(-1.0, 1.0).asin()
}

impl BodyPose {
    /// A pose of nothing, every number NaN: what a caller that needs a bucket pose reports on a
    /// rig with none (such callers refuse those rigs first, `RigSpec::require_bucket`).
    pub fn nan(name: &str) -> BodyPose {
        BodyPose {
            name: name.to_string(),
            reference_point_m: [f64::NAN; 3],
            cg_m: [f64::NAN; 3],
            quaternion_wxyz: [f64::NAN; 4],
            attitude: Attitude {
                pitch_rad: f64::NAN,
                roll_rad: f64::NAN,
                yaw_rad: f64::NAN,
            },
        }
    }
}

impl Pose {
    /// The bucket's pose, or [`BodyPose::nan`] on a rig with no bucket.
    pub fn bucket_or_nan(&self) -> BodyPose {
        self.bucket
            .clone()
            .unwrap_or_else(|| BodyPose::nan("bucket"))
    }

    /// The carry angle (rad), NaN on a rig with no bucket.
    pub fn carry_or_nan_rad(&self) -> f64 {
        self.carry_angle_rad.unwrap_or(f64::NAN)
    }

    /// The carry angle (deg), NaN on a rig with no bucket.
    pub fn carry_or_nan_deg(&self) -> f64 {
        self.carry_angle_deg.unwrap_or(f64::NAN)
    }
}

impl System {
    /// Pose of body `b` in state `y`.
    pub fn body_pose(&self, y: &[f64], b: usize, azimuth: f64) -> BodyPose {
        let o = self.body_offset + BODY_STATES * b;
        let x = Vec3::new(y[o], y[o + 1], y[o + 2]);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            y[o + 6],
            y[o + 7],
            y[o + 8],
            y[o + 9],
        ));
        let r = q.to_rotation_matrix().into_inner();
        let reference = x - r * self.bodies[b].cg_ref_m;
        BodyPose {
            name: self.bodies[b].name.clone(),
            reference_point_m: arr(&reference),
            cg_m: arr(&x),
            quaternion_wxyz: [q.w, q.i, q.j, q.k],
            attitude: attitude(&r, azimuth),
        }
    }

    /// The full pose of state `y` (runs the force model once).
    pub fn pose(&self, drive: &Drive, y: &[f64], sc: &mut Scratch) -> Pose {
        self.real_loads(drive, y, sc, None);
        let bodies: Vec<BodyPose> = (0..self.bodies.len())
            .map(|b| self.body_pose(y, b, drive.azimuth_rad))
            .collect();
        let bucket = self.bucket.map(|b| bodies[b].clone());
        let carry = self.bucket.map(|b| carry_angle(&sc.kin[b].rot));
        let g = self.gravity.norm();
        let segments = self
            .segments
            .iter()
            .map(|seg| {
                let first = seg.strands[0];
                let last = seg.strands[seg.strands.len() - 1];
                let mut tmax: f64 = 0.0;
                let mut tmin = f64::INFINITY;
                let mut slack = false;
                let mut length = 0.0;
                let mut polyline = Vec::new();
                for &k in &seg.strands {
                    let s = &self.strands[k];
                    for (t, e) in sc.tension_n(k).iter().zip(sc.extension_m(k)) {
                        tmax = tmax.max(*t);
                        tmin = tmin.min(*t);
                        slack |= *e <= 0.0;
                    }
                    length += self.strand_length(s, drive, y).0;
                    let end = |e: &End| match e {
                        End::Machine(i) => self.machine_point(*i, drive).0,
                        End::Body { body, rel_m } => sc.kin[*body].point(rel_m).0,
                    };
                    if polyline.is_empty() {
                        polyline.push(arr(&end(&s.start)));
                    }
                    for i in 0..s.particles {
                        let o = s.bead_offset + 6 * i;
                        polyline.push([y[o], y[o + 1], y[o + 2]]);
                    }
                    polyline.push(arr(&end(&s.end)));
                }
                let weight = self.strands[first].material.mass_per_length_kg_m * length * g;
                SegmentLoads {
                    name: seg.name.clone(),
                    tension_start_n: sc.tension_n(first)[0],
                    tension_end_n: *sc.tension_n(last).last().unwrap_or(&0.0),
                    tension_max_n: tmax,
                    tension_min_n: tmin,
                    slack,
                    sagging: tmin < weight,
                    unstretched_length_m: length,
                    polyline_m: polyline,
                }
            })
            .collect();
        let machine: Vec<MachineLoad> = (0..self.machine_points.len())
            .map(|i| MachineLoad {
                name: self.machine_point_names[i].clone(),
                position_m: arr(&self.machine_point(i, drive).0),
                force_n: arr(&sc.machine_force[i]),
            })
            .collect();
        let weight = self.total_weight(sc);
        let pull: Vec3 = sc.machine_force.iter().sum();
        // Ropes pull machine points down by the weight they carry: −pull.z = weight.
        let balance = Balance {
            total_weight_n: weight,
            vertical_error: (-pull.z - weight) / weight,
            horizontal_error: (pull.x * pull.x + pull.y * pull.y).sqrt() / weight,
        };
        Pose {
            bucket,
            carry_angle_rad: carry,
            carry_angle_deg: carry.map(f64::to_degrees),
            bodies,
            segments,
            machine,
            balance,
        }
    }
}
