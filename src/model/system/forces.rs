//! The forces of a state and its derivative (docs/model.md §3-§6): the real loads (rope elements,
//! gravity) into a [`Scratch`], the state derivative with the artificial loads added, and the
//! constraints applied after each step (unit quaternions, sheave stops).
use super::{rot_z, Drive, Scratch, System};
use crate::model::artificial;
use crate::model::body::{self, BodyKin, MassProps, BODY_STATES};
use crate::model::rope::{self, End, LengthSource};
use crate::model::Vec3;
use nalgebra::Matrix3;

/// Where a strand end's force goes: a machine point, or a body at an arm (world, from its own
/// CG, m).
#[derive(Clone, Copy)]
enum At {
    Machine(usize),
    Body(usize, Vec3),
}

/// A strand end as the element loop sees it (world).
#[derive(Clone, Copy)]
struct EndPoint {
    p: Vec3,
    v: Vec3,
    at: At,
}

impl EndPoint {
    /// Apply a force at this end: to a body (force and moment) or a machine point.
    #[inline]
    fn push(&self, f: &Vec3, sc: &mut Scratch) {
        match self.at {
            At::Machine(i) => sc.machine_force[i] += f,
            At::Body(b, arm) => {
                sc.body_force[b] += f;
                sc.body_moment_w[b] += arm.cross(f);
            }
        }
    }
}

impl System {
    /// Position, velocity and arm of a strand end (world).
    #[inline]
    fn end_point(&self, e: &End, drive: &Drive, turn: &Matrix3<f64>, sc: &Scratch) -> EndPoint {
        match e {
            End::Machine(i) => {
                let (p, v) = self.machine_point_turned(*i, turn, drive.azimuth_rate_rad_s);
                EndPoint {
                    p,
                    v,
                    at: At::Machine(*i),
                }
            }
            End::Body { body, rel_m } => {
                let (p, v, arm) = sc.kin[*body].point_and_arm(rel_m);
                EndPoint {
                    p,
                    v,
                    at: At::Body(*body, arm),
                }
            }
        }
    }

    /// The real loads of state `y` (ropes and gravity, no artificial load) into `sc`. If `dy`
    /// is given, the element tension rates are written into it.
    pub fn real_loads(
        &self,
        drive: &Drive,
        y: &[f64],
        sc: &mut Scratch,
        mut dy: Option<&mut [f64]>,
    ) {
        for (b, body) in self.bodies.iter().enumerate() {
            sc.kin[b] = BodyKin::read(self.body_state(y, b));
            sc.props[b] = MassProps::of(body);
            sc.body_force[b] = Vec3::zeros();
            sc.body_moment_w[b] = Vec3::zeros();
        }
        if let Some(b) = self.payload_body() {
            sc.props[b].add_point(self.payload.mass_kg, &self.payload_rel);
        }
        for f in sc.machine_force.iter_mut() {
            *f = Vec3::zeros();
        }
        for f in sc.sheave_force.iter_mut() {
            *f = 0.0;
        }
        let g = self.gravity;
        let turn = rot_z(drive.azimuth_rad);
        for (si, s) in self.strands.iter().enumerate() {
            let first = sc.element_start[si];
            let (l0, l0_rate) = self.strand_length(s, drive, y);
            let n = s.particles;
            let le = s.element_length(l0);
            let le_rate = l0_rate / s.elements() as f64;
            let (ks, kv) = rope::stiffness(&s.material, le);
            let inv_tau = 1.0 / s.material.relaxation_time_s;
            let m = s.bead_mass(l0);
            for e in [&s.start, &s.end] {
                if let End::Body { body, rel_m } = e {
                    sc.props[*body].add_point(0.5 * m, rel_m);
                }
            }
            let start = self.end_point(&s.start, drive, &turn, sc);
            let end = self.end_point(&s.end, drive, &turn, sc);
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
            let (mut p, mut v) = (start.p, start.v);
            for j in 0..=n {
                let (q, vq) = if j < n { bead(j) } else { (end.p, end.v) };
                let d = q - p;
                let len = d.norm().max(1e-12);
                let inv_len = 1.0 / len;
                let ext = len - le;
                let ext_rate = d.dot(&(vq - v)) * inv_len - le_rate;
                let f_state = y[s.tension_offset + j];
                if let Some(dy) = dy.as_deref_mut() {
                    dy[s.tension_offset + j] =
                        rope::tension_rate(inv_tau, ks, kv, ext, ext_rate, f_state);
                }
                // A slack element carries no force; its state F still decays (docs/model.md §3).
                // Applying the decaying F while slack, as a literal reading allows, pumps energy
                // into chains that flutter across slack (see `tests/model_dynamics.rs`).
                let t = if ext > 0.0 { f_state.max(0.0) } else { 0.0 };
                sc.tension_n[first + j] = t;
                sc.extension_m[first + j] = ext;
                let fv = d * (t * inv_len);
                // Element j pulls its start node toward its end node and vice versa.
                if j == 0 {
                    start.push(&fv, sc);
                } else {
                    sc.bead_force[s.bead_index + j - 1] += fv;
                }
                if j == n {
                    end.push(&(-fv), sc);
                } else {
                    sc.bead_force[s.bead_index + j] -= fv;
                }
                p = q;
                v = vq;
            }
            if let LengthSource::Sheave { sheave, side } = s.length {
                sc.sheave_force[sheave] += if side == 0 {
                    sc.tension_n[first + n]
                } else {
                    -sc.tension_n[first]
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

    /// The state derivative dy/dt of state `y` under `drive` (docs/model.md eqs. 1-15).
    pub fn derivative(&self, drive: &Drive, y: &[f64], dy: &mut [f64], sc: &mut Scratch) {
        self.real_loads(drive, y, sc, Some(dy));
        let f_t = drive.f_t;
        for (si, s) in self.strands.iter().enumerate() {
            let law = &self.artificial.strands[si];
            // Every bead of a strand has the same mass: one division per strand.
            let Some(&m) = sc.bead_mass.get(s.bead_index) else {
                continue;
            };
            let inv_m = 1.0 / m;
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                let v = Vec3::new(y[o + 3], y[o + 4], y[o + 5]);
                let real = sc.bead_force[s.bead_index + i];
                let f = real + artificial::force(law, f_t, m, inv_m, &v, &real);
                let a = f * inv_m;
                dy[o..o + 3].copy_from_slice(v.as_slice());
                dy[o + 3..o + 6].copy_from_slice(a.as_slice());
            }
        }
        for b in 0..self.bodies.len() {
            let kin = sc.kin[b];
            let props = sc.props[b];
            let law = &self.artificial.bodies[b];
            let real_f = sc.body_force[b];
            let inv_m = 1.0 / props.mass_kg;
            let force =
                real_f + artificial::force(&law.force, f_t, props.mass_kg, inv_m, &kin.v, &real_f);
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
                &self.artificial.sheaves[k],
                f_t,
                m,
                1.0 / m,
                &Vec3::new(w, 0.0, 0.0),
                &real,
            )
            .x;
            dy[o] = w;
            dy[o + 1] = (sc.sheave_force[k] + fa) / m;
        }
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
}
