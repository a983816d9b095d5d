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
use crate::node::interface::{self, Qos, COMMAND_QOS, MEASURED_QOS};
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
/// A subscription whose messages are checked before use: decoded, and sent by a writer of the
/// subscription's type (a writer of another type on the same name is reported, not read).
struct Checked<M: RosType + serde::de::DeserializeOwned + 'static> {
    subscription: ros2_client::Subscription<M>,
    topic: TapTopic,
    source: Arc<str>,
    writers: WriterTypes,
}

impl<M: RosType + serde::de::DeserializeOwned + serde::Serialize + 'static> Checked<M> {
    /// Subscribes to the node-relative topic `relative` with `qos`.
    fn create(
        node: &mut ros2_client::Node,
        participant: &rustdds::DomainParticipant,
        resolver: &NameResolver,
        relative: &str,
        qos: Qos,
    ) -> Result<Checked<M>, NodeError> {
        let name = resolver.resolve_topic(relative)?;
        let profile = qos.ros2_client();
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
        Ok(Checked {
            subscription,
            topic: TapTopic::new::<M>(&name, qos, Direction::Received),
            source: Arc::from(name.as_str()),
            writers: WriterTypes::new(participant.clone(), M::message_type_name().dds_msg_type()),
        })
    }

    /// Calls `take(message, sender's source timestamp in ns)` for every message that passes
    /// the checks, reporting the others on `events` as malformed, until the task is dropped.
    async fn each<F: FnMut(M, Option<u64>) -> Option<InputEvent>>(
        mut self,
        events: &mpsc::Sender<InputEvent>,
        mut take: F,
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
            if let Some(event) = take(msg, sent_ns) {
                let _ = events.send(event).await;
            }
        }
    }
}

pub struct CommandInput<M: CommandMessage + 'static> {
    input: Checked<M>,
    kind: InputKind,
}

impl<M: CommandMessage + 'static> CommandInput<M> {
    pub fn create(
        node: &mut ros2_client::Node,
        participant: &rustdds::DomainParticipant,
        resolver: &NameResolver,
        relative: &str,
        kind: InputKind,
    ) -> Result<CommandInput<M>, NodeError> {
        Ok(CommandInput {
            input: Checked::create(node, participant, resolver, relative, COMMAND_QOS)?,
            kind,
        })
    }

    /// Takes messages until the task is dropped.
    pub async fn run(self, tap: TapPoint, worker: WorkerHandle, events: mpsc::Sender<InputEvent>) {
        let (topic, source, kind) = (
            self.input.topic.clone(),
            Arc::clone(&self.input.source),
            self.kind,
        );
        self.input
            .each(&events, |msg, sent_ns| {
                // Publish time: the message's own stamp, else the sender's source timestamp.
                let stamp = msg.stamp_ns().or(sent_ns);
                tap.message(&topic, &msg, stamp);
                let update = msg.update(kind);
                let stamp = i64::try_from(stamp.unwrap_or_else(now_ns)).unwrap_or(i64::MAX);
                worker
                    .submit(update, Arc::clone(&source), stamp)
                    .err()
                    .map(|rejection| InputEvent::Rejected {
                        source: Arc::clone(&source),
                        update,
                        stamp_ns: stamp,
                        rejection,
                    })
            })
            .await;
    }
}

/// One measured-tension subscription, ready to run.
pub struct TensionInput {
    input: Checked<Float64>,
    reel: Reel,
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
        Ok(TensionInput {
            input: Checked::create(node, participant, resolver, relative, MEASURED_QOS)?,
            reel,
        })
    }

    /// Takes tensions until the task is dropped.
    pub async fn run(self, tap: TapPoint, events: mpsc::Sender<InputEvent>) {
        let (topic, source, reel) = (
            self.input.topic.clone(),
            Arc::clone(&self.input.source),
            self.reel,
        );
        self.input
            .each(&events, |msg, sent_ns| {
                tap.message(&topic, &msg, sent_ns);
                let stamp_ns = i64::try_from(sent_ns.unwrap_or_else(now_ns)).unwrap_or(i64::MAX);
                Some(InputEvent::Measured {
                    source: Arc::clone(&source),
                    reel,
                    tension_n: msg.data,
                    stamp_ns,
                })
            })
            .await;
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
