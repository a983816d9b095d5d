//! Commands and the prescribed-motion tables they become (docs/model.md §5): hoist and drag payout
//! and boom azimuth as functions of time, linearly interpolated.

use crate::rig::{Limits, Payload};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// What an operator asks for: commanded lengths from the drums (m) and the boom azimuth (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub hoist_length_m: f64,
    pub drag_length_m: f64,
    pub boom_azimuth_rad: f64,
    /// A payload for this command; `None` keeps the current one.
    #[serde(default)]
    pub payload: Option<Payload>,
}

/// What is wrong with a command field's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// NaN.
    NotANumber,
    /// Plus or minus infinity.
    Infinite,
    /// A negative length.
    Negative,
    /// Finite but outside the rig's range.
    OutOfRange,
    /// A payload CG farther than 10 m from the bucket reference point.
    TooFar,
}

/// A command the rig cannot take, naming the value and the limit.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field} = {}: {problem}", crate::ranges::show(*.value))]
pub struct CommandError {
    pub field: &'static str,
    pub value: f64,
    /// The explanation, one line.
    pub problem: String,
    /// What is wrong, for callers that word their own message.
    pub kind: Problem,
    /// The range the rig accepts, in `unit`.
    pub range: [f64; 2],
    /// `m`, `rad` or `kg`.
    pub unit: &'static str,
}

/// The value read in the field's other unit (feet for a length, degrees for an angle) when that
/// reading fits the range: what the user may have meant.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitHint {
    /// The value with the suffix to type (`26.25ft`, `15deg`).
    pub typed: String,
    /// That reading in SI (m or rad).
    pub si: f64,
    /// `m` or `rad`.
    pub unit: &'static str,
}

impl UnitHint {
    /// That reading in SI, to 4 decimals (`8.001 m`, `0.2618 rad`).
    pub fn si_text(&self) -> String {
        format!("{} {}", (self.si * 1e4).round() / 1e4, self.unit)
    }
}

impl std::fmt::Display for UnitHint {
    /// `26.25ft (8.001 m)` for a length, `15deg` for an angle.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.unit {
            "m" => write!(f, "{} ({})", self.typed, self.si_text()),
            _ => write!(f, "{}", self.typed),
        }
    }
}

impl CommandError {
    /// The refusal in the user's words: `name` is what set the value (a flag, `--hoist`, a
    /// file's column, a Python argument), `typed` the text given for that value when known.
    /// The other unit is suggested only for a number typed without one:
    /// `--hoist 26.25 is outside [7.2, 10.4] m; did you mean 26.25ft (8.001 m)?`.
    pub fn worded(&self, name: &str, typed: Option<&str>) -> String {
        let bare = typed.is_some_and(|t| t.parse::<f64>().is_ok());
        let value = match typed {
            Some(t) if bare => t.to_string(),
            // To a micrometre (microradian): 22ft is 6.7056 m, not 6.7056000000000004 m.
            Some(t) => format!("{t} ({} {})", (self.value * 1e6).round() / 1e6, self.unit),
            None => format!("{} {}", self.value, self.unit),
        };
        let [lo, hi] = self.range;
        let unit = self.unit;
        let what = match self.kind {
            Problem::NotANumber => "is not a number (NaN); give a finite value".to_string(),
            Problem::Infinite => "is infinite; give a finite value".to_string(),
            Problem::Negative => {
                format!("is negative: a length must be within [{lo}, {hi}] {unit}")
            }
            Problem::OutOfRange => format!("is outside [{lo}, {hi}] {unit}"),
            Problem::TooFar => format!("({}): {}", self.field, self.problem),
        };
        let hint = self
            .unit_hint()
            .filter(|_| bare)
            .map(|h| format!("; did you mean {h}?"))
            .unwrap_or_default();
        format!("{name} {value} {what}{hint}")
    }

    /// The other reading of an out-of-range value that fits (feet for `m`, degrees for `rad`).
    pub fn unit_hint(&self) -> Option<UnitHint> {
        if self.kind != Problem::OutOfRange {
            return None;
        }
        let (suffix, scale) = match self.unit {
            "m" => ("ft", crate::units::FT),
            "rad" => ("deg", std::f64::consts::PI / 180.0),
            _ => return None,
        };
        let si = self.value * scale;
        (si >= self.range[0] && si <= self.range[1]).then(|| UnitHint {
            typed: format!("{}{suffix}", self.value),
            si,
            unit: self.unit,
        })
    }
}

fn check(
    field: &'static str,
    value: f64,
    range: [f64; 2],
    unit: &'static str,
) -> Result<(), CommandError> {
    let (kind, problem) = if value.is_nan() {
        (
            Problem::NotANumber,
            "is not a number (NaN); send a finite value".to_string(),
        )
    } else if value.is_infinite() {
        (
            Problem::Infinite,
            "is infinite; send a finite value".to_string(),
        )
    } else if value < 0.0 && unit == "m" {
        (
            Problem::Negative,
            format!(
                "a length cannot be negative; the rig accepts [{}, {}] {unit}",
                range[0], range[1]
            ),
        )
    } else if value < range[0] || value > range[1] {
        (
            Problem::OutOfRange,
            format!(
                "is outside what the rig can reach: [{}, {}] {unit} (limits in the rig file)",
                range[0], range[1]
            ),
        )
    } else {
        return Ok(());
    };
    Err(CommandError {
        field,
        value,
        problem,
        kind,
        range,
        unit,
    })
}

impl Command {
    /// Check every field against the rig's limits (a length the rig does not reel is not
    /// checked: it is not used).
    pub fn validate(&self, limits: &Limits) -> Result<(), CommandError> {
        // A rig that reels no such rope (a line between fixed points) does not use the length.
        if let Some(range) = limits.hoist_length_m {
            check("hoist_length", self.hoist_length_m, range, "m")?;
        }
        if let Some(range) = limits.drag_length_m {
            check("drag_length", self.drag_length_m, range, "m")?;
        }
        check(
            "boom_azimuth",
            self.boom_azimuth_rad,
            limits.boom_azimuth_rad,
            "rad",
        )?;
        if let Some(p) = &self.payload {
            check(
                "payload_mass",
                p.mass_kg,
                [0.0, limits.max_payload_kg],
                "kg",
            )?;
            for (i, c) in p.cg_m.iter().enumerate() {
                let field = ["payload_cg.x", "payload_cg.y", "payload_cg.z"][i];
                if !c.is_finite() || c.abs() > 10.0 {
                    return Err(CommandError {
                        field,
                        value: *c,
                        problem: "must be finite and within 10 m of the bucket reference point"
                            .into(),
                        kind: Problem::TooFar,
                        range: [-10.0, 10.0],
                        unit: "m",
                    });
                }
            }
        }
        Ok(())
    }
}

/// One row of the table: commanded hoist and drag lengths (m) and azimuth (rad) at time `t_s`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Knot {
    pub t_s: f64,
    pub hoist_m: f64,
    pub drag_m: f64,
    pub azimuth_rad: f64,
}

/// Values and rates at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub knot: Knot,
    pub hoist_rate: f64,
    pub drag_rate: f64,
    pub azimuth_rate: f64,
}

/// A time table, linearly interpolated, held constant after its last row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Schedule {
    pub knots: Vec<Knot>,
}

impl Schedule {
    /// Hold one setting forever.
    pub fn hold(k: Knot) -> Schedule {
        Schedule { knots: vec![k] }
    }

    /// Move from `from` (at `from.t_s`) to the target at the reel and swing speeds, all three
    /// arriving together, then hold.
    pub fn ramp(from: Knot, to: &Command, reel_speed_m_s: f64, swing_speed_rad_s: f64) -> Schedule {
        let dur = ((to.hoist_length_m - from.hoist_m).abs() / reel_speed_m_s)
            .max((to.drag_length_m - from.drag_m).abs() / reel_speed_m_s)
            .max((to.boom_azimuth_rad - from.azimuth_rad).abs() / swing_speed_rad_s);
        let end = Knot {
            t_s: from.t_s + dur,
            hoist_m: to.hoist_length_m,
            drag_m: to.drag_length_m,
            azimuth_rad: to.boom_azimuth_rad,
        };
        if dur <= 0.0 {
            return Schedule::hold(end);
        }
        Schedule {
            knots: vec![from, end],
        }
    }

    /// Time at which the last move ends (s).
    pub fn end_s(&self) -> f64 {
        self.knots.last().map(|k| k.t_s).unwrap_or(0.0)
    }

    /// Whether the ropes or the boom are moving at time `t` (a rate is non-zero).
    pub fn moving(&self, t: f64) -> bool {
        let s = self.at(t);
        s.hoist_rate != 0.0 || s.drag_rate != 0.0 || s.azimuth_rate != 0.0
    }

    /// End of the move in progress or last begun at `t`: the first knot at or after `t` where
    /// the motion stops (s).
    pub fn move_end_s(&self, t: f64) -> f64 {
        let mut end = self.knots[0].t_s;
        for w in self.knots.windows(2) {
            let moves = w[0].hoist_m != w[1].hoist_m
                || w[0].drag_m != w[1].drag_m
                || w[0].azimuth_rad != w[1].azimuth_rad;
            if moves && w[0].t_s <= t {
                end = w[1].t_s;
            }
        }
        end
    }

    /// Interpolated values and rates at `t`.
    pub fn at(&self, t: f64) -> Sample {
        let first = self.knots[0];
        if t <= first.t_s || self.knots.len() == 1 {
            return Sample {
                knot: Knot { t_s: t, ..first },
                hoist_rate: 0.0,
                drag_rate: 0.0,
                azimuth_rate: 0.0,
            };
        }
        for w in self.knots.windows(2) {
            let (a, b) = (w[0], w[1]);
            if t < b.t_s {
                let dt = b.t_s - a.t_s;
                let s = (t - a.t_s) / dt;
                return Sample {
                    knot: Knot {
                        t_s: t,
                        hoist_m: a.hoist_m + s * (b.hoist_m - a.hoist_m),
                        drag_m: a.drag_m + s * (b.drag_m - a.drag_m),
                        azimuth_rad: a.azimuth_rad + s * (b.azimuth_rad - a.azimuth_rad),
                    },
                    hoist_rate: (b.hoist_m - a.hoist_m) / dt,
                    drag_rate: (b.drag_m - a.drag_m) / dt,
                    azimuth_rate: (b.azimuth_rad - a.azimuth_rad) / dt,
                };
            }
        }
        let last = self.knots[self.knots.len() - 1];
        Sample {
            knot: Knot { t_s: t, ..last },
            hoist_rate: 0.0,
            drag_rate: 0.0,
            azimuth_rate: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_suggest_the_other_unit_when_it_fits() {
        let limits = crate::rig::reference_rig().limits;
        let with = |h: f64, d: f64, a: f64| Command {
            hoist_length_m: h,
            drag_length_m: d,
            boom_azimuth_rad: a,
            payload: None,
        };
        let e = with(26.25, 4.6, 0.0)
            .validate(&limits)
            .expect_err("26.25 m");
        let h = e.unit_hint().expect("26.25 ft fits");
        assert_eq!(h.to_string(), "26.25ft (8.001 m)");
        let e = with(8.0, 15.1, 0.0).validate(&limits).expect_err("15.1 m");
        assert_eq!(e.unit_hint().map(|h| h.typed), Some("15.1ft".into()));
        let e = with(8.0, 4.6, 15.0).validate(&limits).expect_err("15 rad");
        assert_eq!(e.unit_hint().map(|h| h.to_string()), Some("15deg".into()));
        for c in [
            with(100.0, 4.6, 0.0),
            with(-1.0, 4.6, 0.0),
            with(f64::NAN, 4.6, 0.0),
        ] {
            let e = c.validate(&limits).expect_err("refused");
            assert_eq!(e.unit_hint(), None, "{e}");
        }
    }

    #[test]
    fn ramp_interpolates_and_holds() {
        let from = Knot {
            t_s: 2.0,
            hoist_m: 8.0,
            drag_m: 4.6,
            azimuth_rad: 0.0,
        };
        let to = Command {
            hoist_length_m: 8.0,
            drag_length_m: 4.6 - 0.1524,
            boom_azimuth_rad: 0.0,
            payload: None,
        };
        let s = Schedule::ramp(from, &to, 0.1524, 0.2);
        assert!((s.end_s() - 3.0).abs() < 1e-12);
        let mid = s.at(2.5);
        assert!((mid.knot.drag_m - (4.6 - 0.0762)).abs() < 1e-12);
        assert!((mid.drag_rate + 0.1524).abs() < 1e-12);
        assert!(s.moving(2.9) && !s.moving(3.0 + 1e-9));
        assert_eq!(s.at(10.0).drag_rate, 0.0);
        assert!((s.at(10.0).knot.drag_m - to.drag_length_m).abs() < 1e-15);
    }
}
