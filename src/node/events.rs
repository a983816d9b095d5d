//! What the subscription and service tasks report to the publishers: [`InputEvent`], kept
//! below both its senders (inputs, service) and its reader (outputs). The worker's own events
//! are [`crate::node::worker::WorkerEvent`], beside the worker.

use std::sync::Arc;

use crate::rig::Reel;
use crate::settle::{CommandUpdate, Rejection};

/// What the subscription and service tasks report to the publishers.
#[derive(Debug)]
pub enum InputEvent {
    /// A command that failed its limits check.
    Rejected {
        /// Topic it came on.
        source: Arc<str>,
        /// What it asked.
        update: CommandUpdate,
        /// The command's stamp (ns since the epoch; the receive time if it had none).
        stamp_ns: i64,
        /// Why not.
        rejection: Rejection,
    },
    /// A sample on a command topic that does not decode as the topic's type (too short, a
    /// peer publishing another layout under the same type name).
    Malformed {
        /// Topic it came on.
        source: Arc<str>,
        /// The topic's type (`std_msgs/msg/Float64`).
        type_name: &'static str,
        /// The decoder's error.
        reason: String,
    },
    /// A measured rope tension (`hoist_tension_measured`, `drag_tension_measured`), not yet
    /// checked.
    Measured {
        /// Topic it came on.
        source: Arc<str>,
        /// Which rope.
        reel: Reel,
        /// The tension, N.
        tension_n: f64,
        /// Its stamp: the sender's source timestamp, else the receive time (ns since the epoch).
        stamp_ns: i64,
    },
    /// A log line (from the service, say).
    Log {
        /// [`crate::node::msgs::Log::INFO`], [`crate::node::msgs::Log::WARN`], ...
        level: u8,
        /// Text.
        msg: String,
    },
}
