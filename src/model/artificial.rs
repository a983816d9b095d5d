//! Artificial settling loads (docs/model.md §6): opposite to the motion, zero at rest.
//!
//! |F| = f_T · (clamp(factor·V², min, max) + (rate + crossing·w)·m·V) along −v/V (and the same
//! for moments with the inertia and Ω). The paper's Table 3 uses `factor`, `min`, `max`; the
//! project preset uses the mass-proportional terms, which have no dry-friction floor.
//!
//! The crossing weight w = V⁸/(V⁸ + (|a|·τ)⁸) uses the mass's *real* acceleration a (rope
//! tensions and gravity, no artificial load). It is near 1 only while the mass moves fast for
//! the force it feels, that is as it swings through its own equilibrium, and near 0 while it is
//! held away from equilibrium. So the crossing rate brakes a swing where it should end instead
//! of holding the mass where it is. A linear damper cannot make a mode of frequency ω decay
//! faster than ω (critical damping). With the crossing term a lone oscillator slides along
//! V = |a|·τ = ω²τ·|x| and decays at ω²τ, faster than ω when τ > 1/ω, provided the crossing
//! rate exceeds ω²τ + 1/τ to hold it there. In the rig the modes are coupled and the rates were
//! tuned on the paper's moves (`examples/rest_times.rs`).

use super::body::solve_positive_definite;
use super::Vec3;
use crate::rig::LoadLaw;
use nalgebra::Matrix3;

/// Crossing weight w ∈ [0, 1] from the squared speed `speed2` and the squared real
/// acceleration `accel2` (squares, so no square root on the derivative's hot path).
#[inline]
fn crossing_weight(law: &LoadLaw, speed2: f64, accel2: f64) -> f64 {
    if law.crossing_rate_per_s == 0.0 {
        return 0.0;
    }
    let s = speed2.powi(4);
    let q = (accel2 * law.crossing_time_s * law.crossing_time_s).powi(4);
    if s + q == 0.0 {
        0.0
    } else {
        s / (s + q)
    }
}

/// Mass-proportional rate (1/s) at this squared speed and squared real acceleration.
#[inline]
fn linear_rate(law: &LoadLaw, speed2: f64, accel2: f64) -> f64 {
    law.rate_per_s + law.crossing_rate_per_s * crossing_weight(law, speed2, accel2)
}

/// Artificial force on a point mass `mass_kg` moving at `v` (N) while the real force on it is
/// `real_n` (N), scaled by the time factor. `inv_mass` is 1/`mass_kg` (1/kg), which the caller
/// has at hand: this runs for every bead in every derivative, so it spends no square root or
/// division it can avoid.
#[inline]
pub fn force(
    law: &LoadLaw,
    f_t: f64,
    mass_kg: f64,
    inv_mass: f64,
    v: &Vec3,
    real_n: &Vec3,
) -> Vec3 {
    if f_t == 0.0 {
        return Vec3::zeros();
    }
    let speed2 = v.norm_squared();
    if speed2 == 0.0 {
        return Vec3::zeros();
    }
    // |F|/V: the quadratic term's (only if it can be non-zero: it needs V itself), and the
    // linear terms' rate·m, separate from the clamp so their decay has no floor; with rates 0
    // (paper preset) this is exactly §6's form.
    let quad_per_speed = if law.factor == 0.0 && law.min == 0.0 {
        0.0
    } else {
        let speed = speed2.sqrt();
        (law.factor * speed2).clamp(law.min, law.max) / speed
    };
    let accel2 = real_n.norm_squared() * (inv_mass * inv_mass);
    let lin_per_speed = linear_rate(law, speed2, accel2) * mass_kg;
    -f_t * (quad_per_speed + lin_per_speed) * v
}

/// Artificial moment on a body with inertia `inertia` turning at `omega` (body frame, N·m)
/// while the real moment on it is `real_nm` (body frame, N·m).
pub fn moment(
    law: &LoadLaw,
    f_t: f64,
    inertia: &Matrix3<f64>,
    omega: &Vec3,
    real_nm: &Vec3,
) -> Vec3 {
    if f_t == 0.0 {
        return Vec3::zeros();
    }
    let rate2 = omega.norm_squared();
    if rate2 == 0.0 {
        return Vec3::zeros();
    }
    // As in `force`: the quadratic term only if it can be non-zero (it needs |Ω| itself).
    let quad_per_rate = if law.factor == 0.0 && law.min == 0.0 {
        0.0
    } else {
        let rate = rate2.sqrt();
        (law.factor * rate2).clamp(law.min, law.max) / rate
    };
    let alpha2 = if law.crossing_rate_per_s == 0.0 {
        0.0
    } else {
        solve_positive_definite(inertia, real_nm).map_or(0.0, |alpha| alpha.norm_squared())
    };
    -f_t * (quad_per_rate * omega + linear_rate(law, rate2, alpha2) * (inertia * omega))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crossing(rate: f64) -> LoadLaw {
        LoadLaw {
            rate_per_s: 2.0,
            crossing_rate_per_s: rate,
            crossing_time_s: 0.5,
            ..LoadLaw::NONE
        }
    }

    #[test]
    fn nothing_at_rest_or_with_f_t_zero() {
        let law = crossing(50.0);
        let real = Vec3::new(0.0, 0.0, -10.0);
        assert_eq!(
            force(&law, 1.0, 3.0, 1.0 / 3.0, &Vec3::zeros(), &real),
            Vec3::zeros()
        );
        assert_eq!(
            force(&law, 0.0, 3.0, 1.0 / 3.0, &Vec3::x(), &real),
            Vec3::zeros()
        );
        let inertia = Matrix3::identity();
        assert_eq!(
            moment(&law, 1.0, &inertia, &Vec3::zeros(), &real),
            Vec3::zeros()
        );
    }

    /// Passing through equilibrium (real force 0) the full crossing rate brakes; held well away
    /// from it (|a|·τ ten times the speed) only the base rate does; at |a|·τ = V half of it.
    #[test]
    fn crossing_rate_acts_where_the_swing_should_end() {
        let law = crossing(50.0);
        let (m, v) = (3.0, Vec3::new(0.2, 0.0, 0.0));
        let at = |accel: f64| -force(&law, 1.0, m, 1.0 / m, &v, &Vec3::new(0.0, 0.0, m * accel)).x;
        assert!((at(0.0) - (2.0 + 50.0) * m * 0.2).abs() < 1e-12);
        let held = at(10.0 * 0.2 / 0.5);
        assert!(
            (held - 2.0 * m * 0.2).abs() < 50.0 * m * 0.2 * 1e-7,
            "{held}"
        );
        assert!((at(0.2 / 0.5) - (2.0 + 25.0) * m * 0.2).abs() < 1e-12);
        // Opposite to the velocity, and no crossing term when the law has none.
        assert!(force(&law, 1.0, m, 1.0 / m, &v, &Vec3::zeros()).x < 0.0);
        let plain = force(&crossing(0.0), 1.0, m, 1.0 / m, &v, &Vec3::zeros());
        assert!((plain.x + 2.0 * m * 0.2).abs() < 1e-12);
    }

    /// The rotational test uses the angular acceleration I⁻¹·M the real moment gives.
    #[test]
    fn angular_crossing_uses_the_angular_acceleration() {
        let law = crossing(50.0);
        let inertia = Matrix3::from_diagonal(&Vec3::new(2.0, 4.0, 8.0));
        let w = Vec3::new(0.0, 0.0, 0.1);
        // α = 0.2 rad/s² about z: |α|·τ = 0.1 = |ω|, so the weight is 1/2.
        let m = moment(&law, 1.0, &inertia, &w, &Vec3::new(0.0, 0.0, 1.6));
        assert!((m.z + (2.0 + 25.0) * 8.0 * 0.1).abs() < 1e-12, "{m}");
    }

    /// Time (s) after which a 1 kg oscillator of frequency `omega`, let go from x = 1 m at rest,
    /// stays within 1e-6 of equilibrium (|x| and |v|/ω), integrated by RK4 with step 1 ms.
    fn time_to_settle(law: &LoadLaw, omega: f64) -> f64 {
        let acc = |x: f64, v: f64| {
            let real = Vec3::new(-omega * omega * x, 0.0, 0.0);
            (real + force(law, 1.0, 1.0, 1.0, &Vec3::new(v, 0.0, 0.0), &real)).x
        };
        let (dt, mut x, mut v, mut last_out) = (1e-3, 1.0_f64, 0.0_f64, 0.0);
        for i in 1..=20_000 {
            let (k1x, k1v) = (v, acc(x, v));
            let (k2x, k2v) = (
                v + 0.5 * dt * k1v,
                acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v),
            );
            let (k3x, k3v) = (
                v + 0.5 * dt * k2v,
                acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v),
            );
            let (k4x, k4v) = (v + dt * k3v, acc(x + dt * k3x, v + dt * k3v));
            x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if x.abs().max(v.abs() / omega) > 1e-6 {
                last_out = i as f64 * dt;
            }
        }
        last_out
    }

    /// The claim of the module docs on one oscillator (ω = 3 rad/s): the best linear damper
    /// (critical, 2ω) needs ln-many periods; the crossing term with τ = 1 s (ω²τ = 9/s > ω)
    /// and a rate of 50/s (> ω²τ + 1/τ = 10/s) settles in well under half that time.
    #[test]
    fn crossing_term_beats_critical_damping_on_one_oscillator() {
        let omega = 3.0;
        let critical = LoadLaw {
            rate_per_s: 2.0 * omega,
            ..LoadLaw::NONE
        };
        let t_linear = time_to_settle(&critical, omega);
        let crossing = LoadLaw {
            crossing_rate_per_s: 50.0,
            crossing_time_s: 1.0,
            ..LoadLaw::NONE
        };
        let t_crossing = time_to_settle(&crossing, omega);
        println!("to 1e-6: critical {t_linear:.3} s, crossing {t_crossing:.3} s");
        // Critical: (1 + ωt)·e^(−ωt) = 1e-6 at ωt ≈ 16.7, t ≈ 5.6 s.
        assert!((t_linear - 5.6).abs() < 0.2, "{t_linear}");
        assert!(t_crossing < 0.5 * t_linear, "{t_crossing} vs {t_linear}");
    }
}
