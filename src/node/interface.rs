//! The node's ROS 2 interface as data: default node name and namespace, every topic and service
//! name as written (node-relative, resolved with [`crate::node::names::NameResolver`], so
//! `__ns`, `__node` and `-r from:=to` apply), and the QoS of each.

use std::time::Duration;

/// Node name unless `-r __node:=` says otherwise.
pub const NODE_NAME: &str = "dragline_equilibrium";
/// Namespace unless `-r __ns:=` says otherwise.
pub const NAMESPACE: &str = "/dragline";

/// Subscription: hoist length from the drum, m (`std_msgs/msg/Float64`).
pub const HOIST_LENGTH_CMD: &str = "hoist_length_cmd";
/// Subscription: drag length from the drum, m (`std_msgs/msg/Float64`).
pub const DRAG_LENGTH_CMD: &str = "drag_length_cmd";
/// Subscription: boom azimuth, rad (`std_msgs/msg/Float64`).
pub const BOOM_AZIMUTH_CMD: &str = "boom_azimuth_cmd";
/// Subscription: all three at once (`dragline_msgs/msg/Command`).
pub const COMMAND: &str = "command";

/// Subscription: the hoist rope tension measured at the rig's hoist measuring point, N
/// (`std_msgs/msg/Float64`).
pub const HOIST_TENSION_MEASURED: &str = "hoist_tension_measured";
/// Subscription: the drag rope tension measured at the rig's drag measuring point, N
/// (`std_msgs/msg/Float64`).
pub const DRAG_TENSION_MEASURED: &str = "drag_tension_measured";

/// Latched: the loads against the rated loads and both margins to a rating, after each
/// converged, accepted equilibrium (`dragline_msgs/msg/TightLine`).
pub const TIGHT_LINE: &str = "~/tight_line";
/// Latched: the payload estimated from the latest pair of measured tensions
/// (`dragline_msgs/msg/PayloadEstimate`).
pub const PAYLOAD_ESTIMATE: &str = "payload_estimate";

/// Latched: bucket reference point and orientation (`geometry_msgs/msg/PoseStamped`).
pub const BUCKET_POSE: &str = "bucket_pose";
/// Latched: carry angle, rad, lip up positive (`std_msgs/msg/Float64`).
pub const CARRY_ANGLE: &str = "carry_angle";
/// Latched: `tension/<segment>`, the segment's largest element tension, N (`std_msgs/msg/Float64`).
pub const TENSION_PREFIX: &str = "tension/";
/// Latched: the whole equilibrium (`dragline_msgs/msg/EquilibriumState`).
pub const STATE: &str = "state";
/// Latched: ropes and bodies for RViz / Foxglove (`visualization_msgs/msg/MarkerArray`).
pub const MARKERS: &str = "~/markers";
/// While settling: the state so far, `report.converged` false (`dragline_msgs/msg/EquilibriumState`).
pub const TRANSIENT: &str = "~/transient";
/// `world` → each body (`tf2_msgs/msg/TFMessage`).
pub const TF: &str = "/tf";
/// Settling, at rest, command rejected, not converged (`diagnostic_msgs/msg/DiagnosticArray`).
pub const DIAGNOSTICS: &str = "/diagnostics";
/// Log lines (`rcl_interfaces/msg/Log`).
pub const ROSOUT: &str = "/rosout";
/// Service: "where would the bucket be?" (`dragline_msgs/srv/Settle`).
pub const SETTLE_SERVICE: &str = "~/settle";

/// A QoS profile in ROS 2 terms, convertible to ros2-client's and to the recorder's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Reliable (else best effort).
    pub reliable: bool,
    /// Transient local (else volatile).
    pub transient_local: bool,
    /// Keep-last depth.
    pub depth: u32,
    /// Sample lifespan (`None`: infinite).
    pub lifespan: Option<Duration>,
}

/// What `ros2 topic pub` offers and the command subscriptions ask: reliable, volatile, keep-last 10.
pub const COMMAND_QOS: Qos = Qos {
    reliable: true,
    transient_local: false,
    depth: 10,
    lifespan: None,
};

/// The measured-tension subscriptions: best effort, volatile, keep-last 10. A best-effort reader
/// matches both a reliable writer (`ros2 topic pub`) and a sensor driver's best-effort
/// `SensorDataQoS`; a tension that is lost is replaced by the next one.
pub const MEASURED_QOS: Qos = Qos {
    reliable: false,
    transient_local: false,
    depth: 10,
    lifespan: None,
};

/// Latched outputs: reliable, transient local, keep-last 1, so a late joiner gets the latest.
pub const LATCHED_QOS: Qos = Qos {
    reliable: true,
    transient_local: true,
    depth: 1,
    lifespan: None,
};

/// `~/transient`: reliable, volatile, keep-last 10.
pub const STREAM_QOS: Qos = COMMAND_QOS;

/// `/rosout` as rcl publishes it: reliable, transient local, keep-last 1000, lifespan 10 s.
pub const ROSOUT_QOS: Qos = Qos {
    reliable: true,
    transient_local: true,
    depth: 1000,
    lifespan: Some(Duration::from_secs(10)),
};

/// `/parameter_events` as rclcpp publishes it (`rmw_qos_profile_parameter_events`): reliable,
/// volatile, keep-last 1000.
pub const PARAMETER_EVENTS_QOS: Qos = Qos {
    reliable: true,
    transient_local: false,
    depth: 1000,
    lifespan: None,
};

/// Service request and reply topics: rmw's `rmw_qos_profile_services_default`.
pub const SERVICE_QOS: Qos = COMMAND_QOS;

/// How long a reliable write may wait for room in the writer's window before it is dropped
/// (and logged): short, as no publisher may hold up the node.
pub const WRITE_WAIT: Duration = Duration::from_millis(50);

impl Qos {
    /// ros2-client's profile.
    pub fn ros2_client(&self) -> ros2_client::QosProfile {
        use ros2_client::qos::{Durability, History, WhenFull};
        let base = ros2_client::QosProfile::publisher_default();
        let base = if self.reliable {
            base.reliability_reliable(WhenFull::Wait(WRITE_WAIT))
        } else {
            base.reliability_best_effort()
        };
        base.durability(if self.transient_local {
            Durability::TransientLocal
        } else {
            Durability::Volatile
        })
        .history(History::KeepLast {
            depth: self.depth as usize,
        })
        .lifespan(self.lifespan)
    }

    /// The recorder's `offered_qos_profiles` entry.
    pub fn recorded(&self) -> crate::record::QosProfile {
        use crate::record::{Durability, QosProfile, Reliability, RmwTime};
        let mut p = QosProfile::reliable(self.depth);
        if !self.reliable {
            p.reliability = Reliability::BestEffort;
        }
        if self.transient_local {
            p.durability = Durability::TransientLocal;
        }
        if let Some(l) = self.lifespan {
            p.lifespan = RmwTime {
                sec: l.as_secs(),
                nsec: u64::from(l.subsec_nanos()),
            };
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn qos_profiles_match_ros2_defaults() {
        let r = ROSOUT_QOS.recorded();
        assert_eq!(r.depth, 1000);
        assert_eq!(r.durability, crate::record::Durability::TransientLocal);
        assert_eq!(r.lifespan.sec, 10);
        assert_eq!(
            COMMAND_QOS.recorded(),
            crate::record::QosProfile::reliable(10)
        );
    }
}
