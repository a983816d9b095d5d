//! The node's publishers and what it publishes when: the worker's and the subscriptions' events
//! become messages here (through [`crate::node::publish`] and the tap), on the async side.
//!
//! - settling: `~/transient` and `/tf` at the `transient_rate` parameter;
//! - at rest: `state`, `bucket_pose`, `carry_angle`, `tension/<segment>`, `~/markers`, `/tf`
//!   once (the latched topics hold it for late joiners), a `/rosout` info line;
//! - not converged: `state` with `report.converged` false (nothing else: the other latched
//!   topics keep the last converged answer), a `/rosout` warning;
//! - then, a few ms after `state`: `~/tight_line`, the loads and both margins to a rating
//!   (computed beside the settle: [`crate::node::analysis`]);
//! - rejected: a `/rosout` warning naming the value and the limit (or the segment past its
//!   rating, its load and its rating), nothing else published;
//! - a new pair of measured tensions: `payload_estimate` once the estimate is made beside the
//!   settle (a refused one: a `/rosout` warning and the `<node>: payload` entry WARN instead);
//! - `/diagnostics`: `<node>: settle`, `<node>: command`, `<node>: tight line` (OK, WARN when
//!   tight or a margin is below `tight_line_warn_margin`, ERROR past a rating) and
//!   `<node>: recorder` (state, file, counts, drops), `<node>: payload` once tensions came, on
//!   every change (at most every 100 ms while retargeting) and once a second;
//! - recorder problems (queue full, unwritable directory, full disk): one `/rosout` line each;
//! - `/tf` again at the `tf_rate` parameter, so tf listeners keep the frames;
//! - every `/tf` through one gate, at most at the higher of the two rates: under a burst of
//!   answers the newest frames wait for the gate rather than going out at the command rate.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::model::Pose;
use crate::node::error::NodeError;
use crate::node::events::InputEvent;
use tokio::sync::mpsc;

use crate::model::System;
use crate::node::analysis::{self, Accepted, SideResult, TensionPair};
use crate::node::interface::{self, Qos, LATCHED_QOS, ROSOUT_QOS, STREAM_QOS};
use crate::node::msgs::{
    DiagnosticArray, DiagnosticStatus, EquilibriumState, Float64, Header, Log, MarkerArray,
    PayloadEstimate as PayloadEstimateMsg, PoseStamped, TFMessage, TightLine as TightLineMsg, Time,
};
use crate::node::names::NameResolver;
use crate::node::publish;
use crate::node::recording::NodeRecording;
use crate::node::rosout::{logger_name, Rosout};
use crate::node::settings::{period, read, with, SharedSettings};
use crate::node::tap::{TapPoint, TappedPublisher};
use crate::node::worker::{Target, WorkerEvent};
use crate::rig::Reel;
use crate::settle::{CommandUpdate, Rejection};
use crate::settle::{Equilibrium, SettleReport};

/// Diagnostics are re-sent this often even when nothing changes.
const DIAGNOSTICS_PERIOD: Duration = Duration::from_secs(1);
/// ... and not more often than this for routine changes (retargets in a burst).
const DIAGNOSTICS_MIN_GAP: Duration = Duration::from_millis(100);

/// The least time between two `/tf` messages when `transient_rate` and `tf_rate` are both 0
/// (then `/tf` goes out only when the frames change, and no faster than this).
const TF_MIN_GAP_OFF: Duration = Duration::from_millis(100);

/// The node's publishers and the little state it keeps about what it published.
pub struct Outputs {
    node_name: String,
    resolver: NameResolver,
    tap: TapPoint,
    settings: SharedSettings,
    state: TappedPublisher<EquilibriumState>,
    transient: TappedPublisher<EquilibriumState>,
    bucket_pose: TappedPublisher<PoseStamped>,
    carry_angle: TappedPublisher<Float64>,
    tensions: BTreeMap<String, TappedPublisher<Float64>>,
    markers: TappedPublisher<MarkerArray>,
    tf: TappedPublisher<TFMessage>,
    diagnostics: TappedPublisher<DiagnosticArray>,
    tight_line: TappedPublisher<TightLineMsg>,
    payload_estimate: TappedPublisher<PayloadEstimateMsg>,
    rosout: Rosout,
    diag_settle: DiagnosticStatus,
    diag_command: DiagnosticStatus,
    diag_tight_line: DiagnosticStatus,
    /// `<node>: payload`, once a measured tension has come.
    diag_payload: Option<DiagnosticStatus>,
    /// The accepted equilibrium the analyses work at.
    accepted: Option<Arc<Accepted>>,
    /// The sequence number of the equilibrium whose margins are being computed.
    margins_running: Option<u64>,
    /// Measured tensions since the last pair: hoist, drag (N, stamp).
    measured: [Option<(f64, i64)>; 2],
    /// An estimate is being made; the newest pair that came meanwhile waits here.
    estimate_running: bool,
    estimate_waiting: Option<TensionPair>,
    /// Where the analyses send their answers, and (until [`Outputs::side_results`] takes it)
    /// where the loop reads them.
    side_tx: mpsc::Sender<SideResult>,
    side_rx: Option<mpsc::Receiver<SideResult>>,
    /// Malformed samples per command topic: how many, and the last decoder error.
    malformed: BTreeMap<String, (u64, String)>,
    recording: NodeRecording,
    diag_sent: Option<Instant>,
    diag_dirty: bool,
    last_tf: Option<TFMessage>,
    last_tf_sent: Instant,
    /// The newest `/tf` held back by the rate gate ([`Outputs::send_tf`]), sent when it opens.
    pending_tf: Option<TFMessage>,
    /// Settled answers published (for logs and tests).
    pub settled_count: u64,
}

fn create<M: crate::node::msgs::RosType + crate::node::msgs::MessageStamp + serde::Serialize>(
    node: &mut ros2_client::Node,
    resolver: &NameResolver,
    relative: &str,
    qos: Qos,
    tap: &TapPoint,
) -> Result<TappedPublisher<M>, NodeError> {
    let name = resolver.resolve_topic(relative)?;
    TappedPublisher::create(node, &name, qos, tap)
}

impl Outputs {
    /// Creates every publisher: the latched ones, `~/transient`, `/tf`, `/diagnostics`, one
    /// `tension/<segment>` per segment of the startup rig, and `/rosout` unless `rosout` is false.
    /// `recording` is watched for the `/rosout` reports and the `<node>: recorder` diagnostics.
    pub fn create(
        node: &mut ros2_client::Node,
        resolver: &NameResolver,
        settings: &SharedSettings,
        tap: &TapPoint,
        rosout: bool,
        recording: NodeRecording,
    ) -> Result<Outputs, NodeError> {
        let s = read(settings);
        let mut tensions = BTreeMap::new();
        for r in &s.rig.ropes {
            let n = r.name.clone();
            let topic = format!("{}{n}", interface::TENSION_PREFIX);
            tensions.insert(n, create(node, resolver, &topic, LATCHED_QOS, tap)?);
        }
        let rosout_pub = if rosout {
            Some(create(node, resolver, interface::ROSOUT, ROSOUT_QOS, tap)?)
        } else {
            None
        };
        let node_name = resolver.node_name().to_owned();
        let hw = s.rig.name.clone();
        let (side_tx, side_rx) = mpsc::channel(16);
        Ok(Outputs {
            state: create(node, resolver, interface::STATE, LATCHED_QOS, tap)?,
            transient: create(node, resolver, interface::TRANSIENT, STREAM_QOS, tap)?,
            bucket_pose: create(node, resolver, interface::BUCKET_POSE, LATCHED_QOS, tap)?,
            carry_angle: create(node, resolver, interface::CARRY_ANGLE, LATCHED_QOS, tap)?,
            markers: create(node, resolver, interface::MARKERS, LATCHED_QOS, tap)?,
            tf: create(node, resolver, interface::TF, LATCHED_QOS, tap)?,
            diagnostics: create(node, resolver, interface::DIAGNOSTICS, LATCHED_QOS, tap)?,
            tight_line: create(node, resolver, interface::TIGHT_LINE, LATCHED_QOS, tap)?,
            payload_estimate: create(
                node,
                resolver,
                interface::PAYLOAD_ESTIMATE,
                LATCHED_QOS,
                tap,
            )?,
            tensions,
            rosout: Rosout::new(
                rosout_pub,
                logger_name(&resolver.fully_qualified_node_name()),
            ),
            diag_settle: publish::diagnostic(
                DiagnosticStatus::OK,
                &format!("{node_name}: settle"),
                "starting".into(),
                &hw,
                vec![],
            ),
            diag_command: publish::diagnostic(
                DiagnosticStatus::OK,
                &format!("{node_name}: command"),
                "no command yet".into(),
                &hw,
                vec![],
            ),
            diag_tight_line: publish::diagnostic(
                DiagnosticStatus::OK,
                &format!("{node_name}: tight line"),
                "no equilibrium yet".into(),
                &hw,
                vec![],
            ),
            diag_payload: None,
            accepted: None,
            margins_running: None,
            measured: [None, None],
            estimate_running: false,
            estimate_waiting: None,
            side_tx,
            side_rx: Some(side_rx),
            malformed: BTreeMap::new(),
            recording,
            node_name,
            resolver: resolver.clone(),
            tap: tap.clone(),
            settings: Arc::clone(settings),
            diag_sent: None,
            diag_dirty: true,
            last_tf: None,
            last_tf_sent: Instant::now(),
            pending_tf: None,
            settled_count: 0,
        })
    }

    /// Where the analyses' answers arrive, for the loop to hand to [`Outputs::on_side`] (once:
    /// later calls get `None`).
    pub fn side_results(&mut self) -> Option<mpsc::Receiver<SideResult>> {
        self.side_rx.take()
    }

    /// The logger.
    pub fn rosout(&self) -> &Rosout {
        &self.rosout
    }

    /// When the next timed publication is due (a held-back or re-sent `/tf`, or diagnostics).
    pub fn next_deadline(&self) -> Instant {
        let diag = self.next_diag_due();
        match self.next_tf_due() {
            Some(tf) => diag.min(tf),
            None => diag,
        }
    }

    /// Publishes what is due (see [`Outputs::next_deadline`]), and reports what the recorder
    /// has run into since the last look.
    pub async fn on_timer(&mut self) {
        self.watch_recorder().await;
        let now = Instant::now();
        if self.next_tf_due().is_some_and(|due| now >= due) {
            let tf = match self.pending_tf.take() {
                Some(tf) => Some(tf),
                None => self.last_tf.clone().map(|mut tf| {
                    let stamp = Time::now();
                    for t in &mut tf.transforms {
                        t.header.stamp = stamp;
                    }
                    tf
                }),
            };
            if let Some(tf) = tf {
                self.tf.publish(tf).await;
                self.last_tf_sent = now;
            }
        }
        if now >= self.next_diag_due() {
            self.send_diagnostics().await;
        }
    }

    /// The least time between two `/tf` messages: the period of the higher of `transient_rate`
    /// and `tf_rate`, so `/tf` keeps to its parameters however fast commands are answered.
    fn tf_gap(&self) -> Duration {
        let hz = with(&self.settings, |s| s.transient_rate_hz.max(s.tf_rate_hz));
        period(hz).unwrap_or(TF_MIN_GAP_OFF)
    }

    /// When a `/tf` is next due: a held-back one when the gate opens, else the last
    /// equilibrium's re-send at `tf_rate` (none if that is 0 or there is none yet).
    fn next_tf_due(&self) -> Option<Instant> {
        if self.pending_tf.is_some() {
            return Some(self.last_tf_sent + self.tf_gap());
        }
        let resend = period(with(&self.settings, |s| s.tf_rate_hz))?;
        self.last_tf.as_ref().map(|_| self.last_tf_sent + resend)
    }

    /// `/tf` now if the last went out at least [`Outputs::tf_gap`] ago, else held back (the
    /// newest replacing any held before it) and sent by [`Outputs::on_timer`] when the gap
    /// has passed: a burst of answers gives the rate's worth of `/tf`, the newest last.
    async fn send_tf(&mut self, tf: TFMessage) {
        let now = Instant::now();
        if now >= self.last_tf_sent + self.tf_gap() {
            self.pending_tf = None;
            self.tf.publish(tf).await;
            self.last_tf_sent = now;
        } else {
            self.pending_tf = Some(tf);
        }
    }

    fn next_diag_due(&self) -> Instant {
        match self.diag_sent {
            None => Instant::now(),
            Some(t) if self.diag_dirty => t + DIAGNOSTICS_MIN_GAP,
            Some(t) => t + DIAGNOSTICS_PERIOD,
        }
    }

    /// The recorder's news on `/rosout` (each problem once); a changed level is sent at once.
    async fn watch_recorder(&mut self) {
        let poll = self.recording.poll(&read(&self.settings));
        for (level, msg) in poll.logs {
            self.rosout.log(level, &msg).await;
        }
        if poll.changed {
            self.diag_dirty = true;
        }
    }

    /// The recording (where it writes, for the startup banner).
    pub fn recording(&self) -> &NodeRecording {
        &self.recording
    }

    /// The recording, for the shutdown to finish it.
    pub fn recording_mut(&mut self) -> &mut NodeRecording {
        &mut self.recording
    }

    async fn send_diagnostics(&mut self) {
        let hw = read(&self.settings).rig.name.clone();
        let (level, message, values) = self.recording.diagnostic();
        let recorder = publish::diagnostic(
            level,
            &format!("{}: recorder", self.node_name),
            message,
            &hw,
            values,
        );
        let msg = DiagnosticArray {
            header: Header {
                stamp: Time::now(),
                frame_id: String::new(),
            },
            status: [
                self.diag_settle.clone(),
                self.diag_command.clone(),
                self.diag_tight_line.clone(),
                recorder,
            ]
            .into_iter()
            .chain(self.diag_payload.clone())
            .chain(self.inputs_status())
            .collect(),
        };
        self.diagnostics.publish(msg).await;
        self.diag_sent = Some(Instant::now());
        self.diag_dirty = false;
    }

    fn set_settle(&mut self, level: u8, message: String, values: Vec<(&str, String)>) {
        let hw = read(&self.settings).rig.name.clone();
        self.diag_settle = publish::diagnostic(
            level,
            &format!("{}: settle", self.node_name),
            message,
            &hw,
            values,
        );
        self.diag_dirty = true;
    }

    fn set_command(&mut self, level: u8, message: String, values: Vec<(&str, String)>) {
        let hw = read(&self.settings).rig.name.clone();
        self.diag_command = publish::diagnostic(
            level,
            &format!("{}: command", self.node_name),
            message,
            &hw,
            values,
        );
        self.diag_dirty = true;
    }

    fn target_values(t: &Target) -> Vec<(&'static str, String)> {
        vec![
            ("source", t.source.to_string()),
            ("seq", t.seq.to_string()),
            ("hoist_length_m", format!("{}", t.command.hoist_length_m)),
            ("drag_length_m", format!("{}", t.command.drag_length_m)),
            (
                "boom_azimuth_rad",
                format!("{}", t.command.boom_azimuth_rad),
            ),
        ]
    }

    /// Handles one worker event.
    pub async fn on_worker(&mut self, ev: WorkerEvent) {
        match ev {
            WorkerEvent::Settling { target, retarget } => self.on_settling(&target, retarget),
            WorkerEvent::Transient {
                target,
                transient: _,
                pose,
                report,
            } => self.on_transient(&target, &pose, &report).await,
            WorkerEvent::Settled {
                target,
                equilibrium,
                model,
            } => self.on_settled(&target, *equilibrium, model).await,
            WorkerEvent::NotConverged {
                target,
                equilibrium,
            } => self.on_not_converged(&target, &equilibrium).await,
            WorkerEvent::Rejected { target, rejection } => {
                self.on_worker_rejected(&target, &rejection).await
            }
            WorkerEvent::Warning(msg) => self.rosout.log(Log::WARN, &msg).await,
        }
    }

    /// A new target: the command and settle diagnostics say so.
    fn on_settling(&mut self, target: &Target, retarget: bool) {
        tracing::debug!(
            "settling toward {:?} (seq {}, from {}{})",
            target.command,
            target.seq,
            target.source,
            if retarget { ", retargeted" } else { "" }
        );
        self.set_command(
            DiagnosticStatus::OK,
            format!("accepted from {}", target.source),
            Self::target_values(target),
        );
        self.set_settle(
            DiagnosticStatus::OK,
            "settling".into(),
            Self::target_values(target),
        );
    }

    /// A state on the way: `~/transient` and `/tf`.
    async fn on_transient(&mut self, target: &Target, pose: &Pose, report: &SettleReport) {
        let s = read(&self.settings);
        let stamp = Time::now();
        let state = publish::state(
            &target.command,
            Time::from_nanos(target.stamp_ns),
            pose,
            report,
            &s,
            stamp,
        );
        self.transient.publish(state).await;
        self.send_tf(publish::tf(pose, &s, stamp)).await;
    }

    /// At rest: every latched topic, `/tf`, the diagnostics and a `/rosout` info line; then
    /// the margins start beside the settle (`~/tight_line` when they are done).
    async fn on_settled(
        &mut self,
        target: &Target,
        eq: Equilibrium,
        model: Option<Box<(System, Vec<f64>)>>,
    ) {
        let s = read(&self.settings);
        let stamp = Time::now();
        let pose = &eq.pose;
        let state = publish::with_loads(
            publish::state(
                &eq.command,
                Time::from_nanos(target.stamp_ns),
                pose,
                &eq.report,
                &s,
                stamp,
            ),
            eq.tight_line.as_ref(),
        );
        // `state` last: a client waiting on it finds the other topics already updated.
        self.bucket_pose
            .publish(publish::bucket_pose(pose, &s, stamp))
            .await;
        self.carry_angle
            .publish(Float64 {
                data: pose.carry_or_nan_rad(),
            })
            .await;
        for (name, value) in publish::tensions(pose) {
            match self.tensions.get(&name) {
                Some(p) => p.publish(Float64 { data: value }).await,
                None => {
                    tracing::debug!("no tension topic for segment {name} (rig changed)")
                }
            }
        }
        let tf = publish::tf(pose, &s, stamp);
        self.last_tf = Some(tf.clone());
        self.send_tf(tf).await;
        self.markers
            .publish(publish::markers(pose, &s.rig, &s, stamp))
            .await;
        self.state.publish(state).await;
        self.settled_count += 1;
        let c = &eq.command;
        let r = &eq.report;
        self.set_settle(
            DiagnosticStatus::OK,
            "at rest".into(),
            vec![
                ("hoist_length_m", format!("{}", c.hoist_length_m)),
                ("drag_length_m", format!("{}", c.drag_length_m)),
                ("boom_azimuth_rad", format!("{}", c.boom_azimuth_rad)),
                ("carry_angle_rad", format!("{}", pose.carry_or_nan_rad())),
                ("simulated_time_s", format!("{}", r.simulated_time_s)),
                ("wall_time_s", format!("{}", r.wall_time_s)),
                ("steps", r.steps.to_string()),
                ("preset", r.preset.clone()),
            ],
        );
        let (level, message, values) =
            analysis::tight_line_status(eq.tight_line.as_ref(), None, s.tight_line_warn_margin_m);
        self.set_tight_line(level, message, values);
        self.send_diagnostics().await;
        let over = eq
            .tight_line
            .as_ref()
            .and_then(|t| t.over_rating())
            .map(crate::tight_line::Rated::refusal);
        let accepted = Arc::new(Accepted {
            seq: target.seq,
            command: eq.command,
            command_stamp: Time::from_nanos(target.stamp_ns),
            rig: Arc::clone(&s.rig),
            tight_line: eq.tight_line.clone(),
            model,
        });
        self.accepted = Some(Arc::clone(&accepted));
        if self.margins_running.is_none() && analysis::spawn_margins(&accepted, &self.side_tx) {
            self.margins_running = Some(accepted.seq);
        }
        if let Some(text) = over {
            // Accepted only because `over_rating` is `warn`.
            self.rosout
                .log(
                    Log::WARN,
                    &format!(
                        "accepted past a rated load (over_rating is warn): hoist {:.4} m, drag \
                         {:.4} m, azimuth {:.4} rad from {}: {text}",
                        c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad, target.source
                    ),
                )
                .await;
        }
        let latency = target.accepted_at.elapsed().as_secs_f64();
        let bucket = pose.bucket_or_nan();
        self.rosout
            .log(
                Log::INFO,
                &format!(
                    "at rest: hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad -> carry angle {:.2} deg, bucket at ({:.3}, {:.3}, {:.3}) m; settle {:.3} s simulated in {:.3} s wall ({:.3} s since the command)",
                    c.hoist_length_m,
                    c.drag_length_m,
                    c.boom_azimuth_rad,
                    pose.carry_or_nan_deg(),
                    bucket.reference_point_m[0],
                    bucket.reference_point_m[1],
                    bucket.reference_point_m[2],
                    r.simulated_time_s,
                    r.wall_time_s,
                    latency
                ),
            )
            .await;
    }

    /// Not converged: `state` only, an error diagnostic and a `/rosout` warning.
    async fn on_not_converged(&mut self, target: &Target, eq: &Equilibrium) {
        let s = read(&self.settings);
        let stamp = Time::now();
        let state = publish::with_loads(
            publish::state(
                &eq.command,
                Time::from_nanos(target.stamp_ns),
                &eq.pose,
                &eq.report,
                &s,
                stamp,
            ),
            eq.tight_line.as_ref(),
        );
        let text = state.report.message.clone();
        self.state.publish(state).await;
        self.set_settle(DiagnosticStatus::ERROR, "not converged".into(), {
            let mut v = Self::target_values(target);
            v.push(("report", text.clone()));
            v
        });
        self.send_diagnostics().await;
        self.rosout
            .log(
                Log::WARN,
                &format!(
                    "settle for hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad from {}: {text}",
                    eq.command.hoist_length_m,
                    eq.command.drag_length_m,
                    eq.command.boom_azimuth_rad,
                    target.source
                ),
            )
            .await;
    }

    fn set_tight_line(&mut self, level: u8, message: String, values: Vec<(&str, String)>) {
        let hw = read(&self.settings).rig.name.clone();
        self.diag_tight_line = publish::diagnostic(
            level,
            &format!("{}: tight line", self.node_name),
            message,
            &hw,
            values,
        );
        self.diag_dirty = true;
    }

    fn set_payload(&mut self, level: u8, message: String, values: Vec<(&str, String)>) {
        let hw = read(&self.settings).rig.name.clone();
        self.diag_payload = Some(publish::diagnostic(
            level,
            &format!("{}: payload", self.node_name),
            message,
            &hw,
            values,
        ));
        self.diag_dirty = true;
    }

    /// An analysis's answer: `~/tight_line` for the margins of the equilibrium still accepted
    /// (an older one's are dropped, and the current one's started), `payload_estimate` for an
    /// estimate.
    pub async fn on_side(&mut self, r: SideResult) {
        match r {
            SideResult::Margins {
                of,
                margins,
                wall_s,
            } => {
                self.margins_running = None;
                let current = self.accepted.clone();
                match current {
                    Some(now) if now.seq == of.seq => {
                        self.publish_margins(&of, &margins, wall_s).await
                    }
                    // An older equilibrium's: the current one's start now.
                    Some(now) if analysis::spawn_margins(&now, &self.side_tx) => {
                        self.margins_running = Some(now.seq);
                    }
                    _ => {}
                }
            }
            SideResult::MarginsFailed { of, why } => {
                self.margins_running = None;
                tracing::error!("margins at seq {}: {why}", of.seq);
                let current = self.accepted.clone();
                match current {
                    Some(now) if now.seq == of.seq => {
                        let t = now.tight_line.as_ref();
                        let warn = read(&self.settings).tight_line_warn_margin_m;
                        let (level, message, values) = analysis::tight_line_status(t, None, warn);
                        let level = level.max(DiagnosticStatus::WARN);
                        let message = message.replace("margins being computed", &why);
                        self.set_tight_line(level, message, values);
                        self.send_diagnostics().await;
                    }
                    Some(now) if analysis::spawn_margins(&now, &self.side_tx) => {
                        self.margins_running = Some(now.seq);
                    }
                    _ => {}
                }
            }
            SideResult::Estimate {
                of,
                pair,
                result,
                wall_s,
            } => {
                self.estimate_running = false;
                self.publish_estimate(&of, pair, result, wall_s).await;
                if let Some(next) = self.estimate_waiting.take() {
                    self.start_estimate(next).await;
                }
            }
        }
    }

    async fn publish_margins(
        &mut self,
        of: &Accepted,
        margins: &crate::tight_line::Margins,
        wall_s: f64,
    ) {
        let Some(t) = of.tight_line.as_ref() else {
            return;
        };
        let s = read(&self.settings);
        let msg = publish::tight_line(&of.command, of.command_stamp, t, margins, &s, Time::now());
        self.tight_line.publish(msg).await;
        let (level, message, mut values) =
            analysis::tight_line_status(Some(t), Some(margins), s.tight_line_warn_margin_m);
        values.push(("margins_wall_time_s", format!("{wall_s}")));
        self.set_tight_line(level, message, values);
        self.send_diagnostics().await;
    }

    /// A measured tension: checked, kept, and once both ropes have one since the last
    /// estimate, estimated from.
    async fn on_measured(&mut self, source: &str, reel: Reel, tension_n: f64, stamp_ns: i64) {
        if !tension_n.is_finite() || tension_n < 0.0 {
            let msg = format!(
                "payload: ignored {source} = {} N: a rope tension is a finite number >= 0 N",
                crate::ranges::show(tension_n)
            );
            self.set_payload(
                DiagnosticStatus::WARN,
                msg.clone(),
                vec![
                    ("source", source.to_owned()),
                    ("value", format!("{tension_n}")),
                ],
            );
            self.send_diagnostics().await;
            self.rosout.log(Log::WARN, &msg).await;
            return;
        }
        let i = match reel {
            Reel::Hoist => 0,
            Reel::Drag => 1,
        };
        self.measured[i] = Some((tension_n, stamp_ns));
        if let [Some((h, hs)), Some((d, ds))] = self.measured {
            self.measured = [None, None];
            let pair = TensionPair {
                hoist_n: h,
                drag_n: d,
                stamp_ns: hs.max(ds),
            };
            if self.estimate_running {
                self.estimate_waiting = Some(pair);
            } else {
                self.start_estimate(pair).await;
            }
        }
    }

    async fn start_estimate(&mut self, pair: TensionPair) {
        match self.accepted.clone() {
            Some(of) => {
                self.estimate_running = true;
                analysis::spawn_estimate(&of, pair, &self.side_tx);
            }
            None => {
                let msg = "payload: no equilibrium yet to estimate the payload at; the pair of \
                           tensions is dropped"
                    .to_owned();
                self.set_payload(DiagnosticStatus::WARN, msg.clone(), vec![]);
                self.send_diagnostics().await;
                self.rosout.log(Log::WARN, &msg).await;
            }
        }
    }

    async fn publish_estimate(
        &mut self,
        of: &Accepted,
        pair: TensionPair,
        result: Result<Box<crate::payload::PayloadEstimate>, crate::payload::EstimateError>,
        wall_s: f64,
    ) {
        let mut values: Vec<(&str, String)> = vec![
            ("hoist_tension_n", format!("{}", pair.hoist_n)),
            ("drag_tension_n", format!("{}", pair.drag_n)),
            ("hoist_length_m", format!("{}", of.command.hoist_length_m)),
            ("drag_length_m", format!("{}", of.command.drag_length_m)),
            (
                "boom_azimuth_rad",
                format!("{}", of.command.boom_azimuth_rad),
            ),
            ("wall_time_s", format!("{wall_s}")),
        ];
        let e = match result {
            Ok(e) if e.converged => e,
            Ok(e) => {
                let msg = format!(
                    "payload: no estimate from hoist {} N, drag {} N: the fit did not settle \
                     in {} iterations",
                    pair.hoist_n, pair.drag_n, e.iterations
                );
                self.refused_estimate(msg, values).await;
                return;
            }
            Err(why) => {
                let msg = format!(
                    "payload: no estimate from hoist {} N, drag {} N: {why}",
                    pair.hoist_n, pair.drag_n
                );
                self.refused_estimate(msg, values).await;
                return;
            }
        };
        let msg = publish::payload_estimate(
            &of.command,
            of.command_stamp,
            &e,
            Time::from_nanos(pair.stamp_ns),
        );
        self.payload_estimate.publish(msg).await;
        values.push(("mass_kg", format!("{}", e.mass_kg)));
        values.push(("mass_sigma_kg", format!("{}", e.mass_sigma_kg)));
        values.push(("residual_n", format!("{}", e.residual_n)));
        self.set_payload(
            DiagnosticStatus::OK,
            format!(
                "payload {:.3} kg +- {:.3} kg (1 sigma), residual {:.3} N",
                e.mass_kg, e.mass_sigma_kg, e.residual_n
            ),
            values,
        );
        self.send_diagnostics().await;
    }

    async fn refused_estimate(&mut self, msg: String, values: Vec<(&str, String)>) {
        self.set_payload(DiagnosticStatus::WARN, msg.clone(), values);
        self.send_diagnostics().await;
        self.rosout.log(Log::WARN, &msg).await;
    }

    /// A command the worker refused: the warning, and the last good state kept.
    async fn on_worker_rejected(&mut self, target: &Target, rejection: &Rejection) {
        self.rejected(&target.source, None, target.stamp_ns, rejection)
            .await;
        self.set_settle(
            DiagnosticStatus::OK,
            "at rest (last good state kept)".into(),
            vec![],
        );
        self.send_diagnostics().await;
    }

    /// Handles one subscription or service event.
    pub async fn on_input(&mut self, ev: InputEvent) {
        match ev {
            InputEvent::Rejected {
                source,
                update,
                stamp_ns,
                rejection,
            } => {
                self.rejected(&source, Some(update), stamp_ns, &rejection)
                    .await
            }
            InputEvent::Malformed {
                source,
                type_name,
                reason,
            } => self.malformed(&source, type_name, reason).await,
            InputEvent::Measured {
                source,
                reel,
                tension_n,
                stamp_ns,
            } => self.on_measured(&source, reel, tension_n, stamp_ns).await,
            InputEvent::Log { level, msg } => self.rosout.log(level, &msg).await,
        }
    }

    /// A sample that did not decode: counted per topic for the `<node>: inputs` diagnostics
    /// entry (sent at the diagnostics pace, not per sample), and logged on `/rosout` the first
    /// time a topic sends one.
    async fn malformed(&mut self, source: &str, type_name: &str, reason: String) {
        let entry = self.malformed.entry(source.to_owned()).or_default();
        let first = entry.0 == 0;
        entry.0 += 1;
        entry.1.clone_from(&reason);
        self.diag_dirty = true;
        if first {
            let msg = format!(
                "{source}: a sample that is not a valid {type_name}; ignored (later ones are \
                 counted on /diagnostics): {reason}"
            );
            self.rosout.log(Log::WARN, &msg).await;
        }
    }

    /// The `<node>: inputs` diagnostics entry, once any sample was malformed.
    fn inputs_status(&self) -> Option<DiagnosticStatus> {
        if self.malformed.is_empty() {
            return None;
        }
        let total: u64 = self.malformed.values().map(|(n, _)| n).sum();
        let mut values: Vec<(&str, String)> = Vec::new();
        for (topic, (n, last)) in &self.malformed {
            values.push(("topic", topic.clone()));
            values.push(("malformed_samples", n.to_string()));
            values.push(("last_error", last.clone()));
        }
        Some(publish::diagnostic(
            DiagnosticStatus::WARN,
            &format!("{}: inputs", self.node_name),
            format!("{total} malformed command samples ignored"),
            &with(&self.settings, |s| s.rig.name.clone()),
            values,
        ))
    }

    /// A refused command: the `<node>: command` entry turns WARN with the topic it came on,
    /// its stamp (`stamp_ns`, so a client can tell its own command's refusal from an older
    /// one), the values and the reason; a `/rosout` warning.
    async fn rejected(
        &mut self,
        source: &str,
        update: Option<CommandUpdate>,
        stamp_ns: i64,
        rejection: &Rejection,
    ) {
        let limits = read(&self.settings).rig.limits;
        let msg = rejection.message(source, &limits);
        let mut values: Vec<(&str, String)> = vec![
            ("source", source.to_owned()),
            ("stamp_ns", stamp_ns.to_string()),
        ];
        match rejection {
            Rejection::Invalid(e) => {
                values.push(("field", e.field.to_owned()));
                values.push(("value", crate::ranges::show(e.value)));
                values.push((
                    "limit",
                    crate::settle::limit_text(e.field, &limits).unwrap_or_default(),
                ));
                values.push(("problem", e.problem.clone()));
            }
            Rejection::Unreachable { command, reason } => {
                values.push(("hoist_length_m", format!("{}", command.hoist_length_m)));
                values.push(("drag_length_m", format!("{}", command.drag_length_m)));
                values.push(("boom_azimuth_rad", format!("{}", command.boom_azimuth_rad)));
                values.push(("reason", reason.clone()));
            }
            Rejection::OverRating { command, rated } => {
                values.push(("hoist_length_m", format!("{}", command.hoist_length_m)));
                values.push(("drag_length_m", format!("{}", command.drag_length_m)));
                values.push(("boom_azimuth_rad", format!("{}", command.boom_azimuth_rad)));
                values.push(("segment", rated.segment.clone()));
                values.push(("load_n", format!("{}", rated.load_n)));
                values.push(("rated_load_n", format!("{}", rated.rated_load_n)));
                values.push(("ratio", format!("{}", rated.ratio)));
                values.push(("reason", rated.refusal()));
            }
        }
        if let Some(u) = update {
            values.push(("update", format!("{u:?}")));
        }
        self.set_command(DiagnosticStatus::WARN, msg.clone(), values);
        self.send_diagnostics().await;
        self.rosout.log(Log::WARN, &msg).await;
    }

    /// The resolver the publishers were named with.
    pub fn resolver(&self) -> &NameResolver {
        &self.resolver
    }

    /// The tap point.
    pub fn tap(&self) -> &TapPoint {
        &self.tap
    }
}
