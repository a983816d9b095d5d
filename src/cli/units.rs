//! Length arguments: metres by default, feet with an `ft` suffix (`26.25ft`), printed in metres.
//! The parsing itself lives in the library (`dragline::units`), shared with the measured-pose reader.

pub use dragline::units::{parse_angle, parse_length, FT};

use dragline::chart::Lengths;
use dragline::units::ParseUnitError;

/// A number from the command line in SI, with the text as typed (for messages: the value as the
/// user wrote it, and whether it carried a unit).
#[derive(Debug, Clone, PartialEq)]
pub struct Typed<T> {
    /// The value in SI (m, rad).
    pub si: T,
    /// The text as given.
    pub text: String,
}

/// A length flag: [`parse_length`], keeping the text.
pub fn length_arg(s: &str) -> Result<Typed<f64>, ParseUnitError> {
    Ok(Typed {
        si: parse_length(s)?,
        text: s.to_string(),
    })
}

/// An angle flag: [`parse_angle`], keeping the text.
pub fn angle_arg(s: &str) -> Result<Typed<f64>, ParseUnitError> {
    Ok(Typed {
        si: parse_angle(s)?,
        text: s.to_string(),
    })
}

/// A list or range of lengths: [`parse_lengths`], keeping the text.
pub fn lengths_arg(s: &str) -> Result<Typed<Lengths>, LengthsError> {
    Ok(Typed {
        si: parse_lengths(s)?,
        text: s.to_string(),
    })
}

/// A `--hoist`/`--drag` set that is neither a list nor a range of lengths.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LengthsError {
    /// Nothing given.
    #[error("empty: give a list `8.0,8.7,9.3` or a range `start:end:step`")]
    Empty,
    /// A range with other than three parts.
    #[error(
        "`{text}` is not a range: write `start:end:step` (three lengths, e.g. `11ft:15ft:0.25ft`)"
    )]
    NotRange {
        /// The text as given.
        text: String,
    },
    /// A list with an empty entry (`1,,2`).
    #[error("`{text}` has an empty entry: write `8.0,8.7,9.3`")]
    EmptyEntry {
        /// The text as given.
        text: String,
    },
    /// One entry is not a length.
    #[error(transparent)]
    Length(#[from] ParseUnitError),
}

/// Parse a set of lengths: a list `8.0,8.7,9.3` or a range `start:end:step`, every length in
/// metres or with a unit (`11ft:15ft:0.25ft`). The range is expanded by `Lengths::expand`.
pub fn parse_lengths(s: &str) -> Result<Lengths, LengthsError> {
    let t = s.trim();
    if t.is_empty() {
        return Err(LengthsError::Empty);
    }
    if t.contains(':') {
        let parts: Vec<&str> = t.split(':').collect();
        let [start, end, step] = parts.as_slice() else {
            return Err(LengthsError::NotRange {
                text: s.to_string(),
            });
        };
        return Ok(Lengths::Range {
            start_m: parse_length(start)?,
            end_m: parse_length(end)?,
            step_m: parse_length(step)?,
        });
    }
    let lengths_m = t
        .split(',')
        .map(|p| {
            if p.trim().is_empty() {
                Err(LengthsError::EmptyEntry {
                    text: s.to_string(),
                })
            } else {
                Ok(parse_length(p)?)
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(Lengths::List { lengths_m })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_and_ranges() {
        assert_eq!(
            parse_lengths("8.0, 8.7,9.3"),
            Ok(Lengths::List {
                lengths_m: vec![8.0, 8.7, 9.3]
            })
        );
        let r = parse_lengths("11ft:15ft:0.25ft");
        assert!(matches!(r, Ok(Lengths::Range { step_m, .. }) if (step_m - 0.0762).abs() < 1e-12));
        assert!(parse_lengths("").is_err());
        assert!(parse_lengths("1:2").is_err());
        assert!(parse_lengths("1,,2").is_err());
        assert!(parse_lengths("1:2:0.1x").is_err());
    }

    #[test]
    fn typed_values_keep_the_text() {
        let t = length_arg("26.25ft").expect("a length");
        assert!((t.si - 8.001).abs() < 1e-12 && t.text == "26.25ft", "{t:?}");
        assert_eq!(angle_arg("15deg").map(|t| t.text), Ok("15deg".to_string()));
        assert_eq!(
            lengths_arg("8,8.7").map(|t| t.text),
            Ok("8,8.7".to_string())
        );
        assert!(length_arg("eight").is_err());
    }
}
