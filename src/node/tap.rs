//! The one place every message the node receives or publishes passes through, so that a
//! recorder (or a test probe, or a statistics counter) can be attached without touching the
//! topics: [`Tap::on_message`] gets the topic's description, the two times and the CDR bytes
//! as they are (or were) on the wire.
//!
//! The MCAP recorder attaches as it is: [`crate::record::RecorderHandle`] implements [`Tap`].
//! Not tapped: the parameter services (their effect is in `/parameter_events`, which is), and
//! what ros2-client handles itself (`ros_discovery_info`).

use std::sync::Arc;

use serde::Serialize;

use crate::node::error::NodeError;
use crate::node::interface::Qos;
use crate::node::msgs::{to_cdr, MessageStamp, RosType};
use crate::record::type_hash::rihs01;
use crate::record::{
    offered_qos_profiles_yaml, QosYamlStyle, RecorderHandle, TopicInfo, ROS2IDL_SCHEMA_ENCODING,
};

/// Which way a message went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Taken from a subscription or a service request.
    Received,
    /// Published, or sent as a service reply.
    Published,
}

/// A tapped topic: the recorder's [`TopicInfo`] (name, `pkg/msg/Type`, `ros2msg` definition,
/// offered QoS) and the direction.
#[derive(Debug, Clone)]
pub struct TapTopic {
    /// What the recorder needs to know about the topic.
    pub info: Arc<TopicInfo>,
    /// Received or published.
    pub direction: Direction,
}

impl TapTopic {
    /// The description of fully qualified topic `topic` of type `T` with QoS `qos`.
    pub fn new<T: RosType>(topic: &str, qos: Qos, direction: Direction) -> TapTopic {
        TapTopic {
            info: TopicInfo::new(topic, T::TYPE_NAME, T::definition(), qos_yaml(qos)),
            direction,
        }
    }

    /// A service's event topic `<service>/_service_event` of event type `E`
    /// (`pkg/srv/T_Event`), recorded as rosbag2 Jazzy records service introspection: schema
    /// `ros2idl` (the only encoding in which every reader finds the `pkg/srv/...` types), the
    /// type hash of `E`'s rosidl description.
    pub fn service_event<E: RosType>(service: &str, qos: Qos) -> TapTopic {
        let hash = rihs01(E::TYPE_NAME, &E::definition()).ok();
        TapTopic {
            info: TopicInfo::with_schema(
                format!("{service}/{SERVICE_EVENT_SUFFIX}"),
                E::TYPE_NAME,
                ROS2IDL_SCHEMA_ENCODING,
                E::idl(),
                hash,
                qos_yaml(qos),
            ),
            direction: Direction::Published,
        }
    }
}

/// The last name of a service's event topic (rcl's `RCL_SERVICE_INTROSPECTION_TOPIC_POSTFIX`).
pub const SERVICE_EVENT_SUFFIX: &str = "_service_event";

/// rosbag2's `offered_qos_profiles` YAML of one publisher with `qos`.
fn qos_yaml(qos: Qos) -> String {
    offered_qos_profiles_yaml(&[qos.recorded()], QosYamlStyle::default())
}

/// A sink for every message of the node.
pub trait Tap: Send + Sync {
    /// One message: `cdr` with its 4-byte encapsulation header; `log_time_ns` when the node
    /// received or sent it, `publish_time_ns` when its sender sent it (ns since the epoch).
    fn on_message(&self, topic: &TapTopic, log_time_ns: u64, publish_time_ns: u64, cdr: &[u8]);
}

impl Tap for RecorderHandle {
    fn on_message(&self, topic: &TapTopic, log_time_ns: u64, publish_time_ns: u64, cdr: &[u8]) {
        // A full queue is counted in the recorder's status; the node never waits for the disk.
        let _ = self.record(&topic.info, log_time_ns, publish_time_ns, cdr.to_vec());
    }
}

/// The node's tap point: nothing attached by default, in which case no bytes are made.
#[derive(Clone, Default)]
pub struct TapPoint {
    taps: Vec<Arc<dyn Tap>>,
}

impl std::fmt::Debug for TapPoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TapPoint")
            .field("taps", &self.taps.len())
            .finish()
    }
}

impl TapPoint {
    /// Attaches a tap.
    pub fn attach(&mut self, tap: Arc<dyn Tap>) {
        self.taps.push(tap);
    }

    /// Whether anything is attached.
    pub fn is_active(&self) -> bool {
        !self.taps.is_empty()
    }

    /// Passes one message to every tap (serialized once). `publish_time_ns`: the sender's time
    /// when known (a received sample's source timestamp), else now.
    pub fn message<M: Serialize>(&self, topic: &TapTopic, msg: &M, publish_time_ns: Option<u64>) {
        if self.taps.is_empty() {
            return;
        }
        let now = now_ns();
        match to_cdr(msg) {
            Ok(cdr) => {
                for t in &self.taps {
                    t.on_message(topic, now, publish_time_ns.unwrap_or(now), &cdr);
                }
            }
            Err(e) => tracing::warn!(
                "tap: cannot serialize a {} message: {e}",
                topic.info.type_name
            ),
        }
    }
}

/// The system clock in ns since the epoch.
pub fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

/// A publisher whose every message goes through the [`TapPoint`] first. A write that fails
/// (would-block with a full window, a stopped participant) is logged and dropped: no
/// publisher may hold up or crash the node.
pub struct TappedPublisher<M: Serialize> {
    publisher: ros2_client::Publisher<M>,
    topic: TapTopic,
    tap: TapPoint,
}

impl<M: Serialize + RosType + MessageStamp> TappedPublisher<M> {
    /// Creates the publisher on `node` for fully qualified topic `name`.
    pub fn create(
        node: &mut ros2_client::Node,
        name: &str,
        qos: Qos,
        tap: &TapPoint,
    ) -> Result<TappedPublisher<M>, NodeError> {
        let ros_name = crate::node::names::to_ros2_client_name(name)?;
        let profile = qos.ros2_client();
        let topic = node
            .create_topic(&ros_name, M::message_type_name(), &profile)
            .map_err(|e| NodeError::create(name, e))?;
        let publisher = node
            .create_publisher::<M>(&topic, Some(profile))
            .map_err(|e| NodeError::create(name, e))?;
        Ok(TappedPublisher {
            publisher,
            topic: TapTopic::new::<M>(name, qos, Direction::Published),
            tap: tap.clone(),
        })
    }

    /// The fully qualified topic name.
    pub fn name(&self) -> &str {
        &self.topic.info.topic
    }

    /// Taps (publish time: the message's stamp, else now) and publishes `msg`.
    pub async fn publish(&self, msg: M) {
        self.tap.message(&self.topic, &msg, msg.stamp_ns());
        if let Err(e) = self.publisher.async_publish(msg).await {
            tracing::warn!("publish on {} failed, message dropped: {e}", self.name());
        }
    }

    /// Taps and publishes `msg` without waiting (for threads outside the executor).
    pub fn publish_now(&self, msg: M) {
        self.tap.message(&self.topic, &msg, msg.stamp_ns());
        if let Err(e) = self.publisher.publish(msg) {
            tracing::warn!("publish on {} failed, message dropped: {e}", self.name());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::interface::LATCHED_QOS;
    use crate::node::msgs::Float64;
    use std::sync::Mutex;

    #[derive(Default)]
    struct Probe(Mutex<Vec<(String, String, Vec<u8>)>>);

    impl Tap for Probe {
        fn on_message(&self, topic: &TapTopic, _log: u64, _publish: u64, cdr: &[u8]) {
            if let Ok(mut v) = self.0.lock() {
                v.push((
                    topic.info.topic.clone(),
                    topic.info.type_name.clone(),
                    cdr.to_vec(),
                ));
            }
        }
    }

    #[test]
    fn every_attached_tap_gets_the_wire_bytes() {
        let topic =
            TapTopic::new::<Float64>("/dragline/carry_angle", LATCHED_QOS, Direction::Published);
        assert!(topic.info.definition.contains("float64 data"));
        assert!(
            topic.info.offered_qos_profiles.contains("transient_local")
                || topic.info.offered_qos_profiles.contains("durability: 1")
        );
        let mut point = TapPoint::default();
        assert!(!point.is_active());
        point.message(&topic, &Float64 { data: 1.0 }, None);
        let probe = Arc::new(Probe::default());
        point.attach(probe.clone());
        point.message(&topic, &Float64 { data: -0.5 }, Some(7));
        let got = probe.0.lock().map(|v| v.clone()).unwrap_or_default();
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].0, "/dragline/carry_angle");
        assert_eq!(got[0].1, "std_msgs/msg/Float64");
        assert_eq!(
            got[0].2,
            to_cdr(&Float64 { data: -0.5 }).unwrap_or_default()
        );
    }
}
