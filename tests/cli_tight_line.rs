//! The real `dragline` binary on rated loads and measured tensions:
//! - `settle` past a rating is refused (exit 3) naming the segment, its load and its rating;
//!   `--over-rating warn` reports it and exits 0; the JSON carries each segment's ratio, the
//!   tight-line measure and the margins, and a settle at the margin's end is at the rating
//!   (ratio 1 within 1e-5).
//! - `estimate-payload` from the tensions `settle --payload-mass 6` reports at the rig's
//!   measuring points gives back 6 kg (within 1e-4 kg: both sides solve to 2e-10 of the
//!   weight); a rig with no measuring points, or a NaN tension, is refused with exit 2 and a
//!   message that says what to do.

mod common;
use common::cli::{dragline, text};
use serde_json::Value;

fn json(out: &std::process::Output) -> Value {
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

/// The highest load ratio of `dragline settle` at hoist 26.9 ft and `drag` (m).
fn ratio_at_cycle_iii(drag_m: f64) -> f64 {
    let drag = format!("{drag_m}");
    let out = dragline(&[
        "settle",
        "--hoist",
        "26.9ft",
        "--drag",
        &drag,
        "--json",
        "--over-rating",
        "warn",
    ]);
    json(&out)["equilibrium"]["tight_line"]["highest_ratio"]["ratio"]
        .as_f64()
        .expect("a highest ratio")
}

/// `dragline estimate-payload` at hoist 26.25 ft, drag 14.6 ft with these tensions (N).
fn estimate_args<'a>(hoist_n: &'a str, drag_n: &'a str) -> Vec<&'a str> {
    vec![
        "estimate-payload",
        "--hoist",
        "26.25ft",
        "--drag",
        "14.6ft",
        "--hoist-tension",
        hoist_n,
        "--drag-tension",
        drag_n,
    ]
}

#[test]
fn settle_past_a_rating_is_refused_by_default_and_warned_on_request() {
    let args = ["settle", "--hoist", "26.9ft", "--drag", "11ft"];
    let out = dragline(&args);
    assert_eq!(out.status.code(), Some(3), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("the hoist_rope would carry 3698.5 N, past its rated load of 1500 N")
            && t.contains("OVER RATING"),
        "{t}"
    );
    let mut warn = args.to_vec();
    warn.extend(["--over-rating", "warn", "--json"]);
    let out = dragline(&warn);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let v = json(&out);
    assert_eq!(v["status"], "over_rating");
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning (--over-rating warn)"));
    let tl = &v["equilibrium"]["tight_line"];
    assert_eq!(tl["tight"], true);
    assert!(tl["load_factor"].as_f64().expect("factor") > 40.0, "{tl}");
    assert_eq!(v["margins"]["drag"]["end"], "over_now");
}

#[test]
fn settle_reports_ratios_and_a_margin_that_ends_at_the_rating() {
    let out = dragline(&["settle", "--hoist", "26.9ft", "--drag", "12ft", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let v = json(&out);
    assert_eq!(v["status"], "converged");
    let eq = &v["equilibrium"];
    let segs = eq["tight_line"]["segments"].as_array().expect("segments");
    assert_eq!(segs.len(), 9);
    for s in segs {
        let (load, rated) = (s["load_n"].as_f64(), s["rated_load_n"].as_f64());
        let ratio = s["ratio"]
            .as_f64()
            .expect("every reference segment is rated");
        assert!(
            (ratio - load.unwrap_or(0.0) / rated.unwrap_or(1.0)).abs() < 1e-12,
            "{s}"
        );
        assert!(s["rate_drag_n_per_m"].as_f64().is_some(), "{s}");
    }
    let drag = &v["margins"]["drag"];
    assert_eq!(drag["end"], "rating", "{drag}");
    let to = drag["to_length_m"].as_f64().expect("to");
    assert!(drag["margin_m"].as_f64().expect("margin") > 0.1, "{drag}");
    // A settle at the margin's end puts the segment at its rating.
    let r = ratio_at_cycle_iii(to);
    assert!(
        (r - 1.0).abs() < 1e-5,
        "ratio {r} at the margin's end {to} m"
    );
    // Text: the loads table and both margins.
    let t = text(&dragline(&[
        "settle", "--hoist", "26.9ft", "--drag", "12ft",
    ]));
    assert!(
        t.contains("loads:   segment") && t.contains("margin:  the drag can be reeled in"),
        "{t}"
    );
}

#[test]
fn estimate_payload_gives_back_the_settled_payload() {
    let out = dragline(&[
        "settle",
        "--hoist",
        "26.25ft",
        "--drag",
        "14.6ft",
        "--payload-mass",
        "6",
        "--json",
    ]);
    let v = json(&out);
    let segs = v["equilibrium"]["pose"]["segments"]
        .as_array()
        .expect("segments");
    let seg = |name: &str| {
        segs.iter()
            .find(|s| s["name"] == name)
            .expect("segment")
            .clone()
    };
    // The reference rig measures the hoist at the boom point (its `from`) and the drag at the
    // fairlead (its `to`).
    let hoist = seg("hoist_rope")["tension_start_n"]
        .as_f64()
        .expect("hoist");
    let drag = seg("drag_rope")["tension_end_n"].as_f64().expect("drag");
    let (h, d) = (format!("{hoist}"), format!("{drag}"));
    let base = estimate_args(&h, &d);
    let mut args = base.clone();
    args.push("--json");
    let out = dragline(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let v = json(&out);
    assert_eq!(v["schema"], "dragline-payload/1");
    let e = &v["estimate"];
    let mass = e["mass_kg"].as_f64().expect("mass");
    assert!((mass - 6.0).abs() < 1e-4, "{e}");
    assert!(e["mass_sigma_kg"].as_f64().expect("sigma") > 0.0);
    assert_eq!(e["converged"], true);
    let t = text(&dragline(&base));
    assert!(t.contains("payload: 6.0000 kg ± "), "{t}");
}

#[test]
fn estimate_payload_refuses_what_it_cannot_use() {
    let dir = std::env::temp_dir().join(format!("dragline-cli-tight-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let rig = dir.join("no-measurements.yaml");
    let text_rig: String = dragline::rig::REFERENCE_RIG_YAML
        .lines()
        .filter(|l| !l.contains("_tension: {rope"))
        .collect::<Vec<_>>()
        .join("\n")
        .replace("measurements:\n", "");
    std::fs::write(&rig, text_rig).expect("write rig");
    let rig_arg = rig.to_string_lossy().into_owned();
    let base = estimate_args("140", "31");
    let mut args = base.clone();
    args.extend(["--rig", &rig_arg]);
    let out = dragline(&args);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let t = text(&out);
    assert!(
        t.contains("no measuring point for the hoist tension") && t.contains("measurements:"),
        "{t}"
    );
    let args = estimate_args("NaN", "31");
    let out = dragline(&args);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("measured hoist tension is NaN N"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn chart_marks_the_tight_line_and_the_rating_contour() {
    let dir = std::env::temp_dir().join(format!("dragline-chart-tight-{}", std::process::id()));
    let out_dir = dir.to_string_lossy().into_owned();
    let out = dragline(&[
        "chart",
        "--hoist",
        "26.9ft,28.8ft",
        "--drag",
        "11ft:13ft:0.25ft",
        "--threads",
        "1",
        "--out",
        &out_dir,
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let chart: Value =
        serde_json::from_slice(&std::fs::read(dir.join("chart.json")).expect("chart.json"))
            .expect("JSON");
    let cycles = chart["cycles"].as_array().expect("cycles");
    // Cycle III passes the hoist rope's rating between two of its points; 28.8 ft never does.
    let c3 = &cycles[0];
    let pts = c3["points"].as_array().expect("points");
    let ratio = |p: &Value| p["highest_ratio"].as_f64().expect("ratio");
    for p in pts {
        let tight = p["load_factor"].as_f64().expect("factor") >= 3.0;
        assert_eq!(p["tight_line"].as_bool(), Some(tight), "{p}");
    }
    let x = c3["rating_crossings"].as_array().expect("crossings");
    assert_eq!(x.len(), 1, "{x:?}");
    let at = x[0]["drag_m"].as_f64().expect("drag");
    let k = pts
        .iter()
        .position(|p| ratio(p) < 1.0)
        .expect("a point under the rating");
    let (over, under) = (
        pts[k - 1]["drag_m"].as_f64().expect("drag"),
        pts[k]["drag_m"].as_f64().expect("drag"),
    );
    assert!(
        over < at && at < under,
        "crossing {at} m outside ({over}, {under})"
    );
    assert_eq!(x[0]["segment"], "hoist_rope");
    assert!(cycles[1]["rating_crossings"]
        .as_array()
        .expect("crossings")
        .is_empty());
    // A settle at the crossing is at the rating.
    let r = ratio_at_cycle_iii(at);
    assert!((r - 1.0).abs() < 1e-5, "ratio {r} at the crossing");
    let csv = std::fs::read_to_string(dir.join("chart.csv")).expect("csv");
    let header = csv.lines().next().expect("header");
    for col in [
        "hoist_rope_load_ratio",
        "load_factor",
        "tight_line",
        "highest_ratio",
        "highest_ratio_segment",
        "largest_rate_drag_n_per_m",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "no column {col}: {header}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
