//! Rope segments as beads and standard-linear-solid elements (docs/model.md §3).
//!
//! A segment is one or two *strands*: a plain rope is one strand; a rope over a sheave is two
//! strands (from→sheave, sheave→to) whose unstretched lengths share a sliding split.

use super::Vec3;

/// Where a strand end sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// A machine point (index into the system's machine points); its motion is prescribed.
    Machine(usize),
    /// A body point: body index and the point relative to the body CG, body frame (m).
    Body { body: usize, rel_m: Vec3 },
}

/// What sets a strand's unstretched length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LengthSource {
    /// Fixed length (m).
    Fixed(f64),
    /// The free length of the hoist reel (commanded − offset).
    Hoist,
    /// The free length of the drag reel.
    Drag,
    /// Side `side` (0: from→sheave, 1: sheave→to) of sheave `sheave`.
    Sheave { sheave: usize, side: usize },
}

/// Material of a rope (per strand, copied from its segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Mass per unstretched length (kg/m).
    pub mass_per_length_kg_m: f64,
    /// Static EA (N).
    pub ea_static_n: f64,
    /// Maxwell-arm EA (N).
    pub ea_dynamic_n: f64,
    /// Relaxation time τ = C/K_v (s).
    pub relaxation_time_s: f64,
}

/// One strand of beads: `particles` beads, `particles + 1` elements.
#[derive(Debug, Clone, PartialEq)]
pub struct Strand {
    /// Index of the rope segment this strand belongs to.
    pub segment: usize,
    pub start: End,
    pub end: End,
    pub particles: usize,
    pub length: LengthSource,
    pub material: Material,
    /// Offset of the first bead's state `[r, v]` (6 numbers per bead) in the state vector.
    pub bead_offset: usize,
    /// Offset of the first element tension in the state vector.
    pub tension_offset: usize,
    /// Offset of the first bead in the system-wide bead list.
    pub bead_index: usize,
}

impl Strand {
    /// Number of elements.
    pub fn elements(&self) -> usize {
        self.particles + 1
    }

    /// Element unstretched length Le = L0/(n+1) (m).
    pub fn element_length(&self, l0_m: f64) -> f64 {
        l0_m / self.elements() as f64
    }

    /// Bead mass m = ρ·L0/(n+1) (kg); the two end half-elements belong to the ends.
    pub fn bead_mass(&self, l0_m: f64) -> f64 {
        self.material.mass_per_length_kg_m * self.element_length(l0_m)
    }
}

/// Element stiffnesses at element length `le_m`: (K_s, K_v) in N/m.
pub fn stiffness(m: &Material, le_m: f64) -> (f64, f64) {
    (m.ea_static_n / le_m, m.ea_dynamic_n / le_m)
}

/// Rate of change of an element's tension state F (N/s), standard linear solid (docs/model.md §3):
/// taut: Ḟ = (K_v/C)(K_s·e − F) + (K_s + K_v)·ė; slack: Ḟ = −(K_v/C)·F, with K_v/C = 1/τ.
/// `inv_tau` is the material's 1/τ (1/s), which the caller computes once per strand: this runs
/// for every element in every derivative.
#[inline]
pub fn tension_rate(
    inv_tau: f64,
    ks: f64,
    kv: f64,
    ext_m: f64,
    ext_rate_m_s: f64,
    f_n: f64,
) -> f64 {
    if ext_m > 0.0 {
        inv_tau * (ks * ext_m - f_n) + (ks + kv) * ext_rate_m_s
    } else {
        -inv_tau * f_n
    }
}

/// Static tension of an element (N): K_s·max(0, e). What the SLS relaxes to at rest.
pub fn static_tension(ks: f64, ext_m: f64) -> f64 {
    ks * ext_m.max(0.0)
}
