//! How an equilibrium is found: the dynamic settle loop alone, or a static solve confirmed by
//! the settle loop's rest check. One name for the choice the command line (`--method`), the
//! chart, the node (its `engine` parameter), the replay and every report make.

use serde::{Deserialize, Serialize};

/// The settle method. Serializes (and parses, and prints) as `dynamic` or `static`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// The paper's damped RK4 settle loop (docs/model.md §5-§7), from a slack start or from the
    /// previous rest: seconds of wall time per settle, a reeling transient on the way.
    Dynamic,
    /// The static solve (`statics::solve`, Newton with a robust fallback, warm from the current
    /// state), then the rest certificate (`statics::certify`: the rest criterion's residual, and
    /// a positive-definite reduced stiffness, so a stable equilibrium): milliseconds per settle,
    /// no transient (the state jumps). If the solve fails or the certificate refuses, the
    /// dynamic settle carries on from the current state. The default everywhere but
    /// `dragline maneuver` and the paper's figures.
    #[default]
    Static,
}

/// A name that is not a settle method.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("'{value}': must be 'static' or 'dynamic'")]
pub struct UnknownMethod {
    /// The name given.
    pub value: String,
}

impl Method {
    /// Every method, in the order the command line lists them.
    pub const ALL: [Method; 2] = [Method::Static, Method::Dynamic];

    /// The name: `dynamic` or `static`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Dynamic => "dynamic",
            Method::Static => "static",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Method, UnknownMethod> {
        match s {
            "dynamic" => Ok(Method::Dynamic),
            "static" => Ok(Method::Static),
            other => Err(UnknownMethod {
                value: other.to_owned(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_a_bad_one_is_refused() {
        for m in Method::ALL {
            assert_eq!(m.as_str().parse::<Method>(), Ok(m));
            assert_eq!(serde_json::to_string(&m).ok(), Some(format!("\"{m}\"")));
        }
        let e = "fast".parse::<Method>().expect_err("not a method");
        assert_eq!(e.to_string(), "'fast': must be 'static' or 'dynamic'");
    }
}
