//! Errors of reading a rig file: each names the field (as a dotted path) and the problem.

use thiserror::Error;

/// A rig file that cannot be used, and why. `field` is a dotted path such as `bodies.bucket.mass`.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RigError {
    #[error("cannot read rig file {path}: {reason} (check the path and its permissions)")]
    Io { path: String, reason: String },
    #[error("rig file is not valid YAML{at}: {reason}")]
    Yaml { at: String, reason: String },
    #[error("rig file: missing key `{field}`")]
    Missing { field: String },
    #[error("rig file: `{field}` should be {expected}, found {found}")]
    WrongType {
        field: String,
        expected: String,
        found: String,
    },
    #[error("rig file: `{field}` {problem}")]
    Invalid { field: String, problem: String },
    #[error("rig file: `{field}` is `{found}` but this program works in SI: expected `{expected}` (convert the file to SI)")]
    Unit {
        field: String,
        found: String,
        expected: String,
    },
    #[error("rig file: `{field}` names body `{body}`, which is not defined under `bodies` (known: {known})")]
    UnknownBody {
        field: String,
        body: String,
        known: String,
    },
    #[error("rig file: `{field}` names point `{point}` of `{owner}`, which has no such point (known: {known})")]
    UnknownPoint {
        field: String,
        owner: String,
        point: String,
        known: String,
    },
    #[error("rig file: `bodies.{body}` is free: {why}")]
    FreeBody { body: String, why: String },
}
