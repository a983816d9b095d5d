//! What the node ran with, for the replay: the rig, the preset, the settle tolerances and speeds,
//! and the initial command, taken from the bag's `dragline` metadata record (the rig's YAML as
//! loaded and the node's parameters as a params file) through the node's own parameter rules,
//! or the node's defaults for a bag without one.

use std::path::Path;
use std::sync::Arc;

use ros2_client::ParameterValue;

use crate::node::params::{param_doc, ParamKind, ParamPhase};
use crate::node::rcl::{parse_params_yaml, ParamValue};
use crate::node::settings::Settings;
use crate::record::BagMetadata;
use crate::rig::{parse_rig, ArtificialPreset, RigSpec, SettleSpec};
use crate::settle::{find_preset, Command, Method};

/// The engine's configuration for a replay.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The rig.
    pub rig: Arc<RigSpec>,
    /// Where the rig came from (`bag metadata`, a file, `embedded reference rig`).
    pub rig_source: String,
    /// The artificial-load preset.
    pub preset: ArtificialPreset,
    /// The node's settle parameters (laid over the rig's own settle section, as the node does).
    pub settle: SettleSpec,
    /// The command the node cold-started at.
    pub initial: Command,
    /// The settle method the node ran (its `engine` parameter).
    pub engine: Method,
    /// The node's `settle.max_wall` (s): a replayed settle still running after this much wall
    /// time is stopped, over budget, as the node would have stopped it.
    pub max_wall_s: f64,
    /// Where the initial command came from.
    pub initial_source: String,
    /// Namespace the node recorded under (from the metadata), if known.
    pub namespace: Option<String>,
    /// What could not be taken from the metadata.
    pub warnings: Vec<String>,
}

/// What the caller overrides.
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// `--rig FILE`: this rig instead of the one in the bag.
    pub rig: Option<(Arc<RigSpec>, String)>,
    /// `--preset NAME`.
    pub preset: Option<String>,
}

/// Why no setup could be made.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The rig in the metadata does not parse (and no `--rig` was given).
    #[error(
        "the rig recorded in the bag's metadata does not load ({0}); give the rig with --rig FILE"
    )]
    Rig(String),
    /// The preset is not in the rig.
    #[error("{0}")]
    Preset(String),
}

impl Setup {
    /// From the bag's `dragline` metadata records (the first one: what the node started with;
    /// later ones follow parameter changes, reported as a warning) and the overrides.
    pub fn from_metadata(
        records: &[&BagMetadata],
        overrides: &Overrides,
    ) -> Result<Setup, SetupError> {
        let mut warnings = Vec::new();
        let first = records.first();
        if records
            .iter()
            .any(|r| r.entries.get("parameters") != first.and_then(|f| f.entries.get("parameters")))
        {
            warnings.push(
                "the node's parameters changed during the recording (several metadata records): \
                 the replay uses the ones it started with"
                    .to_owned(),
            );
        }
        let (rig, rig_source) = match (
            &overrides.rig,
            first.and_then(|m| m.entries.get("rig_yaml")),
        ) {
            (Some((rig, source)), _) => (Arc::clone(rig), source.clone()),
            (None, Some(yaml)) => {
                let rig = parse_rig(yaml)
                    .and_then(|rig| rig.require_bucket("a replay").map(|_| rig))
                    .map_err(|e| SetupError::Rig(e.to_string()))?;
                let name = first
                    .and_then(|m| m.entries.get("rig_file"))
                    .filter(|f| !f.is_empty())
                    .map(|f| format!("bag metadata (rig file {f})"))
                    .unwrap_or_else(|| "bag metadata (embedded reference rig)".to_owned());
                (Arc::new(rig), name)
            }
            (None, None) => {
                warnings.push(
                    "the bag has no `dragline` metadata record: replaying with the embedded \
                     reference rig and the node's default parameters (give --rig FILE for another rig)"
                        .to_owned(),
                );
                (
                    Arc::new(crate::rig::reference_rig()),
                    "embedded reference rig".to_owned(),
                )
            }
        };
        // The node's defaults for that rig, then its recorded parameters, by its own rules.
        let mut settings = Settings::defaults("").map_err(|e| SetupError::Rig(e.to_string()))?;
        settings.settle = rig.settle;
        settings.rig = Arc::clone(&rig);
        let mut from_params = false;
        if let Some(m) = first {
            if let Some(text) = m.entries.get("parameters") {
                match parse_params_yaml(text, Path::new("<bag metadata>")) {
                    Ok(assignments) => {
                        from_params = true;
                        for a in assignments {
                            // The node writes this text for itself only (`<fqn>:` key).
                            if a.name == "rig_file" {
                                continue;
                            }
                            let value = typed(&a.name, a.value);
                            if let Err(e) = settings.apply(&a.name, &value, ParamPhase::Startup) {
                                if param_doc(&a.name).is_some() {
                                    warnings.push(format!(
                                        "recorded parameter {}: {e}; using the default",
                                        a.name
                                    ));
                                }
                            }
                        }
                    }
                    Err(e) => warnings.push(format!(
                        "the recorded parameters do not parse ({e}); using the node's defaults"
                    )),
                }
            }
        }
        if let Some(p) = &overrides.preset {
            settings.preset = p.clone();
        }
        let preset = find_preset(&rig, settings.preset_name())
            .map_err(|e| SetupError::Preset(e.to_string()))?;
        Ok(Setup {
            rig,
            rig_source,
            preset,
            settle: settings.settle,
            initial: settings.initial,
            engine: settings.engine,
            max_wall_s: settings.max_wall_s,
            initial_source: if from_params {
                "recorded parameters initial.*".into()
            } else {
                DEFAULT_INITIAL.into()
            },
            namespace: first.and_then(|m| m.entries.get("namespace")).cloned(),
            warnings,
        })
    }
}

impl Setup {
    /// For a bag without the node's parameters (a rosbag2 recording, say): when the bag's first
    /// answer comes before its first command, that answer's command is the one the node started
    /// at (its startup settle), and the replay cold-starts there too.
    pub fn adopt_first_answer(
        &mut self,
        first_answer: Option<(u64, Command)>,
        first_command_ns: Option<u64>,
    ) {
        if self.initial_source != DEFAULT_INITIAL {
            return;
        }
        if let Some((t, c)) = first_answer {
            if first_command_ns.is_none_or(|f| t < f) {
                self.initial = c;
                self.initial_source = "the bag's first state, before any command".into();
            }
        }
    }
}

/// `initial_source` when neither the metadata nor the bag says where the node started.
const DEFAULT_INITIAL: &str = "the node's default (the paper's manoeuvre start)";

/// A params-file value as the parameter's type wants it (an integer for a double is that
/// double, as the node takes it).
fn typed(name: &str, v: ParamValue) -> ParameterValue {
    match (param_doc(name).map(|d| d.kind), v) {
        (Some(ParamKind::Double), ParamValue::Integer(i)) => ParameterValue::Double(i as f64),
        (_, v) => v.into(),
    }
}
