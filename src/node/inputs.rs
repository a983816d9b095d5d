//! The command subscriptions: `hoist_length_cmd`, `drag_length_cmd`, `boom_azimuth_cmd`
//! (`std_msgs/msg/Float64`) and `command` (`dragline_msgs/msg/Command`), reliable, volatile,
//! keep-last 10. Each runs as its own task: take, tap, hand to the worker's inbox (a cheap
//! check, never a settle), report a rejection to the publishers.
//!
//! The measured tensions, `hoist_tension_measured` and `drag_tension_measured`
//! (`std_msgs/msg/Float64`, N; best effort, volatile, keep-last 10): take, tap, hand to the
//! publishers, which pair them and estimate the payload beside the settle.

use std::sync::Arc;

use futures::StreamExt;
use tokio::sync::mpsc;

use crate::node::error::NodeError;
use crate::node::events::InputEvent;
use crate::node::interface::{self, COMMAND_QOS, MEASURED_QOS};
use crate::node::msgs::{Command as CommandMsg, Float64, MessageStamp, RosType};
use crate::node::names::{to_ros2_client_name, NameResolver};
use crate::node::tap::{now_ns, Direction, TapPoint, TapTopic};
use crate::node::worker::WorkerHandle;
use crate::node::writer_types::WriterTypes;
use crate::rig::Reel;
use crate::settle::CommandUpdate;

/// A message type that carries a command update.
pub trait CommandMessage:
    RosType + MessageStamp + serde::de::DeserializeOwned + serde::Serialize + Send
{
    /// The update, given which topic it came on.
    fn update(&self, kind: InputKind) -> CommandUpdate;
}

/// Which command topic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// `hoist_length_cmd`.
    Hoist,
    /// `drag_length_cmd`.
    Drag,
    /// `boom_azimuth_cmd`.
    Azimuth,
    /// `command`.
    Full,
}

impl CommandMessage for Float64 {
    fn update(&self, kind: InputKind) -> CommandUpdate {
        match kind {
            InputKind::Hoist => CommandUpdate::Hoist(self.data),
            InputKind::Drag => CommandUpdate::Drag(self.data),
            // `Full` never carries a Float64; treat it as an azimuth to stay total.
            InputKind::Azimuth | InputKind::Full => CommandUpdate::Azimuth(self.data),
        }
    }
}

impl CommandMessage for CommandMsg {
    fn update(&self, _: InputKind) -> CommandUpdate {
        CommandUpdate::Full {
            hoist_length_m: self.hoist_length,
            drag_length_m: self.drag_length,
            boom_azimuth_rad: self.boom_azimuth,
        }
    }
}

/// One command subscription, ready to run.
pub struct CommandInput<M: CommandMessage> {
    subscription: ros2_client::Subscription<M>,
    kind: InputKind,
    topic: TapTopic,
    source: Arc<str>,
    writers: WriterTypes,
}

impl<M: CommandMessage + 'static> CommandInput<M> {
    /// Subscribes to the node-relative topic `relative`.
    pub fn create(
        node: &mut ros2_client::Node,
        participant: &rustdds::DomainParticipant,
        resolver: &NameResolver,
        relative: &str,
        kind: InputKind,
    ) -> Result<CommandInput<M>, NodeError> {
        let name = resolver.resolve_topic(relative)?;
        let profile = COMMAND_QOS.ros2_client();
        let topic = node
            .create_topic(
                &to_ros2_client_name(&name)?,
                M::message_type_name(),
                &profile,
            )
            .map_err(|e| NodeError::create(&name, e))?;
        let subscription = node
            .create_subscription::<M>(&topic, Some(profile))
            .map_err(|e| NodeError::create(&name, e))?;
        Ok(CommandInput {
            subscription,
            kind,
            topic: TapTopic::new::<M>(&name, COMMAND_QOS, Direction::Received),
            source: Arc::from(name.as_str()),
            writers: WriterTypes::new(participant.clone(), M::message_type_name().dds_msg_type()),
        })
    }

    /// Takes messages until the task is dropped.
    pub async fn run(
        mut self,
        tap: TapPoint,
        worker: WorkerHandle,
        events: mpsc::Sender<InputEvent>,
    ) {
        let stream = self.subscription.async_stream();
        futures::pin_mut!(stream);
        while let Some(r) = stream.next().await {
            let malformed = |reason: String| InputEvent::Malformed {
                source: Arc::clone(&self.source),
                type_name: M::TYPE_NAME,
                reason,
            };
            let (msg, info) = match r {
                Ok(x) => x,
                Err(e) => {
                    let _ = events.send(malformed(e.to_string())).await;
                    continue;
                }
            };
            if let Some(found) = self.writers.mismatch(info.publisher_gid()) {
                let _ = events.send(malformed(self.writers.reason(&found))).await;
                continue;
            }
            let sent_ns = info
                .source_timestamp()
                .and_then(|t| u64::try_from(t.to_nanos()).ok())
                .filter(|t| *t > 0);
            // Publish time: the message's own stamp, else the sender's source timestamp.
            let stamp = msg.stamp_ns().or(sent_ns);
            tap.message(&self.topic, &msg, stamp);
            let update = msg.update(self.kind);
            let stamp = i64::try_from(stamp.unwrap_or_else(now_ns)).unwrap_or(i64::MAX);
            if let Err(rejection) = worker.submit(update, Arc::clone(&self.source), stamp) {
                let _ = events
                    .send(InputEvent::Rejected {
                        source: Arc::clone(&self.source),
                        update,
                        stamp_ns: stamp,
                        rejection,
                    })
                    .await;
            }
        }
    }
}

/// One measured-tension subscription, ready to run.
pub struct TensionInput {
    subscription: ros2_client::Subscription<Float64>,
    reel: Reel,
    topic: TapTopic,
    source: Arc<str>,
    writers: WriterTypes,
}

impl TensionInput {
    /// Subscribes to the node-relative topic `relative`.
    pub fn create(
        node: &mut ros2_client::Node,
        participant: &rustdds::DomainParticipant,
        resolver: &NameResolver,
        relative: &str,
        reel: Reel,
    ) -> Result<TensionInput, NodeError> {
        let name = resolver.resolve_topic(relative)?;
        let profile = MEASURED_QOS.ros2_client();
        let topic = node
            .create_topic(
                &to_ros2_client_name(&name)?,
                Float64::message_type_name(),
                &profile,
            )
            .map_err(|e| NodeError::create(&name, e))?;
        let subscription = node
            .create_subscription::<Float64>(&topic, Some(profile))
            .map_err(|e| NodeError::create(&name, e))?;
        Ok(TensionInput {
            subscription,
            reel,
            topic: TapTopic::new::<Float64>(&name, MEASURED_QOS, Direction::Received),
            source: Arc::from(name.as_str()),
            writers: WriterTypes::new(
                participant.clone(),
                Float64::message_type_name().dds_msg_type(),
            ),
        })
    }

    /// Takes tensions until the task is dropped.
    pub async fn run(mut self, tap: TapPoint, events: mpsc::Sender<InputEvent>) {
        let stream = self.subscription.async_stream();
        futures::pin_mut!(stream);
        while let Some(r) = stream.next().await {
            let malformed = |reason: String| InputEvent::Malformed {
                source: Arc::clone(&self.source),
                type_name: Float64::TYPE_NAME,
                reason,
            };
            let (msg, info) = match r {
                Ok(x) => x,
                Err(e) => {
                    let _ = events.send(malformed(e.to_string())).await;
                    continue;
                }
            };
            if let Some(found) = self.writers.mismatch(info.publisher_gid()) {
                let _ = events.send(malformed(self.writers.reason(&found))).await;
                continue;
            }
            let sent_ns = info
                .source_timestamp()
                .and_then(|t| u64::try_from(t.to_nanos()).ok())
                .filter(|t| *t > 0);
            tap.message(&self.topic, &msg, sent_ns);
            let stamp_ns = i64::try_from(sent_ns.unwrap_or_else(now_ns)).unwrap_or(i64::MAX);
            let _ = events
                .send(InputEvent::Measured {
                    source: Arc::clone(&self.source),
                    reel: self.reel,
                    tension_n: msg.data,
                    stamp_ns,
                })
                .await;
        }
    }
}

/// All four command subscriptions and the two measured tensions, spawned on the runtime.
pub fn spawn_all(
    node: &mut ros2_client::Node,
    participant: &rustdds::DomainParticipant,
    resolver: &NameResolver,
    tap: &TapPoint,
    worker: &WorkerHandle,
    events: &mpsc::Sender<InputEvent>,
) -> Result<Vec<tokio::task::JoinHandle<()>>, NodeError> {
    let mut tasks = Vec::new();
    for (relative, kind) in [
        (interface::HOIST_LENGTH_CMD, InputKind::Hoist),
        (interface::DRAG_LENGTH_CMD, InputKind::Drag),
        (interface::BOOM_AZIMUTH_CMD, InputKind::Azimuth),
    ] {
        let input = CommandInput::<Float64>::create(node, participant, resolver, relative, kind)?;
        tasks.push(tokio::spawn(input.run(
            tap.clone(),
            worker.clone(),
            events.clone(),
        )));
    }
    let input = CommandInput::<CommandMsg>::create(
        node,
        participant,
        resolver,
        interface::COMMAND,
        InputKind::Full,
    )?;
    tasks.push(tokio::spawn(input.run(
        tap.clone(),
        worker.clone(),
        events.clone(),
    )));
    for (relative, reel) in [
        (interface::HOIST_TENSION_MEASURED, Reel::Hoist),
        (interface::DRAG_TENSION_MEASURED, Reel::Drag),
    ] {
        let input = TensionInput::create(node, participant, resolver, relative, reel)?;
        tasks.push(tokio::spawn(input.run(tap.clone(), events.clone())));
    }
    Ok(tasks)
}
