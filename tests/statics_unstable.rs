//! An equilibrium that is not stable, against the rest certificate (`statics::certify`,
//! docs/model.md §11) and the settle loop's real-mass rest hold (§7).
//!
//! The rig: a 1 kg bar hung level by two parallel 1 m ropes from machine points 0.2 m apart
//! (named, as a dragline rig's must be, `bucket`, `boom_point` and `fairlead`: the ropes are its
//! two reels), its CG 5 cm off the line through its two hooks. Hung with the CG below that line
//! it is a pendulum (stable); with the CG above it, the bar balanced upside down on its hooks is
//! still an equilibrium, by symmetry exact, but its pitch stiffness is −m·g·d = −0.49 N·m/rad,
//! and it topples.
//!
//! - Newton from the bar level with its ropes taut finds both. The certificate accepts the
//!   hanging bar, with the pendulum's ω² near g/L, and refuses the balanced one (its reduced
//!   stiffness has a negative eigenvalue, so Cholesky fails). From slack the solver's energy
//!   minimisation goes straight to the hanging bar.
//! - The static settle (`Simulator::settle_static`, the default of every command) started next to
//!   the balanced bar does not answer with it: Newton finds it, the certificate refuses it, and
//!   the dynamic settle that carries on topples the bar and hangs it.
//! - The rig's 0.1 s real-mass hold cannot see the balanced bar fall: that mode grows as e^{ωt}
//!   with ω ≈ 10 1/s, about threefold within the hold, and its velocities stay far below the
//!   rest tolerances. So when the hold completes, the settle loop asks the certificate; refused,
//!   it nudges every body and settles on. The settle loop's rest check therefore refuses the bar
//!   tipped by 1e-6 rad, and the paper's dynamic settle started exactly balanced (where it used to
//!   end at rest) topples it and hangs it.

use dragline::model::{System, Vec3};
use dragline::rig::{parse_rig, RigSpec};
use dragline::settle::{find_preset, Command, Method, Simulator};
use dragline::statics::{certify, solve, solve_cold, Equations, StaticOptions};
use nalgebra::UnitQuaternion;

/// The bar's CG offset from the line through its hooks (m): positive is above.
const CG_OFFSET_M: f64 = 0.05;

/// Each rope's length (m).
const ROPE_M: f64 = 1.0;

/// The rest tolerance of the rig below (of its weight).
const REST: f64 = 1e-6;

fn bar_rig(cg_z_m: f64) -> RigSpec {
    let text = format!(
        r#"schema: dragline-rig/1
name: a bar on two ropes, CG {cg_z_m} m from its hooks
units: {{length: m, mass: kg, time: s, force: N, angle: rad}}
gravity: 9.80665
limits:
  hoist_length: [0.5, 1.5]
  drag_length: [0.5, 1.5]
  boom_azimuth: [-3.14159265, 3.14159265]
  ground_z: 0.0
  min_hoist_tension_fraction: 0.01
  max_payload: 1.0
payload: {{mass: 0.0, cg: [0.0, 0.0, 0.0]}}
machine:
  boom_point: [0.0, 0.1, 2.0]
  fairlead: [0.0, -0.1, 2.0]
  hoist_reel_offset: 0.0
  drag_reel_offset: 0.0
bodies:
  bucket:
    mass: 1.0
    cg: [0.0, 0.0, {cg_z_m}]
    inertia: [0.002, 0.002, 0.002]
    points:
      hook_left: [0.0, 0.1, 0.0]
      hook_right: [0.0, -0.1, 0.0]
ropes:
  left:
    from: machine.boom_point
    to: bucket.hook_left
    particles: 4
    mass_per_length: 0.0675
    length: {{reeled: hoist}}
    ea_static: 89000.0
    ea_dynamic_arm: 89000.0
    relaxation_time: 0.01
  right:
    from: machine.fairlead
    to: bucket.hook_right
    particles: 4
    mass_per_length: 0.0675
    length: {{reeled: drag}}
    ea_static: 89000.0
    ea_dynamic_arm: 89000.0
    relaxation_time: 0.01
settle:
  rest_speed: 1.0e-4
  rest_angular_rate: 1.0e-3
  rest_force_residual: {REST}
  rest_hold: 0.1
  max_time: 60.0
  time_step_safety: 0.8
default_artificial_loads: linear
artificial_loads_linear:
  default: {{damping_rate: 9.0, angular_damping_rate: 9.0}}
  bucket: {{damping_rate: 4.0, angular_damping_rate: 9.0}}
  time_factor: {{ramp_up: 0.05, ramp_down: 0.05, while_moving: 1.0}}
"#
    );
    parse_rig(&text).expect("the bar rig parses")
}

/// Both ropes 1 m long (a dragline rig reels two ropes; these reels have no offset).
fn command() -> Command {
    Command {
        hoist_length_m: ROPE_M,
        drag_length_m: ROPE_M,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

/// The static solution by Newton from the hanging bar's equilibrium with the bar's CG moved to
/// `rig`'s (the hooks where they hang, the bar level), and its certificate. (From slack, the
/// solver's energy minimisation finds the hanging bar instead.)
fn solved(rig: &RigSpec) -> (Vec<f64>, dragline::statics::Certificate) {
    let sys = System::new(rig, None);
    let drive = sys.held(ROPE_M, ROPE_M, 0.0);
    let sol = solve(&sys, &drive, &level_start(rig), &StaticOptions::default())
        .expect("a static solution");
    let cert = certify(&sys, &drive, &sol.state, REST).expect("a certificate");
    assert!(
        cert.residual <= REST,
        "balanced: residual {:.2e} of the weight",
        cert.residual
    );
    (sol.state, cert)
}

/// The hanging bar's equilibrium (solved from slack), its CG moved to `rig`'s: ropes taut,
/// hooks in place, the bar level.
fn level_start(rig: &RigSpec) -> Vec<f64> {
    let hanging = bar_rig(-CG_OFFSET_M);
    let hs = System::new(&hanging, None);
    let hd = hs.held(ROPE_M, ROPE_M, 0.0);
    let sol = solve_cold(&hs, &hd, &StaticOptions::default()).expect("the hanging bar solves");
    let mut cfg = Equations::new(&hs, &hd).read(&sol.state);
    cfg.body_cg_m[0].z += cg_offset(rig) + CG_OFFSET_M;
    let sys = System::new(rig, None);
    Equations::new(&sys, &sys.held(ROPE_M, ROPE_M, 0.0)).state(&cfg)
}

/// The bar's CG height above its hooks' midpoint (m) in state `y`.
fn cg_above_hooks(rig: &RigSpec, y: &[f64]) -> f64 {
    let sys = System::new(rig, None);
    let eq = Equations::new(&sys, &sys.held(ROPE_M, ROPE_M, 0.0));
    let cfg = eq.read(y);
    let down = cfg.world_from_body[0] * Vec3::new(0.0, 0.0, cg_offset(rig));
    down.z
}

fn cg_offset(rig: &RigSpec) -> f64 {
    rig.bodies[0].cg_m.z
}

/// State `y` with the bar turned by `angle_rad` about the line through its hooks (y).
fn tip(rig: &RigSpec, y: &[f64], angle_rad: f64) -> Vec<f64> {
    let sys = System::new(rig, None);
    let eq = Equations::new(&sys, &sys.held(ROPE_M, ROPE_M, 0.0));
    let mut cfg = eq.read(y);
    let offset = Vec3::new(0.0, 0.0, cg_offset(rig));
    let hooks = cfg.body_cg_m[0] - cfg.world_from_body[0] * offset;
    let turn = UnitQuaternion::from_scaled_axis(Vec3::new(0.0, angle_rad, 0.0));
    cfg.body_cg_m[0] = hooks + turn * (cfg.body_cg_m[0] - hooks);
    cfg.world_from_body[0] = turn * cfg.world_from_body[0];
    eq.state(&cfg)
}

/// A simulator at state `y`, at rest there, with the rig's hold of `hold_s`.
fn held_for(rig: &RigSpec, y: &[f64], hold_s: f64) -> bool {
    let mut rig = rig.clone();
    rig.settle.rest_hold_s = hold_s;
    let preset = find_preset(&rig, None).expect("the rig's preset");
    let mut sim = Simulator::new(rig, preset, &command()).expect("simulator");
    sim.set_state(y);
    sim.hold_rest()
}

#[test]
fn the_certificate_accepts_the_hanging_bar() {
    let rig = bar_rig(-CG_OFFSET_M);
    let (y, cert) = solved(&rig);
    assert!(
        cg_above_hooks(&rig, &y) < -0.99 * CG_OFFSET_M,
        "hangs below"
    );
    assert!(cert.at_rest(), "{cert:?}");
    let omega2 = cert.smallest_eigenvalue_s2.expect("an eigenvalue");
    // The slowest mode is the bar's swing on 1 m ropes: ω² about g/L = 9.8 1/s².
    println!("hanging bar: smallest omega^2 {omega2:.3} 1/s^2");
    assert!(omega2 > 0.5 * 9.80665 && omega2 < 1.5 * 9.80665, "{omega2}");
    assert!(held_for(&rig, &y, 0.1), "the hold accepts it too");
}

#[test]
fn the_certificate_refuses_the_bar_balanced_upside_down() {
    let rig = bar_rig(CG_OFFSET_M);
    let (y, cert) = solved(&rig);
    assert!(
        cg_above_hooks(&rig, &y) > 0.99 * CG_OFFSET_M,
        "the solver found the balanced bar"
    );
    assert!(!cert.positive_definite, "{cert:?}");
    assert!(!cert.at_rest());
    assert_eq!(cert.smallest_eigenvalue_s2, None);
}

#[test]
fn the_static_settle_does_not_answer_with_the_balanced_bar() {
    let rig = bar_rig(CG_OFFSET_M);
    let preset = find_preset(&rig, None).expect("the rig's preset");
    let mut sim = Simulator::new(rig.clone(), preset, &command()).expect("simulator");
    // Tipped by 1e-3 rad: Newton still finds the balanced bar, and the dynamic settle that
    // follows the refusal has something to topple it.
    sim.set_state(&tip(&rig, &level_start(&rig), 1e-3));
    let r = sim.settle_static(&StaticOptions::default());
    println!(
        "after the refusal the dynamic settle took {:.2} s simulated",
        r.simulated_time_s
    );
    assert!(r.converged, "{r:?}");
    assert!(
        r.method == Method::Dynamic && r.static_iterations.is_none() && r.steps > 0,
        "the static answer was refused and the dynamic settle carried on: {r:?}"
    );
    let cert = r
        .certificate
        .as_ref()
        .expect("the final rest's certificate");
    assert!(cert.at_rest(), "{cert:?}");
    let y = sim.state().to_vec();
    assert!(
        cg_above_hooks(&rig, &y) < -0.99 * CG_OFFSET_M,
        "it toppled and hangs"
    );
}

#[test]
fn the_settle_loops_rest_check_refuses_the_balanced_bar() {
    let rig = bar_rig(CG_OFFSET_M);
    let (y, _) = solved(&rig);
    // Tipped by 1e-6 rad about the hooks' line (y), as round-off or a breath of wind would: the
    // unstable mode grows only threefold within the 0.1 s hold, so the real-mass motion alone
    // stays within the rest tolerances; when the hold completes the settle loop asks the
    // certificate, which refuses, and it nudges the bar and settles on.
    let tipped = tip(&rig, &y, 1e-6);
    assert!(
        !held_for(&rig, &tipped, 0.1),
        "the 0.1 s rest check refuses it"
    );
    // Exactly balanced, the paper's dynamic settle itself ends there at rest by the hold; the
    // nudge topples the bar, and the settle hangs it.
    let preset = find_preset(&rig, None).expect("the rig's preset");
    let mut sim = Simulator::new(rig.clone(), preset, &command()).expect("simulator");
    sim.set_state(&y);
    let r = sim.settle();
    assert!(r.converged, "{r:?}");
    assert!(r.certificate.as_ref().is_some_and(|c| c.at_rest()), "{r:?}");
    println!(
        "the dynamic settle from the balanced bar: at rest after {:.2} s simulated",
        r.simulated_time_s
    );
    assert!(
        cg_above_hooks(&rig, sim.state()) < -0.99 * CG_OFFSET_M,
        "it toppled and hangs"
    );
}
