//! Assembly of a [`System`] from a rig: bodies, strands (split at sheaves), the layout of the
//! state vector, the artificial preset, the payload, and the scratch area sized to match.
use super::{ArtificialLoads, Scratch, Segment, Sheave, System};
use crate::model::body::{Body, BodyKin, MassProps, BODY_STATES};
use crate::model::rope::{End, LengthSource, Material, Strand};
use crate::model::Vec3;
use crate::rig::{
    Anchor, ArtificialPreset, LoadLaw, MemberLoads, Payload, Reel, RigSpec, RopeLength,
};

impl System {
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
            artificial: ArtificialLoads {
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
        self.artificial = ArtificialLoads {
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
        // A rig of ropes alone (a line between fixed points) has no bucket to carry a payload.
        if let Some(bucket) = self.bucket.and_then(|b| rig.bodies.get(b)) {
            self.payload = *payload;
            self.payload_rel = payload.cg_m - bucket.cg_m;
        }
    }

    /// The body carrying a payload (the bucket), if there is a payload and a bucket.
    pub fn payload_body(&self) -> Option<usize> {
        self.bucket.filter(|_| self.payload.mass_kg > 0.0)
    }

    /// A new scratch area sized for this system.
    pub fn scratch(&self) -> Scratch {
        let mut element_start = Vec::with_capacity(self.strands.len() + 1);
        let mut elements = 0;
        for s in &self.strands {
            element_start.push(elements);
            elements += s.elements();
        }
        element_start.push(elements);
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
            tension_n: vec![0.0; elements],
            extension_m: vec![0.0; elements],
            element_start,
        }
    }
}
