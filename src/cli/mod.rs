//! The command line: thin adapters around the library.

pub mod bag_info;
pub mod calibrate;
pub mod chart;
pub mod client;
pub mod common;
pub mod estimate_payload;
pub mod maneuver;
pub mod plot_maneuver;
pub mod progress;
pub mod replay;
pub mod settle;
pub mod units;

use std::process::ExitCode;

/// Why a subcommand failed, with the exit code it maps to.
#[derive(Debug)]
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    /// Bad input (arguments, rig file, command): exit 2.
    pub fn input(m: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: m.into(),
        }
    }
    /// A command the rig cannot take (found by the settle): exit 3.
    pub fn refused(m: impl Into<String>) -> Failure {
        Failure {
            code: 3,
            message: m.into(),
        }
    }
    /// The settle did not reach rest: exit 4.
    pub fn not_converged(m: impl Into<String>) -> Failure {
        Failure {
            code: 4,
            message: m.into(),
        }
    }
    /// Anything else (I/O while writing output): exit 1.
    pub fn other(m: impl Into<String>) -> Failure {
        Failure {
            code: 1,
            message: m.into(),
        }
    }
}

/// Print the failure and turn it into an exit code.
pub fn exit(r: Result<(), Failure>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
