//! `~/settle` (`dragline_msgs/srv/Settle`): "where would the bucket be?". Each request is
//! answered on a copy of the node's engine, taken from the worker between two chunks (so
//! warm-started from the node's current state) and settled on a blocking thread; the node's
//! own target, state and publications are untouched.
//!
//! `success` is true only for a converged, reachable equilibrium within the rated loads (or past
//! one when the `over_rating` parameter is `warn`, the message saying so); otherwise `message`
//! says why (the value and the limit for a bad request, the engine's reason for an unreachable
//! one, the segment, its load and its rating for one past a rating, the report for a settle
//! that did not converge) and `state` holds the best state reached (empty
//! for a request refused before any settle). At most [`MAX_CONCURRENT`] answers are computed at
//! once; further requests wait their turn.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use futures::StreamExt;
use tokio::sync::{mpsc, Semaphore};

use crate::node::events::InputEvent;
use crate::node::interface::SERVICE_QOS;
use crate::node::msgs::{ServiceEventInfo, SettleEvent, SettleRequest, SettleResponse, Time};
use crate::node::publish;
use crate::node::rpc::{Call, RpcServer};
use crate::node::settings::{read, OverRating, SharedSettings};
use crate::node::tap::{TapPoint, TapTopic};
use crate::node::worker::WorkerHandle;
use crate::settle::SettleEngine;
use crate::settle::{Command, CommandError};

/// Service answers computed at the same time (each takes a core while it settles).
pub const MAX_CONCURRENT: usize = 1;

/// Steps between two looks at the stop flag.
const STEPS_PER_CHECK: u32 = 256;

/// The server and what answering needs.
pub struct SettleService {
    server: Arc<RpcServer<SettleRequest, SettleResponse>>,
    worker: WorkerHandle,
    settings: SharedSettings,
    tap: TapPoint,
    event_topic: TapTopic,
    events: mpsc::Sender<InputEvent>,
    stop: Arc<AtomicBool>,
    permits: Arc<Semaphore>,
}

impl SettleService {
    /// Wraps a created server; `name` is the service's fully qualified name.
    pub fn new(
        server: RpcServer<SettleRequest, SettleResponse>,
        name: &str,
        worker: WorkerHandle,
        settings: SharedSettings,
        tap: TapPoint,
        events: mpsc::Sender<InputEvent>,
        stop: Arc<AtomicBool>,
    ) -> SettleService {
        SettleService {
            server: Arc::new(server),
            worker,
            settings,
            tap,
            // Recorded as Jazzy's service introspection publishes (and rosbag2 records) it.
            event_topic: TapTopic::service_event::<SettleEvent>(name, SERVICE_QOS),
            events,
            stop,
            permits: Arc::new(Semaphore::new(MAX_CONCURRENT)),
        }
    }

    /// Serves requests until the task is dropped.
    pub async fn serve(self) {
        let this = Arc::new(self);
        let server = Arc::clone(&this.server);
        let requests = server.requests();
        futures::pin_mut!(requests);
        while let Some(r) = requests.next().await {
            match r {
                Ok((call, req)) => {
                    this.record(&call, ServiceEventInfo::REQUEST_RECEIVED, Some(&req), None);
                    let me = Arc::clone(&this);
                    tokio::spawn(async move {
                        let resp = me.answer(&req).await;
                        me.record(&call, ServiceEventInfo::RESPONSE_SENT, None, Some(&resp));
                        if let Err(e) = me.server.reply(&call, &resp).await {
                            me.log(
                                crate::node::msgs::Log::WARN,
                                format!("~/settle: {e} ({} layout)", call.layout.as_str()),
                            )
                            .await;
                        }
                    });
                }
                Err(e) => tracing::warn!("~/settle: bad request: {e}"),
            }
        }
    }

    /// Records one service event (REQUEST_RECEIVED with the request, RESPONSE_SENT with the
    /// response), stamped now, as rcl's service introspection in `contents` mode.
    fn record(
        &self,
        call: &Call,
        event_type: u8,
        request: Option<&SettleRequest>,
        response: Option<&SettleResponse>,
    ) {
        if !self.tap.is_active() {
            return;
        }
        let event = SettleEvent {
            info: ServiceEventInfo {
                event_type,
                stamp: Time::now(),
                client_gid: call.client_gid(),
                sequence_number: call.sequence_number(),
            },
            request: request.into_iter().cloned().collect(),
            response: response.into_iter().cloned().collect(),
        };
        let sent_ns = u64::try_from(event.info.stamp.to_nanos()).ok();
        self.tap.message(&self.event_topic, &event, sent_ns);
    }

    async fn log(&self, level: u8, msg: String) {
        let _ = self.events.send(InputEvent::Log { level, msg }).await;
    }

    async fn answer(&self, req: &SettleRequest) -> SettleResponse {
        let cmd = Command {
            hoist_length_m: req.hoist_length,
            drag_length_m: req.drag_length,
            boom_azimuth_rad: req.boom_azimuth,
            payload: None,
        };
        let settings = read(&self.settings);
        if let Err(e) = cmd.validate(&settings.rig.limits) {
            return SettleResponse {
                success: false,
                message: format!("request refused: {e}"),
                ..Default::default()
            };
        }
        let Ok(_permit) = Arc::clone(&self.permits).acquire_owned().await else {
            return refused("the node is shutting down");
        };
        let Ok(engine) = self.worker.snapshot().await else {
            return refused("the node is shutting down");
        };
        let stop = Arc::clone(&self.stop);
        let settled = tokio::task::spawn_blocking(move || settle_copy(engine, &cmd, &stop)).await;
        let (mut engine, wall_time_s) = match settled {
            Ok(Ok(x)) => x,
            Ok(Err(reason)) => return refused(&reason.to_string()),
            Err(e) => return refused(&format!("the settle failed: {e}")),
        };
        let mut eq = engine.equilibrium();
        eq.report.wall_time_s = wall_time_s;
        let stamp = Time::now();
        let state = publish::with_loads(
            publish::state(&eq.command, stamp, &eq.pose, &eq.report, &settings, stamp),
            eq.tight_line.as_ref(),
        );
        let over = eq
            .tight_line
            .as_ref()
            .filter(|_| eq.report.converged)
            .and_then(|t| t.over_rating())
            .map(crate::tight_line::Rated::refusal);
        let refuse = settings.over_rating == OverRating::Refuse;
        let (success, message) = match (&eq.unreachable, eq.report.converged, over) {
            (Some(u), _, _) => (false, format!("unreachable: {}", u.reason)),
            (None, false, _) => (false, state.report.message.clone()),
            (None, true, Some(text)) if refuse => (false, format!("over a rated load: {text}")),
            (None, true, over) => (
                true,
                format!(
                    "carry angle {:.2} deg; {}{}",
                    eq.pose.carry_or_nan_deg(),
                    state.report.message,
                    over.map(|t| format!("; WARNING, accepted past a rated load: {t}"))
                        .unwrap_or_default()
                ),
            ),
        };
        self.log(
            crate::node::msgs::Log::INFO,
            format!(
                "~/settle hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad: {message}",
                cmd.hoist_length_m, cmd.drag_length_m, cmd.boom_azimuth_rad
            ),
        )
        .await;
        SettleResponse {
            success,
            message,
            state,
        }
    }
}

fn refused(reason: &str) -> SettleResponse {
    SettleResponse {
        success: false,
        message: reason.to_owned(),
        ..Default::default()
    }
}

/// Why a copy of the engine gave no answer (the text goes back as the response's message).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum CopyError {
    /// The engine refused the request's command.
    #[error("request refused: {0}")]
    Refused(#[from] CommandError),
    /// The node stopped while the copy was settling.
    #[error("the node is shutting down")]
    ShuttingDown,
}

/// Retargets the copy and settles it (on a blocking thread). Stops early when `stop` is set.
fn settle_copy(
    mut engine: Box<dyn SettleEngine>,
    cmd: &Command,
    stop: &AtomicBool,
) -> Result<(Box<dyn SettleEngine>, f64), CopyError> {
    let t0 = Instant::now();
    engine.command(cmd)?;
    while !engine.advance(STEPS_PER_CHECK) {
        if stop.load(Ordering::Relaxed) {
            return Err(CopyError::ShuttingDown);
        }
    }
    Ok((engine, t0.elapsed().as_secs_f64()))
}
