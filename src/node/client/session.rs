//! The DDS side of a client: a participant from the environment (`ROS_DOMAIN_ID`,
//! `ROS_AUTOMATIC_DISCOVERY_RANGE`, `ROS_LOCALHOST_ONLY`, as the node reads them), a
//! ros2-client node of its own (`/dragline_client_<pid>`, no `/rosout`), and the three
//! operations: send a command and wait for its answer, watch `state`, call `~/settle`.
//!
//! [`Session::open`] spawns the spinner: call it inside a tokio runtime.

use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::{Node, NodeName, NodeOptions, Publisher, Subscription};

use crate::node::client::answer::{answers, refusal, Answer};
use crate::node::client::endpoints::Endpoints;
use crate::node::context::{ContextError, DiscoveryRange, RosEnvironment};
use crate::node::interface::{Qos, COMMAND_QOS, LATCHED_QOS, SERVICE_QOS};
use crate::node::msgs::{
    settle_service_type_name, Command as CommandMsg, DiagnosticArray, EquilibriumState, Header,
    RosType, SettleRequest, SettleResponse, Time,
};
use crate::node::names::{to_ros2_client_name, NameError};
use crate::node::rcl::RosArgs;
use crate::node::settings::ServiceMappingChoice;

/// How often a client looks at its subscriptions while it waits.
const POLL: Duration = Duration::from_millis(10);
/// After discovery, before the first write: our side matches before the remote reader (or the
/// server's reply writer) is ready, and a volatile sample written before that is lost.
const MATCH_GRACE: Duration = Duration::from_millis(200);
/// The same for a service: the server may not yet have matched our reply reader.
const SERVICE_GRACE: Duration = Duration::from_secs(1);

/// After the first `state` a watcher gets, how long it collects more to show the newest as the
/// latched one (see [`Session::watch`]).
const LATCHED_WINDOW: Duration = Duration::from_millis(300);

/// The next state `stream` (subscribed to `name`) gives before `until` (`None`: no limit);
/// `None` at the limit or when the stream ends. Unreadable samples are skipped.
async fn next_state<S, I, E>(
    stream: &mut S,
    name: &str,
    until: Option<tokio::time::Instant>,
) -> Option<EquilibriumState>
where
    S: futures::Stream<Item = Result<(EquilibriumState, I), E>> + Unpin,
    E: std::fmt::Display,
{
    loop {
        let next = match until {
            Some(t) => tokio::time::timeout_at(t, stream.next()).await.ok()?,
            None => stream.next().await,
        };
        match next? {
            Ok((s, _)) => return Some(s),
            Err(e) => tracing::debug!("{name}: cannot read a message: {e}"),
        }
    }
}

/// Why a client gave no answer.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// The `--ros-args` name a node that ROS 2 would reject.
    #[error("{0}")]
    Name(#[from] NameError),
    /// The ROS environment or the DDS participant.
    #[error("{0}")]
    Context(#[from] ContextError),
    /// ros2-client refused to create an entity.
    #[error("cannot create {what}: {reason}")]
    Create {
        /// The node, topic or service.
        what: String,
        /// ros2-client's message.
        reason: String,
    },
    /// Nothing matched on `on` within the time allowed.
    #[error(
        "no node found on {on} within {secs} s (looking for {node} on ROS_DOMAIN_ID {domain_id}{hint}). \
         Start it (`dragline node`) with the same ROS_DOMAIN_ID, or name it: \
         `--ros-args -r __ns:=/NS -r __node:=NAME` as the node was started, and ROS_DOMAIN_ID=N; \
         the node's startup banner prints the exact command"
    )]
    NoNode {
        /// The topic or service looked at.
        on: String,
        /// The node looked for.
        node: String,
        /// The time allowed, s.
        secs: f64,
        /// The domain id in force.
        domain_id: u16,
        /// More, when the discovery range is not the default.
        hint: String,
    },
    /// The node was there but gave no answer in time.
    #[error("{node} took the request but gave no answer on {on} within {secs} s (a settle may take longer: raise --timeout)")]
    NoAnswer {
        /// Where the answer was awaited.
        on: String,
        /// The node.
        node: String,
        /// The time allowed, s.
        secs: f64,
    },
    /// A write or read failed.
    #[error("{what}: {reason}")]
    Dds {
        /// What was being done.
        what: String,
        /// The DDS error.
        reason: String,
    },
}

fn create_error(what: &str, e: impl std::fmt::Debug) -> ClientError {
    ClientError::Create {
        what: what.to_owned(),
        reason: format!("{e:?}"),
    }
}

/// A client's DDS participant and node, and the names of the node it talks to.
pub struct Session {
    endpoints: Endpoints,
    env: RosEnvironment,
    node: Node,
    _context: ros2_client::Context,
}

impl Session {
    /// The participant and node, for the node that `ros` (the client's `--ros-args`) names.
    pub fn open(ros: &RosArgs) -> Result<Session, ClientError> {
        let endpoints = Endpoints::from_ros_args(ros)?;
        let env = RosEnvironment::from_env()?;
        let context = env.create_context()?;
        let me = format!("dragline_client_{}", std::process::id());
        let name = NodeName::new("/", &me).map_err(|e| create_error(&me, e))?;
        let mut node = context
            .new_node(name, NodeOptions::new().enable_rosout(false))
            .map_err(|e| create_error(&me, e))?;
        let spinner = node.spinner().map_err(|e| create_error(&me, e))?;
        tokio::spawn(async move {
            if let Err(e) = spinner.spin().await {
                tracing::debug!("the ros2-client spinner stopped: {e:?}");
            }
        });
        Ok(Session {
            endpoints,
            env,
            node,
            _context: context,
        })
    }

    /// The node's names.
    pub fn endpoints(&self) -> &Endpoints {
        &self.endpoints
    }

    /// What the environment made of `ROS_*` that rcl would warn about.
    pub fn warnings(&self) -> &[String] {
        &self.env.warnings
    }

    fn topic<M: RosType>(&mut self, name: &str, qos: Qos) -> Result<rustdds::Topic, ClientError> {
        self.node
            .create_topic(
                &to_ros2_client_name(name)?,
                M::message_type_name(),
                &qos.ros2_client(),
            )
            .map_err(|e| create_error(name, e))
    }

    fn subscription<M: RosType + serde::de::DeserializeOwned>(
        &mut self,
        name: &str,
        qos: Qos,
    ) -> Result<Subscription<M>, ClientError> {
        let t = self.topic::<M>(name, qos)?;
        self.node
            .create_subscription::<M>(&t, Some(qos.ros2_client()))
            .map_err(|e| create_error(name, e))
    }

    /// The error for "nothing answered on `on` within `timeout`".
    pub fn no_node(&self, on: &str, timeout: Duration) -> ClientError {
        let hint = match self.env.discovery_range {
            DiscoveryRange::Off => {
                ", ROS_AUTOMATIC_DISCOVERY_RANGE=OFF: this client discovers no one"
            }
            DiscoveryRange::Localhost => ", discovery limited to this host",
            _ => "",
        };
        ClientError::NoNode {
            on: on.to_owned(),
            node: self.endpoints.node.clone(),
            secs: timeout.as_secs_f64(),
            domain_id: self.env.domain_id,
            hint: hint.to_owned(),
        }
    }

    /// Waits until `p` has matched a subscriber (then [`MATCH_GRACE`]); `false` at `end`.
    async fn matched<M: serde::Serialize>(&self, p: &Publisher<M>, end: Instant) -> bool {
        while p.get_subscription_count(&self.node) == 0 {
            if Instant::now() >= end {
                return false;
            }
            tokio::time::sleep(POLL).await;
        }
        tokio::time::sleep(MATCH_GRACE).await;
        true
    }

    /// Sends the full command (on `command`, stamped now) and waits for the node's answer to
    /// it: its `state` (converged or not) or its refusal on `/diagnostics`.
    pub async fn command(
        &mut self,
        hoist_length_m: f64,
        drag_length_m: f64,
        boom_azimuth_rad: f64,
        timeout: Duration,
    ) -> Result<Answer, ClientError> {
        let end = Instant::now() + timeout;
        let e = self.endpoints.clone();
        let states = self.subscription::<EquilibriumState>(&e.state, LATCHED_QOS)?;
        let diagnostics = self.subscription::<DiagnosticArray>(&e.diagnostics, LATCHED_QOS)?;
        let t = self.topic::<CommandMsg>(&e.command, COMMAND_QOS)?;
        let publisher = self
            .node
            .create_publisher::<CommandMsg>(&t, Some(COMMAND_QOS.ros2_client()))
            .map_err(|x| create_error(&e.command, x))?;
        if !self.matched(&publisher, end).await {
            return Err(self.no_node(&e.command, timeout));
        }
        let sent = CommandMsg {
            header: Header {
                stamp: Time::now(),
                frame_id: String::new(),
            },
            hoist_length: hoist_length_m,
            drag_length: drag_length_m,
            boom_azimuth: boom_azimuth_rad,
        };
        publisher
            .async_publish(sent.clone())
            .await
            .map_err(|x| ClientError::Dds {
                what: format!("cannot publish on {}", e.command),
                reason: format!("{x:?}"),
            })?;
        while Instant::now() < end {
            while let Ok(Some((s, _))) = states.take() {
                if answers(&s, &sent) {
                    return Ok(Answer::State(Box::new(s)));
                }
            }
            while let Ok(Some((d, _))) = diagnostics.take() {
                if let Some(r) = refusal(&d, &e.node_name, &e.command, &sent) {
                    return Ok(Answer::Refused(r));
                }
            }
            tokio::time::sleep(POLL).await;
        }
        Err(ClientError::NoAnswer {
            on: e.state,
            node: e.node,
            secs: timeout.as_secs_f64(),
        })
    }

    /// Calls `on_state` with the latched `state` (once the node is found) and each newer one
    /// after, until it returns `false` or `timeout` (`None`: no limit) has passed. Returns how
    /// many states it showed; [`ClientError::NoNode`] when the time ran out before the first.
    ///
    /// A late joiner may first be sent older states too (a reliable writer keeps samples that
    /// readers which have left never acknowledged), so the latched one is the newest that
    /// arrives within [`LATCHED_WINDOW`] of the first, and a state no newer (by
    /// `header.stamp`) than the last one shown is skipped.
    pub async fn watch(
        &mut self,
        timeout: Option<Duration>,
        mut on_state: impl FnMut(&EquilibriumState) -> bool,
    ) -> Result<u64, ClientError> {
        let name = self.endpoints.state.clone();
        let states = self.subscription::<EquilibriumState>(&name, LATCHED_QOS)?;
        let end = timeout.map(|t| tokio::time::Instant::now() + t);
        let stream = states.async_stream();
        futures::pin_mut!(stream);
        let stamp = |s: &EquilibriumState| s.header.stamp.to_nanos();
        let Some(mut latched) = next_state(&mut stream, &name, end).await else {
            return match timeout {
                Some(t) => Err(self.no_node(&name, t)),
                None => Ok(0),
            };
        };
        let window = tokio::time::Instant::now() + LATCHED_WINDOW;
        let until = end.map_or(window, |e| e.min(window));
        loop {
            match next_state(&mut stream, &name, Some(until)).await {
                Some(s) if stamp(&s) > stamp(&latched) => latched = s,
                Some(_) => {}
                None => break,
            }
        }
        let mut shown = 1;
        let mut last = stamp(&latched);
        if !on_state(&latched) {
            return Ok(shown);
        }
        while let Some(s) = next_state(&mut stream, &name, end).await {
            if stamp(&s) <= last {
                continue;
            }
            shown += 1;
            last = stamp(&s);
            if !on_state(&s) {
                break;
            }
        }
        Ok(shown)
    }

    /// Calls `~/settle` with the node's service mapping `mapping` and returns its response.
    pub async fn call_settle(
        &mut self,
        request: SettleRequest,
        mapping: ServiceMappingChoice,
        timeout: Duration,
    ) -> Result<SettleResponse, ClientError> {
        let end = tokio::time::Instant::now() + timeout;
        let name = self.endpoints.settle.clone();
        let client = self
            .node
            .create_client::<SettleRequest, SettleResponse>(
                mapping.mapping(),
                &to_ros2_client_name(&name)?,
                &settle_service_type_name(),
                SERVICE_QOS.ros2_client(),
                SERVICE_QOS.ros2_client(),
            )
            .map_err(|e| create_error(&name, e))?;
        if tokio::time::timeout_at(end, client.wait_for_service(&self.node))
            .await
            .is_err()
        {
            return Err(self.no_node(&name, timeout));
        }
        tokio::time::sleep(SERVICE_GRACE).await;
        let id = client
            .async_send_request(request)
            .await
            .map_err(|e| ClientError::Dds {
                what: format!("cannot send the request to {name}"),
                reason: format!("{e:?}"),
            })?;
        match tokio::time::timeout_at(end, client.async_receive_response(id)).await {
            Ok(Ok(r)) => Ok(r),
            Ok(Err(e)) => Err(ClientError::Dds {
                what: format!("cannot read the response of {name}"),
                reason: format!("{e:?}"),
            }),
            Err(_) => Err(ClientError::NoAnswer {
                on: name,
                node: self.endpoints.node.clone(),
                secs: timeout.as_secs_f64(),
            }),
        }
    }
}
