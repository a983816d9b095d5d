//! What the node's outputs say about one command, as pure functions of the messages:
//!
//! - the equilibrium for a command sent on `command` is the `state` whose `command.header.stamp`
//!   is the stamp the client put on it (the node copies it there, converged or not);
//! - a command refused at once (a value outside the rig's limits) or after its settle (a state
//!   the rig cannot take) publishes no `state`: the node's `<node>: command` entry on
//!   `/diagnostics` turns WARN with the command's topic, its stamp and the reason;
//! - a `~/settle` response's verdict, from `success`, its `message` and its state's report.

use crate::node::msgs::{Command as CommandMsg, DiagnosticArray, DiagnosticStatus};
use crate::node::msgs::{EquilibriumState, SettleResponse};

/// What became of a command, or a `~/settle` request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// At rest: an equilibrium.
    Converged,
    /// A value outside the rig's limits: refused before any settle.
    Invalid,
    /// The settle found a state the rig cannot take (bucket below ground, slack hoist).
    Unreachable,
    /// The settle gave up before rest: the state is not an equilibrium.
    NotConverged,
    /// Anything else (the node shutting down, a failed settle).
    Failed,
}

/// A command the node refused, and its words for why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// [`Verdict::Invalid`] or [`Verdict::Unreachable`].
    pub verdict: Verdict,
    /// The node's message (names the value and the limit, or the reason).
    pub message: String,
}

/// The node's answer to one command.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// The `state` for the command (look at `report.converged`).
    State(Box<EquilibriumState>),
    /// The command was refused.
    Refused(Refusal),
}

impl Answer {
    /// The verdict.
    pub fn verdict(&self) -> Verdict {
        match self {
            Answer::State(s) if s.report.converged => Verdict::Converged,
            Answer::State(_) => Verdict::NotConverged,
            Answer::Refused(r) => r.verdict,
        }
    }
}

/// `true` when `state` answers the command `sent` (same stamp, as the node copies it).
pub fn answers(state: &EquilibriumState, sent: &CommandMsg) -> bool {
    state.command.header.stamp == sent.header.stamp
}

/// The refusal of `sent` (on topic `source`) that a `/diagnostics` array reports, if any:
/// the node `node_name`'s command entry at WARN with that source and `sent`'s stamp (the node
/// puts the command's stamp there, so an older refusal latched on the topic never matches).
/// Refused on arrival (a `field` is named): [`Verdict::Invalid`]; after the settle:
/// [`Verdict::Unreachable`].
pub fn refusal(
    diagnostics: &DiagnosticArray,
    node_name: &str,
    source: &str,
    sent: &CommandMsg,
) -> Option<Refusal> {
    let entry = format!("{node_name}: command");
    let status = diagnostics
        .status
        .iter()
        .find(|s| s.name == entry && s.level == DiagnosticStatus::WARN)?;
    let value = |key: &str| {
        status
            .values
            .iter()
            .find(|kv| kv.key == key)
            .map(|kv| kv.value.as_str())
    };
    let stamp = sent.header.stamp.to_nanos().to_string();
    if value("source") != Some(source) || value("stamp_ns") != Some(stamp.as_str()) {
        return None;
    }
    let verdict = if value("field").is_some() {
        Verdict::Invalid
    } else {
        Verdict::Unreachable
    };
    Some(Refusal {
        verdict,
        message: status.message.clone(),
    })
}

/// The verdict of a `~/settle` response (see `crate::node::service` for the messages).
pub fn service_verdict(r: &SettleResponse) -> Verdict {
    if r.success {
        Verdict::Converged
    } else if r.message.starts_with("request refused") {
        Verdict::Invalid
    } else if r.message.starts_with("unreachable") {
        Verdict::Unreachable
    } else if !r.state.report.message.is_empty() && !r.state.report.converged {
        Verdict::NotConverged
    } else {
        Verdict::Failed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::msgs::{Header, KeyValue, Time};

    fn sent() -> CommandMsg {
        CommandMsg {
            header: Header {
                stamp: Time::from_nanos(1_700_000_000_123_456_789),
                ..Default::default()
            },
            hoist_length: 8.001,
            drag_length: 0.1 + 0.2,
            boom_azimuth: 0.0,
        }
    }

    fn diagnostics(values: &[(&str, String)]) -> DiagnosticArray {
        DiagnosticArray {
            status: vec![DiagnosticStatus {
                level: DiagnosticStatus::WARN,
                name: "eq: command".into(),
                message: "rejected: why".into(),
                hardware_id: String::new(),
                values: values
                    .iter()
                    .map(|(k, v)| KeyValue {
                        key: (*k).into(),
                        value: v.clone(),
                    })
                    .collect(),
            }],
            ..Default::default()
        }
    }

    #[test]
    fn a_state_answers_the_command_with_its_stamp() {
        let mut s = EquilibriumState::default();
        assert!(!answers(&s, &sent()));
        s.command.header.stamp = sent().header.stamp;
        assert!(answers(&s, &sent()));
        s.report.converged = true;
        assert_eq!(Answer::State(Box::new(s)).verdict(), Verdict::Converged);
    }

    #[test]
    fn refusals_match_the_command_by_source_and_stamp() {
        let c = sent();
        let stamp = c.header.stamp.to_nanos().to_string();
        let invalid = diagnostics(&[
            ("source", "/ns/command".into()),
            ("stamp_ns", stamp.clone()),
            ("field", "drag_length".into()),
        ]);
        let r = refusal(&invalid, "eq", "/ns/command", &c).expect("refused");
        assert_eq!(r.verdict, Verdict::Invalid);
        assert_eq!(r.message, "rejected: why");
        assert_eq!(refusal(&invalid, "eq", "/other/command", &c), None);
        assert_eq!(refusal(&invalid, "other", "/ns/command", &c), None);
        let mut older = c.clone();
        older.header.stamp = Time::from_nanos(c.header.stamp.to_nanos() - 1);
        assert_eq!(refusal(&invalid, "eq", "/ns/command", &older), None);

        let unreachable = diagnostics(&[
            ("source", "/ns/command".into()),
            ("stamp_ns", stamp),
            ("reason", "bucket below ground".into()),
        ]);
        let r = refusal(&unreachable, "eq", "/ns/command", &c).expect("refused");
        assert_eq!(r.verdict, Verdict::Unreachable);
        assert_eq!(refusal(&unreachable, "eq", "/ns/command", &older), None);
        let mut ok = unreachable.clone();
        ok.status[0].level = DiagnosticStatus::OK;
        assert_eq!(refusal(&ok, "eq", "/ns/command", &c), None);
    }

    #[test]
    fn service_responses_have_verdicts() {
        let mut r = SettleResponse {
            success: true,
            ..Default::default()
        };
        assert_eq!(service_verdict(&r), Verdict::Converged);
        r.success = false;
        r.message = "request refused: drag_length = 100 m".into();
        assert_eq!(service_verdict(&r), Verdict::Invalid);
        r.message = "unreachable: bucket below ground".into();
        assert_eq!(service_verdict(&r), Verdict::Unreachable);
        r.message = "did not converge".into();
        r.state.report.message = "did not converge".into();
        assert_eq!(service_verdict(&r), Verdict::NotConverged);
        r.state.report.message.clear();
        r.message = "the node is shutting down".into();
        assert_eq!(service_verdict(&r), Verdict::Failed);
    }
}
