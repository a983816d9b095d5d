//! The node's declared parameters, one descriptor each in [`PARAMETERS`] (name, type, unit,
//! rule, and where it lives in the [`Settings`] they make up), which drives declaring,
//! reading, setting and describing them. The parameter services
//! ([`crate::node::param_services`]: `ros2 param list/get/set`, `set_parameters`,
//! `set_parameters_atomically`) apply values through [`Settings::apply`].
//!
//! When a change takes effect:
//! - `rig_file`, `preset`, `reel_speed`, `swing_speed` and `settle.*`: at once for a settle in
//!   progress (it restarts from where it is with the new values; a new rig cold-starts at its
//!   command), else on the next command;
//! - `transient_rate`, `tf_rate`, `world_frame`, `frame_prefix`: at once;
//! - `over_rating`, `tight_line_warn_margin`: from the next equilibrium on;
//! - `initial.*`, `engine`, `service_mapping` and the recording ones (`record`, `bag_directory`,
//!   `max_bag_size`, `max_bag_duration`): read-only after startup (set them with `-p` or a
//!   params file).
//!
//! Startup values: each parameter's default (from the rig given with `--rig`, or the embedded
//! reference rig), then the command line's `-p` / `--params-file` overrides for this node
//! (rclcpp's precedence, see [`crate::node::rcl`]). An integer override of a double
//! parameter is taken as that double (`-p reel_speed:=1`); rclcpp would refuse it.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use ros2_client::ParameterValue;

use crate::node::rcl::value::ParamValue;
use crate::node::settings::{OverRating, RecordingSettings, ServiceMappingChoice, Settings};
use crate::ranges::{self, show, Range};
use crate::rig::{load_rig_file, reference_rig, RigError, RigSpec};
use crate::settle::maneuver::paper_start;
use crate::settle::{find_preset, Method, SimError};

/// `tight_line_warn_margin`'s default (m): 15 cm of rope, a second or so of reeling at a
/// model's speeds.
pub const DEFAULT_TIGHT_LINE_WARN_MARGIN_M: f64 = 0.15;

/// A parameter's value type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// `double`.
    Double,
    /// `string`.
    String,
    /// `bool`.
    Bool,
    /// `integer`.
    Integer,
}

impl std::fmt::Display for ParamKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ParamKind::Double => "double",
            ParamKind::String => "string",
            ParamKind::Bool => "bool",
            ParamKind::Integer => "integer",
        })
    }
}

/// The rule a double parameter's value must keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DoubleRule {
    /// In a range of [`crate::ranges`] (speeds, tolerances, times, rates).
    In(&'static Range),
    /// Finite (lengths and angles).
    Finite,
    /// Finite and >= 0, 0 meaning no limit.
    Limit,
}

impl DoubleRule {
    fn holds(self, v: f64) -> bool {
        match self {
            DoubleRule::In(r) => r.contains(v),
            DoubleRule::Finite => v.is_finite(),
            DoubleRule::Limit => v.is_finite() && v >= 0.0,
        }
    }
}

impl std::fmt::Display for DoubleRule {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DoubleRule::In(r) => write!(f, "must be in {} {}: {}", r.bounds(), r.unit, r.reason),
            DoubleRule::Finite => f.write_str("must be finite"),
            DoubleRule::Limit => f.write_str("must be finite and >= 0 (0: no limit)"),
        }
    }
}

/// How a parameter is read from [`Settings`] and written into them, by value type. A setter
/// is only called with a value that keeps the parameter's rule, or checks the rule itself
/// (strings); on error it leaves the settings unchanged.
#[derive(Clone, Copy)]
enum Access {
    Double {
        get: fn(&Settings) -> f64,
        set: fn(&mut Settings, f64),
        rule: DoubleRule,
    },
    String {
        get: fn(&Settings) -> String,
        set: fn(&mut Settings, &'static str, &str) -> Result<(), ParamValueError>,
    },
    Bool {
        get: fn(&Settings) -> bool,
        set: fn(&mut Settings, bool),
    },
    /// A count (bytes): a negative value is refused.
    Count {
        get: fn(&Settings) -> u64,
        set: fn(&mut Settings, u64),
    },
}

/// One declared parameter: its name, type, unit, whether it is read-only after startup, what
/// it does, and how it is read from and written into [`Settings`] (with its rule).
#[derive(Clone, Copy)]
pub struct ParamDoc {
    /// Parameter name.
    pub name: &'static str,
    /// Value type.
    pub kind: ParamKind,
    /// Unit (empty when none).
    pub unit: &'static str,
    /// Whether it can only be set at startup.
    pub read_only: bool,
    /// What it does.
    pub meaning: &'static str,
    access: Access,
}

impl std::fmt::Debug for ParamDoc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParamDoc")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("unit", &self.unit)
            .field("read_only", &self.read_only)
            .field("meaning", &self.meaning)
            .finish_non_exhaustive()
    }
}

impl ParamDoc {
    /// The parameter's current value in `s`.
    pub fn get(&self, s: &Settings) -> ParameterValue {
        match self.access {
            Access::Double { get, .. } => ParameterValue::Double(get(s)),
            Access::String { get, .. } => ParameterValue::String(get(s)),
            Access::Bool { get, .. } => ParameterValue::Boolean(get(s)),
            Access::Count { get, .. } => {
                ParameterValue::Integer(i64::try_from(get(s)).unwrap_or(i64::MAX))
            }
        }
    }

    /// The rule a value must keep, in words (empty when only the type is checked).
    pub fn constraints(&self) -> String {
        match self.access {
            Access::Double { rule, .. } => rule.to_string(),
            Access::Count { .. } => "must be >= 0".to_owned(),
            Access::String { .. } | Access::Bool { .. } => String::new(),
        }
    }

    /// Checks `value` (its type, then its rule) and writes it into `s`; on error `s` is
    /// unchanged. Read-only parameters are not refused here (see [`Settings::apply`]).
    pub fn set(&self, s: &mut Settings, value: &ParameterValue) -> Result<(), ParamValueError> {
        let name = self.name;
        match (self.access, value) {
            (Access::Double { set, rule, .. }, ParameterValue::Double(v)) => {
                if !rule.holds(*v) {
                    return Err(ParamValueError::Double {
                        name,
                        value: *v,
                        unit: self.unit,
                        rule,
                    });
                }
                set(s, *v);
            }
            (Access::String { set, .. }, ParameterValue::String(v)) => set(s, name, v)?,
            (Access::Bool { set, .. }, ParameterValue::Boolean(v)) => set(s, *v),
            (Access::Count { set, .. }, ParameterValue::Integer(v)) => {
                let v = u64::try_from(*v).map_err(|_| ParamValueError::Negative {
                    name,
                    value: *v,
                    unit: self.unit,
                })?;
                set(s, v);
            }
            _ => {
                return Err(ParamValueError::WrongType {
                    name,
                    kind: self.kind,
                    value: value.clone(),
                })
            }
        }
        Ok(())
    }
}

/// A double parameter: `place` is the [`Settings`] field (through `s`) it reads and writes.
macro_rules! double {
    ($name:literal, $unit:literal, $ro:literal, $rule:expr, $meaning:literal, |$s:ident| $place:expr) => {
        ParamDoc {
            name: $name,
            kind: ParamKind::Double,
            unit: $unit,
            read_only: $ro,
            meaning: $meaning,
            access: Access::Double {
                get: |$s| $place,
                set: |$s, v| $place = v,
                rule: $rule,
            },
        }
    };
}

/// A string parameter, with its own reader and checking writer.
macro_rules! string {
    ($name:literal, $ro:literal, $meaning:literal, get: $get:expr, set: $set:expr) => {
        ParamDoc {
            name: $name,
            kind: ParamKind::String,
            unit: "",
            read_only: $ro,
            meaning: $meaning,
            access: Access::String {
                get: $get,
                set: $set,
            },
        }
    };
}

/// Every parameter the node declares (besides rclcpp's `use_sim_time`), in the
/// order they are declared, listed and applied at startup.
pub const PARAMETERS: &[ParamDoc] = &[
    string!(
        "rig_file",
        false,
        "rig file (YAML); empty: the embedded reference rig",
        get: |s| s.rig_file.clone(),
        set: |s, _, v| {
            // A preset the new rig lacks falls back to its default (reported when used).
            s.rig = load_rig(v)?;
            s.rig_file = v.to_owned();
            Ok(())
        }
    ),
    string!(
        "preset",
        false,
        "artificial-load preset (`paper`, `project`, `none`); empty: the rig's default",
        get: |s| s.preset.clone(),
        set: |s, _, v| {
            find_preset(&s.rig, (!v.is_empty()).then_some(v)).map_err(ParamValueError::Preset)?;
            s.preset = v.to_owned();
            Ok(())
        }
    ),
    double!(
        "reel_speed",
        "m/s",
        false,
        DoubleRule::In(&ranges::REEL_SPEED),
        "hoist and drag reel speed a length command moves at",
        |s| s.settle.reel_speed_m_s
    ),
    double!(
        "swing_speed",
        "rad/s",
        false,
        DoubleRule::In(&ranges::SWING_SPEED),
        "boom swing speed an azimuth command moves at",
        |s| s.settle.swing_speed_rad_s
    ),
    double!(
        "transient_rate",
        "Hz",
        false,
        DoubleRule::In(&ranges::RATE),
        "rate of `~/transient` and `/tf` while settling; 0: off",
        |s| s.transient_rate_hz
    ),
    double!(
        "tf_rate",
        "Hz",
        false,
        DoubleRule::In(&ranges::RATE),
        "rate at which the last equilibrium's `/tf` is re-sent; 0: only when it changes",
        |s| s.tf_rate_hz
    ),
    double!(
        "settle.rest_speed",
        "m/s",
        false,
        DoubleRule::In(&ranges::REST_SPEED),
        "at rest: every particle and body slower than this",
        |s| s.settle.rest_speed_m_s
    ),
    double!(
        "settle.rest_angular_rate",
        "rad/s",
        false,
        DoubleRule::In(&ranges::REST_ANGULAR_RATE),
        "at rest: every body turning slower than this",
        |s| s.settle.rest_angular_rate_rad_s
    ),
    double!(
        "settle.rest_force_residual",
        "1 (of rig weight)",
        false,
        DoubleRule::In(&ranges::REST_FORCE_RESIDUAL),
        "at rest: largest net force on any mass below this fraction of the rig weight",
        |s| s.settle.rest_force_residual
    ),
    double!(
        "settle.rest_hold",
        "s",
        false,
        DoubleRule::In(&ranges::REST_HOLD),
        "simulated time the rest conditions must hold with no artificial load",
        |s| s.settle.rest_hold_s
    ),
    double!(
        "settle.max_time",
        "s",
        false,
        DoubleRule::In(&ranges::MAX_TIME),
        "simulated time after which a settle is reported as not converged",
        |s| s.settle.max_time_s
    ),
    double!(
        "settle.max_wall",
        "s",
        false,
        DoubleRule::In(&ranges::MAX_WALL),
        "wall time after which a settle is stopped and reported as not converged",
        |s| s.max_wall_s
    ),
    string!(
        "world_frame",
        false,
        "fixed frame of poses, markers and transforms",
        get: |s| s.world_frame.clone(),
        set: |s, name, v| {
            check_frame_id(name, v, false)?;
            s.world_frame = v.to_owned();
            Ok(())
        }
    ),
    string!(
        "frame_prefix",
        false,
        "prefix of the body frame ids (`<prefix>bucket`, ...)",
        get: |s| s.frame_prefix.clone(),
        set: |s, name, v| {
            check_frame_id(name, v, true)?;
            s.frame_prefix = v.to_owned();
            Ok(())
        }
    ),
    double!(
        "initial.hoist_length",
        "m",
        true,
        DoubleRule::Finite,
        "hoist length settled at startup",
        |s| s.initial.hoist_length_m
    ),
    double!(
        "initial.drag_length",
        "m",
        true,
        DoubleRule::Finite,
        "drag length settled at startup",
        |s| s.initial.drag_length_m
    ),
    double!(
        "initial.boom_azimuth",
        "rad",
        true,
        DoubleRule::Finite,
        "boom azimuth settled at startup",
        |s| s.initial.boom_azimuth_rad
    ),
    string!(
        "engine",
        true,
        "settle method: `static` (the default: the static solve, certified at rest, milliseconds) or `dynamic` (the paper's damped RK4 settle, seconds, with its reeling transient on ~/transient)",
        get: |s| s.engine.as_str().into(),
        set: |s, _, v| {
            s.engine = v.parse::<Method>().map_err(ParamValueError::Engine)?;
            Ok(())
        }
    ),
    string!(
        "service_mapping",
        true,
        "services answer rmw_fastrtps, rmw_cyclonedds and basic clients alike; this layout \
         (`cyclone` or `enhanced`) wins for a request whose bytes fit several",
        get: |s| s.service_mapping.as_str().into(),
        set: |s, _, v| {
            s.service_mapping = ServiceMappingChoice::parse(v)?;
            Ok(())
        }
    ),
    string!(
        "over_rating",
        false,
        "a command whose equilibrium puts a segment past its rated load: `refuse` (the default: \
         refused like an unreachable one, naming the segment, its load and its rating) or `warn` \
         (accepted; the tight-line diagnostics go ERROR and /rosout warns)",
        get: |s| s.over_rating.as_str().into(),
        set: |s, _, v| {
            s.over_rating = v.parse::<OverRating>().ok().ok_or_else(|| ParamValueError::OverRating {
                value: v.to_owned(),
            })?;
            Ok(())
        }
    ),
    double!(
        "tight_line_warn_margin",
        "m",
        false,
        DoubleRule::In(&ranges::TIGHT_LINE_WARN_MARGIN),
        "the tight-line diagnostics go WARN when the smaller margin to a rated load (reeling \
         the drag or the hoist rope in) is below this; 0: only the load factor warns",
        |s| s.tight_line_warn_margin_m
    ),
    ParamDoc {
        name: "record",
        kind: ParamKind::Bool,
        unit: "",
        read_only: true,
        meaning: "record every message received and published to an MCAP bag",
        access: Access::Bool {
            get: |s| s.recording.record,
            set: |s, v| s.recording.record = v,
        },
    },
    string!(
        "bag_directory",
        true,
        "directory of the bag files (created if missing)",
        get: |s| s.recording.bag_directory.clone(),
        set: |s, name, v| {
            if v.is_empty() {
                return Err(ParamValueError::EmptyBagDirectory { name });
            }
            s.recording.bag_directory = v.to_owned();
            Ok(())
        }
    ),
    ParamDoc {
        name: "max_bag_size",
        kind: ParamKind::Integer,
        unit: "bytes",
        read_only: true,
        meaning: "roll over to a new bag file at this size; 0: no limit",
        access: Access::Count {
            get: |s| s.recording.max_bag_size_bytes,
            set: |s, v| s.recording.max_bag_size_bytes = v,
        },
    },
    double!(
        "max_bag_duration",
        "s",
        true,
        DoubleRule::Limit,
        "roll over to a new bag file once one spans this long; 0: no limit",
        |s| s.recording.max_bag_duration_s
    ),
];

/// Looks a parameter up by name.
pub fn param_doc(name: &str) -> Option<&'static ParamDoc> {
    PARAMETERS.iter().find(|p| p.name == name)
}

/// When a value is applied: at startup (read-only parameters may be set) or at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamPhase {
    /// Declaring the parameters.
    Startup,
    /// Through the parameter services.
    Runtime,
}

/// Why a parameter value was refused (the text goes back to `ros2 param set` as the reason).
#[derive(Debug, thiserror::Error)]
pub enum ParamValueError {
    /// No declared parameter has that name.
    #[error("'{name}' is not a parameter of this node")]
    NotAParameter {
        /// The name asked for.
        name: String,
    },
    /// A read-only parameter set at run time.
    #[error("parameter '{name}' is read-only after startup (set it with `--ros-args -p {name}:=...` or a params file)")]
    ReadOnly {
        /// The parameter.
        name: &'static str,
    },
    /// A value of another type than the parameter's.
    #[error("parameter '{name}' is a {kind}, got {value:?}")]
    WrongType {
        /// The parameter.
        name: &'static str,
        /// Its type.
        kind: ParamKind,
        /// The value given.
        value: ParameterValue,
    },
    /// A double that breaks its parameter's rule.
    #[error("parameter '{name}' = {} {unit}: {rule}", show(*.value))]
    Double {
        /// The parameter.
        name: &'static str,
        /// The value given, in `unit`.
        value: f64,
        /// The parameter's unit.
        unit: &'static str,
        /// The rule it breaks.
        rule: DoubleRule,
    },
    /// A negative count.
    #[error("parameter '{name}' = {value} {unit}: must be >= 0 (0: no limit)")]
    Negative {
        /// The parameter.
        name: &'static str,
        /// The value given, in `unit`.
        value: i64,
        /// The parameter's unit.
        unit: &'static str,
    },
    /// A rig file that cannot be loaded.
    #[error("{0}")]
    Rig(#[from] RigError),
    /// A preset the rig does not have.
    #[error("parameter 'preset': {0}")]
    Preset(#[source] SimError),
    /// An empty world frame.
    #[error("parameter '{name}' must not be empty")]
    EmptyFrame {
        /// The parameter.
        name: &'static str,
    },
    /// A frame id longer than [`MAX_FRAME_ID_BYTES`].
    #[error("parameter '{name}' is {bytes} bytes long; a frame id may have at most {MAX_FRAME_ID_BYTES}")]
    FrameTooLong {
        /// The parameter.
        name: &'static str,
        /// Its length (bytes).
        bytes: usize,
    },
    /// A frame id with a leading `/`.
    #[error("parameter '{name}' = '{value}': tf2 frame ids must not start with '/'")]
    FrameSlash {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: String,
    },
    /// A frame id with white space or a control character.
    #[error(
        "parameter '{name}' = '{value}': white space or control character {ch:?} in a frame id"
    )]
    FrameChar {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: String,
        /// The first offending character.
        ch: char,
    },
    /// An unknown settle method.
    #[error("parameter 'engine' = {0}")]
    Engine(crate::settle::UnknownMethod),
    /// An unknown over-rating policy.
    #[error("parameter 'over_rating' = '{value}': must be 'refuse' or 'warn'")]
    OverRating {
        /// The value given.
        value: String,
    },
    /// An unknown service mapping.
    #[error("parameter 'service_mapping' = '{value}': must be 'cyclone' or 'enhanced'")]
    ServiceMapping {
        /// The value given.
        value: String,
    },
    /// An empty bag directory.
    #[error("parameter '{name}' must not be empty (use `record:=false` to record nothing)")]
    EmptyBagDirectory {
        /// The parameter.
        name: &'static str,
    },
}

/// Why the startup parameters could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    /// A value that breaks the parameter's rule.
    #[error("parameter '{name}': {source}")]
    Invalid {
        /// The parameter.
        name: String,
        /// What is wrong.
        source: ParamValueError,
    },
    /// A `rig_file` override that is not a string.
    #[error("parameter 'rig_file': is a string parameter, got {value:?}")]
    RigFileType {
        /// The value given.
        value: ParameterValue,
    },
}

impl Settings {
    /// The defaults for a rig (the embedded reference rig when `rig_file` is empty).
    pub fn defaults(rig_file: &str) -> Result<Settings, ParamsError> {
        let rig = load_rig(rig_file).map_err(|e| ParamsError::Invalid {
            name: "rig_file".into(),
            source: e.into(),
        })?;
        Ok(Settings {
            rig_file: rig_file.to_owned(),
            settle: rig.settle,
            rig,
            preset: String::new(),
            max_wall_s: ranges::DEFAULT_MAX_WALL_S,
            transient_rate_hz: 20.0,
            tf_rate_hz: 10.0,
            world_frame: "world".into(),
            frame_prefix: String::new(),
            initial: paper_start(),
            engine: Method::Static,
            service_mapping: ServiceMappingChoice::Cyclone,
            over_rating: OverRating::Refuse,
            tight_line_warn_margin_m: DEFAULT_TIGHT_LINE_WARN_MARGIN_M,
            recording: RecordingSettings::default(),
            settle_generation: 0,
        })
    }

    /// The current value of a declared parameter.
    pub fn get(&self, name: &str) -> Option<ParameterValue> {
        param_doc(name).map(|doc| doc.get(self))
    }

    /// Applies one value, checking its rule. On error `self` is unchanged.
    pub fn apply(
        &mut self,
        name: &str,
        value: &ParameterValue,
        phase: ParamPhase,
    ) -> Result<(), ParamValueError> {
        let doc = param_doc(name).ok_or_else(|| ParamValueError::NotAParameter {
            name: name.to_owned(),
        })?;
        if doc.read_only && phase == ParamPhase::Runtime {
            return Err(ParamValueError::ReadOnly { name: doc.name });
        }
        doc.set(self, value)?;
        if phase == ParamPhase::Runtime && shapes_a_settle(doc.name) {
            self.settle_generation += 1;
        }
        Ok(())
    }
}

/// Whether a parameter is one a settle is made with (a change restarts a settle in progress).
fn shapes_a_settle(name: &str) -> bool {
    matches!(name, "rig_file" | "preset" | "reel_speed" | "swing_speed")
        || (name.starts_with("settle.") && name != "settle.max_wall")
}

impl ServiceMappingChoice {
    /// From the parameter's spelling.
    pub fn parse(v: &str) -> Result<ServiceMappingChoice, ParamValueError> {
        match v {
            "cyclone" => Ok(ServiceMappingChoice::Cyclone),
            "enhanced" => Ok(ServiceMappingChoice::Enhanced),
            other => Err(ParamValueError::ServiceMapping {
                value: other.to_owned(),
            }),
        }
    }
}

/// tf2 frame ids: no leading '/', no white space; the world frame must not be empty.
/// Longest frame id or prefix (bytes): tf2 and viewers show frame ids as labels; 100,000
/// characters were accepted once and sent in every transform.
pub const MAX_FRAME_ID_BYTES: usize = 256;

fn check_frame_id(name: &'static str, v: &str, may_be_empty: bool) -> Result<(), ParamValueError> {
    if v.is_empty() && !may_be_empty {
        return Err(ParamValueError::EmptyFrame { name });
    }
    if v.len() > MAX_FRAME_ID_BYTES {
        return Err(ParamValueError::FrameTooLong {
            name,
            bytes: v.len(),
        });
    }
    if v.starts_with('/') {
        return Err(ParamValueError::FrameSlash {
            name,
            value: v.to_owned(),
        });
    }
    if let Some(ch) = v.chars().find(|c| c.is_whitespace() || c.is_control()) {
        return Err(ParamValueError::FrameChar {
            name,
            value: v.to_owned(),
            ch,
        });
    }
    Ok(())
}

/// Loads a rig file (empty: the embedded reference rig). The node publishes the bucket's pose,
/// so a rig with no bodies is refused.
pub fn load_rig(rig_file: &str) -> Result<Arc<RigSpec>, RigError> {
    if rig_file.is_empty() {
        return Ok(Arc::new(reference_rig()));
    }
    let rig = load_rig_file(Path::new(rig_file))?;
    rig.require_bucket("the node")?;
    Ok(Arc::new(rig))
}

/// The startup settings: defaults for `rig_file` (from `--rig`, or the embedded rig), then the
/// command line's overrides in [`PARAMETERS`] order, `rig_file` first. Returns the settings and
/// the overrides that name no parameter of this node (rclcpp keeps those unused; we report them).
pub fn startup_settings(
    cli_rig_file: Option<&str>,
    cli_preset: Option<&str>,
    overrides: &BTreeMap<String, ParamValue>,
) -> Result<(Settings, Vec<String>), ParamsError> {
    let ros = |name: &str| -> Result<Option<ParameterValue>, ParamsError> {
        let Some(v) = overrides.get(name) else {
            return Ok(None);
        };
        let doc = param_doc(name).map(|d| d.kind);
        let value: ParameterValue = match (doc, v) {
            (Some(ParamKind::Double), ParamValue::Integer(i)) => ParameterValue::Double(*i as f64),
            _ => v.clone().into(),
        };
        Ok(Some(value))
    };
    let invalid = |name: &str, source: ParamValueError| ParamsError::Invalid {
        name: name.into(),
        source,
    };
    let rig_file = match ros("rig_file")? {
        Some(ParameterValue::String(s)) => s,
        Some(value) => return Err(ParamsError::RigFileType { value }),
        None => cli_rig_file.unwrap_or_default().to_owned(),
    };
    let mut s = Settings::defaults(&rig_file)?;
    if let Some(p) = cli_preset {
        s.apply(
            "preset",
            &ParameterValue::String(p.into()),
            ParamPhase::Startup,
        )
        .map_err(|r| invalid("preset", r))?;
    }
    for doc in PARAMETERS.iter().filter(|d| d.name != "rig_file") {
        if let Some(v) = ros(doc.name)? {
            s.apply(doc.name, &v, ParamPhase::Startup)
                .map_err(|r| invalid(doc.name, r))?;
        }
    }
    let unknown = overrides
        .keys()
        .filter(|k| param_doc(k).is_none() && k.as_str() != "use_sim_time")
        .cloned()
        .collect();
    Ok((s, unknown))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_come_from_the_rig() {
        let s = Settings::defaults("").expect("embedded rig");
        assert_eq!(s.settle, s.rig.settle);
        assert_eq!(s.get("transient_rate"), Some(ParameterValue::Double(20.0)));
        assert_eq!(
            s.get("world_frame"),
            Some(ParameterValue::String("world".into()))
        );
        for p in PARAMETERS {
            assert!(s.get(p.name).is_some(), "{}", p.name);
        }
    }

    #[test]
    fn every_parameter_reads_back_what_it_writes_in_its_declared_type() {
        let mut s = Settings::defaults("").expect("embedded rig");
        for p in PARAMETERS {
            let v = p.get(&s);
            let kind = match v {
                ParameterValue::Double(_) => ParamKind::Double,
                ParameterValue::String(_) => ParamKind::String,
                ParameterValue::Boolean(_) => ParamKind::Bool,
                ParameterValue::Integer(_) => ParamKind::Integer,
                _ => panic!("{}: {v:?}", p.name),
            };
            assert_eq!(kind, p.kind, "{}", p.name);
            p.set(&mut s, &v)
                .unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(p.get(&s), v, "{}", p.name);
        }
    }

    #[test]
    fn refusals_read_as_they_always_did() {
        let mut s = Settings::defaults("").expect("embedded rig");
        let mut refused = |name: &str, v: ParameterValue| {
            s.apply(name, &v, ParamPhase::Runtime)
                .expect_err(name)
                .to_string()
        };
        assert_eq!(
            refused("reel_speed", ParameterValue::Double(-1.0)),
            "parameter 'reel_speed' = -1 m/s: must be in [0.001, 10] m/s: below 1 mm/s a metre \
             of rope takes over a quarter of an hour to reel; no dragline drum reels faster \
             than 10 m/s"
        );
        assert_eq!(
            refused("tf_rate", ParameterValue::Double(2000.0)),
            "parameter 'tf_rate' = 2000 Hz: must be in 0 or [0.01, 1000] Hz: 0 switches it off; \
             below 0.01 Hz a message comes less than once a minute (5e-324 Hz made the period \
             overflow); above 1 kHz no viewer keeps up"
        );
        assert_eq!(
            refused("settle.rest_hold", ParameterValue::Double(-1.0)),
            "parameter 'settle.rest_hold' = -1 s: must be in 0 or [0.001, 10] s: 0 checks rest on \
             one RK4 step (the chart's quick check); otherwise under 1 ms is a few RK4 steps, too \
             short to show rest; the slowest pendulum mode of a rig swings in a few seconds"
        );
        assert_eq!(
            refused("reel_speed", ParameterValue::Integer(1)),
            "parameter 'reel_speed' is a double, got Integer(1)"
        );
        assert_eq!(
            refused("nope", ParameterValue::Integer(1)),
            "'nope' is not a parameter of this node"
        );
        assert_eq!(
            refused("world_frame", ParameterValue::String("a b".into())),
            "parameter 'world_frame' = 'a b': white space or control character ' ' in a frame id"
        );
        assert_eq!(
            refused("engine", ParameterValue::String("x".into())),
            "parameter 'engine' is read-only after startup (set it with `--ros-args -p engine:=...` or a params file)"
        );
        let mut s = Settings::defaults("").expect("embedded rig");
        let mut at_startup = |name: &str, v: ParameterValue| {
            s.apply(name, &v, ParamPhase::Startup)
                .expect_err(name)
                .to_string()
        };
        assert_eq!(
            at_startup("max_bag_size", ParameterValue::Integer(-1)),
            "parameter 'max_bag_size' = -1 bytes: must be >= 0 (0: no limit)"
        );
        assert_eq!(
            at_startup("max_bag_duration", ParameterValue::Double(-0.5)),
            "parameter 'max_bag_duration' = -0.5 s: must be finite and >= 0 (0: no limit)"
        );
        assert_eq!(
            at_startup("service_mapping", ParameterValue::String("x".into())),
            "parameter 'service_mapping' = 'x': must be 'cyclone' or 'enhanced'"
        );
    }

    #[test]
    fn extreme_values_of_every_double_parameter_are_refused_and_shown_short() {
        let mut s = Settings::defaults("").expect("embedded rig");
        let before = s.settle;
        for name in [
            "reel_speed",
            "swing_speed",
            "settle.rest_speed",
            "settle.rest_angular_rate",
            "settle.rest_force_residual",
            "settle.rest_hold",
            "settle.max_time",
        ] {
            for v in [5e-324, 1e308, -1.0, 0.0, f64::NAN, f64::INFINITY] {
                if v == 0.0 && name == "settle.rest_hold" {
                    continue; // 0: a one-step rest check
                }
                let e = s
                    .apply(name, &ParameterValue::Double(v), ParamPhase::Runtime)
                    .expect_err(name)
                    .to_string();
                assert!(
                    e.contains(name) && e.contains("must be in ") && e.len() < 400,
                    "{e}"
                );
            }
        }
        for name in ["transient_rate", "tf_rate"] {
            for v in [5e-324, 1e308, -1.0, 2000.0, f64::NAN, f64::INFINITY] {
                let e = s
                    .apply(name, &ParameterValue::Double(v), ParamPhase::Runtime)
                    .expect_err(name)
                    .to_string();
                assert!(e.contains("must be in 0 or [0.01, 1000] Hz"), "{e}");
            }
            s.apply(name, &ParameterValue::Double(0.0), ParamPhase::Runtime)
                .expect("0: off");
        }
        assert_eq!(s.settle, before);
        let long = "x".repeat(100_000);
        let e = s
            .apply(
                "frame_prefix",
                &ParameterValue::String(long),
                ParamPhase::Runtime,
            )
            .expect_err("a 100,000-byte prefix")
            .to_string();
        assert!(
            e.contains("100000 bytes") && e.contains("at most 256"),
            "{e}"
        );
    }

    #[test]
    fn rules_are_checked_and_leave_settings_unchanged() {
        let mut s = Settings::defaults("").expect("embedded rig");
        let before = s.settle;
        let e = s
            .apply(
                "reel_speed",
                &ParameterValue::Double(-1.0),
                ParamPhase::Runtime,
            )
            .expect_err("negative speed")
            .to_string();
        assert!(e.contains("reel_speed") && e.contains("[0.001, 10]"), "{e}");
        assert!(s
            .apply(
                "reel_speed",
                &ParameterValue::Integer(1),
                ParamPhase::Runtime
            )
            .is_err());
        assert_eq!(s.settle, before);
        assert!(s
            .apply(
                "preset",
                &ParameterValue::String("nope".into()),
                ParamPhase::Runtime
            )
            .expect_err("unknown preset")
            .to_string()
            .contains("nope"));
        assert!(s
            .apply(
                "initial.hoist_length",
                &ParameterValue::Double(8.0),
                ParamPhase::Runtime
            )
            .expect_err("read-only")
            .to_string()
            .contains("read-only"));
        assert!(s
            .apply(
                "world_frame",
                &ParameterValue::String("/world".into()),
                ParamPhase::Runtime
            )
            .is_err());
        assert!(s
            .apply(
                "rig_file",
                &ParameterValue::String("/no/such/rig.yaml".into()),
                ParamPhase::Runtime
            )
            .expect_err("missing file")
            .to_string()
            .contains("/no/such/rig.yaml"));
        s.apply(
            "preset",
            &ParameterValue::String("paper".into()),
            ParamPhase::Runtime,
        )
        .expect("paper preset exists");
        assert_eq!(s.preset_name(), Some("paper"));
    }

    #[test]
    fn startup_overrides_are_typed_like_rclcpp_but_take_integers_for_doubles() {
        let mut o = BTreeMap::new();
        o.insert("reel_speed".to_string(), ParamValue::Integer(1));
        o.insert("transient_rate".to_string(), ParamValue::Double(5.0));
        o.insert("frame_prefix".to_string(), ParamValue::String("d1/".into()));
        o.insert("not_ours".to_string(), ParamValue::Bool(true));
        let (s, unknown) = startup_settings(None, Some("paper"), &o).expect("valid");
        assert_eq!(s.settle.reel_speed_m_s, 1.0);
        assert_eq!(s.transient_rate_hz, 5.0);
        assert_eq!(s.body_frame("bucket"), "d1/bucket");
        assert_eq!(s.preset, "paper");
        assert_eq!(unknown, vec!["not_ours".to_string()]);
        o.insert("world_frame".to_string(), ParamValue::Integer(3));
        assert!(startup_settings(None, None, &o).is_err());
    }

    #[test]
    fn recording_parameters_default_on_and_check_their_rules() {
        let (s, _) = startup_settings(None, None, &BTreeMap::new()).expect("defaults");
        assert_eq!(s.recording, RecordingSettings::default());
        assert!(s.recording.record);
        assert_eq!(s.recording.bag_directory, "./bags/");
        let mut o = BTreeMap::new();
        o.insert("record".to_string(), ParamValue::Bool(false));
        o.insert(
            "bag_directory".to_string(),
            ParamValue::String("/tmp/b".into()),
        );
        o.insert("max_bag_size".to_string(), ParamValue::Integer(4096));
        o.insert("max_bag_duration".to_string(), ParamValue::Integer(2));
        let (s, unknown) = startup_settings(None, None, &o).expect("valid");
        assert!(unknown.is_empty());
        assert_eq!(
            s.recording,
            RecordingSettings {
                record: false,
                bag_directory: "/tmp/b".into(),
                max_bag_size_bytes: 4096,
                max_bag_duration_s: 2.0,
            }
        );
        for (name, bad) in [
            ("max_bag_size", ParamValue::Integer(-1)),
            ("max_bag_duration", ParamValue::Double(-0.5)),
            ("bag_directory", ParamValue::String(String::new())),
            ("record", ParamValue::String("yes please".into())),
        ] {
            let mut o = BTreeMap::new();
            o.insert(name.to_string(), bad);
            let e = startup_settings(None, None, &o)
                .expect_err(name)
                .to_string();
            assert!(e.contains(name), "{e}");
        }
        let mut s = s;
        assert!(s
            .apply(
                "record",
                &ParameterValue::Boolean(true),
                ParamPhase::Runtime
            )
            .expect_err("read-only")
            .to_string()
            .contains("read-only"));
    }
}
