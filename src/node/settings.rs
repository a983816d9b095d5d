//! What the node's parameters set, as plain data ([`Settings`]), shared between the parameter
//! callbacks, the worker and the publishers ([`SharedSettings`]). The parameters themselves
//! (names, types, rules, and how each reads and writes these fields) are in
//! [`crate::node::params`].

use std::sync::{Arc, RwLock};

use crate::rig::{RigSpec, SettleSpec};
use crate::settle::{Command, Method};

/// How `~/settle` maps requests and replies onto DDS (see ros2-client's `ServiceMapping`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServiceMappingChoice {
    /// rmw_cyclonedds_cpp's layout (request id in the payload). Same host only, as
    /// ros2-client documents it.
    Cyclone,
    /// The RPC-over-DDS "enhanced" mapping rmw_fastrtps uses (request id in inline QoS).
    Enhanced,
}

impl ServiceMappingChoice {
    /// The parameter's spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            ServiceMappingChoice::Cyclone => "cyclone",
            ServiceMappingChoice::Enhanced => "enhanced",
        }
    }

    /// The layout a server prefers for a request that fits several ([`crate::node::rpc`]).
    pub fn layout(self) -> crate::node::rpc::Layout {
        match self {
            ServiceMappingChoice::Cyclone => crate::node::rpc::Layout::Cyclone,
            ServiceMappingChoice::Enhanced => crate::node::rpc::Layout::Enhanced,
        }
    }

    /// The ros2-client mapping (for clients: `dragline call-settle`).
    pub fn mapping(self) -> ros2_client::ServiceMapping {
        match self {
            ServiceMappingChoice::Cyclone => ros2_client::ServiceMapping::Cyclone,
            ServiceMappingChoice::Enhanced => ros2_client::ServiceMapping::Enhanced,
        }
    }
}

/// `over_rating`: what the node does with a command whose equilibrium puts a segment past its
/// rated load (the command line's `--over-rating` too).
pub use crate::tight_line::OverRating;

/// Everything the parameters set, as plain data. Shared as [`SharedSettings`].
#[derive(Debug, Clone)]
pub struct Settings {
    /// `rig_file`: path of the rig file; empty for the embedded reference rig.
    pub rig_file: String,
    /// The rig `rig_file` names, loaded and validated.
    pub rig: Arc<RigSpec>,
    /// `preset`: artificial-load preset name; empty for the rig's default.
    pub preset: String,
    /// `reel_speed`, `swing_speed`, `settle.*` (the rest of the rig's settle section as loaded).
    pub settle: SettleSpec,
    /// `settle.max_wall`: wall time after which a settle is stopped, not converged (s).
    pub max_wall_s: f64,
    /// `transient_rate`: `~/transient` (and `/tf` while settling) rate, Hz; 0 switches it off.
    pub transient_rate_hz: f64,
    /// `tf_rate`: rate at which the last equilibrium's `/tf` is re-sent, Hz; 0: only on change.
    pub tf_rate_hz: f64,
    /// `world_frame`: the fixed frame of every pose, marker and transform.
    pub world_frame: String,
    /// `frame_prefix`: prepended to body names to make their tf frame ids.
    pub frame_prefix: String,
    /// `initial.*`: the command the node settles at startup.
    pub initial: Command,
    /// `engine`: the settle method (`static`, the default, or `dynamic`).
    pub engine: Method,
    /// `service_mapping`.
    pub service_mapping: ServiceMappingChoice,
    /// `over_rating`: refuse (default) or only warn about an equilibrium past a rated load.
    pub over_rating: OverRating,
    /// `tight_line_warn_margin`: the `<node>: tight line` diagnostics go WARN when the smaller
    /// margin to a rating is below this (m).
    pub tight_line_warn_margin_m: f64,
    /// `record`, `bag_directory`, `max_bag_size`, `max_bag_duration`.
    pub recording: RecordingSettings,
    /// Counts the run-time changes of the parameters a settle is made with (`rig_file`,
    /// `preset`, `reel_speed`, `swing_speed`, `settle.*`): the worker restarts a settle in
    /// progress when it moves, so that the change takes effect at once.
    pub settle_generation: u64,
}

/// The recording parameters (rosbag2's names for the roll-over limits).
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingSettings {
    /// `record`: whether every message is recorded to a bag.
    pub record: bool,
    /// `bag_directory`: where the bag files go (created if missing).
    pub bag_directory: String,
    /// `max_bag_size`: roll over to a new file at this size, bytes; 0: no limit.
    pub max_bag_size_bytes: u64,
    /// `max_bag_duration`: roll over once a file spans this long, s; 0: no limit.
    pub max_bag_duration_s: f64,
}

impl Default for RecordingSettings {
    fn default() -> Self {
        RecordingSettings {
            record: true,
            bag_directory: "./bags/".into(),
            max_bag_size_bytes: 0,
            max_bag_duration_s: 0.0,
        }
    }
}

/// Settings shared between the parameter callbacks, the worker and the publishers.
pub type SharedSettings = Arc<RwLock<Settings>>;

impl Settings {
    /// The preset name to use (`None`: the rig's default).
    pub fn preset_name(&self) -> Option<&str> {
        (!self.preset.is_empty()).then_some(self.preset.as_str())
    }

    /// The tf frame id of a body.
    pub fn body_frame(&self, body: &str) -> String {
        format!("{}{body}", self.frame_prefix)
    }
}

/// A copy of the current settings (a poisoned lock still holds valid settings: every write is
/// a whole-value apply that leaves them unchanged on error).
pub fn read(settings: &SharedSettings) -> Settings {
    with(settings, Settings::clone)
}

/// `f` of the current settings, without copying them (for one field on a hot path: the
/// worker looks between every chunk of RK4 steps).
pub fn with<T>(settings: &SharedSettings, f: impl FnOnce(&Settings) -> T) -> T {
    match settings.read() {
        Ok(g) => f(&g),
        Err(poisoned) => f(&poisoned.into_inner()),
    }
}

/// The period of a publication rate (Hz): `None` when it is off (0) or too slow to represent,
/// so that no rate a parameter holds can make a timer panic.
pub fn period(hz: f64) -> Option<std::time::Duration> {
    if hz > 0.0 {
        std::time::Duration::try_from_secs_f64(1.0 / hz).ok()
    } else {
        None
    }
}
