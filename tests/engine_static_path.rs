//! The fast path (`Simulator::settle_static`): a static solve certified at rest (docs/model.md
//! §11) lands on the equilibrium the dynamic settle finds, and the settle loop's 0.1 s rest
//! hold (`RestCheck::Hold`) accepts the same state.

use dragline::rig::reference_rig;
use dragline::settle::{Command, Method, RestCheck, SettleReport, Simulator};
use dragline::statics::StaticOptions;

fn cmd(drag_m: f64) -> Command {
    Command {
        hoist_length_m: 8.001,
        drag_length_m: drag_m,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

/// A report of the certified static path: at rest with no step taken, the certificate's residual
/// within the rest tolerance (1e-6 of the weight), the stiffness positive definite with a
/// positive smallest ω² (1/s²).
fn assert_certified(r: &SettleReport, what: &str) {
    assert!(
        r.converged && r.static_iterations.is_some(),
        "{what}: {r:?}"
    );
    assert_eq!(r.method, Method::Static, "{what}");
    assert_eq!(r.steps, 0, "{what}: the certificate takes no step");
    assert_eq!(
        r.simulated_time_s, 0.0,
        "{what}: no step, no simulated time"
    );
    let c = r.certificate.as_ref().expect("a certificate");
    assert!(c.at_rest() && c.residual <= 1e-6, "{what}: {c:?}");
    assert!(
        c.smallest_eigenvalue_s2
            .is_some_and(|w| w > 0.0 && w.is_finite()),
        "{what}: {c:?}"
    );
    assert!(r.motion.force_residual < 1e-6 && r.motion.net_force_residual < 1e-6);
    assert_eq!(r.motion.max_speed_m_s, 0.0, "{what}");
}

/// Cold and warm (a 0.5 ft step) static paths reach rest by the strict criterion and agree with
/// the dynamic settle to 0.1 mm in the bucket CG and 0.01 deg in carry angle; the 0.1 s hold
/// accepts the certified state and moves it by round-off only.
#[test]
fn static_path_matches_the_dynamic_settle() {
    let mut dynamic =
        Simulator::with_preset_name(reference_rig(), None, &cmd(4.29768)).expect("sim");
    assert!(dynamic.settle().converged);
    let d = dynamic.equilibrium();

    let mut fast = Simulator::with_preset_name(reference_rig(), None, &cmd(4.45008)).expect("sim");
    let cold = fast.settle_static(&StaticOptions::default());
    assert_certified(&cold, "cold");
    let mut held = fast.clone();
    fast.command(&cmd(4.29768)).expect("valid");
    let warm = fast.settle_static(&StaticOptions::default());
    assert_certified(&warm, "warm");
    let s = fast.equilibrium();
    // The same command through the 0.1 s hold: accepted after about 2,500 RK4 steps, the
    // bucket where the certificate left it.
    held.command(&cmd(4.29768)).expect("valid");
    let h = held.settle_static_with(&StaticOptions::default(), RestCheck::Hold);
    // Certified too, when the hold completed (a stable rest: the settle loop asks).
    assert!(
        h.converged && h.steps > 2000 && h.certificate.as_ref().is_some_and(|c| c.at_rest()),
        "{h:?}"
    );
    let hp = held.equilibrium().pose.bucket_or_nan().cg_m;
    let moved = (0..3)
        .map(|i| (hp[i] - s.pose.bucket_or_nan().cg_m[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(moved < 1e-9, "the hold moved the bucket CG by {moved} m");
    let dx: f64 = (0..3)
        .map(|i| (s.pose.bucket_or_nan().cg_m[i] - d.pose.bucket_or_nan().cg_m[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    let da = (s.pose.carry_or_nan_deg() - d.pose.carry_or_nan_deg()).abs();
    println!(
        "static vs dynamic: bucket CG {dx:.2e} m, carry {da:.2e} deg; static iterations {:?}",
        warm.static_iterations
    );
    assert!(dx < 1e-4, "bucket CG differs by {dx} m");
    assert!(da < 0.01, "carry angle differs by {da} deg");
}
