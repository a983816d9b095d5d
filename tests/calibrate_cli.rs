//! `dragline calibrate` through the real binary: recovery of known parameters from synthetic
//! measurements, the shipped paper-fit rig, refusal of a parameter the data cannot see, and bad
//! input.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::cli::{run, text};

fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", text(o)))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Deterministic standard normal samples (64-bit LCG, Box-Muller): seeded, no crate.
struct Normal(u64);
impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn sample(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The reference rig's text with `edits` (exact old text -> new text) applied.
fn edited_rig(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut t = std::fs::read_to_string("config/reference-rig.yaml").expect("reference rig");
    for (old, new) in edits {
        assert_eq!(
            t.matches(old).count(),
            1,
            "`{old}` once in the reference rig"
        );
        t = t.replacen(old, new, 1);
    }
    let p = dir.join(name);
    std::fs::write(&p, t).expect("write rig");
    p
}

/// The four perturbed values: (fit name, true value, perturbed value, the text edits).
const TRUE_DRAG_OFFSET: f64 = 0.24384;
const TRUE_HOIST_OFFSET: f64 = 6.858;
const TRUE_ARCH_X: f64 = 0.21336;
const TRUE_HITCH_Z: f64 = -0.06096;

#[test]
fn recovers_four_perturbed_parameters_within_three_sigma() {
    let dir = tempfile::tempdir().expect("tmp");
    // Synthetic measurements from the true (reference) rig: static solve confirmed by the settle
    // loop's rest check, at 2 hoist x 3 drag lengths; noise 2 mm on CG x and z, 0.5 deg.
    let mut noise = Normal(20261212);
    let mut csv = String::from(
        "hoist_m,drag_m,bucket_cg_x_m,bucket_cg_z_m,carry_angle_deg,sigma_position_m,sigma_angle_deg\n",
    );
    for hoist_ft in [26.25, 28.8] {
        for drag_ft in [13.1, 14.1, 15.1] {
            let (h, d) = (format!("{hoist_ft}ft"), format!("{drag_ft}ft"));
            let o = run(&[
                "settle", "--hoist", &h, "--drag", &d, "--method", "static", "--json",
            ]);
            assert!(o.status.success(), "true rig settles: {}", text(&o));
            let v = json(&o);
            let cg = &v["equilibrium"]["pose"]["bucket"]["cg_m"];
            let carry = num(&v["equilibrium"]["pose"]["carry_angle_deg"]);
            csv += &format!(
                "{h},{d},{:.6},{:.6},{:.4},0.002,0.5\n",
                num(&cg[0]) + 0.002 * noise.sample(),
                num(&cg[2]) + 0.002 * noise.sample(),
                carry + 0.5 * noise.sample()
            );
        }
    }
    let measured = dir.path().join("synthetic.csv");
    std::fs::write(&measured, &csv).expect("write csv");
    let perturbed = edited_rig(
        dir.path(),
        "perturbed.yaml",
        &[
            ("drag_reel_offset: 0.24384", "drag_reel_offset: 0.27384"),
            ("hoist_reel_offset: 6.858", "hoist_reel_offset: 6.838"),
            ("arch: [0.21336,", "arch: [0.23336,"),
            (
                "drag_hitch_left: [0.3048, 0.12192, -0.06096]",
                "drag_hitch_left: [0.3048, 0.12192, -0.07596]",
            ),
            (
                "drag_hitch_right: [0.3048, -0.12192, -0.06096]",
                "drag_hitch_right: [0.3048, -0.12192, -0.07596]",
            ),
        ],
    );
    let out = dir.path().join("fitted.yaml");
    let names = "machine.drag_reel_offset,machine.hoist_reel_offset,bodies.bucket.points.arch.x,bodies.bucket.points.drag_hitch_*.z";
    let o = run(&[
        "calibrate",
        "--measured",
        measured.to_str().expect("path"),
        "--rig",
        perturbed.to_str().expect("path"),
        "--fit",
        names,
        "--out",
        out.to_str().expect("path"),
        "--json",
    ]);
    assert!(o.status.success(), "calibrate: {}", text(&o));
    let v = json(&o);
    let truth = [
        TRUE_DRAG_OFFSET,
        TRUE_HOIST_OFFSET,
        TRUE_ARCH_X,
        TRUE_HITCH_Z,
    ];
    eprintln!(
        "condition number {:.1} -> {:.1}, reduced chi-square {:.3}, RMS before {} after {}",
        num(&v["fit"]["condition_start"]),
        num(&v["fit"]["condition_end"]),
        num(&v["fit"]["reduced_chi2"]),
        v["fit"]["rms_before"],
        v["fit"]["rms_after"]
    );
    let params = v["fit"]["parameters"].as_array().expect("parameters");
    assert_eq!(params.len(), 4);
    for (p, t) in params.iter().zip(truth) {
        let (value, sigma, initial) = (num(&p["value"]), num(&p["sigma"]), num(&p["initial"]));
        let name = p["name"].as_str().unwrap_or("?");
        eprintln!(
            "{name}: start {initial:.5}, fitted {value:.5} +- {sigma:.5}, true {t:.5} ({:.2} sigma)",
            (value - t) / sigma
        );
        // Within 3 sigma of the truth, and sigma small against the perturbation (the fit really
        // tells the truth from the start), but not implausibly small (> 1 um).
        assert!(
            (value - t).abs() <= 3.0 * sigma,
            "{name}: {value} vs {t} +- {sigma}"
        );
        assert!(
            sigma < 0.3 * (initial - t).abs(),
            "{name}: sigma {sigma} too large"
        );
        assert!(sigma > 1e-6, "{name}: sigma {sigma} implausibly small");
    }
    assert!(v["fit"]["covariance_scaled_by_reduced_chi2"] == Value::Bool(false));
    let rc = num(&v["fit"]["reduced_chi2"]);
    assert!(
        rc < 3.0,
        "reduced chi-square {rc}: the fit should reach the noise"
    );
    // Every pose checked by the dynamic settle, which agrees with the static solves.
    let settled = v["settled"].as_array().expect("settled");
    assert_eq!(settled.len(), 6);
    assert!(settled.iter().all(|s| s["converged"] == Value::Bool(true)));
    let diff = &v["settled_vs_static_largest"];
    assert!(
        num(&diff[0]) < 1e-3 && num(&diff[1]) < 0.05,
        "dynamic vs static {diff}"
    );
    // The written rig loads with --rig and holds the fitted values.
    let written = std::fs::read_to_string(&out).expect("fitted rig written");
    assert!(written.starts_with("# Calibrated by `dragline calibrate`"));
    let o = run(&[
        "settle",
        "--rig",
        out.to_str().expect("path"),
        "--hoist",
        "26.25ft",
        "--drag",
        "14.1ft",
        "--method",
        "static",
    ]);
    assert!(o.status.success(), "fitted rig loads: {}", text(&o));
}

/// The carry angles `dragline maneuver --paper-example` prints at the end of every hold.
fn maneuver_carry_angles(rig: &str) -> Vec<f64> {
    let dir = tempfile::tempdir().expect("tmp");
    let csv = dir.path().join("history.csv");
    let o = run(&[
        "maneuver",
        "--paper-example",
        "--rig",
        rig,
        "--csv",
        csv.to_str().expect("path"),
    ]);
    assert!(o.status.success(), "maneuver: {}", text(&o));
    // `start: drag 4.6025 m (15.1 ft) settled from slack ...: carry -64.79 deg ...`, then one
    // table row per hold: drag (m), drag (ft), carry (deg), ...
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    let mut angles = Vec::new();
    for l in stdout.lines() {
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.first() == Some(&"start:") {
            let at = t
                .iter()
                .position(|w| *w == "carry")
                .expect("start carry angle");
            angles.push(t[at + 1].parse().expect("start carry angle"));
        } else if let (Some(Ok(ft)), Some(Ok(carry))) = (
            t.get(1).map(|w| w.parse::<f64>()),
            t.get(2).map(|w| w.parse::<f64>()),
        ) {
            if (ft - 14.1f64).abs() <= 1.01 {
                assert!(l.trim_end().ends_with(" s"), "hold not at rest: {l}");
                angles.push(carry);
            }
        }
    }
    angles
}

#[test]
fn paper_fit_rig_within_three_degrees_rms_by_dynamic_settle() {
    let paper = [-65.0, -50.0, -34.0, -17.0, -3.0];
    let got = maneuver_carry_angles("config/paper-fit-rig.yaml");
    assert_eq!(got.len(), 5, "five holds: {got:?}");
    let rms = (got
        .iter()
        .zip(paper)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        / 5.0)
        .sqrt();
    eprintln!("paper-fit rig, dynamic settle: {got:?}, RMS {rms:.3} deg");
    assert!(rms < 3.0, "RMS {rms} deg");
}

fn paper_csv() -> &'static str {
    "tests/data/measured/paper-example.csv"
}

/// `calibrate` on the paper's measurements fitting `fit`: exits 2 and writes no rig; its text.
fn refused_fit(fit: &str) -> String {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("never.yaml");
    let o = run(&[
        "calibrate",
        "--measured",
        paper_csv(),
        "--fit",
        fit,
        "--out",
        out.to_str().expect("path"),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(!out.exists());
    text(&o)
}

#[test]
fn refuses_a_parameter_the_data_cannot_see() {
    // The rig is symmetric about its vertical plane: moving the dump rope's end on the drag
    // cluster sideways changes neither the carry angle nor x, z to first order.
    let t = refused_fit("machine.drag_reel_offset,bodies.drag_cluster.points.dump_rope.y");
    assert!(
        t.contains("not identifiable") && t.contains("cannot see"),
        "{t}"
    );
    assert!(t.contains("bodies.drag_cluster.points.dump_rope.y"), "{t}");
    assert!(
        !t.contains("machine.drag_reel_offset ("),
        "only the blind one named: {t}"
    );
}

#[test]
fn refuses_parameters_the_data_see_only_together() {
    // Left and right drag hitch heights fitted separately: carry angles (in the boom plane) see
    // only their mean.
    let t = refused_fit(
        "bodies.bucket.points.drag_hitch_left.z,bodies.bucket.points.drag_hitch_right.z",
    );
    assert!(
        t.contains("not identifiable") && t.contains("condition number"),
        "{t}"
    );
    assert!(
        t.contains("x bodies.bucket.points.drag_hitch_left.z"),
        "{t}"
    );
    assert!(
        t.contains("x bodies.bucket.points.drag_hitch_right.z"),
        "{t}"
    );
}

#[test]
fn bad_input_is_a_clear_error_with_exit_2() {
    let dir = tempfile::tempdir().expect("tmp");
    let write = |name: &str, body: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, body).expect("write");
        p.to_str().expect("path").to_string()
    };
    let out = dir.path().join("never.yaml");
    let out = out.to_str().expect("path");
    let arch = "bodies.bucket.points.arch.x";
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        (
            write("missing.csv", "hoist_m,carry_angle_deg\n8.0,-50\n"),
            arch,
            vec!["missing column `drag_m`", "missing.csv", "line 1"],
        ),
        (
            write(
                "unit.csv",
                "hoist_m,drag_m,carry_angle_deg\n26.25ft,14.6 feet,-50\n",
            ),
            arch,
            vec!["`14.6 feet` is not a length", "line 2", "column `drag_m`"],
        ),
        (
            write("empty.csv", ""),
            arch,
            vec!["empty.csv", "the file is empty"],
        ),
        (
            write("header.csv", "hoist_m,drag_m,carry_angle_deg\n"),
            arch,
            vec!["no data rows"],
        ),
        (
            paper_csv().to_string(),
            "bodies.bucket.points.lip.x",
            vec![
                "no point matching `lip`",
                "trunnion_left",
                "machine.hoist_reel_offset",
            ],
        ),
        (
            write(
                "far.csv",
                "hoist_m,drag_m,carry_angle_deg\n8.0,4.4,-50\n50,4.4,-50\n",
            ),
            arch,
            vec!["far.csv: line 3: hoist_m 50 m is outside [7.2, 10.4] m"],
        ),
        (
            paper_csv().to_string(),
            "bodies.bucket.colour",
            vec![
                "not a parameter of a body",
                "bodies.<body>.points.<point>.{x,y,z}",
            ],
        ),
    ];
    for (measured, fit, says) in cases {
        let o = run(&[
            "calibrate",
            "--measured",
            &measured,
            "--fit",
            fit,
            "--out",
            out,
        ]);
        let t = text(&o);
        assert_eq!(o.status.code(), Some(2), "{measured} {fit}: {t}");
        for s in says {
            assert!(t.contains(s), "{measured} {fit}: expected `{s}` in: {t}");
        }
        assert!(!t.contains("panicked"), "{t}");
    }
    assert!(!Path::new(out).exists());
}
