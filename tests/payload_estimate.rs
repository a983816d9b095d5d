//! The payload estimated from measured rope tensions, by synthetic round trips on the
//! reference rig: settle with a known payload, read the hoist and drag tensions at the rig's
//! measuring points from the real force model (`System::pose`, not the static equations the
//! estimator uses), add Gaussian noise of σ = 0.5 N, and estimate.
//! - Noise-free, with the true CG 2 cm from the rig's, the mass and CG come back to 1e-6 kg and
//!   1e-7 m where the CG is estimated; where the data do not determine the CG (σ above 0.1 of
//!   the bucket's radius), the rig's CG is assumed and biases the mass by under 0.05 kg.
//! - Noisy estimates recover the true mass within 3σ (their own stated σ) beyond that bias: at
//!   most 2 of 36 outside (0.1 expected; 3 or more have probability 1.5e-4), none beyond 4σ;
//!   and the CG within 3σ when they estimate it.
//! - The stated σ is honest: over 36 noisy trials the RMS of (estimate − truth)/σ lies in
//!   [0.5, 1.6] (its 99 % range for 36 draws of a unit normal is about [0.7, 1.3]).
//! - Without noise, and the payload at the rig's CG, the mass comes back to 1e-6 kg.
//! - A rig with no measuring points, or data that cannot tell an empty bucket from a full one,
//!   is refused with a message that says so.

use dragline::model::System;
use dragline::payload::{estimate, EstimateError, Measured};
use dragline::rig::{reference_rig, Payload};
use dragline::settle::Command;
use dragline::statics::{solve_cold, StaticOptions};
use nalgebra::Vector3;

mod common;
use common::paper::ft;
use common::tensions::measured_tensions;

const SIGMA_N: f64 = 0.5;

/// A seeded standard normal generator (xorshift64* and Box–Muller).
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// A command's lengths and azimuth, as `measured_tensions` takes them.
fn at(cmd: &Command) -> (f64, f64, f64) {
    (cmd.hoist_length_m, cmd.drag_length_m, cmd.boom_azimuth_rad)
}

fn command(hoist_ft: f64, drag_ft: f64) -> Command {
    Command {
        hoist_length_m: ft(hoist_ft),
        drag_length_m: ft(drag_ft),
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

#[test]
fn noisy_round_trips_recover_the_payload_within_three_sigma() {
    let rig = reference_rig();
    let mut noise = Normal(0x9E37_79B9_7F4A_7C15);
    let mut z2 = Vec::new();
    let mut beyond_3_sigma = 0;
    for (hoist, drag) in [(26.25, 14.6), (31.0, 13.0), (28.8, 12.5)] {
        for mass in [2.0, 6.0, 15.0] {
            let cmd = command(hoist, drag);
            let truth = Payload {
                mass_kg: mass,
                cg_m: rig.payload.cg_m + Vector3::new(0.02, 0.0, 0.0),
            };
            let t = measured_tensions(&rig, at(&cmd), &truth);
            let exact = Measured {
                hoist_tension_n: t[0],
                drag_tension_n: t[1],
                sigma_n: Some(SIGMA_N),
            };
            // The exact tensions of a payload at the rig's own CG give the mass back exactly.
            let at_cg = Payload {
                mass_kg: mass,
                cg_m: rig.payload.cg_m,
            };
            let te = measured_tensions(&rig, at(&cmd), &at_cg);
            let e = estimate(
                &rig,
                &cmd,
                &Measured {
                    hoist_tension_n: te[0],
                    drag_tension_n: te[1],
                    ..exact
                },
                None,
            )
            .expect("estimate");
            assert!(
                (e.mass_kg - mass).abs() < 1e-6,
                "exact tensions: {} kg for {mass} kg ({e:?})",
                e.mass_kg
            );
            // Noise-free, the true CG 2 cm from the rig's: exact where the CG is estimated;
            // where it is not, the assumed CG biases the mass by a few hundredths of a kg.
            let e0 = estimate(&rig, &cmd, &exact, None).expect("estimate");
            let bias = e0.mass_kg - mass;
            match e0.cg_x_m {
                Some(x) => assert!(
                    bias.abs() < 1e-6 && (x - truth.cg_m.x).abs() < 1e-7,
                    "noise-free: {e0:?}"
                ),
                None => assert!(bias.abs() < 0.05, "noise-free, CG assumed: {e0:?}"),
            }
            for _ in 0..4 {
                let m = Measured {
                    hoist_tension_n: t[0] + SIGMA_N * noise.sample(),
                    drag_tension_n: t[1] + SIGMA_N * noise.sample(),
                    sigma_n: Some(SIGMA_N),
                };
                let e = estimate(&rig, &cmd, &m, None).expect("estimate");
                // The noise's share of the error, against the stated σ.
                let z = (e.mass_kg - e0.mass_kg) / e.mass_sigma_kg;
                println!(
                    "hoist {hoist} ft drag {drag} ft, {mass} kg: {:.4} ± {:.4} kg (z {z:+.2}), \
                     CG x {:?} ± {:?} (true {:.3} m), residual {:.3} N, {} iterations",
                    e.mass_kg,
                    e.mass_sigma_kg,
                    e.cg_x_m,
                    e.cg_x_sigma_m,
                    truth.cg_m.x,
                    e.residual_n,
                    e.iterations
                );
                assert!(e.converged, "{e:?}");
                let off = ((e.mass_kg - mass).abs() - bias.abs()) / e.mass_sigma_kg;
                assert!(
                    off <= 4.0,
                    "mass off by {off:.2}σ beyond the CG's bias: {e:?}"
                );
                beyond_3_sigma += usize::from(off > 3.0);
                if let (Some(x), Some(sx)) = (e.cg_x_m, e.cg_x_sigma_m) {
                    assert!(
                        (x - truth.cg_m.x).abs() <= 3.0 * sx,
                        "CG off by > 3σ: {e:?}"
                    );
                }
                z2.push(z * z);
            }
        }
    }
    let rms = (z2.iter().sum::<f64>() / z2.len() as f64).sqrt();
    println!(
        "RMS of the normalised mass errors over {} trials: {rms:.3}",
        z2.len()
    );
    assert!((0.5..=1.6).contains(&rms), "σ is not honest: RMS z {rms}");
    // A unit normal passes 3σ in 0.27 % of draws: 0.1 of 36 expected; 3 or more happen with
    // probability 1.5e-4.
    println!("{beyond_3_sigma} of {} beyond 3σ", z2.len());
    assert!(
        beyond_3_sigma <= 2,
        "{beyond_3_sigma} of {} estimates beyond 3σ",
        z2.len()
    );
}

#[test]
fn a_rig_without_measuring_points_is_refused() {
    let mut rig = reference_rig();
    rig.measurements.hoist_tension = None;
    let m = Measured {
        hoist_tension_n: 100.0,
        drag_tension_n: 30.0,
        sigma_n: Some(SIGMA_N),
    };
    let e = estimate(&rig, &command(26.25, 14.6), &m, None).expect_err("refused");
    assert_eq!(e, EstimateError::NoMeasuringPoint("hoist"));
    let text = e.to_string();
    assert!(
        text.contains("no measuring point for the hoist tension") && text.contains("measurements:"),
        "{text}"
    );
}

#[test]
fn data_that_cannot_tell_the_payload_are_refused() {
    let rig = reference_rig();
    let cmd = command(26.25, 14.6);
    let t = measured_tensions(&rig, at(&cmd), &rig.payload);
    let m = Measured {
        hoist_tension_n: t[0],
        drag_tension_n: t[1],
        sigma_n: Some(1e4),
    };
    let e = estimate(&rig, &cmd, &m, None).expect_err("refused");
    let text = e.to_string();
    assert!(
        matches!(e, EstimateError::NotDetermined(_)) && text.contains("largest payload"),
        "{text}"
    );
    for bad in [f64::NAN, -1.0, f64::INFINITY] {
        let m = Measured {
            hoist_tension_n: bad,
            ..m
        };
        let e = estimate(&rig, &cmd, &m, None).expect_err("refused");
        assert!(e.to_string().contains("measured hoist tension"), "{e}");
    }
}

/// The payload rates the estimator's Gauss–Newton and σ rest on, against differences of two
/// solves (1 g and 0.1 mm either side): relative 1e-3, or 1e-3 N per unit.
#[test]
fn payload_rates_agree_with_differences_of_two_solves() {
    use dragline::statics::{
        element_tensions, segment_tensions, sensitivities, solve, Equations, Parameter,
    };
    let rig = reference_rig();
    let cmd = command(26.25, 14.6);
    let payload = Payload {
        mass_kg: 6.0,
        cg_m: rig.payload.cg_m,
    };
    let at = |p: &Payload, guess: Option<&[f64]>| {
        let mut sys = System::new(&rig, None);
        sys.set_payload(p, &rig);
        let d = sys.held(cmd.hoist_length_m, cmd.drag_length_m, 0.0);
        let o = StaticOptions::default();
        let y = match guess {
            Some(g) => solve(&sys, &d, g, &o),
            None => solve_cold(&sys, &d, &o),
        }
        .expect("solve")
        .state;
        let eq = Equations::new(&sys, &d);
        let t = segment_tensions(&element_tensions(&eq, &eq.read(&y)));
        (sys, y, t)
    };
    let (sys, y, _) = at(&payload, None);
    let d = sys.held(cmd.hoist_length_m, cmd.drag_length_m, 0.0);
    let rates = sensitivities(
        &sys,
        &rig,
        &d,
        &y,
        &[Parameter::PayloadMass, Parameter::PayloadCgX],
    )
    .expect("rates");
    for (k, (dm, dx)) in [(1e-3, 0.0), (0.0, 1e-5)].into_iter().enumerate() {
        let shift = |s: f64| Payload {
            mass_kg: payload.mass_kg + s * dm,
            cg_m: payload.cg_m + Vector3::new(s * dx, 0.0, 0.0),
        };
        let (_, _, tp) = at(&shift(1.0), Some(&y));
        let (_, _, tm) = at(&shift(-1.0), Some(&y));
        let h = dm + dx;
        for (i, seg) in sys.segments.iter().enumerate() {
            for (what, got, want) in [
                (
                    "start",
                    rates[k].tension_rate[i].start_n,
                    (tp[i].start_n - tm[i].start_n) / (2.0 * h),
                ),
                (
                    "end",
                    rates[k].tension_rate[i].end_n,
                    (tp[i].end_n - tm[i].end_n) / (2.0 * h),
                ),
            ] {
                assert!(
                    (got - want).abs() <= 1e-3 * want.abs() + 1e-3,
                    "{} {what}, {:?}: {got} by the tangent, {want} by two solves",
                    seg.name,
                    rates[k].parameter
                );
            }
        }
    }
}
