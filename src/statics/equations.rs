//! The static equations of the discrete model, written on their own (not through
//! `System::real_loads`): net force on every bead, net force and moment on every body, and equal side
//! tensions at every sheave, with the static element law T = K_s·max(0, e) (docs/model.md §3-§4),
//! together with their analytic Jacobian.
//!
//! Unknowns, in this order: every bead position (3 each, strand by strand in the system's bead
//! order), every body's own-CG position and a world-frame rotation-vector increment of its
//! attitude (6 each: `R ← exp([φ]×)·R`), and each sheave's split u (m). The residual is the
//! net real force (N) on each bead and body, the net moment (N·m, world frame) about each body's
//! own CG, and the tension difference (N) across each sheave, side 0 − side 1.

use super::matrix::{BlockMatrix, Layout, Sink};
use super::strand::StrandLaw;
use crate::model::body::{write_state, MassProps, BODY_STATES};
use crate::model::rope::{End, LengthSource, Strand};
use crate::model::{Drive, System, Vec3};
use nalgebra::{DMatrix, DVector, Matrix3, Quaternion, UnitQuaternion};

/// A split within this distance of a stop (m) is taken as resting on it.
const AT_STOP_M: f64 = 1e-9;

/// A configuration of the rig: the unknowns of the static problem, at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Bead positions (world, m), in the system's bead order.
    pub beads_m: Vec<Vec3>,
    /// Each body's own CG (world, m).
    pub body_cg_m: Vec<Vec3>,
    /// Each body's attitude, body to world.
    pub world_from_body: Vec<UnitQuaternion<f64>>,
    /// Each sheave's split: unstretched length of its side 0 (m).
    pub sheave_split_m: Vec<f64>,
}

/// The residual of a configuration, mass by mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Residual {
    /// Net force on each bead (world, N), gravity included.
    pub bead_force_n: Vec<Vec3>,
    /// Net force on each body (world, N), gravity included.
    pub body_force_n: Vec<Vec3>,
    /// Net moment about each body's own CG (world frame, N·m), gravity included.
    pub body_moment_n_m: Vec<Vec3>,
    /// Tension difference across each sheave (N): side 0 at the sheave − side 1 at the sheave.
    pub sheave_force_n: Vec<f64>,
    /// Force the ropes exert on each machine point (world, N).
    pub machine_force_n: Vec<Vec3>,
    /// Weight of everything the model carries (N): beads, bodies with their half-elements, payload.
    pub weight_n: f64,
}

impl Residual {
    /// The largest net force on any mass relative to the weight; a body's moment counts as a
    /// force at the body's radius (the measure `System::motion` uses for `force_residual`).
    pub fn relative(&self, sys: &System) -> f64 {
        self.worst(sys).1
    }

    /// Which mass has the largest residual (named as `System::mass_name` names it) and that
    /// residual relative to the weight.
    pub fn worst(&self, sys: &System) -> (String, f64) {
        let mut worst = (0usize, -1.0f64);
        let mut note = |idx: usize, r: f64| {
            if r > worst.1 {
                worst = (idx, r);
            }
        };
        for (i, f) in self.bead_force_n.iter().enumerate() {
            note(i, f.norm());
        }
        let nb = self.bead_force_n.len();
        for (b, body) in sys.bodies.iter().enumerate() {
            let r = self.body_force_n[b]
                .norm()
                .max(self.body_moment_n_m[b].norm() / body.radius_m);
            note(nb + b, r);
        }
        for (k, f) in self.sheave_force_n.iter().enumerate() {
            note(nb + sys.bodies.len() + k, f.abs());
        }
        (sys.mass_name(worst.0), worst.1 / self.weight_n)
    }
}

/// A strand end or a bead, as the element loop sees it.
#[derive(Debug, Clone, Copy)]
enum Node {
    /// A machine point (prescribed).
    Machine { point: usize, p: Vec3 },
    /// A bead, by its index in the system's bead list.
    Bead { bead: usize, p: Vec3 },
    /// A body point; `arm` = R·rel, from the body's own CG (world, m).
    Body { body: usize, arm: Vec3, p: Vec3 },
}

impl Node {
    fn position(&self) -> Vec3 {
        match *self {
            Node::Machine { p, .. } | Node::Bead { p, .. } | Node::Body { p, .. } => p,
        }
    }
}

/// Length data of a strand at a configuration.
struct StrandLength {
    /// Unstretched strand length (m).
    l0_m: f64,
    /// dL0/du of the sheave split it depends on: (sheave, ±1), or none.
    split: Option<(usize, f64)>,
}

/// The static problem of one system under one drive (lengths, azimuth; rates and f_T unused).
#[derive(Debug, Clone)]
pub struct Equations<'a> {
    pub sys: &'a System,
    pub drive: Drive,
    pub layout: Layout,
    /// Factor c on every element's stiffness: 1 for the model; the robust path of the solver
    /// minimises softened energies (c < 1) first.
    pub stiffness_factor: f64,
    /// Splits held at a stop (m), per sheave: there the equation of the sheave is u = stop
    /// (written (stop − u)·W/L, N) in place of equal tensions, the stop taking the difference.
    pub held_splits: Vec<Option<f64>>,
    /// Jacobian only: a slack element counts as just taut (tension 0, slope c·K_s), so the
    /// Jacobian bounds the tangent stiffness of every nearby configuration; the residual is
    /// unchanged. Off for the model; on for the fictitious masses of `relax` (docs/model.md §10).
    pub slack_as_taut: bool,
    /// Payload position relative to the bucket's own CG, body frame (m).
    payload_rel_m: Vec3,
}

impl<'a> Equations<'a> {
    /// The static equations of `sys` under `drive`: the model's stiffness, every split free.
    pub fn new(sys: &'a System, drive: &Drive) -> Equations<'a> {
        let payload_rel_m = sys
            .bucket
            .and_then(|b| sys.bodies.get(b))
            .map(|b| sys.payload.cg_m - b.cg_ref_m)
            .unwrap_or_else(Vec3::zeros);
        Equations {
            sys,
            drive: *drive,
            layout: Layout {
                beads: sys.n_beads,
                bodies: sys.bodies.len(),
                sheaves: sys.sheaves.len(),
            },
            payload_rel_m,
            stiffness_factor: 1.0,
            held_splits: vec![None; sys.sheaves.len()],
            slack_as_taut: false,
        }
    }

    /// The same equations with sheave splits held at the given values (m; `None`: free).
    pub fn holding(mut self, held_splits: &[Option<f64>]) -> Equations<'a> {
        self.held_splits = held_splits.to_vec();
        self
    }

    /// The same equations with slack elements counted as just taut in the Jacobian.
    pub fn with_slack_as_taut(mut self) -> Equations<'a> {
        self.slack_as_taut = true;
        self
    }

    /// The same equations with every element's stiffness multiplied by `c`.
    pub fn softened(mut self, c: f64) -> Equations<'a> {
        self.stiffness_factor = c;
        self
    }

    /// Per sheave, the stop its split rests on in `cfg` (m), if it rests on one: the splits
    /// to hold (`holding`) for the tangent problem there.
    pub fn resting_splits(&self, cfg: &Config) -> Vec<Option<f64>> {
        self.sys
            .sheaves
            .iter()
            .zip(&cfg.sheave_split_m)
            .map(|(sh, &u)| {
                let (lo, hi) = sh.stops();
                (u <= lo + AT_STOP_M || u >= hi - AT_STOP_M).then(|| u.clamp(lo, hi))
            })
            .collect()
    }

    /// The configuration held in a state vector (velocities and tension states are ignored).
    pub fn read(&self, y: &[f64]) -> Config {
        let sys = self.sys;
        let mut beads_m = vec![Vec3::zeros(); sys.n_beads];
        for s in &sys.strands {
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                beads_m[s.bead_index + i] = Vec3::new(y[o], y[o + 1], y[o + 2]);
            }
        }
        let mut body_cg_m = Vec::with_capacity(sys.bodies.len());
        let mut world_from_body = Vec::with_capacity(sys.bodies.len());
        for b in 0..sys.bodies.len() {
            let o = sys.body_offset + BODY_STATES * b;
            body_cg_m.push(Vec3::new(y[o], y[o + 1], y[o + 2]));
            world_from_body.push(UnitQuaternion::from_quaternion(Quaternion::new(
                y[o + 6],
                y[o + 7],
                y[o + 8],
                y[o + 9],
            )));
        }
        let sheave_split_m = sys.sheaves.iter().map(|sh| y[sh.state_offset]).collect();
        Config {
            beads_m,
            body_cg_m,
            world_from_body,
            sheave_split_m,
        }
    }

    /// A full state vector at rest for a configuration: zero velocities and rates, every
    /// element tension state at its static value K_s·max(0, e), sheave slide rates zero.
    pub fn state(&self, cfg: &Config) -> Vec<f64> {
        let sys = self.sys;
        let mut y = vec![0.0; sys.n_states];
        for s in &sys.strands {
            for i in 0..s.particles {
                let o = s.bead_offset + 6 * i;
                y[o..o + 3].copy_from_slice(cfg.beads_m[s.bead_index + i].as_slice());
            }
        }
        for b in 0..sys.bodies.len() {
            let o = sys.body_offset + BODY_STATES * b;
            write_state(
                &mut y[o..o + BODY_STATES],
                &cfg.body_cg_m[b],
                &Vec3::zeros(),
                &cfg.world_from_body[b],
                &Vec3::zeros(),
            );
        }
        for (k, sh) in sys.sheaves.iter().enumerate() {
            y[sh.state_offset] = cfg.sheave_split_m[k];
        }
        for s in &sys.strands {
            let len = self.strand_length(s, cfg);
            let le = len.l0_m / s.elements() as f64;
            let ks = s.material.ea_static_n / le;
            let nodes = self.nodes(s, cfg);
            for j in 0..s.elements() {
                let e = (nodes[j + 1].position() - nodes[j].position()).norm() - le;
                y[s.tension_offset + j] = ks * e.max(0.0);
            }
        }
        y
    }

    /// Move a configuration by an increment of the unknowns (rotations as world-frame
    /// rotation vectors composed on the left).
    pub fn retract(&self, cfg: &Config, dz: &[f64]) -> Config {
        let l = self.layout;
        let mut out = cfg.clone();
        for (i, p) in out.beads_m.iter_mut().enumerate() {
            let o = l.bead(i);
            *p += Vec3::new(dz[o], dz[o + 1], dz[o + 2]);
        }
        for b in 0..l.bodies {
            let o = l.body(b);
            out.body_cg_m[b] += Vec3::new(dz[o], dz[o + 1], dz[o + 2]);
            let phi = Vec3::new(dz[o + 3], dz[o + 4], dz[o + 5]);
            out.world_from_body[b] = UnitQuaternion::from_scaled_axis(phi) * cfg.world_from_body[b];
        }
        for (k, u) in out.sheave_split_m.iter_mut().enumerate() {
            *u += dz[l.sheave(k)];
        }
        out
    }

    fn strand_length(&self, s: &Strand, cfg: &Config) -> StrandLength {
        let d = &self.drive;
        match s.length {
            LengthSource::Fixed(l) => StrandLength {
                l0_m: l,
                split: None,
            },
            LengthSource::Hoist => StrandLength {
                l0_m: d.hoist_free_m,
                split: None,
            },
            LengthSource::Drag => StrandLength {
                l0_m: d.drag_free_m,
                split: None,
            },
            LengthSource::Sheave { sheave, side } => {
                let u = cfg.sheave_split_m[sheave];
                if side == 0 {
                    StrandLength {
                        l0_m: u,
                        split: Some((sheave, 1.0)),
                    }
                } else {
                    StrandLength {
                        l0_m: self.sys.sheaves[sheave].total_length_m - u,
                        split: Some((sheave, -1.0)),
                    }
                }
            }
        }
    }

    /// First-order rates of every element tension (N per unit of a parameter), strand by
    /// strand in the system's order, for a move `dz` of the unknowns and rates of the free
    /// hoist and drag lengths: dT = c·K_s·d̂·(δq − δp) − (T/L_e + c·K_s)·δL_e for a taut
    /// element (the derivative `evaluate`'s Jacobian uses), 0 for a slack one. Exact, where a
    /// difference of tensions would count a chain link's stretch by the square of a sideways
    /// move (times 10⁷ N/m).
    pub fn tension_rates(
        &self,
        cfg: &Config,
        dz: &[f64],
        hoist_rate: f64,
        drag_rate: f64,
    ) -> Vec<Vec<f64>> {
        let l = self.layout;
        let at = |o: usize| Vec3::new(dz[o], dz[o + 1], dz[o + 2]);
        let moved = |n: &Node| match *n {
            Node::Machine { .. } => Vec3::zeros(),
            Node::Bead { bead, .. } => at(l.bead(bead)),
            Node::Body { body, arm, .. } => at(l.body(body)) + at(l.body(body) + 3).cross(&arm),
        };
        self.sys
            .strands
            .iter()
            .map(|s| {
                let len = self.strand_length(s, cfg);
                let ne = s.elements() as f64;
                let le = len.l0_m / ne;
                let reeled = match s.length {
                    LengthSource::Hoist => hoist_rate,
                    LengthSource::Drag => drag_rate,
                    _ => 0.0,
                };
                let split = len.split.map_or(0.0, |(k, sign)| sign * dz[l.sheave(k)]);
                let dle = (reeled + split) / ne;
                let ks = self.stiffness_factor * s.material.ea_static_n / le;
                let nodes = self.nodes(s, cfg);
                nodes
                    .windows(2)
                    .map(|w| {
                        let d = w[1].position() - w[0].position();
                        let len_m = d.norm().max(1e-12);
                        let ext = len_m - le;
                        if ext <= 0.0 {
                            return 0.0;
                        }
                        let t = ks * ext;
                        ks * d.dot(&(moved(&w[1]) - moved(&w[0]))) / len_m - (t / le + ks) * dle
                    })
                    .collect()
            })
            .collect()
    }

    fn end_node(&self, e: &End, cfg: &Config) -> Node {
        match *e {
            End::Machine(point) => Node::Machine {
                point,
                p: self.sys.machine_point(point, &self.drive).0,
            },
            End::Body { body, rel_m } => {
                let arm = cfg.world_from_body[body] * rel_m;
                Node::Body {
                    body,
                    arm,
                    p: cfg.body_cg_m[body] + arm,
                }
            }
        }
    }

    /// Place every strand's beads on its discrete catenary between the strand's ends as they
    /// stand in `cfg` (`StrandLaw::shoot`), so that every bead balances. A strand that does not
    /// shoot (slack, or too far from its shape) keeps its beads.
    pub fn place_strands(&self, cfg: &mut Config) {
        let g = self.sys.gravity;
        for s in &self.sys.strands {
            let ne = s.elements();
            let le = self.strand_length(s, cfg).l0_m / ne as f64;
            let law = StrandLaw {
                elements: ne,
                element_length_m: le,
                stiffness_n_m: self.stiffness_factor * s.material.ea_static_n / le,
                bead_weight_n: g * (s.material.mass_per_length_kg_m * le),
            };
            let nodes: Vec<Vec3> = self.nodes(s, cfg).iter().map(Node::position).collect();
            let (a, b) = (nodes[0], nodes[ne]);
            if let Some(t0) = law.shoot(&a, &b, &law.guess(&nodes)) {
                let beads = &mut cfg.beads_m[s.bead_index..s.bead_index + s.particles];
                law.place(&a, &t0, beads);
            }
        }
    }

    /// Start, beads, end of a strand.
    fn nodes(&self, s: &Strand, cfg: &Config) -> Vec<Node> {
        let mut v = Vec::with_capacity(s.particles + 2);
        v.push(self.end_node(&s.start, cfg));
        for i in 0..s.particles {
            let bead = s.bead_index + i;
            v.push(Node::Bead {
                bead,
                p: cfg.beads_m[bead],
            });
        }
        v.push(self.end_node(&s.end, cfg));
        v
    }

    /// Force rows of a node and, for a body, its moment rows and arm.
    fn rows(&self, n: &Node) -> Option<(usize, Option<(usize, Vec3)>)> {
        let l = self.layout;
        match *n {
            Node::Machine { .. } => None,
            Node::Bead { bead, .. } => Some((l.bead(bead), None)),
            Node::Body { body, arm, .. } => Some((l.body(body), Some((l.body(body) + 3, arm)))),
        }
    }

    /// How a node's position moves with the unknowns: (column, ∂p/∂z block), one or two.
    fn cols(&self, n: &Node) -> [Option<(usize, Matrix3<f64>)>; 2] {
        let l = self.layout;
        match *n {
            Node::Machine { .. } => [None, None],
            Node::Bead { bead, .. } => [Some((l.bead(bead), Matrix3::identity())), None],
            Node::Body { body, arm, .. } => [
                Some((l.body(body), Matrix3::identity())),
                // δ(R·rel) = φ × arm = −[arm]× φ.
                Some((l.body(body) + 3, -arm.cross_matrix())),
            ],
        }
    }

    /// The residual vector (N, N·m; layout as the unknowns), the residual by mass, and if asked
    /// the Jacobian ∂r/∂z (written into `jac`, which must be square of the layout's size).
    pub fn evaluate(
        &self,
        cfg: &Config,
        mut jac: Option<&mut dyn Sink>,
    ) -> (DVector<f64>, Residual) {
        let sys = self.sys;
        let l = self.layout;
        let g = sys.gravity;
        let mut r = DVector::zeros(l.len());
        if let Some(j) = jac.as_deref_mut() {
            j.clear();
        }
        let mut machine_force_n = vec![Vec3::zeros(); sys.machine_points.len()];
        // Point masses carried by each body: total mass and first moment (world, about own CG).
        let mut body_mass: Vec<f64> = sys.bodies.iter().map(|b| b.mass_kg).collect();
        let mut first_moment: Vec<Vec3> = vec![Vec3::zeros(); l.bodies];
        if let Some(b) = sys.payload_body() {
            body_mass[b] += sys.payload.mass_kg;
            first_moment[b] += sys.payload.mass_kg * (cfg.world_from_body[b] * self.payload_rel_m);
        }
        let mut weight_mass = 0.0;
        for s in &sys.strands {
            let len = self.strand_length(s, cfg);
            let ne = s.elements() as f64;
            let le = len.l0_m / ne;
            let ea = s.material.ea_static_n;
            let ks = ea / le;
            let rho = s.material.mass_per_length_kg_m;
            let m = rho * le;
            // dLe/du and the split's column, for strands over a sheave.
            let split = len.split.map(|(k, sign)| (l.sheave(k), sign / ne));
            let nodes = self.nodes(s, cfg);
            // Gravity on beads.
            for i in 0..s.particles {
                let row = l.bead(s.bead_index + i);
                for c in 0..3 {
                    r[row + c] += m * g[c];
                }
                if let (Some(j), Some((col, dle))) = (jac.as_deref_mut(), split) {
                    j.add_column(row, col, &(rho * dle * g));
                }
            }
            weight_mass += m * s.particles as f64;
            // Half-elements at body ends.
            for end in [nodes[0], nodes[s.particles + 1]] {
                if let Node::Body { body, arm, .. } = end {
                    body_mass[body] += 0.5 * m;
                    first_moment[body] += 0.5 * m * arm;
                    if let (Some(j), Some((col, dle))) = (jac.as_deref_mut(), split) {
                        let dw = 0.5 * rho * dle * g;
                        j.add_column(l.body(body), col, &dw);
                        j.add_column(l.body(body) + 3, col, &arm.cross(&dw));
                    }
                }
            }
            // Elements: element j pulls node j toward node j + 1 and vice versa.
            for jdx in 0..s.elements() {
                let (pn, qn) = (nodes[jdx], nodes[jdx + 1]);
                let d = qn.position() - pn.position();
                let len_m = d.norm().max(1e-12);
                let ext = len_m - le;
                if ext <= 0.0 && !(self.slack_as_taut && jac.is_some()) {
                    continue;
                }
                // Tension T = c·K_s·e, its slope dT/de and dT/dLe (K_s = EA/Le, e = s − Le).
                let dt_de = self.stiffness_factor * ks;
                let t = dt_de * ext.max(0.0);
                let dt_dle = -t / le - dt_de;
                let f = d * (t / len_m);
                for (node, sigma) in [(pn, 1.0), (qn, -1.0)] {
                    match node {
                        Node::Machine { point, .. } => machine_force_n[point] += sigma * f,
                        Node::Bead { .. } | Node::Body { .. } => {
                            if let Some((fr, mr)) = self.rows(&node) {
                                for c in 0..3 {
                                    r[fr + c] += sigma * f[c];
                                }
                                if let Some((mrow, arm)) = mr {
                                    let mo = sigma * arm.cross(&f);
                                    for c in 0..3 {
                                        r[mrow + c] += mo[c];
                                    }
                                }
                            }
                        }
                    }
                }
                // The sheave's equation reads the tension at the sheave on each side.
                let at_sheave = match s.length {
                    LengthSource::Sheave { sheave, side: 0 } if jdx == s.particles => {
                        Some((sheave, 1.0))
                    }
                    LengthSource::Sheave { sheave, side: 1 } if jdx == 0 => Some((sheave, -1.0)),
                    _ => None,
                }
                .filter(|(k, _)| self.held_splits[*k].is_none());
                if let Some((k, sign)) = at_sheave {
                    r[l.sheave(k)] += sign * t;
                }
                let Some(j) = jac.as_deref_mut() else {
                    continue;
                };
                let dhat = d / len_m;
                // δf = A·δd + b·δu with A = T'·d̂d̂ᵀ + (T/s)(I − d̂d̂ᵀ) = c·K_s[(1 − Le/s)I +
                // (Le/s) d̂d̂ᵀ] and b = ∂T/∂Le·dLe/du·d̂, ∂T/∂Le = −c·EA·s/Le².
                let ddt = dhat * dhat.transpose();
                let a = ddt * dt_de + (Matrix3::identity() - ddt) * (t / len_m);
                let bvec = split.map(|(col, dle)| (col, dt_dle * dle * dhat));
                // δT = T' d̂ᵀ δd + ∂T/∂Le·dLe/du·δu.
                let dt_dd = dhat.transpose() * dt_de;
                for (xnode, sigma) in [(pn, 1.0), (qn, -1.0)] {
                    let Some((fr, mr)) = self.rows(&xnode) else {
                        continue;
                    };
                    for (ynode, tau) in [(pn, -1.0), (qn, 1.0)] {
                        for (col, gm) in self.cols(&ynode).into_iter().flatten() {
                            let blk = a * gm * (sigma * tau);
                            j.add_block(fr, col, &blk);
                            if let Some((mrow, arm)) = mr {
                                j.add_block(mrow, col, &(arm.cross_matrix() * blk));
                            }
                        }
                    }
                    if let Some((mrow, arm)) = mr {
                        // The arm turns with the body: δ(arm × f) ∋ (φ × arm) × f = [f]×[arm]× φ.
                        let blk = f.cross_matrix() * arm.cross_matrix() * sigma;
                        j.add_block(mrow, mrow, &blk);
                    }
                    if let Some((col, b)) = bvec {
                        j.add_column(fr, col, &(sigma * b));
                        if let Some((mrow, arm)) = mr {
                            j.add_column(mrow, col, &(sigma * arm.cross(&b)));
                        }
                    }
                }
                if let Some((k, sign)) = at_sheave {
                    let row = l.sheave(k);
                    for (ynode, tau) in [(pn, -1.0), (qn, 1.0)] {
                        for (col, gm) in self.cols(&ynode).into_iter().flatten() {
                            j.add_row(row, col, &(dt_dd * gm * (sign * tau)));
                        }
                    }
                    if let Some((col, dle)) = split {
                        j.add_entry(row, col, sign * dt_dle * dle);
                    }
                }
            }
        }
        // Gravity on bodies: own mass at the own CG, point masses at their arms.
        for b in 0..l.bodies {
            let o = l.body(b);
            let f = body_mass[b] * g;
            let mo = first_moment[b].cross(&g);
            for c in 0..3 {
                r[o + c] += f[c];
                r[o + 3 + c] += mo[c];
            }
            if let Some(j) = jac.as_deref_mut() {
                // δ(a × g) = (φ × a) × g = [g]×[a]× φ.
                j.add_block(
                    o + 3,
                    o + 3,
                    &(g.cross_matrix() * first_moment[b].cross_matrix()),
                );
            }
            weight_mass += body_mass[b];
        }
        let weight_n = weight_mass * g.norm();
        for (k, held) in self.held_splits.iter().enumerate() {
            if let Some(stop) = held {
                let scale = weight_n / sys.sheaves[k].total_length_m;
                let row = l.sheave(k);
                r[row] = (stop - cfg.sheave_split_m[k]) * scale;
                if let Some(j) = jac.as_deref_mut() {
                    j.add_entry(row, row, -scale);
                }
            }
        }
        let residual = Residual {
            bead_force_n: (0..l.beads)
                .map(|i| Vec3::new(r[3 * i], r[3 * i + 1], r[3 * i + 2]))
                .collect(),
            body_force_n: (0..l.bodies)
                .map(|b| {
                    let o = l.body(b);
                    Vec3::new(r[o], r[o + 1], r[o + 2])
                })
                .collect(),
            body_moment_n_m: (0..l.bodies)
                .map(|b| {
                    let o = l.body(b) + 3;
                    Vec3::new(r[o], r[o + 1], r[o + 2])
                })
                .collect(),
            sheave_force_n: (0..l.sheaves).map(|k| r[l.sheave(k)]).collect(),
            machine_force_n,
            weight_n,
        };
        (r, residual)
    }

    /// Potential energy of a configuration (J): gravity on beads, bodies, their point masses
    /// and the payload, plus the element energy ½·c·K_s·max(0, e)². Its gradient is −r except
    /// in the sheave equations, which are not variational (see `energy_split_derivatives`).
    pub fn energy(&self, cfg: &Config) -> f64 {
        let sys = self.sys;
        let g = sys.gravity;
        let mut v = 0.0;
        for (b, body) in sys.bodies.iter().enumerate() {
            v -= body.mass_kg * g.dot(&cfg.body_cg_m[b]);
        }
        if let Some(b) = sys.payload_body() {
            let p = cfg.body_cg_m[b] + cfg.world_from_body[b] * self.payload_rel_m;
            v -= sys.payload.mass_kg * g.dot(&p);
        }
        for s in &sys.strands {
            let len = self.strand_length(s, cfg);
            let le = len.l0_m / s.elements() as f64;
            let k = self.stiffness_factor * s.material.ea_static_n / le;
            let m = s.material.mass_per_length_kg_m * le;
            let nodes = self.nodes(s, cfg);
            for (i, n) in nodes.iter().enumerate() {
                let w = if i == 0 || i == s.particles + 1 {
                    match n {
                        Node::Body { .. } => 0.5 * m,
                        _ => 0.0,
                    }
                } else {
                    m
                };
                v -= w * g.dot(&n.position());
            }
            for j in 0..s.elements() {
                let e = (nodes[j + 1].position() - nodes[j].position()).norm() - le;
                if e > 0.0 {
                    v += 0.5 * k * e * e;
                }
            }
        }
        v
    }

    /// Derivative of `energy` with respect to each sheave split (N), and the second
    /// derivative (N/m). Where it vanishes the rope's *mean* element tensions balance over the
    /// sheave; the model asks for equal tensions *at* the sheave, which differs by about the
    /// rope's weight: a good start for the sheave equations, not a solution of them.
    pub fn energy_split_derivatives(&self, cfg: &Config) -> Vec<(f64, f64)> {
        let sys = self.sys;
        let g = sys.gravity;
        let mut out = vec![(0.0, 0.0); self.layout.sheaves];
        for s in &sys.strands {
            let len = self.strand_length(s, cfg);
            let Some((k, sign)) = len.split else {
                continue;
            };
            let ne = s.elements() as f64;
            let le = len.l0_m / ne;
            let ea = self.stiffness_factor * s.material.ea_static_n;
            let ks = ea / le;
            let nodes = self.nodes(s, cfg);
            // V(Le) per element: ½·(EA/Le)·e², e = s − Le; gravity −ρ·Le·g·(beads + ½ body ends).
            let mut dv = 0.0;
            let mut d2v = 0.0;
            for j in 0..s.elements() {
                let sl = (nodes[j + 1].position() - nodes[j].position()).norm();
                let e = sl - le;
                if e > 0.0 {
                    dv += -ks * e * e / (2.0 * le) - ks * e;
                    d2v += ea * sl * sl / (le * le * le);
                }
            }
            let mut weighted = Vec3::zeros();
            for (i, n) in nodes.iter().enumerate() {
                if i == 0 || i == s.particles + 1 {
                    if let Node::Body { .. } = n {
                        weighted += 0.5 * n.position();
                    }
                } else {
                    weighted += n.position();
                }
            }
            dv -= s.material.mass_per_length_kg_m * g.dot(&weighted);
            // dLe/du = ±1/(n+1).
            out[k].0 += dv * sign / ne;
            out[k].1 += d2v / (ne * ne);
        }
        out
    }

    /// Turn the rows of the free sheave splits of `jac`, the Jacobian `evaluate` wrote at `cfg`,
    /// into rows of −∇²V, the energy's Hessian: each split's row mirrors its column (the force
    /// equations' derivatives with respect to the split) and its diagonal is −∂²V/∂u² (N/m).
    /// Rows of held splits are left alone. Returns `energy_split_derivatives(cfg)`.
    pub fn energy_split_rows(&self, cfg: &Config, jac: &mut BlockMatrix) -> Vec<(f64, f64)> {
        let l = self.layout;
        let split = self.energy_split_derivatives(cfg);
        for (k, (_, d2v)) in split.iter().enumerate() {
            if self.held_splits[k].is_none() {
                let c = l.sheave(k) - 3 * l.beads;
                jac.mirror_border_column(c);
                jac.border[(c, c)] = -d2v;
            }
        }
        split
    }

    /// The residual of a configuration.
    pub fn residual(&self, cfg: &Config) -> Residual {
        self.evaluate(cfg, None).1
    }

    /// The Jacobian ∂r/∂z at a configuration (dense, square).
    pub fn jacobian(&self, cfg: &Config) -> DMatrix<f64> {
        let n = self.layout.len();
        let mut j = DMatrix::zeros(n, n);
        self.evaluate(cfg, Some(&mut j as &mut dyn Sink));
        j
    }

    /// Row weights that make every equation a force (N): 1 for forces, 1/radius for moments.
    pub fn row_scale(&self) -> DVector<f64> {
        let l = self.layout;
        let mut w = DVector::from_element(l.len(), 1.0);
        for (b, body) in self.sys.bodies.iter().enumerate() {
            for c in 0..3 {
                w[l.body(b) + 3 + c] = 1.0 / body.radius_m;
            }
        }
        w
    }

    /// The lumped mass matrix of the unknowns (kg, kg·m² for rotations, world frame): beads,
    /// bodies with their attached point masses, and the rope sliding over each sheave. The
    /// pseudo-transient steps of the solver use it as their damping metric.
    pub fn mass_matrix(&self, cfg: &Config) -> BlockMatrix {
        let sys = self.sys;
        let l = self.layout;
        let mut m = BlockMatrix::zeros(l);
        let mut props: Vec<MassProps> = sys.bodies.iter().map(MassProps::of).collect();
        if let Some(b) = sys.payload_body() {
            props[b].add_point(sys.payload.mass_kg, &self.payload_rel_m);
        }
        for s in &sys.strands {
            let len = self.strand_length(s, cfg);
            let mb = s.material.mass_per_length_kg_m * len.l0_m / s.elements() as f64;
            for i in 0..s.particles {
                m.diag[s.bead_index + i] = Matrix3::identity() * mb;
            }
            for e in [&s.start, &s.end] {
                if let End::Body { body, rel_m } = e {
                    props[*body].add_point(0.5 * mb, rel_m);
                }
            }
        }
        for (b, p) in props.iter().enumerate() {
            let o = l.body(b);
            m.add_block(o, o, &(Matrix3::identity() * p.mass_kg));
            let rot = cfg.world_from_body[b].to_rotation_matrix().into_inner();
            // Inertia about the own CG (the point the rotation unknowns turn about).
            let inertia_w = rot * p.inertia * rot.transpose();
            m.add_block(o + 3, o + 3, &inertia_w);
        }
        for (k, sh) in sys.sheaves.iter().enumerate() {
            let o = l.sheave(k);
            m.add_entry(o, o, sys.sheave_mass(sh));
        }
        m
    }
}
