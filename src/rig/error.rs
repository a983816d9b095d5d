//! Errors of reading a rig file: each names the field (as a dotted path) and the problem.

/// A rig file that cannot be used, and why. `field` is a dotted path such as `bodies.bucket.mass`.
///
/// Displayed with a `rig file` lead-in; [`RigError::problem`] is the same text without it, for
/// a caller that names the file itself (`--rig FILE: missing key ...`).
#[derive(Debug, Clone, PartialEq)]
pub enum RigError {
    Io {
        path: String,
        reason: String,
    },
    Yaml {
        at: String,
        reason: String,
    },
    Missing {
        field: String,
    },
    WrongType {
        field: String,
        expected: String,
        found: String,
    },
    Invalid {
        field: String,
        problem: String,
    },
    Unit {
        field: String,
        found: String,
        expected: String,
    },
    UnknownBody {
        field: String,
        body: String,
        known: String,
    },
    UnknownPoint {
        field: String,
        owner: String,
        point: String,
        known: String,
    },
    FreeBody {
        body: String,
        why: String,
    },
    /// A rig with no bodies (a line between fixed points) given to something that reports the
    /// bucket.
    NoBucket {
        needed_by: String,
    },
    /// Refused before parsing: too large, or nested too deep (`crate::bounded`).
    Refused {
        reason: String,
    },
}

impl RigError {
    /// What is wrong, without saying which file (`not valid YAML at line 4, column 1: ...`).
    pub fn problem(&self) -> String {
        match self {
            RigError::Io { reason, .. } => {
                format!("cannot read it: {reason} (check the path and its permissions)")
            }
            RigError::Yaml { at, reason } => format!("not valid YAML{at}: {reason}"),
            RigError::Missing { field } => format!("missing key `{field}`"),
            RigError::WrongType {
                field,
                expected,
                found,
            } => format!("`{field}` should be {expected}, found {found}"),
            RigError::Invalid { field, problem } => format!("`{field}` {problem}"),
            RigError::Unit {
                field,
                found,
                expected,
            } => format!(
                "`{field}` is `{found}` but this program works in SI: expected `{expected}` (convert the file to SI)"
            ),
            RigError::UnknownBody { field, body, known } => format!(
                "`{field}` names body `{body}`, which is not defined under `bodies` (known: {known})"
            ),
            RigError::UnknownPoint {
                field,
                owner,
                point,
                known,
            } => format!(
                "`{field}` names point `{point}` of `{owner}`, which has no such point (known: {known})"
            ),
            RigError::FreeBody { body, why } => format!("`bodies.{body}` is free: {why}"),
            RigError::NoBucket { needed_by } => format!(
                "has no bodies, so no bucket: {needed_by} needs one (a line between fixed points \
                 is settled by `dragline settle`)"
            ),
            RigError::Refused { reason } => format!("refused: {reason}"),
        }
    }
}

impl std::fmt::Display for RigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RigError::Io { path, reason } => write!(
                f,
                "cannot read rig file {path}: {reason} (check the path and its permissions)"
            ),
            RigError::Yaml { .. } => write!(f, "rig file is {}", self.problem()),
            _ => write!(f, "rig file: {}", self.problem()),
        }
    }
}

impl std::error::Error for RigError {}
