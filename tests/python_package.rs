//! The Python package (`pip install .`, `import dragline`) through pytest, against the real
//! `dragline` binary: tests/python/test_package.py (settle equal to `dragline settle --json` to
//! 1e-9, chart columns equal to `dragline chart`'s CSV, the command line's error messages, rigs
//! from files, mappings and pickles, the GIL released) and tests/python/test_study.py (a
//! 200-point study on a 2-worker Dask LocalCluster equal to the CLI chart, a worker killed
//! mid-study, multi-azimuth and multi-payload studies) and tests/python/test_example.py (the
//! notebook-style example draws the paper's pose chart; mypy --strict checks user code against
//! the type stubs, and the package itself).
//!
//! The package tested is the one installed in python3's environment: `.ci/run` installs it
//! from this checkout (`pip install .` into .ci/venv). The test first checks that the installed
//! Python files are this checkout's, so a stale install fails here, saying to reinstall.
//! Dask's scheduler and workers talk over TCP on 127.0.0.1; run inside `.ci/netns-run`.
#![cfg(all(feature = "cli", feature = "node"))]

use std::path::Path;
use std::process::Command;

mod common;
use common::cli::BIN;
use common::prereq::{cannot_run, python_imports};

const TEST: &str = "python_package";

/// The installed package's directory, from python3.
fn installed_package() -> String {
    let out = Command::new("python3")
        .args([
            "-c",
            "import dragline, os; print(os.path.dirname(dragline.__file__))",
        ])
        .output()
        .expect("python3 runs");
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

/// Whether every Python file of src/python/dragline is installed unchanged.
fn install_is_current() -> Result<(), String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/python/dragline");
    let dst = installed_package();
    for e in std::fs::read_dir(&src).map_err(|e| e.to_string())? {
        let p = e.map_err(|e| e.to_string())?.path();
        if p.extension().is_some_and(|x| x == "py" || x == "pyi") {
            let name = p.file_name().unwrap_or_default();
            let mine = std::fs::read(&p).map_err(|e| e.to_string())?;
            let theirs = std::fs::read(Path::new(&dst).join(name)).unwrap_or_default();
            if mine != theirs {
                return Err(format!("{} differs from the installed {dst}", p.display()));
            }
        }
    }
    Ok(())
}

#[test]
fn the_python_package_agrees_with_the_command_line() {
    if !python_imports(
        TEST,
        "dragline, numpy, pandas, yaml, pytest, dask.distributed, matplotlib, mypy",
        "the dragline package or its test dependencies",
        ". numpy pandas pyyaml pytest 'dask[distributed]' matplotlib mypy",
    ) {
        return;
    }
    if let Err(why) = install_is_current() {
        if !cannot_run(
            &format!("{TEST}: the installed dragline package is not this checkout's ({why})"),
            "Reinstall it with python3 -m pip install . (.ci/run does)",
        ) {
            return;
        }
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python");
    let out = Command::new("python3")
        .args([
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "-p",
            "no:logging",
        ])
        .args(["test_package.py", "test_study.py", "test_example.py"])
        .current_dir(&dir)
        .env("DRAGLINE_BIN", BIN)
        .output()
        .expect("pytest runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{text}");
    assert!(out.status.success(), "pytest failed:\n{text}");
    // Every test ran: none skipped, the count as in the files.
    assert!(text.contains("25 passed"), "{text}");
    assert!(!text.contains("skipped"), "{text}");
}
