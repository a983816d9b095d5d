//! The assembled model: bodies, strands and sheaves over one flat state vector, and the
//! forces and state derivative (MODEL.md §3-§6). Pure: state in, forces/derivatives out.

use super::artificial;
use super::body::{self, Body, BodyKin, MassProps, BODY_STATES};
use super::rope::{self, End, LengthSource, Material, Strand};
use super::Vec3;
use crate::rig::{
    Anchor, ArtificialPreset, LoadLaw, MemberLoads, Payload, Reel, RigSpec, RopeLength,
};
use nalgebra::Matrix3;

/// The prescribed inputs at one instant (MODEL.md §5): free reeled lengths, azimuth, their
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

/// Artificial loads resolved per strand, body and sheave.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    pub name: String,
    pub strands: Vec<LoadLaw>,
    pub bodies: Vec<MemberLoads>,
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
    /// Index of the bucket among `bodies`.
    pub bucket: usize,
    pub payload: Payload,
    /// Payload position relative to the bucket's own CG, body frame (m).
    payload_rel: Vec3,
    pub loads: Loads,
    pub hoist_reel_offset_m: f64,
    pub drag_reel_offset_m: f64,
    pub body_offset: usize,
    pub n_beads: usize,
    pub n_states: usize,
}

/// Real (not artificial) loads of a state, and what derivative and reports need.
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
    /// Applied tension of every element (N), strand by strand.
    pub tension: Vec<Vec<f64>>,
    /// Element extension (m), strand by strand.
    pub extension: Vec<Vec<f64>>,
}

/// The largest residuals and speeds of a state (MODEL.md §7).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Motion {
    /// Largest particle, body-CG or rope-slide speed (m/s).
    pub max_speed_m_s: f64,
    /// Largest body angular rate (rad/s).
    pub max_angular_rate_rad_s: f64,
    /// Largest net real force on any mass, relative to the rig weight; body moments count as
    /// force at the body's radius.
    pub force_residual: f64,
    /// Which mass has the largest residual: beads, then bodies, then sheaves (see `mass_name`).
    pub worst_mass: usize,
    /// |Σ net real force over every mass| / weight: the global balance error (MODEL.md §7),
    /// which per-mass residuals alone do not bound.
    pub net_force_residual: f64,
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

    /// Build the model of a rig with one of its presets (`None`: the rig's default).
    pub fn new(rig: &RigSpec, preset: Option<&ArtificialPreset>) -> System {
        let bodies: Vec<Body> = rig
            .bodies
            .iter()
            .map(|b| {
                let radius = b
                    .points
                    .iter()
                    .map(|p| (p.position_m - b.cg_m).norm())
                    .fold(0.01, f64::max);
                Body {
                    name: b.name.clone(),
                    mass_kg: b.mass_kg,
                    inertia_kg_m2: b.inertia_kg_m2,
                    cg_ref_m: b.cg_m,
                    radius_m: radius,
                }
            })
            .collect();
        let end = |a: &Anchor| match *a {
            Anchor::Machine { point } => End::Machine(point),
            Anchor::Body { body, point } => End::Body {
                body,
                rel_m: rig.bodies[body].points[point].position_m - rig.bodies[body].cg_m,
            },
        };
        let mut strands = Vec::new();
        let mut segments = Vec::new();
        let mut sheaves = Vec::new();
        let mut offset = 0;
        let mut beads = 0;
        let mut push = |strands: &mut Vec<Strand>, seg, start, endp, n, length, material| {
            strands.push(Strand {
                segment: seg,
                start,
                end: endp,
                particles: n,
                length,
                material,
                bead_offset: 0,
                tension_offset: 0,
                bead_index: beads,
            });
            beads += n;
            strands.len() - 1
        };
        for (si, r) in rig.ropes.iter().enumerate() {
            let material = Material {
                mass_per_length_kg_m: r.mass_per_length_kg_m,
                ea_static_n: r.ea_static_n,
                ea_dynamic_n: r.ea_dynamic_arm_n,
                relaxation_time_s: r.relaxation_time_s,
            };
            let length = match r.length {
                RopeLength::Fixed { length_m } => LengthSource::Fixed(length_m),
                RopeLength::Reeled { reel: Reel::Hoist } => LengthSource::Hoist,
                RopeLength::Reeled { reel: Reel::Drag } => LengthSource::Drag,
            };
            match &r.via {
                None => {
                    let s = push(
                        &mut strands,
                        si,
                        end(&r.from),
                        end(&r.to),
                        r.particles,
                        length,
                        material,
                    );
                    segments.push(Segment {
                        name: r.name.clone(),
                        strands: vec![s],
                    });
                }
                Some(v) => {
                    let total = match r.length {
                        RopeLength::Fixed { length_m } => length_m,
                        RopeLength::Reeled { .. } => 0.0, // refused by the rig parser
                    };
                    let sheave_end = End::Body {
                        body: v.body,
                        rel_m: rig.bodies[v.body].points[v.point].position_m
                            - rig.bodies[v.body].cg_m,
                    };
                    let k = sheaves.len();
                    let a = push(
                        &mut strands,
                        si,
                        end(&r.from),
                        sheave_end,
                        v.particles_split[0],
                        LengthSource::Sheave { sheave: k, side: 0 },
                        material,
                    );
                    let b = push(
                        &mut strands,
                        si,
                        sheave_end,
                        end(&r.to),
                        v.particles_split[1],
                        LengthSource::Sheave { sheave: k, side: 1 },
                        material,
                    );
                    let rel_m = match sheave_end {
                        End::Body { rel_m, .. } => rel_m,
                        End::Machine(_) => Vec3::zeros(),
                    };
                    sheaves.push(Sheave {
                        body: v.body,
                        rel_m,
                        total_length_m: total,
                        mass_per_length_kg_m: r.mass_per_length_kg_m,
                        strands: [a, b],
                        state_offset: 0,
                    });
                    segments.push(Segment {
                        name: r.name.clone(),
                        strands: vec![a, b],
                    });
                }
            }
        }
        for s in strands.iter_mut() {
            s.bead_offset = offset;
            offset += 6 * s.particles;
        }
        for s in strands.iter_mut() {
            s.tension_offset = offset;
            offset += s.elements();
        }
        let body_offset = offset;
        offset += BODY_STATES * bodies.len();
        for sh in sheaves.iter_mut() {
            sh.state_offset = offset;
            offset += 2;
        }
        let machine_points = rig.machine.points.iter().map(|p| p.position_m).collect();
        let machine_point_names = rig.machine.points.iter().map(|p| p.name.clone()).collect();
        let bucket = rig.bucket;
        let mut sys = System {
            gravity: Vec3::new(0.0, 0.0, -rig.gravity_m_s2),
            machine_points,
            machine_point_names,
            bodies,
            strands,
            segments,
            sheaves,
            bucket,
            payload: Payload::default(),
            payload_rel: Vec3::zeros(),
            loads: Loads {
                name: String::new(),
                strands: vec![],
                bodies: vec![],
                sheaves: vec![],
            },
            hoist_reel_offset_m: rig.machine.hoist_reel_offset_m,
            drag_reel_offset_m: rig.machine.drag_reel_offset_m,
            body_offset,
            n_beads: beads,
            n_states: offset,
        };
        sys.set_payload(&rig.payload, rig);
        sys.set_preset(preset.unwrap_or(&rig.presets[rig.default_preset]));
        sys
    }

    /// Use a preset of artificial loads.
    pub fn set_preset(&mut self, preset: &ArtificialPreset) {
        let strands = self
            .strands
            .iter()
            .map(|s| {
                preset
                    .ropes
                    .get(s.segment)
                    .map(|m| m.force)
                    .unwrap_or(LoadLaw::NONE)
            })
            .collect();
        let sheaves = self
            .sheaves
            .iter()
            .map(|sh| {
                let seg = self.strands[sh.strands[0]].segment;
                preset
                    .ropes
                    .get(seg)
                    .map(|m| m.force)
                    .unwrap_or(LoadLaw::NONE)
            })
            .collect();
        self.loads = Loads {
            name: preset.name.clone(),
            strands,
            bodies: (0..self.bodies.len())
                .map(|i| {
                    preset
                        .bodies
                        .get(i)
                        .copied()
                        .unwrap_or_else(MemberLoads::default_none)
                })
                .collect(),
            sheaves,
        };
    }

    /// Put a payload in the bucket (bucket-frame reference coordinates).
    pub fn set_payload(&mut self, payload: &Payload, rig: &RigSpec) {
        // A rig of ropes alone (a test of the catenary) has no bucket to carry a payload.
        if let Some(bucket) = rig.bodies.get(self.bucket) {
            self.payload = *payload;
            self.payload_rel = payload.cg_m - bucket.cg_m;
        }
    }

    /// Position and velocity of a machine point at the drive's azimuth (world).
    pub fn machine_point(&self, i: usize, drive: &Drive) -> (Vec3, Vec3) {
        let p = rot_z(drive.azimuth_rad) * self.machine_points[i];
        let v = Vec3::new(-p.y, p.x, 0.0) * drive.azimuth_rate_rad_s;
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

    /// A new scratch area sized for this system.
    pub fn scratch(&self) -> Scratch {
        Scratch {
            kin: vec![
                BodyKin::read(&[
                    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
                ]);
                self.bodies.len()
            ],
            props: self.bodies.iter().map(MassProps::of).collect(),
            body_force: vec![Vec3::zeros(); self.bodies.len()],
            body_moment_w: vec![Vec3::zeros(); self.bodies.len()],
            bead_force: vec![Vec3::zeros(); self.n_beads],
            bead_mass: vec![0.0; self.n_beads],
            sheave_force: vec![0.0; self.sheaves.len()],
            machine_force: vec![Vec3::zeros(); self.machine_points.len()],
            tension: self
                .strands
                .iter()
                .map(|s| vec![0.0; s.elements()])
                .collect(),
            extension: self
                .strands
                .iter()
                .map(|s| vec![0.0; s.elements()])
                .collect(),
        }
    }

    fn body_state<'a>(&self, y: &'a [f64], b: usize) -> &'a [f64] {
        let o = self.body_offset + BODY_STATES * b;
        &y[o..o + BODY_STATES]
    }

    /// Position and velocity of a strand end (world).
    fn end_point(&self, e: &End, drive: &Drive, sc: &Scratch) -> (Vec3, Vec3) {
        match e {
            End::Machine(i) => self.machine_point(*i, drive),
            End::Body { body, rel_m } => sc.kin[*body].point(rel_m),
        }
    }

    /// Apply a force at a strand end: to a body (force and moment) or a machine point.
    fn push_end(&self, e: &End, f: &Vec3, sc: &mut Scratch) {
        match e {
            End::Machine(i) => sc.machine_force[*i] += f,
            End::Body { body, rel_m } => {
                let arm = sc.kin[*body].rot * rel_m;
                sc.body_force[*body] += f;
                sc.body_moment_w[*body] += arm.cross(f);
            }
        }
    }

    /// The real loads of state `y` (ropes and gravity, no artificial load). If `dy` is given,
    /// the element tension rates are written into it.
    pub fn loads(&self, drive: &Drive, y: &[f64], sc: &mut Scratch, mut dy: Option<&mut [f64]>) {
        for (b, body) in self.bodies.iter().enumerate() {
            sc.kin[b] = BodyKin::read(self.body_state(y, b));
            sc.props[b] = MassProps::of(body);
            sc.body_force[b] = Vec3::zeros();
            sc.body_moment_w[b] = Vec3::zeros();
        }
        if self.payload.mass_kg > 0.0 {
            sc.props[self.bucket].add_point(self.payload.mass_kg, &self.payload_rel);
        }
        for f in sc.machine_force.iter_mut() {
            *f = Vec3::zeros();
        }
        for f in sc.sheave_force.iter_mut() {
            *f = 0.0;
        }
        let g = self.gravity;
        for (si, s) in self.strands.iter().enumerate() {
            let (l0, l0_rate) = self.strand_length(s, drive, y);
            let n = s.particles;
            let le = s.element_length(l0);
            let le_rate = l0_rate / s.elements() as f64;
            let (ks, kv) = rope::stiffness(&s.material, le);
            let m = s.bead_mass(l0);
            for e in [&s.start, &s.end] {
                if let End::Body { body, rel_m } = e {
                    sc.props[*body].add_point(0.5 * m, rel_m);
                }
            }
            let (pa, va) = self.end_point(&s.start, drive, sc);
            let (pb, vb) = self.end_point(&s.end, drive, sc);
            let bead = |i: usize| {
                let o = s.bead_offset + 6 * i;
                (
                    Vec3::new(y[o], y[o + 1], y[o + 2]),
                    Vec3::new(y[o + 3], y[o + 4], y[o + 5]),
                )
            };
            for i in 0..n {
                sc.bead_force[s.bead_index + i] = m * g;
                sc.bead_mass[s.bead_index + i] = m;
            }
            let (mut p, mut v) = (pa, va);
            for j in 0..=n {
                let (q, vq) = if j < n { bead(j) } else { (pb, vb) };
                let d = q - p;
                let len = d.norm().max(1e-12);
                let ext = len - le;
                let ext_rate = d.dot(&(vq - v)) / len - le_rate;
                let f_state = y[s.tension_offset + j];
                if let Some(dy) = dy.as_deref_mut() {
                    dy[s.tension_offset + j] =
                        rope::tension_rate(&s.material, ks, kv, ext, ext_rate, f_state);
                }
                // A slack element carries no force; its state F still decays (MODEL.md §3).
                // Applying the decaying F while slack, as a literal reading allows, pumps energy
                // into chains that flutter across slack (see `tests/model_dynamics.rs`).
                let t = if ext > 0.0 { f_state.max(0.0) } else { 0.0 };
                sc.tension[si][j] = t;
                sc.extension[si][j] = ext;
                let fv = d * (t / len);
                // Element j pulls its start node toward its end node and vice versa.
                if j == 0 {
                    self.push_end(&s.start, &fv, sc);
                } else {
                    sc.bead_force[s.bead_index + j - 1] += fv;
                }
                if j == n {
                    self.push_end(&s.end, &(-fv), sc);
                } else {
                    sc.bead_force[s.bead_index + j] -= fv;
                }
                p = q;
                v = vq;
            }
            if let LengthSource::Sheave { sheave, side } = s.length {
                sc.sheave_force[sheave] += if side == 0 {
                    sc.tension[si][n]
                } else {
                    -sc.tension[si][0]
                };
            }
        }
        for b in 0..self.bodies.len() {
            let props = sc.props[b];
            sc.body_force[b] += props.mass_kg * g;
            let arm = sc.kin[b].rot * props.first_moment;
            sc.body_moment_w[b] += arm.cross(&g);
        }
    }

    /// Mass of the rope sliding over a sheave (kg).
    pub fn sheave_mass(&self, sh: &Sheave) -> f64 {
        sh.mass_per_length_kg_m * sh.total_length_m
    }

    /// The state derivative dy/dt of state `y` under `drive` (MODEL.md eqs. 1-15).
    pub fn derivative(&self, drive: &Drive, y: &[f64], dy: &mut [f64], sc: &mut Scratch) {
        self.loads(drive, y, sc, Some(dy));
        let f_t = drive.f_t;
        for (si, s) in self.strands.iter().enumerate() {
            let law = &self.loads.strands[si];
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                let v = Vec3::new(y[o + 3], y[o + 4], y[o + 5]);
                let m = sc.bead_mass[s.bead_index + i];
                let real = sc.bead_force[s.bead_index + i];
                let f = real + artificial::force(law, f_t, m, &v, &real);
                let a = f / m;
                dy[o..o + 3].copy_from_slice(v.as_slice());
                dy[o + 3..o + 6].copy_from_slice(a.as_slice());
            }
        }
        for b in 0..self.bodies.len() {
            let kin = sc.kin[b];
            let props = sc.props[b];
            let law = &self.loads.bodies[b];
            let real_f = sc.body_force[b];
            let force = real_f + artificial::force(&law.force, f_t, props.mass_kg, &kin.v, &real_f);
            let real_m = kin.rot.transpose() * sc.body_moment_w[b];
            let moment_b =
                real_m + artificial::moment(&law.moment, f_t, &props.inertia, &kin.omega, &real_m);
            let o = self.body_offset + BODY_STATES * b;
            body::derivative(
                &kin,
                &props,
                &force,
                &moment_b,
                &y[o + 6..o + 10],
                &mut dy[o..o + BODY_STATES],
            );
        }
        for (k, sh) in self.sheaves.iter().enumerate() {
            let o = sh.state_offset;
            let w = y[o + 1];
            let m = self.sheave_mass(sh);
            let real = Vec3::new(sc.sheave_force[k], 0.0, 0.0);
            let fa = artificial::force(
                &self.loads.sheaves[k],
                f_t,
                m,
                &Vec3::new(w, 0.0, 0.0),
                &real,
            )
            .x;
            dy[o] = w;
            dy[o + 1] = (sc.sheave_force[k] + fa) / m;
        }
    }

    /// Total mass the model carries (kg): beads, bodies with their half-elements, payload.
    /// Half-elements at machine points are not part of the model (MODEL.md §3).
    pub fn total_mass(&self, sc: &Scratch) -> f64 {
        sc.bead_mass.iter().sum::<f64>() + sc.props.iter().map(|p| p.mass_kg).sum::<f64>()
    }

    /// Total weight the model carries (N), from the last `loads` call.
    pub fn total_weight(&self, sc: &Scratch) -> f64 {
        self.total_mass(sc) * self.gravity.norm()
    }

    /// Speeds and residuals of state `y` (call after `loads`).
    pub fn motion(&self, y: &[f64], sc: &Scratch) -> Motion {
        let weight = self.total_weight(sc);
        let mut m = Motion::default();
        let note = |m: &mut Motion, r: f64, idx: usize| {
            if r > m.force_residual {
                m.force_residual = r;
                m.worst_mass = idx;
            }
        };
        for s in &self.strands {
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                let v = Vec3::new(y[o + 3], y[o + 4], y[o + 5]).norm();
                m.max_speed_m_s = m.max_speed_m_s.max(v);
                note(
                    &mut m,
                    sc.bead_force[s.bead_index + i].norm(),
                    s.bead_index + i,
                );
            }
        }
        for (b, body) in self.bodies.iter().enumerate() {
            let kin = &sc.kin[b];
            m.max_speed_m_s = m.max_speed_m_s.max(kin.v.norm());
            m.max_angular_rate_rad_s = m.max_angular_rate_rad_s.max(kin.omega.norm());
            let r = sc.body_force[b]
                .norm()
                .max(sc.body_moment_w[b].norm() / body.radius_m);
            note(&mut m, r, self.n_beads + b);
        }
        for (k, sh) in self.sheaves.iter().enumerate() {
            m.max_speed_m_s = m.max_speed_m_s.max(y[sh.state_offset + 1].abs());
            // A split resting on a stop while pushed into it is held by the stop, not out of
            // balance.
            let (lo, hi) = sh.stops();
            let u = y[sh.state_offset];
            let f = sc.sheave_force[k];
            if !((u <= lo && f < 0.0) || (u >= hi && f > 0.0)) {
                note(&mut m, f.abs(), self.n_beads + self.bodies.len() + k);
            }
        }
        let net: Vec3 = sc.bead_force.iter().chain(&sc.body_force).sum();
        m.net_force_residual = net.norm() / weight;
        m.force_residual /= weight;
        m
    }

    /// Name of mass `idx` of `Motion::worst_mass`: "bead 3 of drag_rope", "body bucket", ...
    pub fn mass_name(&self, idx: usize) -> String {
        if idx < self.n_beads {
            for s in &self.strands {
                if idx < s.bead_index + s.particles {
                    return format!(
                        "bead {} of {}",
                        idx - s.bead_index + 1,
                        self.segments[s.segment].name
                    );
                }
            }
        }
        if let Some(b) = self.bodies.get(idx - self.n_beads) {
            return format!("body {}", b.name);
        }
        format!(
            "slide of {} over its sheave",
            self.sheaves
                .get(idx - self.n_beads - self.bodies.len())
                .map(|sh| self.segments[self.strands[sh.strands[0]].segment]
                    .name
                    .clone())
                .unwrap_or_default()
        )
    }

    /// After each integration step: renormalise every body quaternion, and keep each sheave's
    /// split inside its stops (a side may not shrink below `SHEAVE_MIN_FRACTION` of the rope;
    /// the rope stops there, its slide rate zeroed).
    pub fn normalize(&self, y: &mut [f64]) {
        for b in 0..self.bodies.len() {
            let o = self.body_offset + BODY_STATES * b + 6;
            let n = (y[o] * y[o] + y[o + 1] * y[o + 1] + y[o + 2] * y[o + 2] + y[o + 3] * y[o + 3])
                .sqrt();
            if n > 0.0 {
                for k in 0..4 {
                    y[o + k] /= n;
                }
            }
        }
        for sh in &self.sheaves {
            let (lo, hi) = sh.stops();
            let o = sh.state_offset;
            if y[o] < lo || y[o] > hi {
                y[o] = y[o].clamp(lo, hi);
                y[o + 1] = 0.0;
            }
        }
    }

    /// Whether every number of the state is finite.
    pub fn is_finite(y: &[f64]) -> bool {
        y.iter().all(|x| x.is_finite())
    }

    /// The body attitude a body has when it hangs level facing the machine at azimuth `a`.
    pub fn facing(a: f64) -> nalgebra::UnitQuaternion<f64> {
        nalgebra::UnitQuaternion::from_axis_angle(&Vec3::z_axis(), a + PI)
    }

    /// Mechanical energy of state `y` (J): kinetic energy of beads, bodies and sliding ropes,
    /// gravity, and the static element energy ½·K_s·e². Call after `loads` for the same state.
    /// At fixed lengths and no artificial load it can only fall (the SLS dissipates).
    pub fn energy(&self, drive: &Drive, y: &[f64], sc: &Scratch) -> f64 {
        let g = -self.gravity.z;
        let mut e = 0.0;
        for (k, s) in self.strands.iter().enumerate() {
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                let m = sc.bead_mass[s.bead_index + i];
                let v2 = y[o + 3] * y[o + 3] + y[o + 4] * y[o + 4] + y[o + 5] * y[o + 5];
                e += 0.5 * m * v2 + m * g * y[o + 2];
            }
            let (l0, _) = self.strand_length(s, drive, y);
            let (ks, _) = rope::stiffness(&s.material, s.element_length(l0));
            for x in &sc.extension[k] {
                e += 0.5 * ks * x.max(0.0).powi(2);
            }
        }
        for (b, kin) in sc.kin.iter().enumerate() {
            let p = &sc.props[b];
            let arm = kin.rot * p.first_moment;
            e += 0.5 * p.mass_kg * kin.v.norm_squared()
                + kin.v.dot(&(kin.rot * kin.omega.cross(&p.first_moment)))
                + 0.5 * kin.omega.dot(&(p.inertia * kin.omega))
                + g * (p.mass_kg * kin.x.z + arm.z);
        }
        for sh in &self.sheaves {
            let w = y[sh.state_offset + 1];
            e += 0.5 * self.sheave_mass(sh) * w * w;
        }
        e
    }
}
