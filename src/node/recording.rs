//! The node's recording: the MCAP [`Recorder`] started from the `record`, `bag_directory`,
//! `max_bag_size` and `max_bag_duration` parameters and attached to the tap point, its
//! metadata record (rig YAML as loaded, parameters, node name, version), and the watch that
//! turns the recorder's status into `/rosout` lines (once per problem) and a diagnostics entry.
//!
//! The recorder never holds up the node: a full queue, an unwritable directory or a full disk
//! is counted and reported, and the node keeps computing and publishing.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::ParameterValue;

use crate::node::msgs::{DiagnosticStatus, Log};
use crate::node::params::PARAMETERS;
use crate::node::settings::Settings;
use crate::record::{
    RecordError, Recorder, RecorderConfig, RecorderHandle, RecorderState, RecorderStatus,
};
use crate::rig::REFERENCE_RIG_YAML;

/// The metadata record's name in every bag file.
pub const METADATA_NAME: &str = "dragline";
/// The bag files' name prefix: `dragline_<UTC start>_<index>.mcap`.
pub const FILE_PREFIX: &str = "dragline";
/// A new queue-full episode is reported at most this often.
const DROP_REPORT_GAP: Duration = Duration::from_secs(10);

/// Who is recording: the node's names, for the metadata record.
#[derive(Debug, Clone)]
pub struct NodeIdentity {
    /// Node name, e.g. `dragline_equilibrium`.
    pub name: String,
    /// Namespace, e.g. `/dragline`.
    pub namespace: String,
    /// Fully qualified name, e.g. `/dragline/dragline_equilibrium`.
    pub fully_qualified_name: String,
}

/// The recorder configuration the parameters ask for.
pub fn recorder_config(settings: &Settings) -> RecorderConfig {
    let r = &settings.recording;
    RecorderConfig {
        directory: PathBuf::from(&r.bag_directory),
        file_prefix: FILE_PREFIX.to_string(),
        max_file_bytes: r.max_bag_size_bytes,
        max_file_duration_secs: r.max_bag_duration_s,
        ..RecorderConfig::default()
    }
}

/// The rig file's text as loaded (the embedded rig's YAML when `rig_file` is empty).
pub fn rig_yaml(settings: &Settings) -> String {
    if settings.rig_file.is_empty() {
        REFERENCE_RIG_YAML.to_string()
    } else {
        crate::bounded::read_capped(std::path::Path::new(&settings.rig_file))
            .map(|b| String::from_utf8_lossy(&b).into_owned())
            .unwrap_or_else(|e| {
                format!(
                    "# cannot read {} again for the bag: {e}\n",
                    settings.rig_file
                )
            })
    }
}

/// The parameters as an rclcpp params file for this node (flat keys, values in YAML).
pub fn parameters_yaml(settings: &Settings, fully_qualified_name: &str) -> String {
    let mut out = format!("{fully_qualified_name}:\n  ros__parameters:\n");
    for doc in PARAMETERS {
        let value = match settings.get(doc.name) {
            Some(ParameterValue::Boolean(b)) => b.to_string(),
            Some(ParameterValue::Integer(i)) => i.to_string(),
            Some(ParameterValue::Double(d)) => yaml_double(d),
            // A JSON string is a YAML double-quoted scalar.
            Some(ParameterValue::String(s)) => {
                serde_json::to_string(&s).unwrap_or_else(|_| "\"\"".into())
            }
            Some(other) => format!("{other:?}"),
            None => continue,
        };
        out.push_str(&format!("    {}: {value}\n", doc.name));
    }
    out
}

/// A double as a YAML 1.1 float (`1.0e-6`, not `1e-6`, which YAML 1.1 reads as a string).
fn yaml_double(d: f64) -> String {
    if d.is_nan() {
        return ".nan".into();
    }
    if d.is_infinite() {
        return if d > 0.0 { ".inf" } else { "-.inf" }.into();
    }
    let t = format!("{d:?}");
    if t.contains('e') && !t.contains('.') {
        t.replacen('e', ".0e", 1)
    } else {
        t
    }
}

/// The metadata record's entries.
pub fn metadata(settings: &Settings, who: &NodeIdentity, rig: &str) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("node_name".into(), who.name.clone());
    m.insert("namespace".into(), who.namespace.clone());
    m.insert(
        "fully_qualified_name".into(),
        who.fully_qualified_name.clone(),
    );
    m.insert("version".into(), env!("CARGO_PKG_VERSION").into());
    m.insert("rig_file".into(), settings.rig_file.clone());
    m.insert("rig_name".into(), settings.rig.name.clone());
    m.insert("rig_yaml".into(), rig.to_owned());
    m.insert(
        "parameters".into(),
        parameters_yaml(settings, &who.fully_qualified_name),
    );
    m
}

/// What the node keeps of its recording: the recorder (finished at shutdown) and the watch.
pub struct NodeRecording {
    recorder: Option<Recorder>,
    watch: RecorderWatch,
    who: NodeIdentity,
    last_parameters: String,
}

impl NodeRecording {
    /// Starts the recorder if `record` is on (its first file is opened now; a failure to do so
    /// is reported by the first [`NodeRecording::poll`], not here). `Err` only for a thread that
    /// cannot be started or an invalid configuration.
    pub fn start(settings: &Settings, who: NodeIdentity) -> Result<NodeRecording, RecordError> {
        let recorder = if settings.recording.record {
            let recorder = Recorder::start(recorder_config(settings))?;
            // Refused only by a stopped recorder, which this one is not.
            let _ = recorder
                .handle()
                .set_metadata(METADATA_NAME, metadata(settings, &who, &rig_yaml(settings)));
            Some(recorder)
        } else {
            None
        };
        Ok(NodeRecording {
            recorder,
            watch: RecorderWatch::default(),
            last_parameters: parameters_yaml(settings, &who.fully_qualified_name),
            who,
        })
    }

    /// No recorder (what is left after [`NodeRecording::finish`] moved it out).
    pub fn disabled() -> NodeRecording {
        NodeRecording {
            recorder: None,
            watch: RecorderWatch::default(),
            who: NodeIdentity {
                name: String::new(),
                namespace: String::new(),
                fully_qualified_name: String::new(),
            },
            last_parameters: String::new(),
        }
    }

    /// The handle to attach to the tap point (`None` with `record:=false`).
    pub fn handle(&self) -> Option<RecorderHandle> {
        self.recorder.as_ref().map(Recorder::handle)
    }

    /// Looks at the recorder: the log lines due (each problem once), and whether the
    /// diagnostics entry changed level. Also re-writes the metadata after a parameter change.
    pub fn poll(&mut self, settings: &Settings) -> Poll {
        let Some(recorder) = &self.recorder else {
            return Poll::default();
        };
        let params = parameters_yaml(settings, &self.who.fully_qualified_name);
        if params != self.last_parameters {
            let rig = rig_yaml(settings);
            let _ = recorder
                .handle()
                .set_metadata(METADATA_NAME, metadata(settings, &self.who, &rig));
            self.last_parameters = params;
        }
        self.watch.poll(&recorder.status(), Instant::now())
    }

    /// Where it records: `None` with `record:=false`, else the file being written, or why
    /// there is none (an unwritable directory, say; retried, see [`NodeRecording::poll`]).
    pub fn file(&self) -> Option<Result<PathBuf, String>> {
        let s = self.recorder.as_ref()?.status();
        Some(match (s.state, s.current_file) {
            (RecorderState::Recording, Some(f)) => Ok(f),
            (RecorderState::Failed(e), _) => Err(e.to_string()),
            (RecorderState::Recording, None) => Err("no file open yet".to_owned()),
            (RecorderState::Finished, _) => Err("finished".to_owned()),
        })
    }

    /// The diagnostics entry `<node>: recorder`.
    pub fn diagnostic(&self) -> (u8, String, Vec<(&'static str, String)>) {
        match &self.recorder {
            None => (
                DiagnosticStatus::OK,
                "off (record:=false)".into(),
                Vec::new(),
            ),
            Some(r) => status_diagnostic(&r.status()),
        }
    }

    /// Writes what is queued and finishes the current file with its summary (blocking: call
    /// it off the async executor). The final status, or the error that left the last file
    /// without its summary.
    pub fn finish(&mut self) -> Option<Result<RecorderStatus, Arc<RecordError>>> {
        self.recorder.take().map(Recorder::finish)
    }
}

/// What a [`NodeRecording::poll`] found.
#[derive(Debug, Default)]
pub struct Poll {
    /// `/rosout` lines: level and text.
    pub logs: Vec<(u8, String)>,
    /// The diagnostics entry's level changed.
    pub changed: bool,
}

/// Remembers what has been reported, so each problem is logged once.
#[derive(Debug, Default)]
pub struct RecorderWatch {
    failing: Option<String>,
    errors_seen: u64,
    queue_full_seen: u64,
    dropping_since: Option<Instant>,
    last_drop_report: Option<Instant>,
    level: u8,
    started: bool,
}

impl RecorderWatch {
    /// Compares `s` with what was seen last time.
    pub fn poll(&mut self, s: &RecorderStatus, now: Instant) -> Poll {
        let mut logs = Vec::new();
        if !self.started {
            self.started = true;
            if let (RecorderState::Recording, Some(f)) = (&s.state, &s.current_file) {
                logs.push((Log::INFO, format!("recording to {}", f.display())));
            }
        }
        match &s.state {
            RecorderState::Failed(err) => {
                let key = problem_key(err);
                if self.failing.as_deref() != Some(key.as_str()) {
                    logs.push((Log::ERROR, failure_line(err)));
                    self.failing = Some(key);
                }
            }
            RecorderState::Recording => {
                if self.failing.take().is_some() {
                    logs.push((
                        Log::INFO,
                        format!(
                            "recording again{}: {} messages lost while no file could be written",
                            s.current_file
                                .as_ref()
                                .map(|f| format!(" to {}", f.display()))
                                .unwrap_or_default(),
                            s.dropped_write_failure
                        ),
                    ));
                } else if s.error_count > self.errors_seen {
                    // An error that did not stop the recording (a roll-over's summary).
                    if let Some(err) = &s.last_error {
                        logs.push((Log::WARN, format!("recorder: {err}")));
                    }
                }
            }
            RecorderState::Finished => {}
        }
        self.errors_seen = s.error_count;
        if s.dropped_queue_full > self.queue_full_seen {
            let quiet = self
                .last_drop_report
                .is_none_or(|t| now.duration_since(t) >= DROP_REPORT_GAP);
            if self.dropping_since.is_none() && quiet {
                logs.push((
                    Log::WARN,
                    format!(
                        "recorder queue full ({} messages): the disk does not keep up; {} \
                         messages not recorded so far (the node keeps publishing; counts in \
                         /diagnostics)",
                        s.queue_capacity_messages, s.dropped_queue_full
                    ),
                ));
                self.last_drop_report = Some(now);
            }
            self.dropping_since.get_or_insert(now);
        } else {
            self.dropping_since = None;
        }
        self.queue_full_seen = s.dropped_queue_full;
        let level = status_diagnostic(s).0;
        let changed = level != self.level;
        self.level = level;
        Poll { logs, changed }
    }
}

/// What makes two failures the same problem: a full disk is one whichever file it hit (each
/// retry names the next file); anything else is its message.
fn problem_key(err: &RecordError) -> String {
    if err.is_disk_full() {
        "disk full".into()
    } else {
        err.to_string()
    }
}

/// The `/rosout` line for a recorder that cannot write: what, where, and what to do.
fn failure_line(err: &RecordError) -> String {
    let fix = if err.is_disk_full() {
        "free disk space"
    } else {
        match err {
            RecordError::CreateDir { .. } | RecordError::CreateFile { .. } => {
                "make the directory writable or start with -p bag_directory:=DIR"
            }
            _ => "check the disk",
        }
    };
    format!(
        "NOT recording: {err}. The node keeps computing and publishing; messages are counted \
         as lost in /diagnostics and a new bag file is tried every 5 s ({fix}, or -p record:=false)"
    )
}

/// Level, message and values of the recorder's diagnostics entry.
pub fn status_diagnostic(s: &RecorderStatus) -> (u8, String, Vec<(&'static str, String)>) {
    let level = match &s.state {
        RecorderState::Failed(_) => DiagnosticStatus::ERROR,
        _ if s.dropped_total() > 0 => DiagnosticStatus::WARN,
        _ => DiagnosticStatus::OK,
    };
    let values = vec![
        (
            "file",
            s.current_file
                .as_ref()
                .map(|f| f.display().to_string())
                .unwrap_or_default(),
        ),
        ("files", s.files.len().to_string()),
        ("messages_written", s.messages_written.to_string()),
        ("messages_flushed", s.messages_flushed.to_string()),
        ("bytes_written", s.bytes_written.to_string()),
        ("queue", format!("{}", s.queue_len_messages)),
        ("queue_capacity", s.queue_capacity_messages.to_string()),
        ("dropped_queue_full", s.dropped_queue_full.to_string()),
        ("dropped_write_failure", s.dropped_write_failure.to_string()),
        ("dropped_stopped", s.dropped_stopped.to_string()),
        ("rollovers", s.rollovers.to_string()),
        ("errors", s.error_count.to_string()),
        (
            "last_error",
            s.last_error
                .as_ref()
                .map(|e| e.to_string())
                .unwrap_or_default(),
        ),
    ];
    (level, s.summary_line(), values)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn status(state: RecorderState) -> RecorderStatus {
        RecorderStatus {
            state,
            current_file: Some(PathBuf::from("bags/x_0.mcap")),
            files: vec![PathBuf::from("bags/x_0.mcap")],
            messages_queued: 0,
            messages_written: 0,
            messages_flushed: 0,
            bytes_written: 0,
            queue_len_messages: 0,
            queue_capacity_messages: 10,
            dropped_queue_full: 0,
            dropped_write_failure: 0,
            dropped_stopped: 0,
            rollovers: 0,
            last_error: None,
            error_count: 0,
        }
    }

    fn failed() -> RecorderState {
        RecorderState::Failed(Arc::new(RecordError::CreateDir {
            path: PathBuf::from("/ro/bags"),
            source: std::io::Error::from(std::io::ErrorKind::PermissionDenied),
        }))
    }

    #[test]
    fn a_failure_is_reported_once_and_its_recovery_once() {
        let mut w = RecorderWatch::default();
        let t = Instant::now();
        let mut s = status(failed());
        s.current_file = None;
        s.error_count = 1;
        let p = w.poll(&s, t);
        assert_eq!(p.logs.len(), 1);
        assert_eq!(p.logs[0].0, Log::ERROR);
        assert!(p.logs[0].1.contains("/ro/bags"), "{}", p.logs[0].1);
        assert!(p.changed);
        // Retries fail the same way: nothing new.
        for i in 2..5 {
            s.error_count = i;
            s.dropped_write_failure = 10 * i;
            let p = w.poll(&s, t);
            assert!(p.logs.is_empty(), "{:?}", p.logs);
            assert!(!p.changed);
        }
        let mut ok = status(RecorderState::Recording);
        ok.error_count = 4;
        ok.dropped_write_failure = 40;
        let p = w.poll(&ok, t);
        assert_eq!(p.logs.len(), 1);
        assert!(p.logs[0].1.contains("40 messages lost"), "{}", p.logs[0].1);
        // Still WARN: messages were lost.
        assert_eq!(status_diagnostic(&ok).0, DiagnosticStatus::WARN);
    }

    #[test]
    fn a_full_disk_is_one_problem_whichever_file_it_hits() {
        let mut w = RecorderWatch::default();
        let t = Instant::now();
        let full = |name: &str| {
            RecorderState::Failed(Arc::new(RecordError::CreateFile {
                path: PathBuf::from(name),
                source: std::io::Error::from_raw_os_error(28),
            }))
        };
        let lines: usize = ["bags/x_0.mcap", "bags/x_1.mcap", "bags/x_1.mcap"]
            .iter()
            .map(|f| w.poll(&status(full(f)), t).logs.len())
            .sum();
        assert_eq!(lines, 1);
    }

    #[test]
    fn queue_full_episodes_are_reported_once_not_per_message() {
        let mut w = RecorderWatch::default();
        let t = Instant::now();
        let mut s = status(RecorderState::Recording);
        assert_eq!(w.poll(&s, t).logs.len(), 1, "the 'recording to' line");
        let mut lines = 0;
        for i in 1..=50 {
            s.dropped_queue_full = i;
            lines += w.poll(&s, t + Duration::from_millis(i * 10)).logs.len();
        }
        assert_eq!(lines, 1);
        // It stops, then starts again 20 s later: one more line.
        assert!(w.poll(&s, t + Duration::from_secs(1)).logs.is_empty());
        s.dropped_queue_full += 5;
        assert_eq!(w.poll(&s, t + Duration::from_secs(20)).logs.len(), 1);
    }

    #[test]
    fn parameters_are_a_params_file_for_the_node() {
        let s = Settings::defaults("").expect("embedded rig");
        let y = parameters_yaml(&s, "/dragline/dragline_equilibrium");
        assert!(y.starts_with("/dragline/dragline_equilibrium:\n  ros__parameters:\n"));
        assert!(y.contains("    record: true\n"), "{y}");
        assert!(y.contains("    bag_directory: \"./bags/\"\n"), "{y}");
        assert!(y.contains("    reel_speed: 0.1524\n"), "{y}");
        assert!(y.contains("    max_bag_size: 0\n"), "{y}");
        assert!(
            y.contains("    settle.rest_force_residual: 1.0e-6\n"),
            "{y}"
        );
        assert_eq!(y.lines().count(), 2 + PARAMETERS.len());
    }
}
