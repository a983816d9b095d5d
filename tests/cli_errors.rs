//! The real `dragline settle` binary on bad input: every malformed rig of `tests/data/bad-rigs/`
//! (`--rig FILE`), unreadable rig paths, and NaN, infinite, negative, out-of-range or unparsable
//! `--hoist`, `--drag`, `--azimuth` and `--payload-mass`. The contract: exit code 2, a one-line
//! `error: ...` on stderr that names the offending field, and never a panic.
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
        RigError::Yaml { .. } => None,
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
        assert!(
            stderr.contains(&expected.to_string()),
            "{name}: stderr lacks the reader's message `{expected}`:\n{stderr}"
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
        assert!(stderr.contains(p), "does not name {p}:\n{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    }
}

/// Arguments after `settle`, the field the error must name, and what else it must say.
#[rustfmt::skip]
const BAD_VALUES: &[(&[&str], &str, &[&str])] = &[
    (&["--hoist", "nan", "--drag", "4.6"], "hoist_length", &["NaN"]),
    (&["--hoist", "inf", "--drag", "4.6"], "hoist_length", &["inf", "finite"]),
    (&["--hoist", "-inf", "--drag", "4.6"], "hoist_length", &["-inf", "finite"]),
    (&["--hoist", "-1", "--drag", "4.6"], "hoist_length", &["-1", "[7.2, 10.4]"]),
    (&["--hoist=-8", "--drag", "4.6"], "hoist_length", &["-8", "negative"]),
    (&["--hoist", "7", "--drag", "4.6"], "hoist_length", &["= 7", "[7.2, 10.4]"]),
    (&["--hoist", "100", "--drag", "4.6"], "hoist_length", &["= 100", "[7.2, 10.4]"]),
    (&["--hoist", "8", "--drag", "NaN"], "drag_length", &["NaN"]),
    (&["--hoist", "8", "--drag", "-inf"], "drag_length", &["-inf"]),
    (&["--hoist", "8", "--drag", "-4.6"], "drag_length", &["-4.6", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "0.5"], "drag_length", &["= 0.5", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "6.5"], "drag_length", &["= 6.5", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "100ft"], "drag_length", &["= 30.48", "[1.2, 6.1]"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "NaN"], "boom_azimuth", &["NaN"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "inf"], "boom_azimuth", &["inf"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "-4"], "boom_azimuth", &["-4", "3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "7"], "boom_azimuth", &["= 7", "3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--azimuth", "400deg"], "boom_azimuth", &["3.14159265"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass=-3"], "payload_mass", &["-3", "[0, 20]"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass", "nan"], "payload_mass", &["NaN"]),
    (&["--hoist", "8", "--drag", "4.6", "--payload-mass", "25"], "payload_mass",
        &["25", "[0, 20]"]),
];

#[test]
fn bad_command_values_are_refused_with_one_line_naming_the_field() {
    for (args, field, needles) in BAD_VALUES {
        let what = args.join(" ");
        let stderr = refused(&settle(args), &what);
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{what}: not one line:\n{stderr}"
        );
        assert!(
            stderr.contains(field),
            "{what}: does not name {field}:\n{stderr}"
        );
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "{what}: lacks {needle:?}:\n{stderr}"
            );
        }
    }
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
