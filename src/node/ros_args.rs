//! The ROS 2 command line (`--ros-args … [--]`), parsed the way rcl and rclcpp parse it.
//!
//! Spec: the ROS 2 design article "ROS command line arguments", checked against rcl's
//! `arguments.c`, `remap.c` and `rcl_yaml_param_parser`, and rclcpp's parameter override
//! resolution.
//!
//! - [`split_ros_args`] separates the user's own arguments (for clap) from the ROS ones: every
//!   `--ros-args` opens a block that `--` or the end of argv closes; there may be several.
//! - [`RosArgs::parse`] reads the ROS arguments: `-r/--remap [node:]from:=to` (with `__node:=`,
//!   `__ns:=`, and the `rostopic://` / `rosservice://` scopes), `-p/--param [node:]name:=value`
//!   (value typed as rcl types YAML scalars), `--params-file FILE`, `--log-level [name:=]level`,
//!   `-e/--enclave`, `--log-config-file`, `--log-file-name` and the `--enable-*/--disable-*` log
//!   switches. Anything else inside a `--ros-args` block is an error naming it, as rclcpp's
//!   `UnknownROSArgsError` is.
//! - [`RosArgs::parameter_overrides`] resolves the parameter assignments for one node.
//!
//! Precedence, as the design article states it:
//! - Remap rules: the first matching rule in command-line order wins; node-specific rules do not
//!   beat global ones (see [`crate::node::names::NameResolver`]).
//! - Parameters: `--params-file` and `-p` are applied left to right, later assignments win;
//!   assignments that name the node exactly beat wildcard ones (`/**`, `/*`, and `-p` without a
//!   node prefix) wherever they appear. (rclcpp since Humble merges node entries in the order they
//!   first appear instead, which differs only when a wildcard entry first appears after an exact
//!   one; we follow the documented rule.)
//! - A params-file node key without a leading `/` is taken from the root namespace, as rcl does:
//!   `dragline_equilibrium:` matches only `/dragline_equilibrium`; write
//!   `/dragline/dragline_equilibrium:` or `/**:` for a node in `/dragline`. Likewise `-p node:x:=1`
//!   targets `/node`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::TScalarStyle;

use crate::node::names::{self, NameError, NameResolver};

/// Problems in the ROS part of the command line, each naming the argument and the problem.
#[derive(Debug, thiserror::Error)]
pub enum RosArgsError {
    /// A flag that takes a value was last in its block.
    #[error("ROS argument '{flag}' needs a value after it")]
    MissingValue {
        /// The flag.
        flag: String,
    },
    /// Not a ROS argument rcl knows.
    #[error("unknown ROS argument '{arg}' (inside --ros-args; put your own arguments before --ros-args or after --)")]
    UnknownArgument {
        /// The argument.
        arg: String,
    },
    /// A `-r` rule that does not parse or names an invalid name.
    #[error("bad remap rule '{rule}' after '{flag}': {reason}")]
    BadRemap {
        /// `-r` or `--remap`.
        flag: String,
        /// The rule as given.
        rule: String,
        /// What is wrong.
        reason: String,
    },
    /// A `-p` assignment that does not parse.
    #[error("bad parameter assignment '{assignment}' after '{flag}': {reason}")]
    BadParam {
        /// `-p` or `--param`.
        flag: String,
        /// The assignment as given.
        assignment: String,
        /// What is wrong.
        reason: String,
    },
    /// A params file that cannot be read.
    #[error("cannot read params file '{}': {source}", path.display())]
    ParamsFileIo {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A params file that does not follow rcl's layout or typing rules.
    #[error("params file '{}' line {line}: {reason}", path.display())]
    ParamsFile {
        /// The file.
        path: PathBuf,
        /// 1-based line of the problem (0 when unknown).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A `--log-level` value that is not `[name:=]level`.
    #[error("bad log level '{value}' after '--log-level': {reason}")]
    BadLogLevel {
        /// The value as given.
        value: String,
        /// What is wrong.
        reason: String,
    },
    /// An enclave that is not a valid absolute path of ROS names.
    #[error("bad enclave '{value}' after '{flag}': {source}")]
    BadEnclave {
        /// `-e` or `--enclave`.
        flag: String,
        /// The value as given.
        value: String,
        /// Why the name is invalid.
        #[source]
        source: NameError,
    },
}

/// Which names a remap rule may rename.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RemapScope {
    /// Topics and services (no scheme).
    Any,
    /// `rostopic://` rules: topics only.
    Topic,
    /// `rosservice://` rules: services only.
    Service,
}

/// What a remap rule does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RemapKind {
    /// `from:=to` on a topic or service name (both sides unexpanded, as written).
    Name {
        /// The match side.
        from: String,
        /// The replacement.
        to: String,
        /// Topics, services or both.
        scope: RemapScope,
    },
    /// `__node:=name` (also `__name:=`).
    NodeName(String),
    /// `__ns:=/namespace`.
    Namespace(String),
}

/// One `-r` rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RemapRule {
    /// `node:` prefix: the rule applies only to the node of that name.
    pub node: Option<String>,
    /// What the rule does.
    pub kind: RemapKind,
}

/// A parameter value, typed as rcl types YAML (see [`ParamValue::from_yaml_scalar`]).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// `true`, `yes`, `on`, … (unquoted).
    Bool(bool),
    /// An integer (`strtol` base 0: `10`, `0x1f`, `010` is octal 8).
    Integer(i64),
    /// A double (`1.5`, `1e3`, `.inf`, `.nan`).
    Double(f64),
    /// Anything else, or any quoted scalar.
    String(String),
    /// A sequence of booleans.
    BoolArray(Vec<bool>),
    /// A sequence of integers.
    IntegerArray(Vec<i64>),
    /// A sequence of doubles.
    DoubleArray(Vec<f64>),
    /// A sequence of strings.
    StringArray(Vec<String>),
}

impl ParamValue {
    /// Types one YAML scalar exactly as rcl's `get_value` does: a quoted scalar is a string;
    /// otherwise YAML 1.1 booleans (`y`, `yes`, `true`, `on` and their negatives, in the three
    /// casings rcl lists), then a whole-string C integer (`strtol(…, 0)`), then a whole-string
    /// double (`strtod`, plus `.inf`/`.nan` spellings), else a string.
    pub fn from_yaml_scalar(value: &str, quoted: bool) -> ParamValue {
        if quoted {
            return ParamValue::String(value.to_owned());
        }
        const TRUE: [&str; 11] = [
            "Y", "y", "yes", "Yes", "YES", "true", "True", "TRUE", "on", "On", "ON",
        ];
        const FALSE: [&str; 11] = [
            "N", "n", "no", "No", "NO", "false", "False", "FALSE", "off", "Off", "OFF",
        ];
        if TRUE.contains(&value) {
            return ParamValue::Bool(true);
        }
        if FALSE.contains(&value) {
            return ParamValue::Bool(false);
        }
        if let Some(i) = parse_c_long(value) {
            return ParamValue::Integer(i);
        }
        if let Some(d) = parse_c_double(value) {
            return ParamValue::Double(d);
        }
        ParamValue::String(value.to_owned())
    }

    /// The ROS 2 parameter type name, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Bool(_) => "bool",
            ParamValue::Integer(_) => "integer",
            ParamValue::Double(_) => "double",
            ParamValue::String(_) => "string",
            ParamValue::BoolArray(_) => "bool array",
            ParamValue::IntegerArray(_) => "integer array",
            ParamValue::DoubleArray(_) => "double array",
            ParamValue::StringArray(_) => "string array",
        }
    }
}

impl From<ParamValue> for ros2_client::ParameterValue {
    fn from(v: ParamValue) -> Self {
        use ros2_client::ParameterValue as P;
        match v {
            ParamValue::Bool(b) => P::Boolean(b),
            ParamValue::Integer(i) => P::Integer(i),
            ParamValue::Double(d) => P::Double(d),
            ParamValue::String(s) => P::String(s),
            ParamValue::BoolArray(v) => P::BooleanArray(v),
            ParamValue::IntegerArray(v) => P::IntegerArray(v),
            ParamValue::DoubleArray(v) => P::DoubleArray(v),
            ParamValue::StringArray(v) => P::StringArray(v),
        }
    }
}

/// `strtol(s, &end, 0)` accepting only a whole-string match with no overflow.
fn parse_c_long(s: &str) -> Option<i64> {
    // strtol skips leading white space; so do we.
    let t = s.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    let (neg, body) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let (radix, digits) =
        if let Some(h) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
            (16, h)
        } else if body.len() > 1 && body.starts_with('0') {
            (8, &body[1..])
        } else {
            (10, body)
        };
    if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
        return None;
    }
    let magnitude = i128::from_str_radix(digits, radix).ok()?;
    let v = if neg { -magnitude } else { magnitude };
    i64::try_from(v).ok()
}

/// `strtod` accepting only a whole-string match, plus rcl's `.inf`/`.nan` spellings.
fn parse_c_double(s: &str) -> Option<f64> {
    match s {
        ".nan" | ".NaN" | ".NAN" => return Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" | "+.inf" | "+.Inf" | "+.INF" => return Some(f64::INFINITY),
        "-.inf" | "-.Inf" | "-.INF" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    let t = s.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    if t.is_empty() {
        return None;
    }
    // strtod also takes "inf", "infinity", "nan" in any case, and hex floats; Rust's parser
    // takes the first three. Hex floats are rare enough in parameter files to leave out.
    let lower = t.to_ascii_lowercase();
    let unsigned = lower.trim_start_matches(['+', '-']);
    if matches!(unsigned, "inf" | "infinity" | "nan") {
        return lower.parse::<f64>().ok();
    }
    if !t
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-'))
    {
        return None;
    }
    t.parse::<f64>().ok()
}

/// The node(s) an assignment targets.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ParamTarget {
    /// Every node: `/**`, or `-p` without a node prefix.
    All,
    /// A node name or pattern, normalized with a leading `/` (may contain `/*` or `/**`).
    Node(String),
}

impl ParamTarget {
    fn from_key(key: &str) -> ParamTarget {
        if key == "/**" {
            ParamTarget::All
        } else if key.starts_with('/') {
            ParamTarget::Node(key.to_owned())
        } else {
            ParamTarget::Node(format!("/{key}"))
        }
    }

    /// `Some(true)` for an exact match of `node_fqn`, `Some(false)` for a wildcard match, `None`
    /// when the assignment does not apply to that node.
    fn matches(&self, node_fqn: &str) -> Option<bool> {
        match self {
            ParamTarget::All => Some(false),
            ParamTarget::Node(p) if !p.contains('*') => (p == node_fqn).then_some(true),
            ParamTarget::Node(p) => pattern_matches(p, node_fqn).then_some(false),
        }
    }
}

/// rclcpp's wildcard matching: `/*` is one token, `/**` any number of tokens (also none).
fn pattern_matches(pattern: &str, fqn: &str) -> bool {
    fn tokens(s: &str) -> Vec<&str> {
        s.split('/').filter(|t| !t.is_empty()).collect()
    }
    fn go(p: &[&str], n: &[&str]) -> bool {
        match p.first() {
            None => n.is_empty(),
            Some(&"**") => (0..=n.len()).any(|k| go(&p[1..], &n[k..])),
            Some(&"*") => !n.is_empty() && go(&p[1..], &n[1..]),
            Some(lit) => n.first() == Some(lit) && go(&p[1..], &n[1..]),
        }
    }
    go(&tokens(pattern), &tokens(fqn))
}

/// Where an assignment came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ParamOrigin {
    /// A `-p` flag.
    CommandLine,
    /// A `--params-file`.
    File(PathBuf),
}

/// One parameter assignment, from `-p` or a params file, in command-line order.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamAssignment {
    /// The node(s) it applies to.
    pub target: ParamTarget,
    /// Parameter name, nested YAML keys joined with `.`.
    pub name: String,
    /// The typed value.
    pub value: ParamValue,
    /// Where it came from.
    pub origin: ParamOrigin,
}

/// A logging severity as rcutils names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum LogSeverity {
    /// Inherit from the parent logger.
    Unset,
    /// `DEBUG`.
    Debug,
    /// `INFO`.
    Info,
    /// `WARN`.
    Warn,
    /// `ERROR`.
    Error,
    /// `FATAL`.
    Fatal,
}

impl LogSeverity {
    /// Case-insensitive rcutils name (`debug`, `INFO`, `warn`/`warning`, …).
    pub fn parse(s: &str) -> Option<LogSeverity> {
        Some(match s.to_ascii_uppercase().as_str() {
            "UNSET" => LogSeverity::Unset,
            "DEBUG" => LogSeverity::Debug,
            "INFO" => LogSeverity::Info,
            "WARN" | "WARNING" => LogSeverity::Warn,
            "ERROR" => LogSeverity::Error,
            "FATAL" => LogSeverity::Fatal,
            _ => return None,
        })
    }
}

/// One `--log-level` argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogLevelRule {
    /// `name:=` prefix: the logger it sets; `None` for the default level.
    pub logger: Option<String>,
    /// The level.
    pub level: LogSeverity,
}

/// The command line split into the user's arguments and the ROS arguments.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SplitArgs {
    /// `argv[0]` and every argument outside `--ros-args` blocks, in order (for clap).
    pub user: Vec<String>,
    /// Every argument inside `--ros-args` blocks, in order, without the markers.
    pub ros: Vec<String>,
}

/// Splits argv at `--ros-args` blocks. A block ends at `--` (which is dropped) or at the end of
/// argv; `--ros-args --` is an empty block; several blocks may appear. A `--` outside a block is
/// the user's and is kept.
pub fn split_ros_args<I, S>(argv: I) -> SplitArgs
where
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let mut out = SplitArgs::default();
    let mut in_block = false;
    for arg in argv {
        let arg = arg.into();
        if in_block {
            if arg == "--" {
                in_block = false;
            } else if arg == "--ros-args" {
                // A nested marker just continues the block (rcl does the same).
            } else {
                out.ros.push(arg);
            }
        } else if arg == "--ros-args" {
            in_block = true;
        } else {
            out.user.push(arg);
        }
    }
    out
}

/// Everything the ROS part of a command line says.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RosArgs {
    /// `-r` rules, in order.
    pub remap_rules: Vec<RemapRule>,
    /// `-p` assignments and params-file assignments, in command-line order.
    pub params: Vec<ParamAssignment>,
    /// The params files, in order.
    pub params_files: Vec<PathBuf>,
    /// `--log-level` arguments, in order.
    pub log_levels: Vec<LogLevelRule>,
    /// `--log-config-file`.
    pub log_config_file: Option<PathBuf>,
    /// `--log-file-name`.
    pub log_file_name: Option<String>,
    /// `--enable-rosout-logs` / `--disable-rosout-logs` (last one wins).
    pub rosout_logs: Option<bool>,
    /// `--enable-stdout-logs` / `--disable-stdout-logs`.
    pub stdout_logs: Option<bool>,
    /// `--enable-external-lib-logs` / `--disable-external-lib-logs`.
    pub external_lib_logs: Option<bool>,
    /// `-e/--enclave`.
    pub enclave: Option<String>,
}

impl RosArgs {
    /// Splits `argv` and parses its ROS part. Returns the user's arguments (with `argv[0]`) for
    /// clap, and the ROS arguments.
    pub fn from_argv<I, S>(argv: I) -> Result<(Vec<String>, RosArgs), RosArgsError>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let split = split_ros_args(argv);
        let ros = RosArgs::parse(&split.ros)?;
        Ok((split.user, ros))
    }

    /// Parses the arguments found inside `--ros-args` blocks (see [`split_ros_args`]). Params
    /// files are read here, so that their assignments take their place in command-line order.
    pub fn parse<S: AsRef<str>>(args: &[S]) -> Result<RosArgs, RosArgsError> {
        let mut out = RosArgs::default();
        let mut it = args.iter().map(AsRef::as_ref);
        while let Some(flag) = it.next() {
            let value = |it: &mut dyn Iterator<Item = &str>| {
                it.next()
                    .map(str::to_owned)
                    .ok_or_else(|| RosArgsError::MissingValue { flag: flag.into() })
            };
            match flag {
                "-r" | "--remap" => {
                    let rule = value(&mut it)?;
                    out.remap_rules.push(parse_remap(flag, &rule)?);
                }
                "-p" | "--param" => {
                    let a = value(&mut it)?;
                    out.params.push(parse_param(flag, &a)?);
                }
                "--params-file" => {
                    let path = PathBuf::from(value(&mut it)?);
                    out.params.extend(parse_params_file(&path)?);
                    out.params_files.push(path);
                }
                "--log-level" => {
                    let v = value(&mut it)?;
                    out.log_levels.push(parse_log_level(&v)?);
                }
                "--log-config-file" => out.log_config_file = Some(PathBuf::from(value(&mut it)?)),
                "--log-file-name" => out.log_file_name = Some(value(&mut it)?),
                "-e" | "--enclave" => {
                    let v = value(&mut it)?;
                    names::validate_namespace(&v).map_err(|source| RosArgsError::BadEnclave {
                        flag: flag.into(),
                        value: v.clone(),
                        source,
                    })?;
                    out.enclave = Some(v);
                }
                "--enable-rosout-logs" => out.rosout_logs = Some(true),
                "--disable-rosout-logs" => out.rosout_logs = Some(false),
                "--enable-stdout-logs" => out.stdout_logs = Some(true),
                "--disable-stdout-logs" => out.stdout_logs = Some(false),
                "--enable-external-lib-logs" => out.external_lib_logs = Some(true),
                "--disable-external-lib-logs" => out.external_lib_logs = Some(false),
                other => return Err(RosArgsError::UnknownArgument { arg: other.into() }),
            }
        }
        Ok(out)
    }

    /// The node's resolved name, namespace and topic remapping, from code defaults and `-r`.
    pub fn name_resolver(
        &self,
        default_node_name: &str,
        default_namespace: &str,
    ) -> Result<NameResolver, NameError> {
        NameResolver::new(default_node_name, default_namespace, &self.remap_rules)
    }

    /// The parameter values the command line sets for the node `node_fqn` (`/ns/name`, after
    /// remapping): exact-node assignments beat wildcard ones, later beats earlier.
    pub fn parameter_overrides(&self, node_fqn: &str) -> BTreeMap<String, ParamValue> {
        let mut wildcard = BTreeMap::new();
        let mut exact = BTreeMap::new();
        for a in &self.params {
            match a.target.matches(node_fqn) {
                Some(true) => exact.insert(a.name.clone(), a.value.clone()),
                Some(false) => wildcard.insert(a.name.clone(), a.value.clone()),
                None => None,
            };
        }
        wildcard.extend(exact);
        wildcard
    }

    /// The level `--log-level` sets for `logger` (a `name:=` rule for it, else the default
    /// rule), last argument winning; `None` when the command line says nothing.
    pub fn log_level(&self, logger: &str) -> Option<LogSeverity> {
        let named = self
            .log_levels
            .iter()
            .rev()
            .find(|r| r.logger.as_deref() == Some(logger));
        named
            .or_else(|| self.log_levels.iter().rev().find(|r| r.logger.is_none()))
            .map(|r| r.level)
    }
}

/// Splits `node:rest` when the colon is a node prefix, not part of `:=` or `://`.
fn split_node_prefix(lhs: &str) -> (Option<&str>, &str) {
    match lhs.find(':') {
        Some(i) if !lhs[i + 1..].starts_with("//") => (Some(&lhs[..i]), &lhs[i + 1..]),
        _ => (None, lhs),
    }
}

fn parse_remap(flag: &str, rule: &str) -> Result<RemapRule, RosArgsError> {
    let bad = |reason: String| RosArgsError::BadRemap {
        flag: flag.into(),
        rule: rule.into(),
        reason,
    };
    let (lhs, to) = rule
        .split_once(":=")
        .ok_or_else(|| bad("expected [node:]from:=to".into()))?;
    let (node, from) = split_node_prefix(lhs);
    if let Some(n) = node {
        names::validate_node_name(n).map_err(|e| bad(format!("node prefix: {e}")))?;
    }
    let node = node.map(str::to_owned);
    if to.is_empty() {
        return Err(bad("empty replacement".into()));
    }
    let kind = match from {
        "__node" | "__name" => {
            names::validate_node_name(to).map_err(|e| bad(e.to_string()))?;
            RemapKind::NodeName(to.into())
        }
        "__ns" => {
            names::validate_namespace(to).map_err(|e| bad(e.to_string()))?;
            RemapKind::Namespace(to.into())
        }
        _ => {
            let (scope, from) = if let Some(f) = from.strip_prefix("rostopic://") {
                (RemapScope::Topic, f)
            } else if let Some(f) = from.strip_prefix("rosservice://") {
                (RemapScope::Service, f)
            } else if from.contains("://") {
                return Err(bad("unknown scheme (rostopic:// or rosservice://)".into()));
            } else {
                (RemapScope::Any, from)
            };
            if from.contains('*') {
                return Err(bad(
                    "wildcards in remap rules are not supported (nor by rcl)".into(),
                ));
            }
            names::validate_topic_name(from).map_err(|e| bad(format!("match side: {e}")))?;
            names::validate_topic_name(to).map_err(|e| bad(format!("replacement: {e}")))?;
            RemapKind::Name {
                from: from.into(),
                to: to.into(),
                scope,
            }
        }
    };
    Ok(RemapRule { node, kind })
}

fn validate_param_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("empty parameter name".into());
    }
    for tok in name.split('.') {
        if tok.is_empty() {
            return Err(format!(
                "parameter name '{name}' has an empty token between dots"
            ));
        }
        if !tok.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            || tok.starts_with(|c: char| c.is_ascii_digit())
        {
            return Err(format!(
                "parameter name '{name}': tokens are letters, digits and '_', not starting with a digit"
            ));
        }
    }
    Ok(())
}

fn parse_param(flag: &str, assignment: &str) -> Result<ParamAssignment, RosArgsError> {
    let bad = |reason: String| RosArgsError::BadParam {
        flag: flag.into(),
        assignment: assignment.into(),
        reason,
    };
    let (lhs, value) = assignment
        .split_once(":=")
        .ok_or_else(|| bad("expected [node:]name:=value".into()))?;
    let (node, name) = split_node_prefix(lhs);
    let target = match node {
        None => ParamTarget::All,
        Some(n) => {
            names::validate_node_name(n).map_err(|e| bad(format!("node prefix: {e}")))?;
            ParamTarget::from_key(n)
        }
    };
    validate_param_name(name).map_err(bad)?;
    let doc = load_yaml(value).map_err(|(_, e)| bad(format!("value is not YAML: {e}")))?;
    let value = match doc {
        None => return Err(bad("no value after ':='".into())),
        Some(node) => yaml_to_param(&node).map_err(|(_, e)| bad(e))?,
    };
    Ok(ParamAssignment {
        target,
        name: name.into(),
        value,
        origin: ParamOrigin::CommandLine,
    })
}

fn parse_log_level(v: &str) -> Result<LogLevelRule, RosArgsError> {
    let bad = |reason: &str| RosArgsError::BadLogLevel {
        value: v.into(),
        reason: reason.into(),
    };
    let (logger, level) = match v.split_once(":=") {
        Some(("", _)) => return Err(bad("empty logger name before ':='")),
        Some((name, level)) => (Some(name.to_owned()), level),
        None => (None, v),
    };
    let level = LogSeverity::parse(level)
        .ok_or_else(|| bad("level must be one of debug, info, warn, error, fatal, unset"))?;
    Ok(LogLevelRule { logger, level })
}

// ---------------------------------------------------------------------------------------------
// YAML, keeping each scalar's quoting (rcl types quoted scalars as strings).

#[derive(Debug, Clone)]
enum YNode {
    Scalar {
        value: String,
        quoted: bool,
        line: usize,
    },
    Seq {
        items: Vec<YNode>,
        line: usize,
    },
    Map {
        entries: Vec<(YNode, YNode)>,
        line: usize,
    },
}

impl YNode {
    fn line(&self) -> usize {
        match self {
            YNode::Scalar { line, .. } | YNode::Seq { line, .. } | YNode::Map { line, .. } => *line,
        }
    }
}

type YamlError = (usize, String);

/// Loads the first YAML document of `text` into a tree; `None` for an empty stream.
fn load_yaml(text: &str) -> Result<Option<YNode>, YamlError> {
    enum Frame {
        Seq(Vec<YNode>, usize),
        Map(Vec<(YNode, YNode)>, Option<YNode>, usize),
    }
    let mut parser = Parser::new_from_str(text);
    let mut stack: Vec<Frame> = Vec::new();
    let mut root: Option<YNode> = None;
    loop {
        let (event, mark) = parser
            .next_token()
            .map_err(|e| (e.marker().line(), e.to_string()))?;
        let line = mark.line();
        let finished: Option<YNode> = match event {
            Event::StreamEnd | Event::DocumentEnd => break,
            Event::Nothing | Event::StreamStart | Event::DocumentStart => None,
            Event::Alias(_) => {
                return Err((line, "YAML aliases are not supported (nor by rcl)".into()))
            }
            Event::Scalar(value, style, _, _) => {
                let quoted = matches!(
                    style,
                    TScalarStyle::SingleQuoted | TScalarStyle::DoubleQuoted
                );
                Some(YNode::Scalar {
                    value,
                    quoted,
                    line,
                })
            }
            Event::SequenceStart(..) => {
                stack.push(Frame::Seq(Vec::new(), line));
                None
            }
            Event::MappingStart(..) => {
                stack.push(Frame::Map(Vec::new(), None, line));
                None
            }
            Event::SequenceEnd => match stack.pop() {
                Some(Frame::Seq(items, l)) => Some(YNode::Seq { items, line: l }),
                _ => return Err((line, "unbalanced sequence".into())),
            },
            Event::MappingEnd => match stack.pop() {
                Some(Frame::Map(entries, None, l)) => Some(YNode::Map { entries, line: l }),
                _ => return Err((line, "unbalanced mapping".into())),
            },
        };
        if let Some(node) = finished {
            match stack.last_mut() {
                None => {
                    root = Some(node);
                }
                Some(Frame::Seq(items, _)) => items.push(node),
                Some(Frame::Map(entries, pending, _)) => match pending.take() {
                    None => *pending = Some(node),
                    Some(key) => entries.push((key, node)),
                },
            }
        }
    }
    Ok(root)
}

/// A parameter value from a YAML node: a scalar, or a sequence of scalars of one type.
fn yaml_to_param(node: &YNode) -> Result<ParamValue, YamlError> {
    match node {
        YNode::Scalar {
            value,
            quoted,
            line,
        } => {
            if !quoted && value.is_empty() {
                return Err((*line, "no value".into()));
            }
            Ok(ParamValue::from_yaml_scalar(value, *quoted))
        }
        YNode::Map { line, .. } => Err((*line, "a mapping is not a parameter value".into())),
        YNode::Seq { items, line } => {
            let mut typed = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    YNode::Scalar {
                        value,
                        quoted,
                        line,
                    } => {
                        if !quoted && value.is_empty() {
                            return Err((*line, "empty element in a sequence".into()));
                        }
                        typed.push(ParamValue::from_yaml_scalar(value, *quoted));
                    }
                    other => return Err((other.line(), "sequences may hold only scalars".into())),
                }
            }
            let Some(first) = typed.first() else {
                return Err((
                    *line,
                    "an empty sequence has no type (rcl rejects it too)".into(),
                ));
            };
            let kind = std::mem::discriminant(first);
            if let Some(odd) = typed.iter().find(|v| std::mem::discriminant(*v) != kind) {
                return Err((
                    *line,
                    format!(
                        "sequence mixes {} and {} values; rcl requires one type",
                        first.type_name(),
                        odd.type_name()
                    ),
                ));
            }
            Ok(match first {
                ParamValue::Bool(_) => ParamValue::BoolArray(
                    typed
                        .into_iter()
                        .map(|v| matches!(v, ParamValue::Bool(true)))
                        .collect(),
                ),
                ParamValue::Integer(_) => ParamValue::IntegerArray(
                    typed
                        .into_iter()
                        .filter_map(|v| {
                            if let ParamValue::Integer(i) = v {
                                Some(i)
                            } else {
                                None
                            }
                        })
                        .collect(),
                ),
                ParamValue::Double(_) => ParamValue::DoubleArray(
                    typed
                        .into_iter()
                        .filter_map(|v| {
                            if let ParamValue::Double(d) = v {
                                Some(d)
                            } else {
                                None
                            }
                        })
                        .collect(),
                ),
                _ => ParamValue::StringArray(
                    typed
                        .into_iter()
                        .filter_map(|v| {
                            if let ParamValue::String(s) = v {
                                Some(s)
                            } else {
                                None
                            }
                        })
                        .collect(),
                ),
            })
        }
    }
}

const PARAMS_KEY: &str = "ros__parameters";

/// Reads an rclcpp params file: node keys (possibly nested: `ns: node:`), then
/// `ros__parameters:`, then parameters with nested keys joined by `.`.
pub fn parse_params_file(path: &Path) -> Result<Vec<ParamAssignment>, RosArgsError> {
    let text = std::fs::read_to_string(path).map_err(|source| RosArgsError::ParamsFileIo {
        path: path.into(),
        source,
    })?;
    parse_params_yaml(&text, path)
}

/// [`parse_params_file`] on text already read; `path` only names the file in errors.
pub fn parse_params_yaml(text: &str, path: &Path) -> Result<Vec<ParamAssignment>, RosArgsError> {
    let err = |(line, reason): YamlError| RosArgsError::ParamsFile {
        path: path.into(),
        line,
        reason,
    };
    let mut out = Vec::new();
    match load_yaml(text).map_err(err)? {
        None => {}
        Some(root @ YNode::Map { .. }) => {
            walk_nodes(&root, &mut Vec::new(), path, &mut out).map_err(err)?
        }
        Some(other) => {
            return Err(err((
                other.line(),
                "the top level must be a mapping of node names".into(),
            )))
        }
    }
    Ok(out)
}

fn key_text(key: &YNode) -> Result<&str, YamlError> {
    match key {
        YNode::Scalar { value, .. } if !value.is_empty() => Ok(value),
        other => Err((other.line(), "keys must be non-empty scalars".into())),
    }
}

fn walk_nodes(
    map: &YNode,
    prefix: &mut Vec<String>,
    path: &Path,
    out: &mut Vec<ParamAssignment>,
) -> Result<(), YamlError> {
    let YNode::Map { entries, .. } = map else {
        unreachable!("walk_nodes takes a mapping")
    };
    for (k, v) in entries {
        let key = key_text(k)?;
        if key.starts_with(PARAMS_KEY) {
            if prefix.is_empty() {
                return Err((k.line(), format!("no node name before {PARAMS_KEY}")));
            }
            let node_key = prefix.join("/");
            validate_node_key(&node_key).map_err(|e| (k.line(), e))?;
            let target = ParamTarget::from_key(&node_key);
            match v {
                YNode::Map { .. } => walk_params(v, &mut Vec::new(), &target, path, out)?,
                other => {
                    return Err((
                        other.line(),
                        format!("{PARAMS_KEY} must hold a mapping of parameters"),
                    ))
                }
            }
        } else {
            match v {
                YNode::Map { .. } => {
                    prefix.push(key.to_owned());
                    walk_nodes(v, prefix, path, out)?;
                    prefix.pop();
                }
                other => {
                    return Err((
                        other.line(),
                        format!("cannot have a value before {PARAMS_KEY} (key '{key}')"),
                    ))
                }
            }
        }
    }
    Ok(())
}

/// rcl's `__validate_name` for node keys: `/**`, or `[ns/]node` with `/**` allowed as the
/// namespace and `*` as the node.
fn validate_node_key(key: &str) -> Result<(), String> {
    if key == "/**" {
        return Ok(());
    }
    let (ns, node) = match key.rfind('/') {
        None => (None, key),
        Some(i) => {
            let ns = &key[..i];
            (
                Some(if ns.starts_with('/') {
                    ns.to_owned()
                } else {
                    format!("/{ns}")
                }),
                &key[i + 1..],
            )
        }
    };
    if let Some(ns) = ns {
        if ns != "/**" && ns != "/" && !ns.is_empty() {
            // Let "/*" and "/**" tokens through inside the namespace; validate the rest.
            let literal: String = ns
                .split('/')
                .filter(|t| *t != "*" && *t != "**")
                .collect::<Vec<_>>()
                .join("/");
            let literal = if literal.is_empty() || literal == "/" {
                "/".to_owned()
            } else {
                literal
            };
            names::validate_namespace(&literal).map_err(|e| format!("node key '{key}': {e}"))?;
        }
    }
    if node != "*" {
        names::validate_node_name(node).map_err(|e| format!("node key '{key}': {e}"))?;
    }
    Ok(())
}

fn walk_params(
    map: &YNode,
    prefix: &mut Vec<String>,
    target: &ParamTarget,
    path: &Path,
    out: &mut Vec<ParamAssignment>,
) -> Result<(), YamlError> {
    let YNode::Map { entries, .. } = map else {
        unreachable!("walk_params takes a mapping")
    };
    for (k, v) in entries {
        let key = key_text(k)?;
        prefix.push(key.to_owned());
        match v {
            YNode::Map { .. } => walk_params(v, prefix, target, path, out)?,
            _ => {
                let name = prefix.join(".");
                validate_param_name(&name).map_err(|e| (k.line(), e))?;
                let value = yaml_to_param(v)?;
                out.push(ParamAssignment {
                    target: target.clone(),
                    name,
                    value,
                    origin: ParamOrigin::File(path.to_owned()),
                });
            }
        }
        prefix.pop();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_typing_matches_rcl() {
        use ParamValue::*;
        let t = |s| ParamValue::from_yaml_scalar(s, false);
        assert_eq!(t("yes"), Bool(true));
        assert_eq!(t("Off"), Bool(false));
        assert_eq!(t("42"), Integer(42));
        assert_eq!(t("0x1f"), Integer(31));
        assert_eq!(t("010"), Integer(8));
        assert_eq!(t("-3"), Integer(-3));
        assert_eq!(t("1.5"), Double(1.5));
        assert_eq!(t("1e3"), Double(1000.0));
        assert_eq!(t("-.inf"), Double(f64::NEG_INFINITY));
        assert_eq!(t("hello"), String("hello".into()));
        assert_eq!(t("1.2.3"), String("1.2.3".into()));
        assert_eq!(
            ParamValue::from_yaml_scalar("42", true),
            String("42".into())
        );
    }

    #[test]
    fn pattern_matching() {
        assert!(pattern_matches("/**", "/a/b"));
        assert!(pattern_matches("/**/b", "/b"));
        assert!(pattern_matches("/**/b", "/a/x/b"));
        assert!(pattern_matches("/a/*", "/a/b"));
        assert!(!pattern_matches("/a/*", "/a/b/c"));
        assert!(!pattern_matches("/x/*", "/a/b"));
    }
}
