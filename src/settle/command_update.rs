//! What arrives on the command topics, and how it becomes a full [`Command`]: the single-length
//! topics change one field of the latest accepted target and keep the others; `command` sets
//! all three. Every composed command is checked against the rig's limits before it is accepted.

use super::schedule::{Command, CommandError};
use crate::rig::Limits;
use crate::tight_line::Rated;

/// The range the rig accepts for a command field, with its unit (`None` for other fields and
/// for a length the rig does not reel).
pub fn limit_text(field: &str, limits: &Limits) -> Option<String> {
    let (r, unit) = match field {
        "hoist_length" => (limits.hoist_length_m?, "m"),
        "drag_length" => (limits.drag_length_m?, "m"),
        "boom_azimuth" => (limits.boom_azimuth_rad, "rad"),
        _ => return None,
    };
    Some(format!("[{}, {}] {unit}", r[0], r[1]))
}

/// One message from a command topic, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CommandUpdate {
    /// `hoist_length_cmd`, m.
    Hoist(f64),
    /// `drag_length_cmd`, m.
    Drag(f64),
    /// `boom_azimuth_cmd`, rad.
    Azimuth(f64),
    /// `command`: all three.
    Full {
        /// m.
        hoist_length_m: f64,
        /// m.
        drag_length_m: f64,
        /// rad.
        boom_azimuth_rad: f64,
    },
}

impl CommandUpdate {
    /// `base` with this update applied (the payload is kept).
    pub fn apply_to(&self, base: &Command) -> Command {
        let mut c = *base;
        c.payload = None;
        match *self {
            CommandUpdate::Hoist(v) => c.hoist_length_m = v,
            CommandUpdate::Drag(v) => c.drag_length_m = v,
            CommandUpdate::Azimuth(v) => c.boom_azimuth_rad = v,
            CommandUpdate::Full {
                hoist_length_m,
                drag_length_m,
                boom_azimuth_rad,
            } => {
                c.hoist_length_m = hoist_length_m;
                c.drag_length_m = drag_length_m;
                c.boom_azimuth_rad = boom_azimuth_rad;
            }
        }
        c
    }

    /// The field an update sets, for messages (`Full` names no single field).
    pub fn field(&self) -> Option<&'static str> {
        match self {
            CommandUpdate::Hoist(_) => Some("hoist_length"),
            CommandUpdate::Drag(_) => Some("drag_length"),
            CommandUpdate::Azimuth(_) => Some("boom_azimuth"),
            CommandUpdate::Full { .. } => None,
        }
    }
}

/// Why a command was not taken.
#[derive(Debug, Clone, PartialEq)]
pub enum Rejection {
    /// A value outside the rig's limits (NaN, infinite, negative, out of range).
    Invalid(CommandError),
    /// The settle found a state the rig cannot take (bucket below ground, slack hoist).
    Unreachable {
        /// The command.
        command: Command,
        /// The engine's explanation.
        reason: String,
    },
    /// The settled equilibrium puts a segment past its rated load (`tight_line`), and the node
    /// refuses such commands (its `over_rating` parameter).
    OverRating {
        /// The command.
        command: Command,
        /// The segment past its rating, its load and its rating.
        rated: Rated,
    },
}

impl Rejection {
    /// One line naming the value and the limit (`limits`: the rig's, to name the range even
    /// when the value is NaN or infinite).
    pub fn message(&self, source: &str, limits: &Limits) -> String {
        match self {
            Rejection::Invalid(e) => {
                let range = limit_text(e.field, limits)
                    .filter(|_| !e.problem.contains('['))
                    .map(|r| format!(" (the rig accepts {r})"))
                    .unwrap_or_default();
                // A topic takes SI only: say what to send if the value was in the other unit.
                let hint = e
                    .unit_hint()
                    .map(|h| format!("; if {} was meant, send {}", h.typed, h.si_text()))
                    .unwrap_or_default();
                format!(
                    "rejected command on {source}: {e}{range}{hint}; keeping the last good state"
                )
            }
            Rejection::Unreachable { command, reason } => format!(
                "rejected command on {source} (hoist_length {:.4} m, drag_length {:.4} m, boom_azimuth {:.4} rad): {reason}; back to the last good state",
                command.hoist_length_m, command.drag_length_m, command.boom_azimuth_rad
            ),
            Rejection::OverRating { command, rated } => format!(
                "rejected command on {source} (hoist_length {:.4} m, drag_length {:.4} m, boom_azimuth {:.4} rad): {}; back to the last good state",
                command.hoist_length_m,
                command.drag_length_m,
                command.boom_azimuth_rad,
                rated.refusal()
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejections_name_the_value_and_the_limit() {
        let limits = crate::rig::reference_rig().limits;
        let base = crate::settle::maneuver::paper_start();
        for (u, needles) in [
            (
                CommandUpdate::Drag(f64::NAN),
                ["drag_length = NaN", "[1.2, 6.1] m"],
            ),
            (
                CommandUpdate::Hoist(-1.0),
                ["hoist_length = -1", "[7.2, 10.4] m"],
            ),
            (
                CommandUpdate::Azimuth(f64::INFINITY),
                ["boom_azimuth = inf", "rad"],
            ),
        ] {
            let e = u.apply_to(&base).validate(&limits).expect_err("bad value");
            let m = Rejection::Invalid(e).message("/dragline/x", &limits);
            for n in needles {
                assert!(m.contains(n), "{n} not in: {m}");
            }
            assert!(m.contains("/dragline/x"), "{m}");
        }
        let e = CommandUpdate::Hoist(26.25)
            .apply_to(&base)
            .validate(&limits)
            .expect_err("26.25 m");
        let m = Rejection::Invalid(e).message("/dragline/x", &limits);
        assert!(m.contains("; if 26.25ft was meant, send 8.001 m;"), "{m}");
    }

    #[test]
    fn single_length_updates_keep_the_other_fields() {
        let base = Command {
            hoist_length_m: 8.0,
            drag_length_m: 4.6,
            boom_azimuth_rad: 0.1,
            payload: None,
        };
        let c = CommandUpdate::Drag(4.45).apply_to(&base);
        assert_eq!(
            (c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad),
            (8.0, 4.45, 0.1)
        );
        let c = CommandUpdate::Hoist(8.5).apply_to(&c);
        assert_eq!((c.hoist_length_m, c.drag_length_m), (8.5, 4.45));
        let c = CommandUpdate::Azimuth(-0.2).apply_to(&c);
        assert_eq!(c.boom_azimuth_rad, -0.2);
        let c = CommandUpdate::Full {
            hoist_length_m: 7.5,
            drag_length_m: 4.0,
            boom_azimuth_rad: 0.0,
        }
        .apply_to(&c);
        assert_eq!(
            (c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad),
            (7.5, 4.0, 0.0)
        );
    }
}
