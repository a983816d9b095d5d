//! The static shape of one strand between its two ends: the discrete elastic catenary
//! (docs/model.md §10).
//!
//! At rest every bead of a strand balances its two elements and its weight, so the element
//! tension vectors follow from the first one: t_j = t₀ − j·m·g (t_j the pull of element j on
//! its start node, toward its end node; m the bead mass). Each taut element is T_j/K_s longer
//! than its unstretched length Le, so the whole shape follows from t₀ by marching bead by bead:
//!
//! ```text
//! p_{j+1} = p_j + (Le + |t_j|/K_s)·t̂_j,      j = 0 … n−1 (n elements)
//! ```
//!
//! and the strand ends at B when f(t₀) = p_n − B = 0: three equations in three unknowns, with
//! the symmetric positive-definite Jacobian ∂f/∂t₀ = Σ_j [(Le/|t_j|)(I − t̂_j t̂_jᵀ) + I/K_s],
//! the strand's compliance. Shooting solves them by Newton with backtracking, in microseconds.
//!
//! The static solver places every strand's beads this way after each of its steps: the beads
//! then balance exactly, and the step of the bodies and sheaves is Newton's on the problem with
//! the beads eliminated. This removes what makes plain Newton poor on the rig: a step that
//! moves a chain sideways stretches its stiff links by the square of the move.

use crate::model::Vec3;
use nalgebra::Matrix3;

/// Most Newton iterations of one shooting.
const MAX_ITERATIONS: usize = 60;
/// Smallest line-search fraction of a shooting step.
const MIN_STEP: f64 = 1.0 / 4096.0;

/// One strand's static data: its elements, their unstretched length and static stiffness, and
/// the weight of each bead.
#[derive(Debug, Clone, Copy)]
pub struct StrandLaw {
    /// Number of elements n (the strand has n − 1 beads).
    pub elements: usize,
    /// Unstretched element length Le (m).
    pub element_length_m: f64,
    /// Static element stiffness K_s = EA_static/Le, times the solver's stiffness factor (N/m).
    pub stiffness_n_m: f64,
    /// Weight of one bead, m·g (world, N).
    pub bead_weight_n: Vec3,
}

impl StrandLaw {
    /// Tension vector of element j given the first one (N).
    fn tension(&self, t0: &Vec3, j: usize) -> Vec3 {
        t0 - self.bead_weight_n * j as f64
    }

    /// The end of the strand hung from `a` with first tension `t0`, and the compliance
    /// ∂p_n/∂t₀ (m/N). `None` if an element carries no tension.
    fn end(&self, a: &Vec3, t0: &Vec3) -> Option<(Vec3, Matrix3<f64>)> {
        let mut p = *a;
        // The compliance Σ_j (Le/|t_j|)(I − t̂_j t̂_jᵀ) + n·I/K_s, accumulated as its scalar
        // part Σ Le/|t_j| and the outer products Σ (Le/|t_j|³) t_j t_jᵀ: this runs for every
        // strand in every step of the solver.
        let mut along = Matrix3::zeros();
        let mut lateral = 0.0;
        let soft = 1.0 / self.stiffness_n_m;
        for j in 0..self.elements {
            let t = self.tension(t0, j);
            let tn = t.norm();
            if !(tn > 0.0 && tn.is_finite()) {
                return None;
            }
            let inv = 1.0 / tn;
            let w = self.element_length_m * inv;
            p += t * (w + soft);
            lateral += w;
            along += (t * t.transpose()) * (w * inv * inv);
        }
        let c = Matrix3::identity() * (lateral + self.elements as f64 * soft) - along;
        Some((p, c))
    }

    /// The first element's tension (N) that hangs the strand from `a` to `b`, by Newton from
    /// `guess`; `None` if it does not converge to round-off (a slack strand, a far guess).
    pub fn shoot(&self, a: &Vec3, b: &Vec3, guess: &Vec3) -> Option<Vec3> {
        let scale = (b - a).norm().max(self.element_length_m);
        let enough = 1e-14 * scale;
        let mut t0 = *guess;
        let (mut p, mut c) = self.end(a, &t0)?;
        let mut miss = (p - b).norm();
        for _ in 0..MAX_ITERATIONS {
            if miss <= enough {
                return Some(t0);
            }
            let step = c.cholesky()?.solve(&(b - p));
            let mut alpha = 1.0;
            loop {
                let trial = t0 + step * alpha;
                if let Some((pt, ct)) = self.end(a, &trial) {
                    let mt = (pt - b).norm();
                    if mt < miss {
                        (t0, p, c, miss) = (trial, pt, ct, mt);
                        break;
                    }
                }
                alpha *= 0.5;
                if alpha < MIN_STEP {
                    // No decrease left: converged to round-off, or stuck.
                    return (miss <= 1e3 * enough).then_some(t0);
                }
            }
        }
        (miss <= 1e3 * enough).then_some(t0)
    }

    /// The bead positions (m) of the strand hung from `a` with first tension `t0`, written
    /// into `beads` (n − 1 of them).
    pub fn place(&self, a: &Vec3, t0: &Vec3, beads: &mut [Vec3]) {
        let soft = 1.0 / self.stiffness_n_m;
        let mut p = *a;
        for (j, bead) in beads.iter_mut().enumerate() {
            let t = self.tension(t0, j);
            let tn = t.norm();
            p += t * ((self.element_length_m + tn * soft) / tn);
            *bead = p;
        }
    }

    /// A first tension (N) from a shape: each taut element's tension vector, carried back to
    /// element 0 by the bead weights, averaged; for a wholly slack shape, the chord's direction
    /// with the strand's weight as tension and the vertical share of a symmetric hang.
    pub fn guess(&self, nodes: &[Vec3]) -> Vec3 {
        let mut sum = Vec3::zeros();
        let mut taut = 0;
        for (j, w) in nodes.windows(2).enumerate() {
            let d = w[1] - w[0];
            let s = d.norm();
            let e = s - self.element_length_m;
            if e > 0.0 && s > 0.0 {
                sum += d * (self.stiffness_n_m * e / s) + self.bead_weight_n * j as f64;
                taut += 1;
            }
        }
        if taut > 0 {
            return sum / taut as f64;
        }
        let (a, b) = (nodes[0], nodes[nodes.len() - 1]);
        let weight = self.bead_weight_n * (self.elements - 1) as f64;
        let chord = (b - a).try_normalize(0.0).unwrap_or_else(Vec3::x);
        chord * weight.norm() + weight * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catenary;

    fn law(elements: usize, length_m: f64, ea_n: f64, kg_m: f64) -> StrandLaw {
        let le = length_m / elements as f64;
        StrandLaw {
            elements,
            element_length_m: le,
            stiffness_n_m: ea_n / le,
            bead_weight_n: Vec3::new(0.0, 0.0, -9.80665 * kg_m * le),
        }
    }

    #[test]
    fn a_shot_strand_balances_every_bead_and_ends_at_b() {
        let s = law(20, 3.5, 89e3, 0.0675);
        let (a, b) = (Vec3::zeros(), Vec3::new(3.0, 0.0, 1.0));
        let t0 = s
            .shoot(&a, &b, &s.guess(&[a, b]))
            .expect("the strand hangs");
        let mut beads = vec![Vec3::zeros(); 19];
        s.place(&a, &t0, &mut beads);
        let mut nodes = vec![a];
        nodes.extend_from_slice(&beads);
        nodes.push(b);
        let tension = |j: usize| {
            let d = nodes[j + 1] - nodes[j];
            d * (s.stiffness_n_m * (d.norm() - s.element_length_m) / d.norm())
        };
        let weight = 9.80665 * 0.0675 * 3.5;
        for j in 1..20 {
            let net = tension(j) - tension(j - 1) + s.bead_weight_n;
            assert!(net.norm() < 1e-9 * weight, "bead {j}: {net:?}");
        }
        // Element 0 spans s = 0 … Le of the continuum: its tension is the continuum's at
        // Le/2 but for the lumping of the weight into beads.
        let cat = catenary::solve(3.0, 1.0, 3.5, 89e3, 9.80665 * 0.0675).expect("catenary");
        let t_mid = cat.tension_at_n(0.5 * s.element_length_m);
        let rel = (t0.norm() - t_mid).abs() / t_mid;
        assert!(
            rel < 1e-3,
            "first tension {} vs {t_mid}: {rel:.1e}",
            t0.norm()
        );
    }
}
