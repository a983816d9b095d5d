//! The rig reader on malformed input: every file of `tests/data/bad-rigs/` gives the expected
//! `RigError`, whose message names the offending field (as a dotted path) and says what is wrong;
//! unreadable paths give `RigError::Io`; the reference rig parses with the values it states; and
//! `parse_rig` never panics, on arbitrary text or on random mutations of the reference rig.

mod common;

use common::prereq;
use dragline::rig::{
    load_rig_file, parse_rig, reference_rig, Anchor, RampShape, RigError, RigSpec, RopeLength,
    REFERENCE_RIG_YAML,
};
use proptest::prelude::*;
use serde_yaml_ng::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bad-rigs")
}

fn variant(e: &RigError) -> &'static str {
    match e {
        RigError::Io { .. } => "Io",
        RigError::Yaml { .. } => "Yaml",
        RigError::Missing { .. } => "Missing",
        RigError::WrongType { .. } => "WrongType",
        RigError::Invalid { .. } => "Invalid",
        RigError::Unit { .. } => "Unit",
        RigError::UnknownBody { .. } => "UnknownBody",
        RigError::UnknownPoint { .. } => "UnknownPoint",
        RigError::FreeBody { .. } => "FreeBody",
        RigError::NoBucket { .. } => "NoBucket",
        RigError::Refused { .. } => "Refused",
    }
}

/// Every corpus file (`<stem>.yaml`), the variant it must give, and what its message must contain:
/// first the offending field as it is printed (a dotted path in backticks; for a file that is not
/// YAML, its position), then the words that say what is wrong.
#[rustfmt::skip]
const CASES: &[(&str, &str, &[&str])] = &[
    // Not a rig file at all.
    ("not-yaml", "Yaml", &["at line 3", "not valid YAML"]),
    ("not-mapping", "WrongType", &["`(top level)`", "a mapping", "a list of 2 items"]),
    ("scalar-document", "WrongType", &["`(top level)`", "a mapping", "the string"]),
    ("empty", "WrongType", &["`(top level)`", "a mapping", "empty"]),
    ("multi-document", "Yaml", &["not valid YAML", "more than one YAML document"]),
    ("duplicate-key", "Yaml", &["at line 11", "duplicate entry", "gravity"]),
    ("alias-bomb", "Yaml", &["not valid YAML", "repetition limit"]),
    ("deep-nesting", "Refused", &["line 2 nests 10001 levels deep", "at most 64"]),
    ("binary-garbage", "Yaml", &["at line 2, column 1", "not UTF-8"]),
    // Schema and units.
    ("schema-missing", "Missing", &["`schema`", "missing key"]),
    ("schema-wrong", "Invalid", &["`schema`", "dragline-rig/2", "dragline-rig/1"]),
    ("schema-not-string", "WrongType", &["`schema`", "a string", "the number 1"]),
    ("units-length-ft", "Unit", &["`units.length`", "`ft`", "expected `m`"]),
    ("units-force-lbf", "Unit", &["`units.force`", "`lbf`", "expected `N`"]),
    ("units-missing-angle", "Missing", &["`units.angle`", "missing key"]),
    // A missing key in each section.
    ("gravity-missing", "Missing", &["`gravity`", "missing key"]),
    ("boom-point-missing", "Missing", &["`machine.boom_point`", "missing key"]),
    ("hoist-reel-offset-missing", "Missing", &["`machine.hoist_reel_offset`", "missing key"]),
    ("bucket-mass-missing", "Missing", &["`bodies.bucket.mass`", "missing key"]),
    ("spreader-inertia-missing", "Missing", &["`bodies.spreader_bar.inertia`", "missing key"]),
    ("rope-from-missing", "Missing", &["`ropes.hoist_rope.from`", "missing key"]),
    ("rope-particles-missing", "Missing", &["`ropes.drag_chain_left.particles`", "missing key"]),
    ("rope-ea-static-missing", "Missing", &["`ropes.dump_rope.ea_static`", "missing key"]),
    ("limits-hoist-missing", "Missing", &["`limits.hoist_length`", "missing key"]),
    ("bucket-missing", "Missing", &["`bodies.bucket`", "missing key"]),
    // Wrong values.
    ("mass-negative", "Invalid", &["`bodies.bucket.mass` = -5.497523 kg", "outside [0.001, 1e6] kg"]),
    ("mass-zero", "Invalid", &["`bodies.drag_cluster.mass` = 0 kg", "outside [0.001, 1e6] kg"]),
    ("gravity-negative", "Invalid", &["`gravity` = -9.80665 m/s^2", "outside [1, 25]"]),
    ("inertia-zero", "Invalid", &["`bodies.hoist_cluster.inertia`", "positive definite"]),
    ("inertia-negative", "Invalid", &["`bodies.drag_cluster.inertia`", "positive definite"]),
    ("inertia-not-positive-definite", "Invalid", &["`bodies.bucket.inertia`", "positive definite"]),
    ("inertia-four-entries", "WrongType",
        &["`bodies.spreader_bar.inertia`", "[Ixx, Iyy, Izz]", "4 entries"]),
    ("gravity-not-number", "WrongType", &["`gravity`", "a number", "`standard`"]),
    ("vector-element-not-number", "WrongType", &["`bodies.bucket.cg[1]`", "a number", "`zero`"]),
    ("vector-two-elements", "Invalid", &["`machine.boom_point`", "3 numbers, found 2"]),
    ("point-not-list", "WrongType",
        &["`bodies.bucket.points.arch`", "a list of 3 numbers", "the number 0.21336"]),
    ("nan-cg", "Invalid", &["`bodies.bucket.cg[2]`", "finite", "NaN"]),
    ("inf-ea-static", "Invalid", &["`ropes.hoist_rope.ea_static`", "finite", "inf"]),
    ("minus-inf-limit", "Invalid", &["`limits.drag_length[0]`", "finite", "-inf"]),
    ("tagged-mass", "WrongType", &["`bodies.bucket.mass`", "no YAML tags", "`!slug`"]),
    ("key-not-string", "Invalid", &["`(top level)`", "key that is not a string"]),
    ("control-char-in-string", "Invalid",
        &["`ropes.lower_hoist_chain_left.to`", "trunnion_left\\nerror", "control character"]),
    ("control-char-in-key", "Invalid", &["`ropes`", "drag_rope\\u{1b}[31m", "control character"]),
    // References.
    ("unknown-body", "UnknownBody",
        &["`ropes.drag_chain_left.to`", "`drag_clutser`", "not defined"]),
    ("unknown-body-point", "UnknownPoint",
        &["`ropes.lower_hoist_chain_right.to`", "`trunion_right`", "no such point"]),
    ("unknown-machine-point", "UnknownPoint",
        &["`ropes.drag_rope.to`", "`fairleed`", "`machine`", "no such point"]),
    ("anchor-without-owner", "Invalid",
        &["`ropes.hoist_rope.from`", "`boom_point`", "owner.point"]),
    ("rope-to-itself", "Invalid", &["`ropes.upper_hoist_chain_left.to`", "same point as `from`"]),
    ("sheave-on-machine", "Invalid", &["`ropes.dump_rope.via`", "must sit on a body"]),
    ("sheave-at-rope-end", "Invalid",
        &["`ropes.dump_rope.via`", "own `from` point", "between the two ends"]),
    // Ropes.
    ("particles-zero", "Invalid", &["`ropes.drag_rope.particles`", "at least 1"]),
    ("particles-fraction", "WrongType",
        &["`ropes.lower_hoist_chain_left.particles`", "whole number", "2.5"]),
    ("particles-huge", "Invalid", &["`ropes.hoist_rope.particles`", "at most 1000"]),
    ("particles-split-sum", "Invalid",
        &["`ropes.dump_rope.particles_split`", "adding up to particles (5)", "[3.0, 3.0]"]),
    ("particles-split-huge", "Invalid",
        &["`ropes.dump_rope.particles_split`", "adding up to particles (5)", "1e300"]),
    ("particles-split-missing", "Missing", &["`ropes.dump_rope.particles_split`", "missing key"]),
    ("length-negative", "Invalid",
        &["`ropes.drag_chain_right.length` = -0.59055 m", "outside [0.001, 10000] m"]),
    ("reel-unknown", "Invalid", &["`ropes.hoist_rope.length.reeled`", "`swing`", "`hoist`"]),
    ("two-hoist-reels", "Invalid", &["`ropes`", "exactly one", "reeled: hoist", "found 2"]),
    ("no-drag-reel", "Invalid", &["`ropes`", "exactly one", "reeled: drag", "found 0"]),
    ("reeled-over-sheave", "Invalid", &["`ropes.dump_rope.via`", "reeled rope", "not supported"]),
    ("free-body", "FreeBody", &["`bodies.counterweight`", "free", "no rope is attached"]),
    ("free-group", "FreeBody", &["`bodies.bucket`", "free", "machine point"]),
    // Artificial loads.
    ("preset-unknown-member", "Invalid",
        &["`artificial_loads_paper.dump_ropes`", "neither a rope nor a body"]),
    ("preset-missing-member", "Missing",
        &["`artificial_loads_paper.spreader_bar", "missing key", "`default`"]),
    ("preset-min-above-max", "Invalid",
        &["`artificial_loads_paper.bucket.min_force`", "exceeds `max_force`"]),
    ("preset-negative-factor", "Invalid",
        &["`artificial_loads_paper.hoist_rope.force_factor` = -12.7361489", "outside [0, 1e6]"]),
    ("preset-while-moving", "Invalid",
        &["`artificial_loads_project.time_factor.while_moving`", "[0, 1]"]),
    ("default-preset-unknown", "Invalid",
        &["`default_artificial_loads`", "`fast`", "`paper`, `project`"]),
    ("no-preset", "Missing", &["`artificial_loads_<name>", "at least one preset"]),
    // Limits, settle, payload.
    ("limits-min-above-max", "Invalid", &["`limits.drag_length`", "min < max", "[6.1, 1.2]"]),
    ("limits-min-equals-max", "Invalid", &["`limits.boom_azimuth`", "min < max"]),
    ("hoist-limit-below-offset", "Invalid",
        &["`limits.hoist_length`", "machine.hoist_reel_offset", "no free rope"]),
    ("time-step-safety", "Invalid", &["`settle.time_step_safety`", "stability limit"]),
    ("reel-speed-subnormal", "Invalid",
        &["`settle.reel_speed` = 5e-324 m/s", "outside [0.001, 10] m/s"]),
    ("rest-speed-huge", "Invalid", &["`settle.rest_speed` = 1e308 m/s", "round-off"]),
    ("payload-above-max", "Invalid", &["`payload.mass`", "limits.max_payload"]),
    // Physical ranges (src/ranges.rs): in SI, but not a rig.
    ("gravity-in-ft-s2", "Invalid",
        &["`gravity` = 32.174 m/s^2 is outside [1, 25] m/s^2", "ft/s^2"]),
    ("ea-static-huge", "Invalid",
        &["`ropes.hoist_rope.ea_static` = 1e300 N is outside [1, 1e11] N"]),
    ("point-far", "Invalid", &["`machine.fairlead[2]` = 100000 m is outside [-10000, 10000] m"]),
    ("inertia-huge", "Invalid",
        &["`bodies.bucket.inertia` has a principal moment of 1e12 kg*m^2", "[1e-9, 1e9]"]),
    ("relaxation-time-tiny", "Invalid",
        &["`ropes.dump_rope.relaxation_time` = 1e-9 s is outside [1e-6, 1000] s"]),
    ("damping-rate-huge", "Invalid",
        &["`artificial_loads_project.default.damping_rate` = 1e9 1/s", "outside [0, 10000] 1/s"]),
    ("mass-per-length-huge", "Invalid",
        &["`ropes.drag_rope.mass_per_length` = 1e6 kg/m is outside [1e-5, 10000] kg/m"]),
    ("azimuth-limit-degrees", "Invalid",
        &["`limits.boom_azimuth[0]` = -180 rad", "degrees are not radians"]),
];

#[test]
fn every_bad_rig_gives_its_error_naming_the_field_and_the_problem() {
    let mut failures = Vec::new();
    for (stem, want, needles) in CASES {
        let path = corpus_dir().join(format!("{stem}.yaml"));
        match load_rig_file(&path) {
            Ok(_) => failures.push(format!("{stem}: parsed without an error")),
            Err(e) => {
                let msg = e.to_string();
                if variant(&e) != *want {
                    failures.push(format!("{stem}: {} instead of {want}: {msg}", variant(&e)));
                }
                for needle in *needles {
                    if !msg.contains(needle) {
                        failures.push(format!("{stem}: message lacks {needle:?}: {msg}"));
                    }
                }
                if msg.contains('\n') {
                    failures.push(format!("{stem}: message is not one line: {msg:?}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_table_covers_the_whole_corpus_and_each_file_says_what_is_wrong() {
    let on_disk: BTreeSet<String> = std::fs::read_dir(corpus_dir())
        .expect("corpus directory")
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".yaml").map(str::to_string)
        })
        .collect();
    let in_table: BTreeSet<String> = CASES.iter().map(|c| c.0.to_string()).collect();
    assert_eq!(CASES.len(), in_table.len(), "a file is listed twice");
    assert_eq!(on_disk, in_table, "corpus files and table rows differ");
    for stem in &on_disk {
        let bytes = std::fs::read(corpus_dir().join(format!("{stem}.yaml"))).expect("read");
        assert!(
            bytes.starts_with(b"# BAD: ") && bytes.len() > 12,
            "{stem}.yaml must begin with a `# BAD: <what is wrong>` line"
        );
    }
}

#[test]
fn parse_rig_and_load_rig_file_agree_on_the_text_files() {
    for (stem, _, _) in CASES {
        let path = corpus_dir().join(format!("{stem}.yaml"));
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue; // binary-garbage: not text, load_rig_file's own case
        };
        assert_eq!(parse_rig(&text).err(), load_rig_file(&path).err(), "{stem}");
    }
}

#[test]
fn a_zero_byte_file_is_an_empty_document() {
    let f = tempfile::NamedTempFile::new().expect("temp file");
    let e = load_rig_file(f.path()).expect_err("an empty file is no rig");
    assert_eq!(variant(&e), "WrongType", "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("`(top level)`") && msg.contains("empty"),
        "{msg}"
    );
}

// --- unreadable paths -----------------------------------------------------------------------

#[test]
fn a_directory_is_an_io_error_naming_the_path() {
    let dir = corpus_dir();
    let e = load_rig_file(&dir).expect_err("a directory is no rig file");
    assert_eq!(variant(&e), "Io", "{e}");
    let msg = e.to_string();
    assert!(msg.contains(&dir.display().to_string()), "{msg}");
    assert!(msg.to_lowercase().contains("directory"), "{msg}");
}

#[test]
fn a_missing_file_is_an_io_error_naming_the_path() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("no-such-rig.yaml");
    let e = load_rig_file(&path).expect_err("a missing file is no rig");
    assert_eq!(variant(&e), "Io", "{e}");
    let msg = e.to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(msg.contains("No such file"), "{msg}");
}

/// Where `an_unreadable_file_...` tells its unprivileged re-run which file to try.
const LOCKED_FILE_VAR: &str = "RIG_ERRORS_LOCKED_FILE";

fn assert_permission_denied(path: &Path) {
    let e = load_rig_file(path).expect_err("an unreadable file is no rig");
    assert_eq!(variant(&e), "Io", "{e}");
    let msg = e.to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(msg.contains("ermission denied"), "{msg}");
}

#[test]
fn an_unreadable_file_is_an_io_error_naming_the_path() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o755)).expect("chmod");
    let path = dir.path().join("locked-rig.yaml");
    std::fs::write(&path, REFERENCE_RIG_YAML).expect("write");
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o000)).expect("chmod");
    if std::fs::read(&path).is_err() {
        return assert_permission_denied(&path);
    }
    // Root reads a mode-000 file (CAP_DAC_OVERRIDE): run the check again as `nobody`, by
    // re-running this test binary's ignored helper under setpriv; fail (or skip when asked) if that cannot be.
    let exe = std::env::current_exe().expect("test binary");
    let run = std::process::Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups"])
        .arg(&exe)
        .args([
            "--exact",
            "unreadable_file_helper",
            "--ignored",
            "--test-threads=1",
        ])
        .env(LOCKED_FILE_VAR, &path)
        .output();
    let out = match run {
        Ok(out) => out,
        Err(e) => {
            prereq::cannot_run(
                &format!("the permission check: running as root, no setpriv ({e})"),
                "Install setpriv (util-linux) or run the test as a user other than root",
            );
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !stdout.contains("running 1 test") {
        prereq::cannot_run(
            &format!(
                "the permission check: running as root, and setpriv could not drop to nobody: \
                 {stderr}"
            ),
            "Run the test as a user other than root",
        );
        return;
    }
    assert!(
        out.status.success() && stdout.contains("1 passed"),
        "as nobody:\n{stdout}\n{stderr}"
    );
}

#[test]
#[ignore = "run as nobody by an_unreadable_file_is_an_io_error_naming_the_path"]
fn unreadable_file_helper() {
    let Some(path) = std::env::var_os(LOCKED_FILE_VAR).map(PathBuf::from) else {
        eprintln!("note: nothing to do: this helper is run by the unreadable-file test");
        return;
    };
    assert!(
        std::fs::read(&path).is_err(),
        "still readable: not unprivileged"
    );
    assert_permission_denied(&path);
}

#[test]
fn a_path_below_a_file_is_an_io_error() {
    // Meaningful as root too: no privilege makes a regular file a directory.
    let f = tempfile::NamedTempFile::new().expect("temp file");
    let path = f.path().join("rig.yaml");
    let e = load_rig_file(&path).expect_err("no such path");
    assert_eq!(variant(&e), "Io", "{e}");
    assert!(e.to_string().contains(&path.display().to_string()), "{e}");
}

// --- the reference rig says what it states --------------------------------------------------

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn the_reference_rig_parses_with_the_values_it_states() {
    let rig = parse_rig(REFERENCE_RIG_YAML).expect("the reference rig parses");
    let from_disk =
        load_rig_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("config/reference-rig.yaml"))
            .expect("config/reference-rig.yaml loads");
    assert_eq!(rig, reference_rig());
    assert_eq!(rig.bodies.len(), from_disk.bodies.len());

    assert!(close(rig.gravity_m_s2, 9.80665));
    assert_eq!(rig.bodies.len(), 4);
    assert_eq!(rig.ropes.len(), 9);
    let bucket = &rig.bodies[rig.bucket.expect("bucket")];
    assert_eq!(bucket.name, "bucket");
    assert!(
        close(bucket.mass_kg, 5.497523),
        "bucket mass {}",
        bucket.mass_kg
    );
    let d = bucket.inertia_kg_m2.diagonal();
    assert!(close(d.x, 0.071234672) && close(d.y, 0.085863948) && close(d.z, 0.011944756));
    assert!(close(bucket.cg_m.x, 0.093208) && close(bucket.cg_m.z, -0.020726));

    let m = &rig.machine;
    let point = |name: &str| {
        m.points
            .iter()
            .find(|p| p.name == name)
            .unwrap_or_else(|| panic!("machine point {name}"))
            .position_m
    };
    let boom = point("boom_point");
    assert!(
        close(boom.x, 5.73024) && boom.y == 0.0 && close(boom.z, 3.38328),
        "{boom}"
    );
    let fairlead = point("fairlead");
    assert!(
        close(fairlead.x, 0.762) && close(fairlead.z, 0.18288),
        "{fairlead}"
    );
    assert!(close(m.hoist_reel_offset_m, 6.858));
    assert!(close(m.drag_reel_offset_m, 0.24384));

    let hoist = &rig.ropes[rig.rope_index("hoist_rope").expect("hoist_rope")];
    assert_eq!(hoist.particles, 10);
    assert!(matches!(hoist.length, RopeLength::Reeled { .. }));
    assert!(matches!(hoist.from, Anchor::Machine { .. }));
    let dump = &rig.ropes[rig.rope_index("dump_rope").expect("dump_rope")];
    let via = dump.via.as_ref().expect("the dump rope runs over a sheave");
    assert_eq!(rig.bodies[via.body].name, "hoist_cluster");
    assert_eq!(via.particles_split, [3, 2]);
    let lower_r = &rig.ropes[rig.rope_index("lower_hoist_chain_right").expect("chain")];
    assert!(
        close(lower_r.mass_per_length_kg_m, 0.568099),
        "the rig's one L/R asymmetry"
    );

    assert_eq!(rig.limits.hoist_length_m, Some([7.2, 10.4]));
    assert_eq!(rig.limits.drag_length_m, Some([1.2, 6.1]));
    assert!(close(rig.limits.max_payload_kg, 20.0));

    let paper = rig.preset("paper").expect("the paper preset (Table 3)");
    let b = &paper.bodies[rig.bucket.expect("bucket")];
    assert!(
        close(b.force.max, 1374.01117),
        "bucket max_force {}",
        b.force.max
    );
    assert!(close(b.force.factor, 2.3461327) && close(b.force.min, 0.167698));
    assert!(close(b.moment.max, 1790.89992));
    let drag = &paper.ropes[rig.rope_index("drag_rope").expect("drag_rope")];
    assert!(close(drag.force.max, 784.66629) && drag.moment.factor == 0.0);
    assert!(rig.preset("project").is_some(), "the project preset");
    assert_eq!(
        rig.presets[rig.default_preset].name, "project",
        "the default preset"
    );
}

// --- never a panic --------------------------------------------------------------------------

/// What an accepted rig guarantees (so that a mutation the reader lets through is harmless).
fn assert_valid(rig: &RigSpec) {
    assert!(rig.gravity_m_s2 > 0.0 && rig.gravity_m_s2.is_finite());
    assert!(rig.bucket.is_some_and(|b| b < rig.bodies.len()));
    for b in &rig.bodies {
        assert!(b.mass_kg > 0.0 && b.mass_kg.is_finite(), "{}", b.name);
        assert!(b.inertia_kg_m2.iter().all(|x| x.is_finite()), "{}", b.name);
        assert!(b.inertia_kg_m2.cholesky().is_some(), "{}", b.name);
    }
    let anchor_ok = |a: &Anchor| match *a {
        Anchor::Machine { point } => point < rig.machine.points.len(),
        Anchor::Body { body, point } => {
            body < rig.bodies.len() && point < rig.bodies[body].points.len()
        }
    };
    for r in &rig.ropes {
        assert!((1..=1000).contains(&r.particles), "{}", r.name);
        assert!(
            anchor_ok(&r.from) && anchor_ok(&r.to) && r.from != r.to,
            "{}",
            r.name
        );
        if let Some(v) = &r.via {
            assert_eq!(v.particles_split[0] + v.particles_split[1], r.particles);
            assert!(v.particles_split.iter().all(|&n| n >= 1));
        }
        if let RopeLength::Fixed { length_m } = r.length {
            assert!(length_m > 0.0 && length_m.is_finite(), "{}", r.name);
        }
        assert!(r.ea_static_n > 0.0 && r.ea_static_n.is_finite());
    }
    assert!(!rig.presets.is_empty() && rig.default_preset < rig.presets.len());
    for p in &rig.presets {
        assert_eq!(p.ropes.len(), rig.ropes.len());
        assert_eq!(p.bodies.len(), rig.bodies.len());
        for l in p.ropes.iter().chain(&p.bodies) {
            assert!(l.force.min <= l.force.max && l.moment.min <= l.moment.max);
        }
    }
    let l = &rig.limits;
    let (hoist, drag) = (
        l.hoist_length_m.expect("a dragline's hoist range"),
        l.drag_length_m.expect("a dragline's drag range"),
    );
    for r in [hoist, drag, l.boom_azimuth_rad] {
        assert!(r[0] < r[1] && r.iter().all(|x| x.is_finite()));
    }
    assert!(hoist[0] > rig.machine.hoist_reel_offset_m);
    assert!(drag[0] > rig.machine.drag_reel_offset_m);
    assert!(rig.settle.time_step_safety > 0.0 && rig.settle.time_step_safety <= 1.0);
    assert!(rig.payload.mass_kg >= 0.0 && rig.payload.mass_kg <= l.max_payload_kg);
}

/// The one property: an error (one line, non-empty) or a valid rig, never a panic.
fn check(text: &str) -> Result<(), TestCaseError> {
    match parse_rig(text) {
        Ok(rig) => assert_valid(&rig),
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty());
            prop_assert!(
                !msg.contains('\n'),
                "error message is not one line: {:?}",
                msg
            );
        }
    }
    Ok(())
}

/// Words the reader gives meaning to, so random text reaches past the YAML parser.
const WORDS: &[&str] = &[
    "schema",
    "dragline-rig/1",
    "units",
    "m",
    "kg",
    "s",
    "N",
    "rad",
    "ft",
    "gravity",
    "machine",
    "boom_point",
    "fairlead",
    "hoist_reel_offset",
    "bodies",
    "bucket",
    "mass",
    "cg",
    "inertia",
    "points",
    "arch",
    "ropes",
    "from",
    "to",
    "via",
    "machine.boom_point",
    "bucket.arch",
    "particles",
    "particles_split",
    "length",
    "reeled",
    "hoist",
    "drag",
    "ea_static",
    "limits",
    "hoist_length",
    "artificial_loads_paper",
    "default",
    "default_artificial_loads",
    "paper",
    ".nan",
    ".inf",
    "-.inf",
    "~",
    "null",
    "true",
    "0",
    "-1",
    "1e400",
    "2.5",
    "[1, 2, 3]",
    "[]",
    "{}",
    "!tag",
    "&a",
    "*a",
    "<<",
    "---",
    "...",
    "'",
    "\"",
    "?",
    "-",
    ":",
    "#",
    "|",
    ">",
    "\t",
];

fn random_value() -> impl Strategy<Value = Value> {
    let plain = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<f64>().prop_map(|x| Value::Number(x.into())),
        (-3i64..2000).prop_map(|n| Value::Number(n.into())),
        any::<u64>().prop_map(|n| Value::Number(n.into())),
        prop::sample::select(WORDS).prop_map(|w| Value::String(w.to_string())),
        "\\PC{0,12}".prop_map(Value::String),
        "[\\x00-\\x7f]{0,8}".prop_map(Value::String),
    ];
    // A tagged scalar (serde_yaml_ng cannot write a tag inside a tag, so only leaves get one).
    let leaf = prop_oneof![
        4 => plain.clone(),
        1 => plain.prop_map(|v| {
            Value::Tagged(Box::new(serde_yaml_ng::value::TaggedValue {
                tag: serde_yaml_ng::value::Tag::new("slug"),
                value: v,
            }))
        }),
    ];
    leaf.prop_recursive(2, 12, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..7).prop_map(Value::Sequence),
            prop::collection::vec(("[a-z_]{1,12}", inner), 0..4).prop_map(|kv| {
                Value::Mapping(kv.into_iter().map(|(k, v)| (Value::String(k), v)).collect())
            }),
        ]
    })
}

/// A change to the YAML tree: replace the `n`-th node (pre-order) by a value, or delete an
/// entry of the `n`-th mapping or list.
#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, Value),
    Delete(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        3 => (any::<usize>(), random_value()).prop_map(|(n, v)| Edit::Replace(n, v)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(n, k)| Edit::Delete(n, k)),
    ]
}

fn count(v: &Value) -> usize {
    1 + match v {
        Value::Sequence(s) => s.iter().map(count).sum(),
        Value::Mapping(m) => m.values().map(count).sum(),
        Value::Tagged(t) => count(&t.value),
        _ => 0,
    }
}

/// Apply `e` to node `*n` of `v` (pre-order); returns true once done.
fn apply(v: &mut Value, n: &mut usize, e: &Edit) -> bool {
    if *n == 0 {
        match e {
            Edit::Replace(_, new) => *v = new.clone(),
            Edit::Delete(_, k) => match v {
                Value::Mapping(m) if !m.is_empty() => {
                    let key = m.keys().nth(k % m.len()).cloned();
                    if let Some(key) = key {
                        m.remove(&key);
                    }
                }
                Value::Sequence(s) if !s.is_empty() => {
                    s.remove(k % s.len());
                }
                _ => *v = Value::Null,
            },
        }
        return true;
    }
    *n -= 1;
    match v {
        Value::Sequence(s) => s.iter_mut().any(|c| apply(c, n, e)),
        Value::Mapping(m) => m.values_mut().any(|c| apply(c, n, e)),
        Value::Tagged(t) => apply(&mut t.value, n, e),
        _ => false,
    }
}

fn reference_tree() -> Value {
    serde_yaml_ng::from_str(REFERENCE_RIG_YAML).expect("reference rig is YAML")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn never_panics_on_arbitrary_text(text in "\\PC{0,400}") {
        check(&text)?;
    }

    #[test]
    fn never_panics_on_arbitrary_characters(text in "(?s).{0,400}") {
        check(&text)?;
    }

    #[test]
    fn never_panics_on_rig_words_in_random_order(
        words in prop::collection::vec((prop::sample::select(WORDS), 0usize..6), 0..80)
    ) {
        let sep = [" ", ": ", "\n", "\n  ", ", ", "\n- "];
        let text: String = words.iter().map(|(w, s)| format!("{w}{}", sep[*s])).collect();
        check(&text)?;
    }

    #[test]
    fn never_panics_on_mutated_reference_trees(edits in prop::collection::vec(edit(), 1..4)) {
        let mut tree = reference_tree();
        for e in &edits {
            let n = match e { Edit::Replace(n, _) | Edit::Delete(n, _) => *n };
            let mut i = n % count(&tree);
            apply(&mut tree, &mut i, e);
        }
        // An edit can nest a tagged value in a tagged value, which serde_yaml_ng cannot
        // write: such a tree has no text to read, so the case is discarded, not passed.
        let text = serde_yaml_ng::to_string(&tree);
        prop_assume!(text.is_ok(), "{:?}", text);
        check(&text.unwrap_or_default())?;
    }

    #[test]
    fn never_panics_on_mutated_reference_lines(
        deletions in prop::collection::vec(any::<usize>(), 0..4),
        swaps in prop::collection::vec((any::<usize>(), prop::sample::select(WORDS)), 0..4),
    ) {
        let mut lines: Vec<String> = REFERENCE_RIG_YAML.lines().map(str::to_string).collect();
        for d in deletions {
            let i = d % lines.len();
            lines.remove(i);
        }
        // Replace the scalar after a `key:` by a random word, or a value-less line's end.
        for (i, word) in swaps {
            let i = i % lines.len();
            let line = &lines[i];
            lines[i] = match line.find(": ") {
                Some(at) => format!("{}: {word}", &line[..at]),
                None => format!("{line} {word}"),
            };
        }
        check(&lines.join("\n"))?;
    }
}

#[test]
fn every_single_line_deletion_of_the_reference_rig_is_an_error_or_a_valid_rig() {
    // Exhaustive where it is cheap: each of the ~330 lines in turn.
    let lines: Vec<&str> = REFERENCE_RIG_YAML.lines().collect();
    for i in 0..lines.len() {
        let mut l = lines.clone();
        l.remove(i);
        if let Err(e) = check(&l.join("\n")) {
            panic!("deleting line {} ({:?}): {e}", i + 1, lines[i]);
        }
    }
}

/// The reference rig with `line` replaced by `edited` is refused with an error naming `field`
/// and saying `problem`.
fn refused_edit(line: &str, edited: &str, field: &str, problem: &str) {
    assert!(REFERENCE_RIG_YAML.contains(line), "{line}");
    let msg = parse_rig(&REFERENCE_RIG_YAML.replace(line, edited))
        .expect_err(edited)
        .to_string();
    assert!(msg.contains(field) && msg.contains(problem), "{msg}");
}

/// The crossing term needs its time scale, an unknown ramp-down shape is refused, and so is
/// `tracking` on a preset with no dry-friction floor; each names the field. The reference rig
/// states the values, and the project preset's are read.
#[test]
fn crossing_damping_and_ramp_down_shape_are_read_and_checked() {
    let rig = parse_rig(REFERENCE_RIG_YAML).expect("the reference rig parses");
    let project = rig.preset("project").expect("project preset");
    let bucket = &project.bodies[rig.bucket.expect("bucket")];
    assert_eq!(
        (
            bucket.force.crossing_rate_per_s,
            bucket.force.crossing_time_s
        ),
        (50.0, 0.67)
    );
    assert_eq!(bucket.moment.crossing_rate_per_s, 70.0);
    let linear = rig.preset("linear").expect("linear preset");
    assert!(linear
        .bodies
        .iter()
        .chain(&linear.ropes)
        .all(|m| m.force.crossing_rate_per_s == 0.0 && m.moment.crossing_rate_per_s == 0.0));
    assert_eq!(
        rig.preset("paper").expect("paper").ramp_down_shape,
        RampShape::Tracking
    );
    assert_eq!(
        project.ramp_down_shape,
        RampShape::Smooth,
        "the default shape"
    );

    refused_edit(
        "default: {damping_rate: 12.0, crossing_damping_rate: 85.0, crossing_time: 0.37}",
        "default: {damping_rate: 12.0, crossing_damping_rate: 85.0}",
        "artificial_loads_project.default.crossing_time",
        "positive",
    );
    let shape = "ramp_down_shape: tracking,";
    refused_edit(
        shape,
        "ramp_down_shape: linear,",
        "artificial_loads_paper.time_factor.ramp_down_shape",
        "`linear` is not a ramp shape (smooth, exponential or tracking)",
    );
    let exponential = REFERENCE_RIG_YAML.replace(shape, "ramp_down_shape: exponential,");
    let rig = parse_rig(&exponential).expect("the exponential shape parses");
    assert_eq!(
        rig.preset("paper").expect("paper").ramp_down_shape,
        RampShape::Exponential
    );
    // Tracking follows the dry-friction floors: a preset without one is refused.
    refused_edit(
        "time_factor: {ramp_up: 0.05, ramp_down: 0.05, while_moving: 0.4}",
        "time_factor: {ramp_up: 0.05, ramp_down: 0.05, ramp_down_shape: tracking, while_moving: 0.4}",
        "artificial_loads_project.time_factor.ramp_down_shape",
        "no rope or body of this preset has one",
    );
}
