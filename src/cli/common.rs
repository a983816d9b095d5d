//! Options every engine subcommand shares: the rig, the preset, the settle tolerances.

use super::units::parse_length;
use super::Failure;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use dragline::ranges::{
    Range, MAX_TIME, REST_ANGULAR_RATE, REST_FORCE_RESIDUAL, REST_HOLD, REST_SPEED,
};
use dragline::rig::{load_rig_file, reference_rig, ArtificialPreset, Payload, RigSpec};
use dragline::settle::{find_preset, CommandError, Method};
use std::path::{Path, PathBuf};

/// The text typed for each command flag, to word a refused command in the user's terms.
pub struct TypedCommand<'a> {
    /// `--hoist` as typed (one length, or a list or range for `chart`).
    pub hoist: &'a str,
    /// `--drag` as typed.
    pub drag: &'a str,
    /// `--azimuth` as typed.
    pub azimuth: &'a str,
    pub payload: &'a PayloadArgs,
}

impl TypedCommand<'_> {
    /// `e` worded with the flag that set the refused value, as typed (see `CommandError::worded`).
    pub fn refused(&self, e: &CommandError) -> String {
        let (flag, text) = match e.field {
            "hoist_length" => ("--hoist", Some(self.hoist)),
            "drag_length" => ("--drag", Some(self.drag)),
            "boom_azimuth" => ("--azimuth", Some(self.azimuth)),
            "payload_mass" => ("--payload-mass", None),
            _ => ("--payload-cg", self.payload.payload_cg.as_deref()),
        };
        let typed = match text {
            Some(t) => value_as_typed(t, e.value),
            // A plain number (kg): clap parsed it, so it was typed bare.
            None => Some(e.value.to_string()),
        };
        e.worded(flag, typed.as_deref())
    }
}

/// What the user typed for `value` in a flag's text `t`: all of it for a single value, the
/// number itself in a list or range of bare numbers, unknown in a list with units.
fn value_as_typed(t: &str, value: f64) -> Option<String> {
    let parts: Vec<&str> = t.split([',', ':']).collect();
    if parts.len() == 1 {
        Some(t.trim().to_string())
    } else if parts.iter().all(|p| p.trim().parse::<f64>().is_ok()) {
        Some(value.to_string())
    } else {
        None
    }
}

/// A `--rig FILE`, its errors starting with the path as given: `--rig README.md: not valid
/// YAML at line 4, column 1: ...`.
pub fn load_rig_arg(path: &Path) -> Result<RigSpec, Failure> {
    load_rig_file(path)
        .map_err(|e| Failure::input(format!("--rig {}: {}", path.display(), e.problem())))
}

/// `--preset`'s help, listing the presets of the embedded rig as the code has them.
fn preset_help() -> String {
    let rig = reference_rig();
    let names: Vec<&str> = rig.presets.iter().map(|p| p.name.as_str()).collect();
    format!(
        "Artificial-load preset: a name from the rig file (the embedded rig has {}; default {}) or `none`",
        names.join(", "),
        rig.presets[rig.default_preset].name
    )
}

/// `--method`: a [`Method`] by name, its values listed in the help and in the error for a bad
/// one as clap lists an enum's.
pub fn method_parser() -> impl TypedValueParser<Value = Method> {
    PossibleValuesParser::new(Method::ALL.map(Method::as_str))
        .try_map(|name| name.parse::<Method>())
}

#[derive(Debug, Args, Clone)]
pub struct RigArgs {
    /// Rig file (dragline-rig/1 YAML, SI units); the embedded reference rig if omitted.
    #[arg(long, value_name = "FILE")]
    pub rig: Option<PathBuf>,
    #[arg(long, value_name = "NAME", help = preset_help())]
    pub preset: Option<String>,
    /// Rest: every speed below this (m/s) [rig file: settle.rest_speed].
    #[arg(long, value_name = "M_S")]
    pub rest_speed: Option<f64>,
    /// Rest: every angular rate below this (rad/s) [settle.rest_angular_rate].
    #[arg(long, value_name = "RAD_S")]
    pub rest_angular_rate: Option<f64>,
    /// Rest: largest net force on any mass below this fraction of the rig weight
    /// [settle.rest_force_residual].
    #[arg(long, value_name = "FRACTION")]
    pub rest_residual: Option<f64>,
    /// Rest: how long the above must hold with f_T = 0 (s) [settle.rest_hold].
    #[arg(long, value_name = "S")]
    pub rest_hold: Option<f64>,
    /// Give up after this much simulated time (s) [settle.max_time].
    #[arg(long, value_name = "S")]
    pub max_time: Option<f64>,
}

/// `--name`'s value checked against its range (the error names the flag).
pub fn checked(name: &str, v: f64, range: Range) -> Result<f64, Failure> {
    range
        .check(v)
        .map_err(|e| Failure::input(format!("--{name} {e}")))
}

/// `--name`'s value, if given, checked against its range (the error names the flag).
pub fn in_range(name: &str, v: Option<f64>, range: Range) -> Result<Option<f64>, Failure> {
    v.map(|x| checked(name, x, range)).transpose()
}

/// [`in_range`] into `slot`, when given.
fn set_in_range(name: &str, v: Option<f64>, range: Range, slot: &mut f64) -> Result<(), Failure> {
    if let Some(x) = in_range(name, v, range)? {
        *slot = x;
    }
    Ok(())
}

impl RigArgs {
    /// The rig (file or embedded) with the flags applied, and the chosen preset.
    pub fn load(&self) -> Result<(RigSpec, ArtificialPreset), Failure> {
        let mut rig = match &self.rig {
            Some(p) => load_rig_arg(p)?,
            None => reference_rig(),
        };
        let s = &mut rig.settle;
        set_in_range(
            "rest-speed",
            self.rest_speed,
            REST_SPEED,
            &mut s.rest_speed_m_s,
        )?;
        set_in_range(
            "rest-angular-rate",
            self.rest_angular_rate,
            REST_ANGULAR_RATE,
            &mut s.rest_angular_rate_rad_s,
        )?;
        set_in_range(
            "rest-residual",
            self.rest_residual,
            REST_FORCE_RESIDUAL,
            &mut s.rest_force_residual,
        )?;
        set_in_range("rest-hold", self.rest_hold, REST_HOLD, &mut s.rest_hold_s)?;
        set_in_range("max-time", self.max_time, MAX_TIME, &mut s.max_time_s)?;
        let preset =
            find_preset(&rig, self.preset.as_deref()).map_err(|e| Failure::input(e.to_string()))?;
        Ok((rig, preset))
    }

    /// [`RigArgs::load`] for a subcommand that reports the bucket (`what`, e.g. `dragline
    /// chart`): a rig with no bodies is refused.
    pub fn load_dragline(&self, what: &str) -> Result<(RigSpec, ArtificialPreset), Failure> {
        let (rig, preset) = self.load()?;
        rig.require_bucket(what)
            .map_err(|e| Failure::input(format!("--rig {}: {}", self.source(), e.problem())))?;
        Ok((rig, preset))
    }

    /// A short name of the rig's source, for output.
    pub fn source(&self) -> String {
        match &self.rig {
            Some(p) => p.display().to_string(),
            None => "embedded reference rig".into(),
        }
    }
}

/// Payload options.
#[derive(Debug, Args, Clone)]
pub struct PayloadArgs {
    /// Payload mass in the bucket (kg); the rig file's payload if omitted.
    #[arg(long, value_name = "KG")]
    pub payload_mass: Option<f64>,
    /// Payload CG in the bucket frame, `x,y,z` (m; `ft` suffix accepted on each).
    #[arg(long, value_name = "X,Y,Z", requires = "payload_mass")]
    pub payload_cg: Option<String>,
}

impl PayloadArgs {
    pub fn payload(&self, rig: &RigSpec) -> Result<Option<Payload>, Failure> {
        let Some(mass_kg) = self.payload_mass else {
            return Ok(None);
        };
        let cg_m = match &self.payload_cg {
            None => rig.payload.cg_m,
            Some(s) => {
                let v: Vec<f64> = s
                    .split(',')
                    .map(parse_length)
                    .collect::<Result<_, _>>()
                    .map_err(|e| Failure::input(format!("--payload-cg: {e}")))?;
                if v.len() != 3 {
                    return Err(Failure::input(format!(
                        "--payload-cg `{s}`: give three numbers x,y,z"
                    )));
                }
                nalgebra::Vector3::new(v[0], v[1], v[2])
            }
        };
        Ok(Some(Payload { mass_kg, cg_m }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_value_is_quoted_as_typed_where_the_text_says_it() {
        assert_eq!(value_as_typed(" 26.25 ", 26.25), Some("26.25".into()));
        assert_eq!(value_as_typed("26.25ft", 8.001), Some("26.25ft".into()));
        assert_eq!(value_as_typed("8,8.7,26.25", 26.25), Some("26.25".into()));
        assert_eq!(value_as_typed("11:15:0.5", 11.0), Some("11".into()));
        assert_eq!(value_as_typed("31ft,100ft", 30.48), None);
    }
}
