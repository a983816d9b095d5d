//! What a state says about itself: the largest speeds and force residuals (docs/model.md §7), the
//! name of a mass, total mass and weight, and the mechanical energy.
use super::{Drive, Scratch, System};
use crate::model::rope;
use crate::model::Vec3;

/// The largest residuals and speeds of a state (docs/model.md §7).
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
    /// |Σ net real force over every mass| / weight: the global balance error (docs/model.md §7),
    /// which per-mass residuals alone do not bound.
    pub net_force_residual: f64,
}

impl System {
    /// Total mass the model carries (kg): beads, bodies with their half-elements, payload.
    /// Half-elements at machine points are not part of the model (docs/model.md §3).
    pub fn total_mass(&self, sc: &Scratch) -> f64 {
        sc.bead_mass.iter().sum::<f64>() + sc.props.iter().map(|p| p.mass_kg).sum::<f64>()
    }

    /// Total weight the model carries (N), from the last `real_loads` call.
    pub fn total_weight(&self, sc: &Scratch) -> f64 {
        self.total_mass(sc) * self.gravity.norm()
    }

    /// Speeds and residuals of state `y` (call after `real_loads`).
    pub fn motion(&self, y: &[f64], sc: &Scratch) -> Motion {
        let weight = self.total_weight(sc);
        let mut m = Motion::default();
        let note = |m: &mut Motion, r: f64, idx: usize| {
            if r > m.force_residual {
                m.force_residual = r;
                m.worst_mass = idx;
            }
        };
        // The beads' largest speed and force, compared squared: one square root each at the
        // end instead of two per bead (this runs after every RK4 step).
        let mut speed2: f64 = 0.0;
        let mut force2 = (0.0f64, 0usize);
        for s in &self.strands {
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                speed2 = speed2.max(Vec3::new(y[o + 3], y[o + 4], y[o + 5]).norm_squared());
                let f2 = sc.bead_force[s.bead_index + i].norm_squared();
                if f2 > force2.0 {
                    force2 = (f2, s.bead_index + i);
                }
            }
        }
        m.max_speed_m_s = speed2.sqrt();
        // No bead, or none with a force: noting 0 changes nothing, as before.
        note(&mut m, force2.0.sqrt(), force2.1);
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

    /// Mechanical energy of state `y` (J): kinetic energy of beads, bodies and sliding ropes,
    /// gravity, and the static element energy ½·K_s·e². Call after `real_loads` for the same state.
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
            for x in sc.extension_m(k) {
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
