//! `dragline chart` through the real binary: the paper's three cycles (hoist 31, 28.8, 26.9 ft;
//! drag 11 to 15 ft by 0.25 ft) write CSV, JSON, SVG and PNG; the CSV agrees with independent
//! dynamic settles (`dragline settle --json`, cold from slack) to 0.1 mm and 0.01°; feet and
//! metres, lists and ranges give the same points; the unreachable point is marked, not fatal;
//! bad input exits 2 naming the argument; the pictures are valid PNG and SVG with their axis
//! labels.
#![cfg(all(feature = "cli", feature = "node"))]

use std::collections::HashMap;
use std::path::Path;
use std::process::Output;

mod common;
use common::cli::{dragline, run};

/// Agreement of the chart with the dynamic settle.
const POSITION_M: f64 = 1e-4;
const ANGLE_DEG: f64 = 0.01;
/// Agreement of every segment's largest tension with the dynamic settle: 0.1 % of the value
/// plus 1e-6 of the rig weight (the settle's rest bound on the force residual, 77 N rig).
const TENSION_REL: f64 = 1e-3;
const TENSION_ABS_N: f64 = 1e-4;

fn chart(args: &[&str], dir: &Path) -> Output {
    let mut a = vec!["chart"];
    a.extend_from_slice(args);
    let d = dir.to_str().expect("utf-8 path");
    a.extend_from_slice(&["--out", d]);
    dragline(&a)
}

/// A CSV as rows of column name → cell.
fn read_csv(path: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let text = std::fs::read_to_string(path).expect("read csv");
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| {
            // The only quoted cell is the last (`message`); split the rest on commas.
            let (plain, message) = match l.find('"') {
                Some(i) => (&l[..i], l[i..].trim_matches('"').to_string()),
                None => (l, String::new()),
            };
            let mut cells: Vec<String> = plain.split(',').map(String::from).collect();
            if !message.is_empty() {
                cells.pop();
                cells.push(message);
            }
            assert_eq!(cells.len(), head.len(), "row width: {l}");
            head.iter().cloned().zip(cells).collect()
        })
        .collect();
    (head, rows)
}

fn num(row: &HashMap<String, String>, col: &str) -> f64 {
    row.get(col)
        .unwrap_or_else(|| panic!("no column {col}"))
        .parse()
        .unwrap_or_else(|_| panic!("column {col} is not a number: {:?}", row.get(col)))
}

const THREE_CYCLES: [&str; 4] = [
    "--hoist",
    "31ft,28.8ft,26.9ft",
    "--drag",
    "11ft:15ft:0.25ft",
];

#[test]
fn three_cycle_chart_writes_csv_json_svg_png() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = chart(&THREE_CYCLES, dir.path());
    assert!(out.status.success(), "exit {:?}", out.status);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("hoist: 9.4488, 8.77824, 8.19912 m"),
        "lengths printed back in metres"
    );
    assert!(stdout.contains("drag:  3.3528 to 4.572 m by 0.0762 m (17 points)"));

    let (head, rows) = read_csv(&dir.path().join("chart.csv"));
    let first = [
        "hoist_m",
        "drag_m",
        "azimuth_rad",
        "status",
        "bucket_cg_x_m",
        "bucket_cg_y_m",
        "bucket_cg_z_m",
        "bucket_ref_x_m",
        "bucket_ref_y_m",
        "bucket_ref_z_m",
        "carry_angle_deg",
        "pitch_deg",
        "roll_deg",
        "yaw_deg",
        "hoist_rope_tension_start_n",
        "hoist_rope_tension_end_n",
        "hoist_rope_tension_max_n",
        "hoist_rope_slack",
        "hoist_rope_sagging",
    ];
    assert_eq!(&head[..first.len()], &first);
    assert_eq!(
        head.len(),
        14 + 9 * 6 + 6 + 2,
        "9 segments of 6 columns, 6 tight-line columns"
    );
    assert_eq!(rows.len(), 51);
    // Sweep order: cycle by cycle, drag ascending.
    assert_eq!(num(&rows[0], "hoist_m"), 9.4488);
    assert_eq!(num(&rows[0], "drag_m"), 3.3528);
    assert_eq!(num(&rows[16], "drag_m"), 4.572);
    assert_eq!(num(&rows[50], "hoist_m"), 8.19912);

    // The one point the rig cannot take: cycle I at the longest drag, bucket on the ground.
    let marked: Vec<&HashMap<String, String>> =
        rows.iter().filter(|r| r["status"] != "converged").collect();
    assert_eq!(marked.len(), 1, "one point marked");
    assert_eq!(marked[0]["status"], "unreachable");
    assert_eq!(num(marked[0], "hoist_m"), 9.4488);
    assert_eq!(num(marked[0], "drag_m"), 4.572);
    assert!(marked[0]["message"].contains("below the ground"));
    assert!(stdout.contains("1 unreachable, 0 not converged"));
    for r in rows.iter().filter(|r| r["status"] == "converged") {
        assert!(
            num(r, "force_residual") < 1e-6,
            "residual within the rest bound"
        );
        assert!(num(r, "bucket_cg_z_m") > 0.0);
    }

    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("chart.json")).expect("read json"),
    )
    .expect("chart.json parses");
    assert_eq!(json["schema"], "dragline-chart/1");
    assert_eq!(json["counts"]["points"], 51);
    assert_eq!(json["counts"]["unreachable"], 1);
    assert_eq!(json["method"], "static");
    assert_eq!(json["cycles"].as_array().map(Vec::len), Some(3));
    let p = &json["cycles"][1]["points"][4];
    let row = &rows[17 + 4];
    assert_eq!(
        p["bucket_cg_m"][0].as_f64(),
        Some(num(row, "bucket_cg_x_m"))
    );
    assert_eq!(
        p["carry_angle_deg"].as_f64(),
        Some(num(row, "carry_angle_deg"))
    );
    let names: Vec<&str> = json["machine"]
        .as_array()
        .expect("machine points")
        .iter()
        .filter_map(|m| m["name"].as_str())
        .collect();
    assert_eq!(names, ["boom_point", "fairlead"]);

    let labels = [
        (
            "chart-pose",
            (1200, 820),
            vec![
                "distance out along the boom from the swing axis (m)",
                "height above the ground (m)",
            ],
        ),
        (
            "chart-carry-angle",
            (1100, 750),
            vec![
                "drag rope length from the drum (m)",
                "carry angle, lip up positive (deg)",
            ],
        ),
        (
            "chart-tensions",
            (1680, 1280),
            vec!["drag rope length (m)", "largest tension (N)", "hoist rope"],
        ),
    ];
    for (stem, size, texts) in labels {
        check_svg(&dir.path().join(format!("{stem}.svg")), &texts);
        check_png(&dir.path().join(format!("{stem}.png")), size);
    }
}

/// The SVG parses as XML, is an `<svg>` document, and carries these texts.
fn check_svg(path: &Path, texts: &[&str]) {
    let s = std::fs::read_to_string(path).expect("read svg");
    let doc = roxmltree::Document::parse(&s).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let found: Vec<String> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    for t in texts {
        assert!(
            found.iter().any(|f| f == t),
            "{}: no text `{t}`",
            path.display()
        );
    }
}

/// The PNG has its signature, decodes to the picture's size, and is not blank.
fn check_png(path: &Path, size: (u32, u32)) {
    let bytes = std::fs::read(path).expect("read png");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png frame");
    assert_eq!((info.width, info.height), size, "{}", path.display());
    let px = &buf[..info.buffer_size()];
    let dark = px.chunks(3).filter(|c| c.iter().all(|&v| v < 100)).count();
    let coloured = px
        .chunks(3)
        .filter(|c| {
            let (lo, hi) = (c.iter().min(), c.iter().max());
            matches!((lo, hi), (Some(&l), Some(&h)) if h - l > 80)
        })
        .count();
    assert!(
        dark > 2000,
        "{}: {dark} dark pixels (text, axes)",
        path.display()
    );
    assert!(
        coloured > 500,
        "{}: {coloured} coloured pixels (the lines)",
        path.display()
    );
}

#[test]
fn chart_agrees_with_independent_dynamic_settles() {
    // Three points, one per cycle, in the chart's range (ft as the chart takes them).
    let points = [("31ft", "12ft"), ("28.8ft", "13.5ft"), ("26.9ft", "14.5ft")];
    let settles: Vec<serde_json::Value> = std::thread::scope(|s| {
        let handles: Vec<_> = points
            .iter()
            .map(|(h, d)| {
                s.spawn(move || {
                    let out = run(&[
                        "settle", "--hoist", h, "--drag", d, "--method", "dynamic", "--json",
                    ]);
                    assert!(out.status.success(), "settle {h} {d}: {:?}", out.status);
                    serde_json::from_slice::<serde_json::Value>(&out.stdout).expect("json")
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("settle thread"))
            .collect()
    });
    let dir = tempfile::tempdir().expect("tempdir");
    let out = chart(
        &[
            "--hoist",
            "31ft,28.8ft,26.9ft",
            "--drag",
            "12ft,13.5ft,14.5ft",
        ],
        dir.path(),
    );
    assert!(out.status.success());
    let (_, rows) = read_csv(&dir.path().join("chart.csv"));
    for ((h, d), settle) in points.iter().zip(&settles) {
        let eq = &settle["equilibrium"];
        assert_eq!(settle["status"], "converged");
        assert_eq!(eq["report"]["method"], "dynamic");
        let hoist = eq["command"]["hoist_length_m"].as_f64().expect("hoist");
        let drag = eq["command"]["drag_length_m"].as_f64().expect("drag");
        let row = rows
            .iter()
            .find(|r| {
                (num(r, "hoist_m") - hoist).abs() < 1e-9 && (num(r, "drag_m") - drag).abs() < 1e-9
            })
            .unwrap_or_else(|| panic!("no chart row at {h} {d}"));
        assert_eq!(row["status"], "converged");
        let b = &eq["pose"]["bucket"];
        let f = |v: &serde_json::Value| v.as_f64().expect("number");
        let mut worst_pos: f64 = 0.0;
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let dc = (num(row, &format!("bucket_cg_{axis}_m")) - f(&b["cg_m"][k])).abs();
            let dr =
                (num(row, &format!("bucket_ref_{axis}_m")) - f(&b["reference_point_m"][k])).abs();
            worst_pos = worst_pos.max(dc).max(dr);
        }
        let att = &b["attitude"];
        let angles = [
            ("carry_angle_deg", f(&eq["pose"]["carry_angle_deg"])),
            ("pitch_deg", f(&att["pitch_rad"]).to_degrees()),
            ("roll_deg", f(&att["roll_rad"]).to_degrees()),
            ("yaw_deg", f(&att["yaw_rad"]).to_degrees()),
        ];
        let worst_ang = angles
            .iter()
            .map(|(c, v)| (num(row, c) - v).abs())
            .fold(0.0, f64::max);
        let mut worst_t: f64 = 0.0;
        for s in eq["pose"]["segments"].as_array().expect("segments") {
            let name = s["name"].as_str().expect("name");
            let t = f(&s["tension_max_n"]);
            let c = num(row, &format!("{name}_tension_max_n"));
            assert!(
                (c - t).abs() <= TENSION_REL * t.abs() + TENSION_ABS_N,
                "{h} {d} {name}: chart {c} N, settle {t} N"
            );
            worst_t = worst_t.max((c - t).abs());
            let slack = if s["slack"].as_bool() == Some(true) {
                "1"
            } else {
                "0"
            };
            assert_eq!(row[&format!("{name}_slack")], slack, "{name} slack flag");
        }
        println!(
            "{h} {d}: chart − settle: position {worst_pos:.2e} m, angle {worst_ang:.2e} deg, tension {worst_t:.2e} N"
        );
        assert!(worst_pos < POSITION_M, "{h} {d}: position {worst_pos} m");
        assert!(worst_ang < ANGLE_DEG, "{h} {d}: angle {worst_ang} deg");
    }
}

#[test]
fn feet_and_metres_lists_and_ranges_give_the_same_points() {
    let runs = [
        vec!["--hoist", "28.8ft", "--drag", "12ft,12.5ft,13ft"],
        vec!["--hoist", "8.77824", "--drag", "3.6576,3.81,3.9624"],
        vec!["--hoist", "8.77824m", "--drag", "12ft:13ft:0.5ft"],
        vec!["--hoist", "8.77824", "--drag", "3.6576:3.9624:0.1524"],
    ];
    let texts: Vec<String> = runs
        .iter()
        .map(|args| {
            let dir = tempfile::tempdir().expect("tempdir");
            let out = chart(args, dir.path());
            assert!(out.status.success());
            std::fs::read_to_string(dir.path().join("chart.csv")).expect("csv")
        })
        .collect();
    assert_eq!(texts[0].lines().count(), 4);
    for (i, t) in texts.iter().enumerate().skip(1) {
        assert_eq!(t, &texts[0], "run {i} ({:?}) differs from run 0", runs[i]);
    }
}

#[test]
fn bad_input_exits_2_naming_the_argument() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases: [(&[&str], &[&str]); 13] = [
        (
            &["--hoist", "31ft", "--drag", "11ft:15ft:0"],
            &["--drag", "step", "positive"],
        ),
        (
            &["--hoist", "31ft", "--drag", "15ft:11ft:-0.25ft"],
            &["--drag", "step"],
        ),
        (&["--hoist", "31ft", "--drag", ""], &["--drag", "empty"]),
        (
            &["--hoist", "31ft", "--drag", "11ft:15ft"],
            &["--drag", "start:end:step"],
        ),
        (
            &["--hoist", "31ft", "--drag", "11ft,,12ft"],
            &["--drag", "empty entry"],
        ),
        (
            &["--hoist", "NaN", "--drag", "12ft"],
            &["--hoist", "not a finite number"],
        ),
        (
            &["--hoist", "31ft", "--drag", "11ft:NaN:0.25ft"],
            &["--drag", "not a finite number"],
        ),
        (
            &["--hoist", "31yd", "--drag", "12ft"],
            &["--hoist", "not a length"],
        ),
        (
            &["--hoist", "31ft", "--drag", "11ft:15ft:0.25fathom"],
            &["--drag", "not a length"],
        ),
        (
            &["--hoist", "31ft", "--drag", "12ft", "--threads", "0"],
            &["--threads"],
        ),
        (
            &["--hoist", "31ft", "--drag", "12ft", "--threads", "100000"],
            &["--threads 100000", "core(s); give at most"],
        ),
        (
            &["--hoist", "100", "--drag", "12ft"],
            &["--hoist 100 is outside [7.2, 10.4] m"],
        ),
        (
            &["--hoist", "31ft", "--drag", "11:15:0.5"],
            &["--drag 11 is outside [1.2, 6.1] m; did you mean 11ft (3.3528 m)?"],
        ),
    ];
    for (args, words) in cases {
        let out = chart(args, dir.path());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: exit {:?}",
            out.status
        );
        for w in words {
            assert!(
                err.contains(w),
                "{args:?}: message `{err}` does not name `{w}`"
            );
        }
        assert!(!err.contains("panicked"), "{args:?} panicked");
    }
    assert!(
        !dir.path().join("chart.csv").exists(),
        "no output for refused input"
    );
}

/// A point whose settle runs past `--max-wall` is stopped there and marked, not waited for:
/// two dynamic settles (5.0 s for both here without the budget) under a 0.1 s budget end in a
/// fraction of a second, exit 4 with every output written and both points `not_converged`.
#[test]
fn a_point_past_its_wall_budget_is_marked_not_converged() {
    let dir = tempfile::tempdir().expect("tempdir");
    let started = std::time::Instant::now();
    let args = [
        "--method",
        "dynamic",
        "--max-wall",
        "0.1",
        "--hoist",
        "8.001",
        "--drag",
        "4.4,4.45",
    ];
    let out = chart(&args, dir.path());
    let wall = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("2 of 2 points did not converge"),
        "{stderr}"
    );
    let (_, rows) = read_csv(&dir.path().join("chart.csv"));
    assert_eq!(rows.len(), 2);
    assert!(
        rows.iter().all(|r| r["status"] == "not_converged"),
        "{rows:?}"
    );
    assert!(wall.as_secs_f64() < 5.0, "the chart took {wall:?}");
    // Out of its range: refused before any work.
    let out = chart(
        &["--max-wall", "0", "--hoist", "8.001", "--drag", "4.4"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--max-wall 0 s is outside [0.1, 3600] s"),
        "{stderr}"
    );
}
