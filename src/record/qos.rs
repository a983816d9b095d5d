//! QoS profiles rendered as rosbag2's `offered_qos_profiles` channel metadata (YAML).
//!
//! rosbag2 stores, for each topic, the QoS offered by every publisher it saw, as a YAML sequence
//! of maps (yaml-cpp's `Dump` layout). `ros2 bag play` reads it back to choose its own QoS.
//! Bags of format version 9 and later (Iron, Jazzy, ...) spell the policies as words
//! (`reliable`); older ones (Humble) as the `rmw` enum integers (`1`). A Jazzy reader of a lone
//! `.mcap` without a `rosbag2` metadata record expects the words.

use std::fmt::Write as _;

/// Reliability policy (`rmw_qos_reliability_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reliability {
    /// Left to the middleware.
    SystemDefault,
    /// Retransmit until acknowledged.
    Reliable,
    /// Send once.
    BestEffort,
}

/// Durability policy (`rmw_qos_durability_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    /// Left to the middleware.
    SystemDefault,
    /// Late joiners get the last `depth` samples ("latched").
    TransientLocal,
    /// Late joiners get nothing old.
    Volatile,
}

/// History policy (`rmw_qos_history_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum History {
    /// Left to the middleware.
    SystemDefault,
    /// Keep the last `depth` samples.
    KeepLast,
    /// Keep everything (bounded by resource limits).
    KeepAll,
    /// Not known (what rosbag2 writes for a publisher discovered over the graph).
    Unknown,
}

/// Liveliness policy (`rmw_qos_liveliness_policy_e`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Liveliness {
    /// Left to the middleware.
    SystemDefault,
    /// Asserted by the middleware while the process runs.
    Automatic,
    /// Asserted by the application per topic.
    ManualByTopic,
}

/// A duration as `rmw_time_t`: whole seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RmwTime {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, 0 ..= 999 999 999 (except for [`RmwTime::INFINITE`]).
    pub nsec: u64,
}

impl RmwTime {
    /// `RMW_DURATION_INFINITE` (2^63 - 1 ns), what rosbag2 writes for "no deadline" etc.
    pub const INFINITE: RmwTime = RmwTime {
        sec: 9_223_372_036,
        nsec: 854_775_807,
    };
    /// `RMW_DURATION_UNSPECIFIED` (0 s): the middleware's default.
    pub const UNSPECIFIED: RmwTime = RmwTime { sec: 0, nsec: 0 };
}

/// How the policy enums are spelled in the YAML.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QosYamlStyle {
    /// Words (`reliable`, `keep_last`): rosbag2 bag format 9 and later (Iron, Jazzy, ...).
    Names,
    /// `rmw` enum integers (`1`, `2`): rosbag2 before format 9 (Humble).
    Integers,
}

impl Default for QosYamlStyle {
    /// Integers when the crate is built with the `humble` feature, words otherwise.
    fn default() -> Self {
        if cfg!(feature = "humble") {
            QosYamlStyle::Integers
        } else {
            QosYamlStyle::Names
        }
    }
}

/// One publisher's offered QoS, as rosbag2 records it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QosProfile {
    /// History policy.
    pub history: History,
    /// History depth in samples (0 when unknown).
    pub depth: u32,
    /// Reliability policy.
    pub reliability: Reliability,
    /// Durability policy.
    pub durability: Durability,
    /// Deadline period.
    pub deadline: RmwTime,
    /// Lifespan of a sample.
    pub lifespan: RmwTime,
    /// Liveliness policy.
    pub liveliness: Liveliness,
    /// Liveliness lease duration.
    pub liveliness_lease_duration: RmwTime,
    /// `avoid_ros_namespace_conventions` flag.
    pub avoid_ros_namespace_conventions: bool,
}

impl QosProfile {
    /// Keep-last `depth`, reliable, volatile, no deadline or lifespan: ROS 2's default
    /// publisher profile (`rmw_qos_profile_default`) as rosbag2 writes it.
    pub fn reliable(depth: u32) -> Self {
        QosProfile {
            history: History::KeepLast,
            depth,
            reliability: Reliability::Reliable,
            durability: Durability::Volatile,
            deadline: RmwTime::INFINITE,
            lifespan: RmwTime::INFINITE,
            liveliness: Liveliness::Automatic,
            liveliness_lease_duration: RmwTime::INFINITE,
            avoid_ros_namespace_conventions: false,
        }
    }

    /// Like [`QosProfile::reliable`] but best effort (sensor data).
    pub fn best_effort(depth: u32) -> Self {
        QosProfile {
            reliability: Reliability::BestEffort,
            ..QosProfile::reliable(depth)
        }
    }

    /// Like [`QosProfile::reliable`] but transient local (latched: `/tf_static`, parameters).
    pub fn transient_local(depth: u32) -> Self {
        QosProfile {
            durability: Durability::TransientLocal,
            ..QosProfile::reliable(depth)
        }
    }
}

/// Renders the `offered_qos_profiles` YAML of a topic: one entry per publisher, in yaml-cpp's
/// layout as rosbag2 writes it. An empty slice gives `[]`.
pub fn offered_qos_profiles_yaml(profiles: &[QosProfile], style: QosYamlStyle) -> String {
    if profiles.is_empty() {
        return "[]".to_string();
    }
    let mut out = String::new();
    for (i, p) in profiles.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        let word = |name: &'static str, number: u8| -> String {
            match style {
                QosYamlStyle::Names => name.to_string(),
                QosYamlStyle::Integers => number.to_string(),
            }
        };
        let history = match p.history {
            History::SystemDefault => word("system_default", 0),
            History::KeepLast => word("keep_last", 1),
            History::KeepAll => word("keep_all", 2),
            History::Unknown => word("unknown", 3),
        };
        let reliability = match p.reliability {
            Reliability::SystemDefault => word("system_default", 0),
            Reliability::Reliable => word("reliable", 1),
            Reliability::BestEffort => word("best_effort", 2),
        };
        let durability = match p.durability {
            Durability::SystemDefault => word("system_default", 0),
            Durability::TransientLocal => word("transient_local", 1),
            Durability::Volatile => word("volatile", 2),
        };
        let liveliness = match p.liveliness {
            Liveliness::SystemDefault => word("system_default", 0),
            Liveliness::Automatic => word("automatic", 1),
            Liveliness::ManualByTopic => word("manual_by_topic", 3),
        };
        // Writing to a String cannot fail.
        let _ = write!(
            out,
            "- history: {history}\n  depth: {depth}\n  reliability: {reliability}\n  \
             durability: {durability}\n  deadline:\n{deadline}  lifespan:\n{lifespan}  \
             liveliness: {liveliness}\n  liveliness_lease_duration:\n{lease}  \
             avoid_ros_namespace_conventions: {avoid}",
            depth = p.depth,
            deadline = time_yaml(p.deadline),
            lifespan = time_yaml(p.lifespan),
            lease = time_yaml(p.liveliness_lease_duration),
            avoid = p.avoid_ros_namespace_conventions,
        );
    }
    out
}

fn time_yaml(t: RmwTime) -> String {
    format!("    sec: {}\n    nsec: {}\n", t.sec, t.nsec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jazzy_style_matches_rosbag2_layout() {
        let yaml = offered_qos_profiles_yaml(&[QosProfile::reliable(10)], QosYamlStyle::Names);
        let expected = "- history: keep_last\n  depth: 10\n  reliability: reliable\n  \
                        durability: volatile\n  deadline:\n    sec: 9223372036\n    \
                        nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  \
                        liveliness: automatic\n  liveliness_lease_duration:\n    \
                        sec: 9223372036\n    nsec: 854775807\n  \
                        avoid_ros_namespace_conventions: false";
        assert_eq!(yaml, expected);
    }

    #[test]
    fn humble_style_uses_rmw_integers() {
        let yaml = offered_qos_profiles_yaml(
            &[QosProfile::transient_local(1), QosProfile::best_effort(5)],
            QosYamlStyle::Integers,
        );
        let value: serde_yaml_ng::Value = serde_yaml_ng::from_str(&yaml).expect("valid YAML");
        let seq = value.as_sequence().expect("a sequence");
        assert_eq!(seq.len(), 2);
        assert_eq!(seq[0]["durability"].as_u64(), Some(1));
        assert_eq!(seq[0]["history"].as_u64(), Some(1));
        assert_eq!(seq[1]["reliability"].as_u64(), Some(2));
        assert_eq!(seq[1]["depth"].as_u64(), Some(5));
        assert_eq!(seq[1]["deadline"]["nsec"].as_u64(), Some(854_775_807));
    }

    #[test]
    fn no_publishers_is_an_empty_sequence() {
        assert_eq!(offered_qos_profiles_yaml(&[], QosYamlStyle::Names), "[]");
    }
}
