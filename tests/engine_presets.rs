//! The artificial loads (docs/model.md §6) only hasten the settle: they vanish at rest, and f_T is
//! lowered to 0 before a state is accepted, so every preset must find the same equilibrium.
//!
//! One command of the paper's example (hoist 8.001 m, drag 4.29768 m), settled cold with the
//! rig's `project` preset (mass-proportional, with the crossing term), the `paper` preset
//! (Table 3: quadratic with bounds) and a preset built here unlike both (3/s linear plus a
//! quadratic term and bounds on every member, other ramps). Tolerances among them: bucket CG and reference point 0.1 mm,
//! every body's attitude angles 0.01°, every segment's largest tension 1e-4 relative. The rest
//! criterion (every residual below 1e-6 of the rig weight, speeds below 1e-4 m/s) settles the
//! pose to ~1e-6 m and the tensions to ~1e-6 relative, so these bounds leave the settle's own
//! scatter far below them and catch any load that survives at rest.
//!
//! The `paper` preset reaches the strict rest too, later (12.0 s simulated): its dry-friction
//! floors (0.168 N on the bucket, 2.2e-3 of the weight) would hold the bucket short of
//! equilibrium at f_T = 1, so its `tracking` release keeps the largest floor under the residual
//! it brakes and lowers f_T with it. (With a plain 0.3 s smooth ramp after the damping phase, as
//! once, the stuck bucket was let go at once, swung with only the ropes' own damping and never
//! reached rest in the rig's 60 s; with a geometric 5 s release it took 24.4 s.) Every pose is
//! also compared with the independent static solution of the same command.

use dragline::model::Pose;
use dragline::rig::{reference_rig, ArtificialPreset, LoadLaw, MemberLoads, RampShape};
use dragline::settle::{find_preset, Command, SettleReport, Simulator};
use dragline::statics::StaticOptions;

/// A preset unlike `project` and `paper`: linear 3/s plus a quadratic term, bounded, on every
/// rope particle and every body's translation and rotation; other ramps, half load while reeling.
/// Its floors (1e-5 N, 1e-6 N·m) sit below half the rest criterion's force residual (1e-6 of
/// the 77 N weight = 7.7e-5 N), so a state stuck on them can still pass the quiet test; a
/// larger floor is the `paper` preset's trouble (module docs).
fn different_preset(ropes: usize, bodies: usize) -> ArtificialPreset {
    let rope = MemberLoads {
        force: LoadLaw {
            rate_per_s: 3.0,
            factor: 2.0,
            min: 1e-5,
            max: 50.0,
            ..LoadLaw::NONE
        },
        moment: LoadLaw::NONE,
    };
    let body = MemberLoads {
        force: LoadLaw {
            rate_per_s: 3.0,
            factor: 1.0,
            min: 1e-5,
            max: 200.0,
            ..LoadLaw::NONE
        },
        moment: LoadLaw {
            rate_per_s: 3.0,
            factor: 0.01,
            min: 1e-6,
            max: 5.0,
            ..LoadLaw::NONE
        },
    };
    ArtificialPreset {
        name: "different".into(),
        ropes: vec![rope; ropes],
        bodies: vec![body; bodies],
        ramp_up_s: 0.1,
        ramp_down_s: 0.2,
        ramp_down_shape: RampShape::Smooth,
        while_moving: 0.5,
    }
}

fn settle_cold(preset: ArtificialPreset) -> (SettleReport, Pose) {
    let rig = reference_rig();
    let mut sim = Simulator::new(rig, preset, &command()).expect("valid command");
    let report = sim.settle();
    (report, sim.pose())
}

/// Largest differences between two poses: bucket CG or reference point (m), any body's
/// attitude angle (rad), any segment's largest tension (relative).
fn differences(a: &Pose, b: &Pose) -> (f64, f64, f64) {
    let dist =
        |x: &[f64; 3], y: &[f64; 3]| (0..3).map(|k| (x[k] - y[k]).powi(2)).sum::<f64>().sqrt();
    let dp = dist(&a.bucket_or_nan().cg_m, &b.bucket_or_nan().cg_m).max(dist(
        &a.bucket_or_nan().reference_point_m,
        &b.bucket_or_nan().reference_point_m,
    ));
    let mut da: f64 = 0.0;
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        da = da
            .max((x.attitude.pitch_rad - y.attitude.pitch_rad).abs())
            .max((x.attitude.roll_rad - y.attitude.roll_rad).abs())
            .max((x.attitude.yaw_rad - y.attitude.yaw_rad).abs());
    }
    let mut dt: f64 = 0.0;
    for (x, y) in a.segments.iter().zip(&b.segments) {
        dt = dt.max((x.tension_max_n - y.tension_max_n).abs() / y.tension_max_n);
    }
    (dp, da, dt)
}

/// The command every preset settles: one of the paper's example.
fn command() -> Command {
    Command {
        hoist_length_m: 8.001,
        drag_length_m: 4.29768,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

/// Settle cold with each preset (side by side, one thread each), solve the same command with
/// the static solver, print the figures, and check the tolerances of the module docs among all
/// of them.
fn presets_agree(names: &[&str]) {
    let rig = reference_rig();
    let presets: Vec<ArtificialPreset> = names
        .iter()
        .map(|&n| match n {
            "different" => different_preset(rig.ropes.len(), rig.bodies.len()),
            _ => find_preset(&rig, Some(n)).expect("preset of the reference rig"),
        })
        .collect();
    let results: Vec<(SettleReport, Pose)> = std::thread::scope(|s| {
        let handles: Vec<_> = presets
            .into_iter()
            .map(|p| s.spawn(move || settle_cold(p)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("settle thread"))
            .collect()
    });
    for (r, p) in &results {
        println!(
            "{}: converged {} ({:?}) in {:.3} s simulated, {} steps; bucket CG {:?}, carry \
             {:.4} deg; report {r:?}",
            r.preset,
            r.converged,
            r.outcome,
            r.simulated_time_s,
            r.steps,
            p.bucket_or_nan().cg_m,
            p.carry_or_nan_deg()
        );
    }
    // The independent static solution of the same command (src/statics, confirmed by the rest
    // check), compared like another preset.
    let mut sim = Simulator::with_preset_name(rig, None, &command()).expect("valid command");
    let r = sim.settle_static(&StaticOptions::default());
    assert!(r.converged, "static solve: {r:?}");
    let mut poses: Vec<(String, Pose)> = results
        .iter()
        .map(|(r, p)| (r.preset.clone(), p.clone()))
        .collect();
    poses.push(("static solve".into(), sim.pose()));
    let (mut d_pos, mut d_att, mut d_t): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for i in 0..poses.len() {
        for j in i + 1..poses.len() {
            let (dp, da, dt) = differences(&poses[i].1, &poses[j].1);
            println!(
                "{} vs {}: bucket {dp:.3e} m, attitudes {:.3e} deg, largest tensions {dt:.3e} rel",
                poses[i].0,
                poses[j].0,
                da.to_degrees()
            );
            d_pos = d_pos.max(dp);
            d_att = d_att.max(da);
            d_t = d_t.max(dt);
        }
    }
    for (r, _) in &results {
        assert!(r.converged, "{} did not settle: {r:?}", r.preset);
    }
    assert!(d_pos < 1e-4, "bucket positions differ by {d_pos} m");
    assert!(d_att.to_degrees() < 0.01, "attitudes differ by {d_att} rad");
    assert!(d_t < 1e-4, "largest tensions differ by {d_t} relative");
}

/// The rig's `project` preset, the paper's Table 3 preset (12.0 s simulated to the strict rest:
/// its friction floors are lowered with the residual they brake) and
/// a different one built here find the same equilibrium, and it is the static solution's.
#[test]
fn every_preset_finds_the_static_equilibrium() {
    presets_agree(&["project", "paper", "different"]);
}
