//! Artificial settling loads (MODEL.md §6): opposite to the motion, zero at rest.
//!
//! |F| = f_T · clamp(rate·m·V + factor·V², min, max) along −v/V (and the same for moments with
//! the inertia and Ω). The paper's Table 3 uses `factor`, `min`, `max`; the project preset uses
//! the mass-proportional `rate` term, which has no dry-friction floor.

use super::Vec3;
use crate::rig::LoadLaw;
use nalgebra::Matrix3;

/// Artificial force on a point mass `mass_kg` moving at `v` (N), scaled by the time factor.
pub fn force(law: &LoadLaw, f_t: f64, mass_kg: f64, v: &Vec3) -> Vec3 {
    if f_t == 0.0 {
        return Vec3::zeros();
    }
    let speed = v.norm();
    if speed == 0.0 {
        return Vec3::zeros();
    }
    let quad = (law.factor * speed * speed).clamp(law.min, law.max);
    // The linear term is separate from the clamp so its exponential decay has no floor;
    // with rate 0 (paper preset) this is exactly §6's form.
    let lin = law.rate_per_s * mass_kg * speed;
    -f_t * (quad + lin) / speed * v
}

/// Artificial moment on a body with inertia `inertia` turning at `omega` (body frame, N·m).
pub fn moment(law: &LoadLaw, f_t: f64, inertia: &Matrix3<f64>, omega: &Vec3) -> Vec3 {
    if f_t == 0.0 {
        return Vec3::zeros();
    }
    let rate = omega.norm();
    if rate == 0.0 {
        return Vec3::zeros();
    }
    let quad = (law.factor * rate * rate).clamp(law.min, law.max);
    -f_t * (quad / rate * omega + law.rate_per_s * (inertia * omega))
}
