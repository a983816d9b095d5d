//! Global and local balance at equilibria of the reference rig found by the dynamic engine
//! (docs/model.md §7), and the invariance of an equilibrium under the boom's azimuth.
//!
//! What is exact and what is not, at an equilibrium of the bead model (up to the settle's
//! residual, every net real force below 1e-6 of the rig weight W by the reference rig's rest
//! criterion):
//! * exact: the ropes pull the boom point and the fairlead down by W together, and their
//!   horizontal pulls cancel; W is the weight of the bodies, the beads and the body-end half
//!   elements, i.e. the rig's whole mass less the half elements at the two machine points
//!   (recomputed here from the rig spec, not taken from the engine);
//! * exact: the hoist rope's top element is what pulls the boom point, so its tension is the
//!   boom point's force, |F_boom|² = (W − fairlead's downward pull)² + (fairlead's horizontal
//!   pull)²; and its largest tension is that top element's (each bead below adds weight);
//! * exact: the bucket is a free body: the end elements of the ropes that hold it (lower hoist
//!   chains, drag chains, dump rope), rebuilt from the reported end tensions and polylines, carry
//!   its weight (body, payload, half elements at its points) and balance its moment;
//! * approximate only: the hoist rope's tension against W − fairlead's downward pull; they differ
//!   by the rope's inclination at the boom point (a cosine): 1 % to 13 % over the paper's
//!   example, 27 % where the rig tight-lines. Also only approximate: how the bucket's weight is
//!   shared (lower hoist chains 40-46 % each, dump rope 13-62 %, drag chains pulling it down by
//!   2-24 % each), printed for the log.
//!
//! The global balance is checked to 1e-6 of W. Note that the per-mass rest criterion
//! does not imply it: the balance errors are exactly the sum of the residuals of all ~45 masses,
//! each below 1e-6 of W (a cold start at hoist 9.4488 m, drag 3.6576 m once gave a horizontal
//! error of 1.24e-6); along these warm-started sweeps the largest is 9.3e-7.

use dragline::model::{Pose, SegmentLoads, Vec3};
use dragline::rig::{reference_rig, Anchor, Reel, RigSpec, RopeLength};
use dragline::settle::{find_preset, Command, Equilibrium, Simulator};
use std::sync::OnceLock;

const PAPER_HOIST_M: f64 = 8.001;
const PAPER_DRAGS_M: [f64; 5] = [4.60248, 4.45008, 4.29768, 4.14528, 3.99288];

fn cmd(hoist_m: f64, drag_m: f64, azimuth_rad: f64) -> Command {
    Command {
        hoist_length_m: hoist_m,
        drag_length_m: drag_m,
        boom_azimuth_rad: azimuth_rad,
        payload: None,
    }
}

/// One settled point of a sweep: the answer, the state and the simulator as they were.
struct Point {
    eq: Equilibrium,
    y: Vec<f64>,
    sim: Simulator,
}

/// Settle along a sweep of drag lengths at one hoist length: one simulator, cold at the first
/// point, warm-started (`command` then `settle`) from each equilibrium to the next.
fn sweep(hoist_m: f64, drags_m: &[f64]) -> Vec<Point> {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("default preset");
    let mut sim = Simulator::new(rig, preset, &cmd(hoist_m, drags_m[0], 0.0)).expect("valid");
    let mut out = Vec::new();
    for (k, &d) in drags_m.iter().enumerate() {
        if k > 0 {
            sim.command(&cmd(hoist_m, d, 0.0)).expect("valid command");
        }
        sim.settle();
        out.push(Point {
            eq: sim.equilibrium(),
            y: sim.state().to_vec(),
            sim: sim.clone(),
        });
    }
    out
}

/// The paper's example sweep, settled once for the tests that need it.
fn paper_sweep() -> &'static [Point] {
    static SWEEP: OnceLock<Vec<Point>> = OnceLock::new();
    SWEEP.get_or_init(|| sweep(PAPER_HOIST_M, &PAPER_DRAGS_M))
}

/// Index of the machine point a rope is anchored at, by its reel.
fn machine_point_of(rig: &RigSpec, reel: Reel) -> usize {
    let r = rig
        .ropes
        .iter()
        .find(|r| r.length == RopeLength::Reeled { reel })
        .expect("reeled rope");
    match (&r.from, &r.to) {
        (Anchor::Machine { point }, _) | (_, Anchor::Machine { point }) => *point,
        _ => panic!("reeled rope without a machine end"),
    }
}

fn v3(a: &[f64; 3]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// Weight the model carries (N), from the rig spec alone: every mass less the half elements at
/// the machine points (docs/model.md §3), which the machine holds directly.
fn model_weight_n(rig: &RigSpec, eq: &Equilibrium) -> f64 {
    let hoist_free = eq.command.hoist_length_m - rig.machine.hoist_reel_offset_m;
    let drag_free = eq.command.drag_length_m - rig.machine.drag_reel_offset_m;
    let mut mass = rig.total_mass_kg(hoist_free, drag_free, &eq.payload);
    for r in &rig.ropes {
        let l0 = match r.length {
            RopeLength::Fixed { length_m } => length_m,
            RopeLength::Reeled { reel: Reel::Hoist } => hoist_free,
            RopeLength::Reeled { reel: Reel::Drag } => drag_free,
        };
        for end in [&r.from, &r.to] {
            if matches!(end, Anchor::Machine { .. }) {
                assert!(r.via.is_none(), "a rope over a sheave ends on bodies");
                mass -= 0.5 * r.mass_per_length_kg_m * l0 / (r.particles + 1) as f64;
            }
        }
    }
    mass * rig.gravity_m_s2
}

/// The force (N) the end element of `seg` exerts on the body at its `from` (start) or `to` end,
/// rebuilt from the reported end tension and the polyline: along the element, toward the rope.
fn end_force(seg: &SegmentLoads, at_start: bool) -> (Vec3, Vec3) {
    let p = &seg.polyline_m;
    let (end, next, t) = if at_start {
        (v3(&p[0]), v3(&p[1]), seg.tension_start_n)
    } else {
        (v3(&p[p.len() - 1]), v3(&p[p.len() - 2]), seg.tension_end_n)
    };
    (end, (next - end).normalize() * t)
}

/// Every check of the module docs on one equilibrium; returns the figures for the log.
fn check_balance(label: &str, sim: &Simulator, y: &[f64], eq: &Equilibrium) {
    let rig = sim.rig();
    let pose: &Pose = &eq.pose;
    assert!(eq.report.converged, "{label}: not at rest: {:?}", eq.report);
    let w = model_weight_n(rig, eq);
    let bal = pose.balance;
    // The engine's weight is the same sum (round-off only).
    assert!(
        ((bal.total_weight_n - w) / w).abs() < 1e-12,
        "{label}: model weight {} vs {w}",
        bal.total_weight_n
    );
    // The balance errors are exactly the net real force on all masses together (the element
    // forces between masses cancel in pairs): recomputed from the state, to round-off.
    let mut sc = sim.sys.scratch();
    sim.sys.real_loads(&sim.current_drive(), y, &mut sc, None);
    let net: Vec3 = sc.bead_force.iter().chain(&sc.body_force).sum::<Vec3>() / w;
    assert!(
        (net.z - bal.vertical_error).abs() < 1e-12
            && (net.xy().norm() - bal.horizontal_error).abs() < 1e-12,
        "{label}: balance {bal:?} against the net force {net:?}"
    );
    assert!(
        bal.vertical_error.abs() < 1e-6 && bal.horizontal_error < 1e-6,
        "{label}: balance {bal:?}"
    );
    // Same balance, against the independent weight.
    let boom = machine_point_of(rig, Reel::Hoist);
    let fair = machine_point_of(rig, Reel::Drag);
    let f_boom = v3(&pose.machine[boom].force_n);
    let f_fair = v3(&pose.machine[fair].force_n);
    let vertical = (-(f_boom.z + f_fair.z) - w) / w;
    let horizontal = (f_boom + f_fair).xy().norm() / w;
    assert!(
        vertical.abs() < 1e-6 && horizontal < 1e-6,
        "{label}: {vertical} {horizontal}"
    );

    // Every element pulls; taut-ness is checked by the callers where it is expected.
    for s in &pose.segments {
        assert!(
            s.tension_min_n > 0.0,
            "{label}: {} has a zero tension",
            s.name
        );
    }
    // The hoist rope: its top element pulls the boom point, and carries the most.
    let hi = rig
        .ropes
        .iter()
        .position(|r| r.length == RopeLength::Reeled { reel: Reel::Hoist })
        .expect("hoist rope");
    let hoist = &pose.segments[hi];
    assert!(matches!(rig.ropes[hi].from, Anchor::Machine { .. }));
    assert!(((f_boom.norm() - hoist.tension_start_n) / hoist.tension_start_n).abs() < 1e-12);
    assert_eq!(hoist.tension_max_n, hoist.tension_start_n, "{label}");
    let held_by_boom = w + f_fair.z; // W − the fairlead's downward pull
    let t_pred = held_by_boom.hypot(f_fair.xy().norm());
    let e_top = (hoist.tension_max_n - t_pred) / t_pred;
    assert!(e_top.abs() < 1e-5, "{label}: hoist top tension {e_top}");
    // The same from the geometry: the top element's inclination from the polyline.
    let top = (v3(&hoist.polyline_m[1]) - v3(&hoist.polyline_m[0])).normalize();
    let e_cos = (hoist.tension_max_n * -top.z - held_by_boom) / held_by_boom;
    assert!(e_cos.abs() < 1e-5, "{label}: hoist top inclination {e_cos}");
    // Approximate only: 1/cos of that inclination, 8° to 27° from the vertical over the paper's
    // example, 7° to 38° at the chart points (38°: tight-lined, hoist 8.19912 m, drag 3.6576 m).
    let ratio = hoist.tension_max_n / held_by_boom;
    assert!(
        (1.0..1.3).contains(&ratio),
        "{label}: hoist/(W − fairlead) = {ratio}"
    );

    // The bucket as a free body.
    let b = rig.bucket.expect("the reference rig has a bucket");
    let bucket = &pose.bodies[b];
    let cg = v3(&bucket.cg_m);
    let g = Vec3::new(0.0, 0.0, -rig.gravity_m_s2);
    let drive = sim.current_drive();
    let mut force = (rig.bodies[b].mass_kg + eq.payload.mass_kg) * g;
    assert_eq!(
        eq.payload.mass_kg, 0.0,
        "the reference rig's bucket is empty"
    );
    let mut moment = Vec3::zeros();
    let mut shares: Vec<(String, f64)> = Vec::new();
    for (si, r) in rig.ropes.iter().enumerate() {
        for (anchor, at_start) in [(&r.from, true), (&r.to, false)] {
            if !matches!(anchor, Anchor::Body { body, .. } if *body == b) {
                continue;
            }
            let seg = &pose.segments[si];
            let (p, f) = end_force(seg, at_start);
            // The half element at this end: its strand's element length (a dump rope's side
            // over the sheave slides, so read it from the state).
            let strand = sim.sys.segments[si].strands[if at_start {
                0
            } else {
                sim.sys.segments[si].strands.len() - 1
            }];
            let st = &sim.sys.strands[strand];
            let le = sim.sys.strand_length(st, &drive, y).0 / st.elements() as f64;
            let half = 0.5 * r.mass_per_length_kg_m * le * g;
            force += f + half;
            moment += (p - cg).cross(&(f + half));
            shares.push((seg.name.clone(), f.z));
        }
    }
    let bucket_w: f64 = shares.iter().map(|s| s.1).sum();
    let shares: Vec<String> = shares
        .iter()
        .map(|(n, fz)| format!("{n} {:.3}", fz / bucket_w))
        .collect();
    let radius = rig.bodies[b]
        .points
        .iter()
        .map(|p| (p.position_m - rig.bodies[b].cg_m).norm())
        .fold(0.01, f64::max);
    let e_force = force.norm() / w;
    let e_moment = moment.norm() / (w * radius);
    assert!(e_force < 2e-6, "{label}: bucket net force {force:?}");
    assert!(e_moment < 2e-6, "{label}: bucket net moment {moment:?}");
    println!(
        "{label}: carry {:+.2} deg; W {w:.6} N; balance vertical {:+.2e}, horizontal {:.2e}; \
         hoist top {:.4} N vs predicted {e_top:+.2e}, /(W − fairlead) {ratio:.5}; bucket \
         ({bucket_w:.3} N) net force {e_force:.2e} W, moment {e_moment:.2e} W·r; min tension \
         {:.4} N ({}); {} s simulated; bucket weight shares {shares:?}",
        pose.carry_or_nan_deg(),
        bal.vertical_error,
        bal.horizontal_error,
        hoist.tension_max_n,
        pose.segments
            .iter()
            .map(|s| s.tension_min_n)
            .fold(f64::INFINITY, f64::min),
        pose.segments
            .iter()
            .min_by(|a, b| a.tension_min_n.total_cmp(&b.tension_min_n))
            .map(|s| s.name.as_str())
            .unwrap_or(""),
        eq.report.simulated_time_s
    );
}

/// The paper's example (hoist 8.001 m, drag 4.60248 … 3.99288 m), warm-started along the sweep:
/// every balance of the module docs, and every segment taut (no element unstretched).
#[test]
fn paper_example_balances() {
    for p in paper_sweep() {
        let label = format!(
            "hoist {} drag {}",
            PAPER_HOIST_M, p.eq.command.drag_length_m
        );
        check_balance(&label, &p.sim, &p.y, &p.eq);
        for s in &p.eq.pose.segments {
            assert!(!s.slack, "{label}: {} is slack", s.name);
        }
    }
}

/// Pose-chart points of cycles I and III (hoist 9.4488 and 8.19912 m), drag shortened from
/// 4.2672 to 3.6576 m as the paper sweeps: every balance of the module docs, reachable, taut.
/// (Cold-started at hoist 8.19912 m, drag 3.6576 m, the engine diverges: see the ignored test
/// at the end.)
#[test]
fn pose_chart_points_balance() {
    for hoist in [9.4488, 8.19912] {
        for p in sweep(hoist, &[4.2672, 3.6576]) {
            let label = format!("hoist {hoist} drag {}", p.eq.command.drag_length_m);
            check_balance(&label, &p.sim, &p.y, &p.eq);
            assert!(
                p.eq.unreachable.is_none(),
                "{label}: {:?}",
                p.eq.unreachable
            );
            // Taut here too (observed; the paper's sweeps only promise it for the example).
            for s in &p.eq.pose.segments {
                assert!(!s.slack, "{label}: {} is slack", s.name);
            }
        }
    }
}

/// Settled at boom azimuth 0.5 rad, the equilibrium is the azimuth-0 one turned about world z:
/// bucket CG and reference point to 1e-6 relative, carry angle and the attitude angles (which
/// are relative to the facing frame) to 1e-5 rad, every tension to 1e-6 relative, and the
/// machine loads turned (1e-6 relative). Both settles start cold at the same command (the paper
/// sweep's first point), the one start being the other turned.
#[test]
fn azimuth_turns_the_equilibrium() {
    let a = 0.5;
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("default preset");
    let mut sim =
        Simulator::new(rig, preset, &cmd(PAPER_HOIST_M, PAPER_DRAGS_M[0], a)).expect("valid");
    sim.settle();
    let e1 = sim.equilibrium();
    let e0 = &paper_sweep()[0].eq;
    assert!(
        e0.report.converged && e1.report.converged,
        "{:?}",
        e1.report
    );
    let rz = dragline::model::system::rot_z(a);
    let rel = |x: Vec3, y: Vec3| (x - y).norm() / y.norm();
    let (p0, p1) = (&e0.pose, &e1.pose);
    let e_cg = rel(
        v3(&p1.bucket_or_nan().cg_m),
        rz * v3(&p0.bucket_or_nan().cg_m),
    );
    let e_ref = rel(
        v3(&p1.bucket_or_nan().reference_point_m),
        rz * v3(&p0.bucket_or_nan().reference_point_m),
    );
    let e_carry = (p1.carry_or_nan_rad() - p0.carry_or_nan_rad()).abs();
    let mut e_att: f64 = 0.0;
    let mut e_bodies: f64 = 0.0;
    for (b0, b1) in p0.bodies.iter().zip(&p1.bodies) {
        e_att = e_att
            .max((b1.attitude.pitch_rad - b0.attitude.pitch_rad).abs())
            .max((b1.attitude.roll_rad - b0.attitude.roll_rad).abs())
            .max((b1.attitude.yaw_rad - b0.attitude.yaw_rad).abs());
        e_bodies = e_bodies.max(rel(v3(&b1.cg_m), rz * v3(&b0.cg_m)));
    }
    let mut e_t: f64 = 0.0;
    for (s0, s1) in p0.segments.iter().zip(&p1.segments) {
        for (t0, t1) in [
            (s0.tension_start_n, s1.tension_start_n),
            (s0.tension_end_n, s1.tension_end_n),
            (s0.tension_max_n, s1.tension_max_n),
            (s0.tension_min_n, s1.tension_min_n),
        ] {
            e_t = e_t.max(((t1 - t0) / t0).abs());
        }
    }
    let mut e_m: f64 = 0.0;
    for (m0, m1) in p0.machine.iter().zip(&p1.machine) {
        e_m = e_m.max(rel(v3(&m1.force_n), rz * v3(&m0.force_n)));
    }
    println!(
        "azimuth {a}: bucket CG {e_cg:.2e} rel, reference {e_ref:.2e} rel, every body CG \
         {e_bodies:.2e} rel, carry {e_carry:.2e} rad, attitudes {e_att:.2e} rad, tensions \
         {e_t:.2e} rel, machine loads {e_m:.2e} rel; {} and {} s simulated",
        e0.report.simulated_time_s, e1.report.simulated_time_s
    );
    assert!(e_cg < 1e-6 && e_ref < 1e-6 && e_bodies < 1e-6, "positions");
    assert!(e_carry < 1e-5 && e_att < 1e-5, "angles");
    assert!(e_t < 1e-6, "tensions");
    assert!(e_m < 1e-6, "machine loads");
}

/// Regression test of a fixed engine defect: cold-started at the tight-lined chart point
/// (hoist 8.19912 m, drag 3.6576 m) the settle diverged within 0.02 s simulated. (Fixed: the
/// cold start now pays the reeled ropes out until it is slack and reels in; the sheave split has
/// stops; the step shrinks if the split slides to a stiffer side.) What happened: The cold-start
/// state (`model::initial::slack_state`) is not slack there (hoist rope 3.0 kN, drag rope
/// 4.4 kN, drag chains 2.4 and 4.1 kN, against an equilibrium of 152 N, 104 N and 31 N), the
/// violent transient slides the dump rope over its sheave at ~27 m/s, and the split `u`, which
/// nothing bounds to (0, L), runs past the end of the rope (side 1 length → 0 → negative), where
/// the fixed RK4 step no longer resolves it. The warm-started sweep of `pose_chart_points_balance`
/// reaches the same point without trouble.
#[test]
fn cold_start_at_the_tight_line_point_settles() {
    let rig = reference_rig();
    let preset = find_preset(&rig, None).expect("default preset");
    let mut sim = Simulator::new(rig, preset, &cmd(8.19912, 3.6576, 0.0)).expect("valid");
    let report = sim.settle();
    assert!(report.converged, "{report:?}");
}
