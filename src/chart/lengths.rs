//! The lengths a chart sweeps: a list as given, or an inclusive range `start:end:step` (m).

use serde::Serialize;

/// Most points one list or range may hold (a guard against a step typed in the wrong unit).
pub const MAX_POINTS: usize = 100_000;

/// Lengths are taken to the nanometre (`NANOMETRE_GRID`), so that `11ft` and `3.3528` are the
/// same point and print as such.
pub const NANOMETRE_GRID: f64 = 1e9;

/// `v` rounded to the nanometre (m).
pub fn to_nanometre(v: f64) -> f64 {
    (v * NANOMETRE_GRID).round() / NANOMETRE_GRID
}

/// A set of lengths (m).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Lengths {
    /// These lengths, in this order.
    List { lengths_m: Vec<f64> },
    /// From `start_m` towards `end_m` (either way) by `step_m` > 0. The range ends at the grid
    /// point nearest `end_m`, so it includes the end whenever the span is a whole number of
    /// steps (to within half a step, whatever the round-off), and never passes it by more than
    /// half a step.
    Range {
        start_m: f64,
        end_m: f64,
        step_m: f64,
    },
}

/// Why a list or range holds no usable lengths.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LengthsError {
    #[error("the list is empty: give at least one length")]
    Empty,
    #[error("{what} = {value} is not a finite number")]
    NotFinite { what: &'static str, value: f64 },
    #[error("the step {step_m} m must be positive (the range runs from start towards end whichever way)")]
    Step { step_m: f64 },
    #[error("{count} points is more than {MAX_POINTS}: use a larger step")]
    TooMany { count: f64 },
}

fn finite(what: &'static str, value: f64) -> Result<f64, LengthsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LengthsError::NotFinite { what, value })
    }
}

impl Lengths {
    /// The lengths in sweep order (m).
    pub fn expand(&self) -> Result<Vec<f64>, LengthsError> {
        match self {
            Lengths::List { lengths_m } => {
                if lengths_m.is_empty() {
                    return Err(LengthsError::Empty);
                }
                if lengths_m.len() > MAX_POINTS {
                    return Err(LengthsError::TooMany {
                        count: lengths_m.len() as f64,
                    });
                }
                lengths_m
                    .iter()
                    .map(|&v| finite("a length", v).map(to_nanometre))
                    .collect()
            }
            Lengths::Range {
                start_m,
                end_m,
                step_m,
            } => range(*start_m, *end_m, *step_m),
        }
    }
}

fn range(start: f64, end: f64, step: f64) -> Result<Vec<f64>, LengthsError> {
    finite("the start", start)?;
    finite("the end", end)?;
    finite("the step", step)?;
    if step <= 0.0 {
        return Err(LengthsError::Step { step_m: step });
    }
    let span = end - start;
    let steps = (span.abs() / step).round();
    if steps + 1.0 > MAX_POINTS as f64 {
        return Err(LengthsError::TooMany { count: steps + 1.0 });
    }
    let n = steps as usize;
    let dir = span.signum();
    Ok((0..=n)
        .map(|k| to_nanometre(start + dir * step * k as f64))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(start_m: f64, end_m: f64, step_m: f64) -> Result<Vec<f64>, LengthsError> {
        Lengths::Range {
            start_m,
            end_m,
            step_m,
        }
        .expand()
    }

    #[test]
    fn ranges_include_the_end_on_the_grid() {
        let v = r(3.4, 4.6, 0.05).unwrap_or_default();
        assert_eq!(v.len(), 25);
        assert_eq!(v[24], 4.6);
        assert_eq!(v[7], 3.75);
        assert!((v[1] - 3.45).abs() < 1e-12);
        let ft = 0.3048;
        let v = r(11.0 * ft, 15.0 * ft, 0.25 * ft).unwrap_or_default();
        assert_eq!(v.len(), 17);
        assert_eq!(v[0], 3.3528);
        assert_eq!(v[16], 4.572);
    }

    #[test]
    fn ranges_run_either_way_and_stop_nearest_the_end() {
        assert_eq!(r(2.0, 1.0, 0.5), Ok(vec![2.0, 1.5, 1.0]));
        // 1.0 is 0.1 past 0.9 and 0.2 short of 1.2: the range ends at 0.9.
        let v = r(0.0, 1.0, 0.3).unwrap_or_default();
        assert_eq!(v.len(), 4);
        assert!((v[3] - 0.9).abs() < 1e-12);
        assert_eq!(r(5.0, 5.0, 0.1), Ok(vec![5.0]));
    }

    #[test]
    fn bad_ranges_and_lists_are_refused() {
        assert_eq!(r(1.0, 2.0, 0.0), Err(LengthsError::Step { step_m: 0.0 }));
        assert_eq!(r(1.0, 2.0, -0.1), Err(LengthsError::Step { step_m: -0.1 }));
        assert!(matches!(
            r(f64::NAN, 2.0, 0.1),
            Err(LengthsError::NotFinite {
                what: "the start",
                ..
            })
        ));
        assert!(matches!(
            r(1.0, 2.0, f64::NAN),
            Err(LengthsError::NotFinite { .. })
        ));
        assert!(matches!(
            r(0.0, 1.0, 1e-9),
            Err(LengthsError::TooMany { .. })
        ));
        let empty = Lengths::List { lengths_m: vec![] };
        assert_eq!(empty.expand(), Err(LengthsError::Empty));
        let nan = Lengths::List {
            lengths_m: vec![1.0, f64::NAN],
        };
        assert!(matches!(nan.expand(), Err(LengthsError::NotFinite { .. })));
    }
}
