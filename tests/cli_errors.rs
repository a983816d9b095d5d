//! The real `dragline settle` binary on bad input: every malformed rig of `tests/data/bad-rigs/`
//! (`--rig FILE`), unreadable rig paths, and NaN, infinite, negative, out-of-range or unparsable
//! `--hoist`, `--drag`, `--azimuth` and `--payload-mass`. The contract: exit code 2, a one-line
//! `error: ...` on stderr that names the offending flag (or the rig file first), and never a panic.
#![cfg(feature = "cli")]

use dragline::rig::{load_rig_file, RigError};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_dragline");

/// A command the reference rig takes (the paper's example: hoist 26.25 ft, drag 15.1 ft).
const GOOD: [&str; 4] = ["--hoist", "8.001", "--drag", "4.60248"];

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad-rigs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("corpus directory")
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 40, "corpus has {} files", files.len());
    files
}

fn settle(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("settle")
        .args(args)
        .output()
        .expect("run dragline")
}

/// Check the contract for bad input and return stderr.
fn refused(out: &Output, what: &str) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !stderr.contains("panicked"),
        "{what}: the binary panicked:\n{stderr}"
    );
    assert!(
        !out.status.success(),
        "{what}: exit 0 for bad input; stdout:\n{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        out.status.code(),
        Some(2),
        "{what}: bad input exits with 2; stderr:\n{stderr}"
    );
    assert!(
        stderr.starts_with("error: "),
        "{what}: stderr does not begin with `error: `:\n{stderr}"
    );
    stderr
}

/// The field a reader error is about, as its message prints it.
fn field_of(e: &RigError) -> Option<String> {
    match e {
        RigError::Missing { field }
        | RigError::WrongType { field, .. }
        | RigError::Invalid { field, .. }
        | RigError::Unit { field, .. }
        | RigError::UnknownBody { field, .. }
        | RigError::UnknownPoint { field, .. } => Some(field.clone()),
        RigError::FreeBody { body, .. } => Some(format!("bodies.{body}")),
        RigError::Io { path, .. } => Some(path.clone()),
        RigError::Yaml { .. } | RigError::Refused { .. } | RigError::NoBucket { .. } => None,
    }
}

#[test]
fn every_bad_rig_file_is_refused_with_one_line_naming_the_field() {
    for path in corpus() {
        let name = path
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        let expected = load_rig_file(&path).expect_err("every corpus file is bad");
        let file = path.to_str().expect("UTF-8 path");
        let out = settle(&[&GOOD[..], &["--rig", file]].concat());
        let stderr = refused(&out, &name);
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{name}: not one line:\n{stderr}"
        );
        let lead = format!("error: --rig {file}: ");
        assert!(
            stderr.starts_with(&lead),
            "{name}: stderr does not start with `{lead}`:\n{stderr}"
        );
        assert!(
            stderr.contains(&expected.problem()),
            "{name}: stderr lacks the reader's message `{}`:\n{stderr}",
            expected.problem()
        );
        if let Some(field) = field_of(&expected) {
            assert!(
                stderr.contains(&field),
                "{name}: stderr does not name `{field}`:\n{stderr}"
            );
        }
        if matches!(expected, RigError::Yaml { .. }) {
            assert!(stderr.contains("YAML"), "{name}: {stderr}");
        }
    }
}

#[test]
fn an_unreadable_rig_path_is_refused_naming_the_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let missing = dir.path().join("no-such-rig.yaml");
    for path in [missing.as_path(), dir.path()] {
        let p = path.to_str().expect("UTF-8 path");
        let out = settle(&[&GOOD[..], &["--rig", p]].concat());
        let stderr = refused(&out, p);
        assert!(
            stderr.starts_with(&format!("error: --rig {p}: cannot read it: ")),
            "does not start with the path {p}:\n{stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
}

#[test]
fn a_huge_a_deep_or_an_endless_rig_file_is_refused_at_once() {
    let dir = tempfile::tempdir().expect("temp dir");
    let deep = dir.path().join("deep.yaml");
    std::fs::write(
        &deep,
        format!("a: {}1{}\n", "[".repeat(100_000), "]".repeat(100_000)),
    )
    .expect("write");
    let big = dir.path().join("big.yaml");
    std::fs::write(&big, format!("# {}\n", "x".repeat(2 << 20))).expect("write");
    let stiff = dir.path().join("stiff.yaml");
    let rig =
        dragline::rig::REFERENCE_RIG_YAML.replacen("ea_static: 88964.432", "ea_static: 1e11", 1);
    assert_ne!(
        rig,
        dragline::rig::REFERENCE_RIG_YAML,
        "the hoist rope's EA is where it was"
    );
    std::fs::write(&stiff, rig).expect("write");
    let cases: [(&Path, &[&str]); 4] = [
        (&deep, &["line 1 nests", "at most 64"]),
        (&big, &["larger than 1 MiB"]),
        (Path::new("/dev/zero"), &["larger than 1 MiB"]),
        (
            &stiff,
            &[
                "hoist_rope needs an RK4 step of",
                "below the smallest allowed (1e-6 s)",
            ],
        ),
    ];
    for (path, says) in cases {
        let p = path.to_str().expect("UTF-8 path");
        let started = std::time::Instant::now();
        let out = settle(&[&GOOD[..], &["--rig", p]].concat());
        let wall = started.elapsed();
        let stderr = refused(&out, p);
        for s in says {
            assert!(stderr.contains(s), "{p}: no `{s}` in:\n{stderr}");
        }
        // Bounded work, not a timing claim: unbounded reads and parses took 20 s to over 300 s.
        assert!(wall.as_secs() < 10, "{p} took {wall:?}");
    }
}

#[test]
fn output_into_a_closed_pipe_ends_quietly_not_with_a_panic() {
    use std::process::Stdio;
    let mut child = Command::new(BIN)
        .args(["settle", "--method", "static"])
        .args(GOOD)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run dragline");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(141), "{stderr}");
}

/// Arguments after `settle`, the flag the error must name, and what else it must say.
#[rustfmt::skip]
const BAD_VALUES: &[(&[&str], &str, &[&str])] = &[
    (&["--hoist", "nan", "--drag", "4.6"], "--hoist", &["NaN"]),
    (&["--hoist", "inf", "--drag", "4.6"], "--hoist", &["inf", "finite"]),
    (&["--hoist", "-inf", "--drag", "4.6"], "--hoist", &["-inf", "finite"]),
    (&["--hoist", "-1", "--drag", "4.6"], "--hoist", &["-1 ", "[7.2, 10.4]"]),
    (&["--hoist=-8", "--drag", "4.6"], "--hoist", &["-8 ", "negative"]),
    (&["--hoist", "7", "--drag", "4.6"], "--hoist", &["--hoist 7 ", "[7.2, 10.4] m"]),
    (&["--hoist", "100", "--drag", "4.6"], "--hoist", &["--hoist 100 ", "[7.2, 10.4] m"]),
    (&["--hoist", "8", "--drag", "NaN"], "--drag", &["NaN"]),
    (&["--hoist", "8", "--drag", "-inf"], "--drag", &["-inf"]),
    (&["--hoist", "8", "--drag", "-4.6"], "--drag", &["-4.6 ", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "0.5"], "--drag", &["--drag 0.5 ", "[1.2, 6.1] m"]),
    (&["--hoist", "8", "--drag", "6.5"], "--drag", &["--drag 6.5 ", "[1.2, 6.1] m"]),
    (&["--hoist", "8", "--drag", "100ft"], "--drag", &["--drag 100ft (30.48 m)", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "NaN"], "--azimuth", &["NaN"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "inf"], "--azimuth", &["inf"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "-4"], "--azimuth", &["-4 ", "3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "7"], "--azimuth", &["--azimuth 7 ", "3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "400deg"], "--azimuth", &["400deg (", "3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass=-3"], "--payload-mass", &["-3 ", "[0, 20]"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass", "nan"], "--payload-mass", &["NaN"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass", "25"], "--payload-mass",
        &["25 ", "[0, 20] kg"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass", "5", "--payload-cg", "0,0,30"],
        "--payload-cg", &["30 ", "payload_cg.z", "within 10 m"]),
    // Settle options: each against its one range (src/ranges.rs), shown short.
    (&["--hoist", "8", "--drag", "4.6", "--rest-speed", "1e308"], "--rest-speed",
        &["1e308 m/s", "[1e-9, 0.01] m/s"]),
    (&["--hoist", "8", "--drag", "4.6", "--rest-angular-rate", "5e-324"], "--rest-angular-rate",
        &["5e-324 rad/s", "[1e-9, 0.01]"]),
    (&["--hoist", "8", "--drag", "4.6", "--rest-residual", "1e308"], "--rest-residual",
        &["1e308", "not an equilibrium"]),
    (&["--hoist", "8", "--drag", "4.6", "--rest-hold", "0.0005"], "--rest-hold",
        &["0 or [0.001, 10] s"]),
    (&["--hoist", "8", "--drag", "4.6", "--max-time", "1e9"], "--max-time",
        &["1e9 s", "[0.001, 3600] s"]),
    (&["--hoist", "8", "--drag", "4.6", "--max-wall", "0.001"], "--max-wall",
        &["0.001 s", "[0.1, 3600] s"]),
    (&["--hoist", "8", "--drag", "4.6", "--max-wall", "NaN"], "--max-wall", &["NaN s"]),
];

/// A settle past its wall-clock budget stops there: exit 4 (not converged), the report says
/// over budget and why, and the run ends near the budget, not at the settle's natural end
/// (a cold settle of the reference rig takes about 3.6 s of wall time here).
#[test]
fn a_settle_past_its_wall_budget_stops_not_converged_over_budget() {
    let started = std::time::Instant::now();
    // The paper's settle (seconds) under a 0.1 s budget.
    let dynamic = [&GOOD[..], &["--method", "dynamic"]].concat();
    let out = settle(&[&dynamic[..], &["--max-wall", "0.1", "--json"]].concat());
    let wall = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("OverBudget") && stderr.contains("by --max-wall 0.1 s"),
        "{stderr}"
    );
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(doc["status"], "not_converged");
    assert_eq!(doc["equilibrium"]["report"]["outcome"], "over_budget");
    assert_eq!(doc["equilibrium"]["report"]["converged"], false);
    let engine_wall = doc["equilibrium"]["report"]["wall_time_s"]
        .as_f64()
        .expect("wall time");
    // The budget is checked every 1024 RK4 steps (about 20 ms here: 18-21 us a step).
    assert!(
        (0.1..0.5).contains(&engine_wall),
        "engine wall {engine_wall} s"
    );
    assert!(wall.as_secs_f64() < 5.0, "the process took {wall:?}");
    // The same settle with the default budget converges: the budget, not the rig, stopped it.
    let out = settle(&dynamic);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn bad_command_values_are_refused_with_one_line_naming_the_flag() {
    for (args, flag, needles) in BAD_VALUES {
        let what = args.join(" ");
        let stderr = refused(&settle(args), &what);
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{what}: not one line:\n{stderr}"
        );
        assert!(
            stderr.starts_with(&format!("error: {flag} ")),
            "{what}: does not start with {flag}:\n{stderr}"
        );
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "{what}: lacks {needle:?}:\n{stderr}"
            );
        }
    }
}

/// A value typed with its unit and refused is shown in SI to a micrometre (22 ft is
/// 6.7056 m, which an f64 prints as 6.7056000000000004), with no other unit suggested.
#[test]
fn a_value_with_its_unit_is_shown_in_si_rounded() {
    let args = ["--hoist", "22ft", "--drag", "4.6"];
    let stderr = refused(&settle(&args), "--hoist 22ft");
    let says = "error: --hoist 22ft (6.7056 m) is outside [7.2, 10.4] m\n";
    assert!(stderr.contains(says), "lacks {says:?}:\n{stderr}");
}

/// A bare number outside the range that fits in the other unit: the message suggests it.
#[test]
fn a_bare_number_that_fits_in_the_other_unit_is_suggested() {
    #[rustfmt::skip]
    let cases: &[(&[&str], &str)] = &[
        (&["--hoist", "26.25", "--drag", "4.6"],
            "--hoist 26.25 is outside [7.2, 10.4] m; did you mean 26.25ft (8.001 m)?"),
        (&["--hoist", "8", "--drag", "15.1"], "did you mean 15.1ft (4.6025 m)?"),
        (&["--hoist", "8", "--drag", "4.6", "--azimuth", "15"], "rad; did you mean 15deg?"),
        (&["--hoist", "8", "--drag", "4.6", "--azimuth", "15"], "error: --azimuth 15 is outside ["),
    ];
    for (args, says) in cases {
        let what = args.join(" ");
        let stderr = refused(&settle(args), &what);
        assert!(stderr.contains(says), "{what}: lacks {says:?}:\n{stderr}");
    }
    // No suggestion when the value carried a unit, or the other reading does not fit either.
    for args in [
        &["--hoist", "26.25m", "--drag", "4.6"][..],
        &["--hoist", "100", "--drag", "4.6"][..],
        &["--hoist", "8", "--drag", "4.6", "--azimuth", "400deg"][..],
    ] {
        let what = args.join(" ");
        let stderr = refused(&settle(args), &what);
        assert!(!stderr.contains("did you mean"), "{what}:\n{stderr}");
    }
}

/// `--help` lists every preset the embedded rig has, and `none`; an unknown one lists them too.
#[test]
fn presets_are_listed_in_help_and_for_an_unknown_name() {
    let rig = dragline::rig::reference_rig();
    let names: Vec<&str> = rig.presets.iter().map(|p| p.name.as_str()).collect();
    assert!(names.contains(&"linear"), "{names:?}");
    let help = settle(&["--help"]);
    assert!(help.status.success());
    let help = String::from_utf8_lossy(&help.stdout);
    let line = help
        .lines()
        .skip_while(|l| !l.contains("--preset"))
        .take(3)
        .collect::<Vec<_>>()
        .join(" ");
    for n in names.iter().chain(&["none"]) {
        assert!(line.contains(n), "--preset help lacks {n}: {line}");
    }
    let stderr = refused(
        &settle(&[&GOOD[..], &["--preset", "bogus"]].concat()),
        "--preset bogus",
    );
    for n in names.iter().chain(&["none"]) {
        assert!(stderr.contains(n), "lacks {n}:\n{stderr}");
    }
}

/// A file that is not a rig at all: the message starts with its path.
#[test]
fn a_file_that_is_not_yaml_is_refused_naming_it_first() {
    let readme = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let p = readme.to_str().expect("UTF-8 path");
    let stderr = refused(&settle(&[&GOOD[..], &["--rig", p]].concat()), p);
    assert!(
        stderr.starts_with(&format!("error: --rig {p}: ")),
        "{stderr}"
    );
}

#[test]
fn unparsable_numbers_are_refused_naming_the_option() {
    for (args, option) in [
        (&["--hoist", "abc", "--drag", "4.6"][..], "--hoist"),
        (&["--hoist", "8", "--drag", "4.6m.5"][..], "--drag"),
        (
            &["--hoist", "8", "--drag", "4.6", "--azimuth", "north"][..],
            "--azimuth",
        ),
        (
            &["--hoist", "8", "--drag", "4.6", "--payload-mass", "heavy"][..],
            "--payload-mass",
        ),
    ] {
        let what = args.join(" ");
        let stderr = refused(&settle(args), &what);
        let first = stderr.lines().next().unwrap_or_default();
        assert!(
            first.contains(option),
            "{what}: first line does not name {option}:\n{stderr}"
        );
    }
}

#[test]
fn other_commands_flags_are_checked_against_their_ranges() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("m.csv");
    let csv = csv.to_str().expect("UTF-8 path");
    let cases: [(&[&str], &str); 4] = [
        (
            &[
                "maneuver",
                "--paper-example",
                "--csv",
                csv,
                "--sample",
                "1e308",
            ],
            "--sample 1e308 s is outside [1e-4, 10] s",
        ),
        (
            &["maneuver", "--paper-example", "--csv", csv, "--sample", "0"],
            "--sample 0 s is outside",
        ),
        (
            &["replay", "--publish", "--rate", "5e-324", "no-such.mcap"],
            "--rate 5e-324 (of recorded speed) is outside [0.01, 1000]",
        ),
        (
            &["replay", "--publish", "--delay", "1e308", "no-such.mcap"],
            "--delay 1e308 s is outside [0, 3600] s",
        ),
    ];
    for (args, says) in cases {
        let out = Command::new(BIN).args(args).output().expect("run dragline");
        let stderr = refused(&out, &args.join(" "));
        assert!(stderr.contains(says), "{args:?}: no `{says}` in:\n{stderr}");
    }
}

/// `dragline maneuver --max-wall` bounds the whole run (about 8.6 s here unbounded): stopped in
/// the start's settle (0.1 s) or in the manoeuvre (4 s: the start settles in about 2.1 s
/// here, a busy machine may stop in it instead), it exits 4 near the budget, says what stopped
/// it, and keeps the rows written.
#[test]
fn a_maneuver_past_its_wall_budget_stops_with_what_it_wrote() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("m.csv");
    let csv = csv.to_str().expect("UTF-8 path");
    for budget in [0.1, 4.0] {
        let started = std::time::Instant::now();
        let out = Command::new(BIN)
            .args(["maneuver", "--paper-example", "--csv", csv, "--max-wall"])
            .arg(budget.to_string())
            .output()
            .expect("run dragline");
        let wall = started.elapsed().as_secs_f64();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(4), "{budget} s: {stderr}");
        assert!(
            wall < budget + 5.0,
            "{budget} s budget: the run took {wall} s"
        );
        let rows = std::fs::read_to_string(csv).map_or(0, |t| t.lines().count());
        if stderr.contains("the initial state did not settle: OverBudget") {
            assert!(
                stderr.contains(&format!("by --max-wall {budget} s")),
                "{stderr}"
            );
        } else {
            // Reached the manoeuvre: its rows so far are in the file.
            assert!(stderr.contains("of the 4 holds"), "{stderr}");
            assert!(rows > 1, "{rows} rows written");
        }
        if budget == 0.1 {
            assert!(stderr.contains("did not settle"), "{stderr}");
        }
    }
}
