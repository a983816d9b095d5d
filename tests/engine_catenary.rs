//! One rope between two fixed machine points, no bodies, settled by the dynamic engine
//! (`Simulator::settle`), against Irvine's analytic elastic catenary (`dragline::catenary`).
//!
//! The rope is the reference hoist rope's material (EA 88964.432 N static and dynamic arm,
//! 0.067511 kg/m, τ 0.01 s), damped by a mass-proportional artificial load of 6/s. The rest
//! tolerances of this rig are tighter than the reference rig's (speed 1e-6 m/s, force residual
//! 1e-8 of the rope's weight), so that what is measured is the bead model's lumping error and
//! not the settle's: with them the sag is settled to ~1e-7 m, well below the lumping error at
//! 80 beads (~1e-5 m and more).
//!
//! Discrete analogues (see `src/catenary.rs`, "Comparing with the discrete bead model"):
//! * mid-span sag: the nodes (ends and beads) interpolated by a cubic at x = l/2, measured down
//!   from the chord; Irvine's sag is at the same x. A straight line between two beads would add
//!   an interpolation error of O(Le²) that depends on where l/2 falls within its element (which
//!   makes the error's ratio erratic on an inclined rope); the cubic's is O(Le⁴), so what remains
//!   is the lumping error, O(Le²), and it roughly quarters as the bead count doubles;
//! * bead positions: bead i of n is the material point s = i·L0/(n+1) (pure lumping error);
//! * end tension: the support carries its end element's force plus the half element's weight
//!   w·Le/2, as a vector sum; that compares with Irvine's T_A, T_B.
//!
//! Run with `--nocapture` to see the figures (sag, errors) in the log.

use dragline::catenary::{self, ElasticCatenary};
use dragline::model::{Scratch, System, Vec3};
use dragline::rig::{
    Anchor, ArtificialPreset, Limits, LoadLaw, MachinePoint, MachineSpec, MemberLoads, Payload,
    RampShape, RigSpec, RopeLength, RopeSpec, SettleSpec,
};
use dragline::settle::{Command, Simulator};

const G: f64 = 9.80665;
const EA_N: f64 = 88964.432;
const RHO_KG_M: f64 = 0.067511;

/// A rig of one fixed-length rope from machine point A to machine point B, `n` beads.
fn rope_rig(a: Vec3, b: Vec3, l0_m: f64, n: usize) -> RigSpec {
    let damping = MemberLoads {
        force: LoadLaw {
            rate_per_s: 6.0,
            ..LoadLaw::NONE
        },
        moment: LoadLaw::NONE,
    };
    RigSpec {
        name: "one rope between two machine points".into(),
        gravity_m_s2: G,
        machine: MachineSpec {
            points: vec![
                MachinePoint {
                    name: "a".into(),
                    position_m: a,
                },
                MachinePoint {
                    name: "b".into(),
                    position_m: b,
                },
            ],
            hoist_reel_offset_m: 0.0,
            drag_reel_offset_m: 0.0,
        },
        bodies: vec![],
        ropes: vec![RopeSpec {
            name: "rope".into(),
            from: Anchor::Machine { point: 0 },
            to: Anchor::Machine { point: 1 },
            via: None,
            particles: n,
            mass_per_length_kg_m: RHO_KG_M,
            length: RopeLength::Fixed { length_m: l0_m },
            ea_static_n: EA_N,
            ea_dynamic_arm_n: EA_N,
            relaxation_time_s: 0.01,
            rated_load_n: None,
        }],
        presets: vec![ArtificialPreset {
            name: "linear 6/s".into(),
            ropes: vec![damping],
            bodies: vec![],
            ramp_up_s: 0.05,
            ramp_down_s: 0.05,
            ramp_down_shape: RampShape::Smooth,
            while_moving: 1.0,
        }],
        default_preset: 0,
        limits: Limits {
            hoist_length_m: None,
            drag_length_m: None,
            boom_azimuth_rad: [-4.0, 4.0],
            ground_z_m: -100.0,
            min_hoist_tension_fraction: 0.0,
            max_payload_kg: 0.0,
            tight_line_load_factor: 3.0,
        },
        settle: SettleSpec {
            rest_speed_m_s: 1e-6,
            rest_angular_rate_rad_s: 1e-3,
            rest_force_residual: 1e-8,
            rest_hold_s: 0.1,
            max_time_s: 60.0,
            reel_speed_m_s: 0.1524,
            swing_speed_rad_s: 0.2,
            time_step_safety: 0.5,
        },
        payload: Payload::default(),
        bucket: None,
        measurements: Default::default(),
    }
}

/// What the settled bead model says, in the vertical plane through A and B (relative to A).
struct Settled {
    /// (x, z) of A, the beads and B.
    nodes: Vec<(f64, f64)>,
    /// Largest distance of a bead from the vertical plane through A and B (m).
    out_of_plane_m: f64,
    /// Support loads at A and B: end element force plus half-element weight, vector sum (N).
    support_a: Vec3,
    support_b: Vec3,
    simulated_s: f64,
}

fn settle_rope(a: Vec3, b: Vec3, l0_m: f64, n: usize) -> Settled {
    let rig = rope_rig(a, b, l0_m, n);
    let preset = rig.presets[0].clone();
    // Hoist and drag are irrelevant for a fixed rope but must lie within the limits.
    let cmd = Command {
        hoist_length_m: 1.0,
        drag_length_m: 1.0,
        boom_azimuth_rad: 0.0,
        payload: None,
    };
    let mut sim = Simulator::new(rig, preset, &cmd).expect("valid command");
    let report = sim.settle();
    assert!(report.converged, "n = {n}: not at rest: {report:?}");
    let drive = sim.current_drive();
    let y = sim.state().to_vec();
    let sys: &System = &sim.sys;
    let mut sc: Scratch = sys.scratch();
    sys.real_loads(&drive, &y, &mut sc, None);
    let s = &sys.strands[0];
    let le = l0_m / (n + 1) as f64;
    let half_weight = Vec3::new(0.0, 0.0, -0.5 * RHO_KG_M * le * G);
    let horiz = Vec3::new(b.x - a.x, b.y - a.y, 0.0);
    let ex = horiz.normalize();
    let ey = Vec3::z().cross(&ex);
    let mut nodes = vec![(0.0, 0.0)];
    let mut out_of_plane_m: f64 = 0.0;
    for i in 0..n {
        let o = s.bead_offset + 6 * i;
        let r = Vec3::new(y[o], y[o + 1], y[o + 2]) - a;
        nodes.push((r.dot(&ex), r.z));
        out_of_plane_m = out_of_plane_m.max(r.dot(&ey).abs());
    }
    nodes.push((horiz.norm(), b.z - a.z));
    Settled {
        nodes,
        out_of_plane_m,
        support_a: sc.machine_force[0] + half_weight,
        support_b: sc.machine_force[1] + half_weight,
        simulated_s: report.simulated_time_s,
    }
}

impl Settled {
    /// Sag of the bead model at x = l/2 below the chord (m): the cubic through the four nodes
    /// around x = l/2 (Lagrange), so that interpolating between beads adds an error of O(Le⁴)
    /// only and what remains is the lumping error, O(Le²).
    fn sag_at_midspan_m(&self, span_m: f64, rise_m: f64) -> f64 {
        let xm = 0.5 * span_m;
        let k = self
            .nodes
            .windows(2)
            .position(|w| w[0].0 <= xm && xm <= w[1].0)
            .expect("x = l/2 lies between two nodes");
        let first = k.clamp(1, self.nodes.len() - 3) - 1;
        let pts = &self.nodes[first..first + 4];
        let z: f64 = (0..4)
            .map(|i| {
                let li: f64 = (0..4)
                    .filter(|&j| j != i)
                    .map(|j| (xm - pts[j].0) / (pts[i].0 - pts[j].0))
                    .product();
                li * pts[i].1
            })
            .sum();
        0.5 * rise_m - z
    }

    /// Largest distance of a bead from its material point on Irvine's curve (m).
    fn bead_error_m(&self, c: &ElasticCatenary) -> f64 {
        let n = self.nodes.len() - 2;
        c.bead_positions(n)
            .iter()
            .zip(&self.nodes[1..=n])
            .map(|(e, b)| (e.0 - b.0).hypot(e.1 - b.1))
            .fold(0.0, f64::max)
    }
}

/// Irvine's catenary for the chord A→B.
fn irvine(a: Vec3, b: Vec3, l0_m: f64) -> ElasticCatenary {
    let span = (b - a).xy().norm();
    catenary::solve(span, b.z - a.z, l0_m, EA_N, RHO_KG_M * G).expect("catenary solves")
}

/// Sag within 1 % of Irvine's at 20 beads, its error roughly quartering as the beads double
/// (ratio between 3 and 5.5 from 20 to 40 and from 40 to 80; second-order lumping), the bead
/// positions' error shrinking too (ratio over 3), and both end tensions within 1 % at every
/// count. The rope stays in the vertical plane through A and B (1e-9 m).
fn convergence_study(label: &str, a: Vec3, b: Vec3, l0_m: f64) {
    let c = irvine(a, b, l0_m);
    let (span, rise) = (c.span_m, c.rise_m);
    let sag_ref = c.sag_at_midspan_m();
    println!(
        "{label}: span {span} m, rise {rise} m, L0 {l0_m} m; Irvine sag {sag_ref:.6} m, \
         H {:.6} N, T_A {:.6} N, T_B {:.6} N",
        c.horizontal_tension_n,
        c.tension_a_n(),
        c.tension_b_n()
    );
    let mut sag_err = Vec::new();
    let mut bead_err = Vec::new();
    for n in [20, 40, 80] {
        let s = settle_rope(a, b, l0_m, n);
        let sag = s.sag_at_midspan_m(span, rise);
        let e_sag = (sag - sag_ref) / sag_ref;
        let e_bead = s.bead_error_m(&c);
        let e_ta = (s.support_a.norm() - c.tension_a_n()) / c.tension_a_n();
        let e_tb = (s.support_b.norm() - c.tension_b_n()) / c.tension_b_n();
        println!(
            "{label}: n {n:3}: sag {sag:.6} m, error {e_sag:+.3e} rel; bead position error \
             {e_bead:.3e} m; T_A {:.6} N ({e_ta:+.3e} rel), T_B {:.6} N ({e_tb:+.3e} rel); \
             out of plane {:.1e} m; settled in {:.2} s simulated",
            s.support_a.norm(),
            s.support_b.norm(),
            s.out_of_plane_m,
            s.simulated_s
        );
        assert!(s.out_of_plane_m < 1e-9, "{label} n {n}: off the plane");
        assert!(
            e_ta.abs() < 0.01 && e_tb.abs() < 0.01,
            "{label} n {n}: end tensions"
        );
        if n == 20 {
            assert!(e_sag.abs() < 0.01, "{label}: sag error {e_sag} at 20 beads");
        }
        sag_err.push(e_sag.abs());
        bead_err.push(e_bead);
    }
    for k in 0..2 {
        let r = sag_err[k] / sag_err[k + 1];
        let rb = bead_err[k] / bead_err[k + 1];
        println!("{label}: sag error ratio {r:.3}, bead error ratio {rb:.3}");
        assert!((3.0..5.5).contains(&r), "{label}: sag error ratio {r}");
        assert!(rb > 3.0, "{label}: bead error ratio {rb}");
    }
}

/// Level supports 4 m apart, L0 = 4.2 m (5 % slack): sag about 0.55 m.
#[test]
fn symmetric_rope_converges_to_irvine() {
    convergence_study(
        "level",
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::new(4.0, 0.0, 5.0),
        4.2,
    );
}

/// B 3 m away horizontally in an oblique vertical plane and 1.5 m higher, L0 = 3.6 m
/// (chord 3.354 m): the two ends carry different loads.
#[test]
fn inclined_rope_converges_to_irvine() {
    convergence_study(
        "inclined",
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::new(1.8, 2.4, 6.5),
        3.6,
    );
}

/// L0 shorter than the 4 m chord: an elastic taut string, tension ≈ EA·(chord/L0 − 1), 20 beads.
///
/// Strain 1e-3 (≈ 89 N against a weight of 2.6 N): the sag (about 14 mm) lengthens the rope's
/// path by ≈ 8·sag²/(3·l) = 1.4e-4 m, which is 14 % of the stretch, so the bare formula is 3.4 %
/// low. With the path corrected, EA·((c + 8·sag²/(3c))/L0 − 1) is the mean tension of a smooth
/// curve; the end tension exceeds the mean by V²/(3H) ≈ 7e-5 relative, and the bead polygon's
/// path is shorter than the smooth curve's by κ²·Le²·L0/24 (κ the curvature), worth 8e-5 of the
/// tension: the two partly cancel, so 2e-4 is asserted. Strain 1e-2 (≈ 890 N): the path
/// correction is 4e-5 and the bare formula is asserted to 1e-4. Both: sag and end tensions within
/// 1 % of Irvine's.
#[test]
fn taut_rope_is_an_elastic_string() {
    let (a, b) = (Vec3::new(0.0, 0.0, 5.0), Vec3::new(4.0, 0.0, 5.0));
    let chord = 4.0;
    let n = 20;
    for (strain, tol_bare, tol_path) in [(1e-3, f64::INFINITY, 2e-4), (1e-2, 1e-4, 2e-4)] {
        let l0 = chord / (1.0 + strain);
        let c = irvine(a, b, l0);
        let s = settle_rope(a, b, l0, n);
        let sag = s.sag_at_midspan_m(chord, 0.0);
        let e_sag = (sag - c.sag_at_midspan_m()) / c.sag_at_midspan_m();
        let (ta, tb) = (s.support_a.norm(), s.support_b.norm());
        let e_ta = (ta - c.tension_a_n()) / c.tension_a_n();
        let e_tb = (tb - c.tension_b_n()) / c.tension_b_n();
        let t_bare = EA_N * (chord / l0 - 1.0);
        let t_path = EA_N * ((chord + 8.0 * sag * sag / (3.0 * chord)) / l0 - 1.0);
        let (e_bare, e_path) = ((ta - t_bare) / t_bare, (ta - t_path) / t_path);
        println!(
            "taut, strain {strain:.0e}: n {n}: sag {sag:.6e} m (Irvine {:.6e} m, error \
             {e_sag:+.3e} rel); T_A {ta:.6} N ({e_ta:+.3e} rel to Irvine {:.6} N), T_B error \
             {e_tb:+.3e} rel; EA(c/L0 - 1) = {t_bare:.6} N ({e_bare:+.3e} rel), with the sag's \
             path {t_path:.6} N ({e_path:+.3e} rel); bead position error {:.3e} m",
            c.sag_at_midspan_m(),
            c.tension_a_n(),
            s.bead_error_m(&c)
        );
        assert!(e_sag.abs() < 0.01, "strain {strain}: sag error {e_sag}");
        assert!(
            e_ta.abs() < 0.01 && e_tb.abs() < 0.01,
            "strain {strain}: end tensions"
        );
        assert!(
            e_bare.abs() < tol_bare,
            "strain {strain}: taut string {e_bare}"
        );
        assert!(
            e_path.abs() < tol_path,
            "strain {strain}: taut string {e_path}"
        );
    }
}
