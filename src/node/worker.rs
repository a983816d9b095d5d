//! The settle loop, on its own OS thread (never on the async executor, so DDS traffic is never
//! blocked by physics), fed through a latest-wins inbox.
//!
//! - [`WorkerHandle::submit`] composes a command update with the latest accepted target, checks
//!   it against the rig's limits and leaves it in the inbox, replacing whatever was waiting
//!   there: a burst of 1,000 commands costs 1,000 cheap checks, not 1,000 settles.
//! - The thread advances the engine in chunks of [`CHUNK_STEPS`] steps (about a millisecond) and
//!   looks at the inbox between chunks: a new target retargets the running settle from the
//!   current state; a snapshot request gets a copy of the engine; the stop flag ends the loop.
//! - While settling it emits a [`WorkerEvent::Transient`] at the `transient_rate` parameter;
//!   at the end exactly one of `Settled`, `NotConverged` or `Rejected`. A command whose settled
//!   state the rig cannot take (bucket below ground, slack hoist), or that puts a segment past
//!   its rated load (unless the `over_rating` parameter is `warn`), is rejected and the engine
//!   goes back to the last good equilibrium, as does a diverged one.
//! - Parameter changes of rig, preset, speeds and tolerances are picked up when a target is
//!   taken (a new rig cold-starts at that target).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use tokio::sync::{mpsc, oneshot};

use crate::model::{Pose, System};
use crate::node::settings::{period, read, with, OverRating, SharedSettings};
use crate::rig::RigSpec;
use crate::settle::{
    find_preset, merged_spec, Command, EngineFactory, Equilibrium, Outcome, SettleEngine,
    SettleReport, SimError, Transient,
};
use crate::settle::{CommandUpdate, Rejection};
use crate::tight_line::Rated;

fn a_started(active: &Option<Active>) -> f64 {
    active
        .as_ref()
        .map(|a| a.started.elapsed().as_secs_f64())
        .unwrap_or(0.0)
}

/// Steps between two looks at the inbox: about 1 ms at 30,000 RK4 steps per second.
pub const CHUNK_STEPS: u32 = 32;

/// Why the worker could not start.
#[derive(Debug, thiserror::Error)]
pub enum WorkerError {
    /// The engine could not be built for the startup settings (bad initial command, preset).
    #[error("cannot start the settle engine: {0}")]
    Engine(#[from] SimError),
    /// The OS refused a thread.
    #[error("cannot start the settle thread: {0}")]
    Thread(std::io::Error),
}

/// A command the node has accepted, with where it came from.
#[derive(Debug, Clone)]
pub struct Target {
    /// The full command.
    pub command: Command,
    /// Increases by one per accepted command (0: the startup command).
    pub seq: u64,
    /// The topic (or `initial`) it came from.
    pub source: Arc<str>,
    /// When the node accepted it.
    pub accepted_at: Instant,
    /// The sender's stamp, if the message had one (ns since the epoch), else the receive time.
    pub stamp_ns: i64,
}

/// What the worker reports.
#[derive(Debug)]
pub enum WorkerEvent {
    /// A settle began (`retarget`: it replaced one in progress).
    Settling {
        /// The new target.
        target: Target,
        /// A settle was running and now heads for the new target from where it was.
        retarget: bool,
    },
    /// A snapshot while settling.
    Transient {
        /// The target being settled.
        target: Target,
        /// The bucket.
        transient: Transient,
        /// Every body and segment.
        pose: Box<Pose>,
        /// The settle so far (`converged` false).
        report: Box<SettleReport>,
    },
    /// At rest, reachable (and within the ratings, unless `over_rating` is `warn`): the new
    /// state of the node.
    Settled {
        /// The target.
        target: Target,
        /// The answer (`report.wall_time_s` filled in).
        equilibrium: Box<Equilibrium>,
        /// The engine's model and state vector at the answer, for the analyses beside it
        /// (margins, payload estimates); `None` if the engine has none.
        model: Option<Box<(System, Vec<f64>)>>,
    },
    /// Timed out or diverged.
    NotConverged {
        /// The target.
        target: Target,
        /// The best state reached (or the last good one after a divergence).
        equilibrium: Box<Equilibrium>,
    },
    /// Refused after the settle (unreachable, or past a rated load), or by the engine when
    /// taking the target.
    Rejected {
        /// The target.
        target: Target,
        /// Why.
        rejection: Rejection,
    },
    /// Something the operator should know that is not about one command.
    Warning(String),
}

struct Inbox {
    /// Composition base: the latest accepted target's command.
    base: Command,
    /// Sequence number of `base`.
    base_seq: u64,
    next_seq: u64,
    pending: Option<Target>,
    snapshots: Vec<oneshot::Sender<Box<dyn SettleEngine>>>,
    stop: bool,
}

struct Shared {
    inbox: Mutex<Inbox>,
    wake: Condvar,
    /// Something is in the inbox (saves the worker a lock per chunk).
    dirty: AtomicBool,
    settings: SharedSettings,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Inbox> {
        match self.inbox.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        }
    }

    fn poke(&self) {
        self.dirty.store(true, Ordering::Release);
        self.wake.notify_one();
    }
}

/// The cheap, cloneable side of the worker: submit, snapshot, stop.
#[derive(Clone)]
pub struct WorkerHandle {
    shared: Arc<Shared>,
}

impl WorkerHandle {
    /// Composes `update` with the latest accepted target, checks it against the limits of the
    /// rig the next settle will use, and leaves it in the inbox (replacing any waiting one).
    pub fn submit(
        &self,
        update: CommandUpdate,
        source: Arc<str>,
        stamp_ns: i64,
    ) -> Result<Target, Rejection> {
        let limits = with(&self.shared.settings, |s| s.rig.limits);
        let mut inbox = self.shared.lock();
        let command = update.apply_to(&inbox.base);
        command.validate(&limits).map_err(Rejection::Invalid)?;
        let target = Target {
            command,
            seq: inbox.next_seq,
            source,
            accepted_at: Instant::now(),
            stamp_ns,
        };
        inbox.next_seq += 1;
        inbox.base = command;
        inbox.base_seq = target.seq;
        inbox.pending = Some(target.clone());
        drop(inbox);
        self.shared.poke();
        Ok(target)
    }

    /// A copy of the engine as it is now (taken between two chunks).
    pub fn snapshot(&self) -> oneshot::Receiver<Box<dyn SettleEngine>> {
        let (tx, rx) = oneshot::channel();
        self.shared.lock().snapshots.push(tx);
        self.shared.poke();
        rx
    }

    /// Asks the thread to stop after its current chunk.
    pub fn stop(&self) {
        self.shared.lock().stop = true;
        self.shared.poke();
    }

    /// The latest accepted command (what single-length updates compose with).
    pub fn base(&self) -> Command {
        self.shared.lock().base
    }
}

/// The worker thread and its handle.
pub struct Worker {
    handle: WorkerHandle,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Builds the engine for the startup settings (cold start at `initial.*`) and starts the
    /// thread, which settles that first target (sequence 0) at once.
    pub fn spawn(
        settings: SharedSettings,
        factory: EngineFactory,
        events: mpsc::Sender<WorkerEvent>,
    ) -> Result<Worker, WorkerError> {
        let s = read(&settings);
        let preset = find_preset(&s.rig, s.preset_name())?;
        let mut engine = factory(Arc::clone(&s.rig), preset, &s.initial)?;
        engine.set_settle_spec(merged_spec(engine.rig(), &s.settle));
        let initial = Target {
            command: s.initial,
            seq: 0,
            source: Arc::from("initial"),
            accepted_at: Instant::now(),
            stamp_ns: crate::node::msgs::Time::now().to_nanos(),
        };
        let shared = Arc::new(Shared {
            inbox: Mutex::new(Inbox {
                base: s.initial,
                base_seq: 0,
                next_seq: 1,
                pending: None,
                snapshots: Vec::new(),
                stop: false,
            }),
            wake: Condvar::new(),
            dirty: AtomicBool::new(false),
            settings,
        });
        let mut run = Loop {
            shared: Arc::clone(&shared),
            engine,
            rig: s.rig,
            factory,
            events,
            last_good: None,
            active: None,
            next_transient: Instant::now(),
        };
        let thread = std::thread::Builder::new()
            .name("dragline-settle".into())
            .spawn(move || run.run(initial))
            .map_err(WorkerError::Thread)?;
        Ok(Worker {
            handle: WorkerHandle { shared },
            thread: Some(thread),
        })
    }

    /// The handle.
    pub fn handle(&self) -> WorkerHandle {
        self.handle.clone()
    }

    /// Stops the thread and waits for it (at most one chunk, about a millisecond).
    pub fn shutdown(mut self) {
        self.handle.stop();
        if let Some(t) = self.thread.take() {
            if t.join().is_err() {
                tracing::error!("the settle thread panicked");
            }
        }
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.handle.stop();
    }
}

/// The message of a caught panic.
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

struct Active {
    target: Target,
    started: Instant,
    /// `Settings::settle_generation` when it started.
    generation: u64,
}

struct Loop {
    shared: Arc<Shared>,
    engine: Box<dyn SettleEngine>,
    /// The rig the engine was built from (compared with the settings' to see a change).
    rig: Arc<RigSpec>,
    factory: EngineFactory,
    events: mpsc::Sender<WorkerEvent>,
    /// The engine at the last converged, reachable equilibrium.
    last_good: Option<Box<dyn SettleEngine>>,
    active: Option<Active>,
    /// When the next `~/transient` may go out. Kept across commands, so that a command storm
    /// does not publish one transient per command (500-800 Hz were seen at a 20 Hz rate).
    next_transient: Instant,
}

impl Loop {
    fn emit(&self, e: WorkerEvent) {
        // Only fails when the node is shutting down.
        let _ = self.events.blocking_send(e);
    }

    fn run(&mut self, initial: Target) {
        let now = Instant::now();
        self.emit(WorkerEvent::Settling {
            target: initial.clone(),
            retarget: false,
        });
        self.active = Some(Active {
            target: initial,
            started: now,
            generation: with(&self.shared.settings, |s| s.settle_generation),
        });
        loop {
            let Some((target, snapshots)) = self.take_inbox() else {
                return;
            };
            for tx in snapshots {
                let _ = tx.send(self.engine.boxed_clone());
            }
            if let Some(t) = target.or_else(|| self.restart_for_new_settings()) {
                self.retarget(t);
            }
            if self.active.is_some() {
                // An engine bug must not take the node down: the settle is refused and the
                // engine goes back to the last good state.
                let work = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    if self.engine.advance(CHUNK_STEPS) {
                        self.finish();
                    } else if self.over_wall_budget() {
                        // Reported as not converged (outcome over_budget), the state kept.
                        self.finish();
                    } else {
                        self.maybe_transient();
                    }
                }));
                if let Err(panic) = work {
                    self.engine_failed(panic_text(panic.as_ref()));
                }
            }
        }
    }

    /// The settle in progress's target, if a parameter it is made with changed since it
    /// started: it restarts with the new values.
    fn restart_for_new_settings(&self) -> Option<Target> {
        let a = self.active.as_ref()?;
        let now = with(&self.shared.settings, |s| s.settle_generation);
        (now != a.generation).then(|| a.target.clone())
    }

    fn engine_failed(&mut self, what: String) {
        let Some(a) = self.active.take() else {
            return;
        };
        tracing::error!("the settle engine panicked: {what}");
        let command = a.target.command;
        self.restore_last_good(a.target.seq);
        self.emit(WorkerEvent::Rejected {
            target: a.target,
            rejection: Rejection::Unreachable {
                command,
                reason: format!("the settle engine failed ({what})"),
            },
        });
    }

    /// Takes what is in the inbox; sleeps while idle and empty. `None`: stop.
    #[allow(clippy::type_complexity)]
    fn take_inbox(
        &mut self,
    ) -> Option<(Option<Target>, Vec<oneshot::Sender<Box<dyn SettleEngine>>>)> {
        if self.active.is_some() && !self.shared.dirty.swap(false, Ordering::AcqRel) {
            return Some((None, Vec::new()));
        }
        let mut inbox = self.shared.lock();
        loop {
            if inbox.stop {
                return None;
            }
            if inbox.pending.is_some() || !inbox.snapshots.is_empty() || self.active.is_some() {
                self.shared.dirty.store(false, Ordering::Release);
                return Some((inbox.pending.take(), std::mem::take(&mut inbox.snapshots)));
            }
            inbox = match self.shared.wake.wait(inbox) {
                Ok(g) => g,
                Err(p) => p.into_inner(),
            };
        }
    }

    fn retarget(&mut self, target: Target) {
        let settings = read(&self.shared.settings);
        let retarget = self.active.is_some();
        if !Arc::ptr_eq(&settings.rig, &self.rig) {
            let preset = match find_preset(&settings.rig, settings.preset_name()) {
                Ok(p) => p,
                Err(e) => {
                    self.emit(WorkerEvent::Warning(format!(
                        "{e}; using the new rig's default preset"
                    )));
                    settings.rig.presets[settings.rig.default_preset].clone()
                }
            };
            match (self.factory)(Arc::clone(&settings.rig), preset, &target.command) {
                Ok(mut e) => {
                    e.set_settle_spec(merged_spec(e.rig(), &settings.settle));
                    self.engine = e;
                    self.rig = Arc::clone(&settings.rig);
                    self.last_good = None;
                    self.emit(WorkerEvent::Warning(format!(
                        "rig changed to '{}' ({}): cold start at the new command",
                        settings.rig.name,
                        if settings.rig_file.is_empty() {
                            "embedded reference rig"
                        } else {
                            settings.rig_file.as_str()
                        }
                    )));
                    self.start(target, retarget);
                }
                Err(e) => {
                    let rejection = match e {
                        SimError::Command(c) => Rejection::Invalid(c),
                        other => Rejection::Unreachable {
                            command: target.command,
                            reason: other.to_string(),
                        },
                    };
                    self.reject(target, rejection);
                }
            }
            return;
        }
        let wanted = settings
            .preset_name()
            .map(str::to_owned)
            .unwrap_or_else(|| self.rig.presets[self.rig.default_preset].name.clone());
        if wanted != self.engine.preset_name() {
            match find_preset(&self.rig, Some(&wanted)) {
                Ok(p) => self.engine.set_preset(p),
                Err(e) => self.emit(WorkerEvent::Warning(format!(
                    "{e}; keeping preset '{}'",
                    self.engine.preset_name()
                ))),
            }
        }
        let spec = merged_spec(self.engine.rig(), &settings.settle);
        self.engine.set_settle_spec(spec);
        match self.engine.command(&target.command) {
            Ok(()) => self.start(target, retarget),
            Err(e) => self.reject(target, Rejection::Invalid(e)),
        }
    }

    fn start(&mut self, target: Target, retarget: bool) {
        let now = Instant::now();
        let ev = WorkerEvent::Settling {
            target: target.clone(),
            retarget,
        };
        if retarget {
            // In a burst only the latest matters; never wait for the publishers here.
            let _ = self.events.try_send(ev);
        } else {
            self.emit(ev);
        }
        self.active = Some(Active {
            target,
            started: now,
            generation: with(&self.shared.settings, |s| s.settle_generation),
        });
    }

    fn transient_period(&self) -> Option<Duration> {
        period(with(&self.shared.settings, |s| s.transient_rate_hz))
    }

    fn maybe_transient(&mut self) {
        let Some(period) = self.transient_period() else {
            return;
        };
        let now = Instant::now();
        let Some(a) = self.active.as_ref() else {
            return;
        };
        if now < self.next_transient {
            return;
        }
        self.next_transient = now + period;
        let target = a.target.clone();
        let transient = self.engine.transient();
        let pose = Box::new(self.engine.pose());
        let mut report = Box::new(self.engine.report());
        report.wall_time_s = a_started(&self.active);
        let _ = self.events.try_send(WorkerEvent::Transient {
            target,
            transient,
            pose,
            report,
        });
    }

    /// Whether the settle in progress has run longer than the `settle.max_wall` parameter: a
    /// bound beside the engine's step budget that holds on any machine.
    fn over_wall_budget(&self) -> bool {
        let max = with(&self.shared.settings, |s| s.max_wall_s);
        self.active
            .as_ref()
            .is_some_and(|a| a.started.elapsed().as_secs_f64() > max)
    }

    fn finish(&mut self) {
        let Some(a) = self.active.take() else {
            return;
        };
        let mut eq = self.engine.equilibrium();
        eq.report.wall_time_s = a.started.elapsed().as_secs_f64();
        // Stopped by the wall-clock budget, if the engine was not done.
        eq.report.stopped();
        if let Some(u) = eq.unreachable.take() {
            let rejection = Rejection::Unreachable {
                command: eq.command,
                reason: u.reason,
            };
            self.restore_last_good(a.target.seq);
            self.emit(WorkerEvent::Rejected {
                target: a.target,
                rejection,
            });
        } else if let Some(rated) = self.refused_over_rating(&eq) {
            let rejection = Rejection::OverRating {
                command: eq.command,
                rated,
            };
            self.restore_last_good(a.target.seq);
            self.emit(WorkerEvent::Rejected {
                target: a.target,
                rejection,
            });
        } else if eq.report.converged {
            self.last_good = Some(self.engine.boxed_clone());
            let model = self.engine.model_state().map(Box::new);
            self.emit(WorkerEvent::Settled {
                target: a.target,
                equilibrium: Box::new(eq),
                model,
            });
        } else {
            if eq.report.outcome == Outcome::Diverged {
                self.restore_last_good(a.target.seq);
            }
            self.emit(WorkerEvent::NotConverged {
                target: a.target,
                equilibrium: Box::new(eq),
            });
        }
    }

    /// The segment past its rating at a converged `eq`, when the `over_rating` parameter says
    /// to refuse such a command.
    fn refused_over_rating(&self, eq: &Equilibrium) -> Option<Rated> {
        if !eq.report.converged
            || with(&self.shared.settings, |s| s.over_rating) != OverRating::Refuse
        {
            return None;
        }
        eq.tight_line.as_ref()?.over_rating().cloned()
    }

    fn reject(&mut self, target: Target, rejection: Rejection) {
        let seq = target.seq;
        self.emit(WorkerEvent::Rejected { target, rejection });
        // The engine did not take the target; it keeps settling (or resting) where it was.
        self.reset_base(seq);
    }

    /// The engine goes back to the last good equilibrium, and so does the composition base
    /// unless a newer command has arrived meanwhile.
    fn restore_last_good(&mut self, seq: u64) {
        if let Some(g) = &self.last_good {
            self.engine = g.boxed_clone();
        }
        self.reset_base(seq);
    }

    /// Single-length updates compose with the engine's command again, unless a newer command
    /// has been accepted since `seq`.
    fn reset_base(&mut self, seq: u64) {
        let command = self.engine.current_command();
        let mut inbox = self.shared.lock();
        if inbox.base_seq == seq && inbox.pending.is_none() {
            inbox.base = command;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::settings::Settings;
    use crate::rig::{ArtificialPreset, SettleSpec};
    use crate::settle::maneuver::paper_start;
    use crate::settle::Simulator;
    use std::sync::RwLock;

    /// A stand-in engine: "settles" in three chunks, panics for a drag length of 5 m.
    struct Fake {
        sim: Simulator,
        cmd: Command,
        chunks_left: u32,
    }

    impl SettleEngine for Fake {
        fn command(&mut self, cmd: &Command) -> Result<(), crate::settle::CommandError> {
            cmd.validate(&self.sim.rig().limits)?;
            self.cmd = *cmd;
            self.chunks_left = 3;
            Ok(())
        }
        fn advance(&mut self, _: u32) -> bool {
            assert!(self.cmd.drag_length_m != 5.0, "fake engine failure");
            self.chunks_left = self.chunks_left.saturating_sub(1);
            std::thread::sleep(Duration::from_millis(1));
            self.chunks_left == 0
        }
        fn done(&self) -> bool {
            self.chunks_left == 0
        }
        fn transient(&self) -> Transient {
            self.sim.transient()
        }
        fn report(&self) -> SettleReport {
            self.sim.report()
        }
        fn equilibrium(&mut self) -> Equilibrium {
            let mut e = self.sim.equilibrium();
            e.command = self.cmd;
            e.report.converged = true;
            e.report.outcome = Outcome::Rest;
            e.unreachable = None;
            e
        }
        fn pose(&mut self) -> Pose {
            self.sim.pose()
        }
        fn current_command(&self) -> Command {
            self.cmd
        }
        fn rig(&self) -> &RigSpec {
            self.sim.rig()
        }
        fn set_settle_spec(&mut self, _: SettleSpec) {}
        fn set_preset(&mut self, _: ArtificialPreset) {}
        fn preset_name(&self) -> &str {
            &self.sim.preset().name
        }
        fn boxed_clone(&self) -> Box<dyn SettleEngine> {
            Box::new(Fake {
                sim: self.sim.clone(),
                cmd: self.cmd,
                chunks_left: self.chunks_left,
            })
        }
    }

    fn fake(
        rig: Arc<RigSpec>,
        preset: ArtificialPreset,
        initial: &Command,
    ) -> Result<Box<dyn SettleEngine>, SimError> {
        let sim = Simulator::new(Arc::unwrap_or_clone(rig), preset, initial)?;
        Ok(Box::new(Fake {
            sim,
            cmd: *initial,
            chunks_left: 3,
        }))
    }

    fn start() -> (Worker, mpsc::Receiver<WorkerEvent>) {
        let mut s = Settings::defaults("").expect("embedded rig");
        s.transient_rate_hz = 0.0;
        let (tx, rx) = mpsc::channel(64);
        let w = Worker::spawn(Arc::new(RwLock::new(s)), fake, tx).expect("worker");
        (w, rx)
    }

    /// The next final event (Settled, NotConverged or Rejected).
    fn next_final(rx: &mut mpsc::Receiver<WorkerEvent>) -> WorkerEvent {
        loop {
            match rx.blocking_recv() {
                Some(WorkerEvent::Settling { .. }) | Some(WorkerEvent::Transient { .. }) => {}
                Some(e) => return e,
                None => panic!("the worker stopped"),
            }
        }
    }

    #[test]
    fn a_burst_coalesces_into_one_answer_for_the_last_command() {
        let (w, mut rx) = start();
        assert!(matches!(next_final(&mut rx), WorkerEvent::Settled { .. }));
        let h = w.handle();
        let src: Arc<str> = Arc::from("test");
        for i in 0..1000 {
            let d = 4.0 + f64::from(i % 7) * 0.05;
            h.submit(CommandUpdate::Drag(d), src.clone(), 0)
                .expect("valid");
        }
        h.submit(CommandUpdate::Drag(4.45), src.clone(), 0)
            .expect("valid");
        match next_final(&mut rx) {
            WorkerEvent::Settled {
                target,
                equilibrium,
                ..
            } => {
                assert_eq!(target.seq, 1001);
                assert_eq!(equilibrium.command.drag_length_m, 4.45);
                assert_eq!(
                    equilibrium.command.hoist_length_m,
                    paper_start().hoist_length_m
                );
            }
            other => panic!("{other:?}"),
        }
        // Nothing else is queued: one answer for the burst.
        std::thread::sleep(Duration::from_millis(50));
        let mut finals = 0;
        while let Ok(e) = rx.try_recv() {
            if !matches!(
                e,
                WorkerEvent::Settling { .. } | WorkerEvent::Transient { .. }
            ) {
                finals += 1;
            }
        }
        assert_eq!(finals, 0);
        w.shutdown();
    }

    #[test]
    fn a_bad_value_is_refused_before_the_inbox_and_an_engine_panic_is_survived() {
        let (w, mut rx) = start();
        assert!(matches!(next_final(&mut rx), WorkerEvent::Settled { .. }));
        let h = w.handle();
        let src: Arc<str> = Arc::from("test");
        let e = h
            .submit(CommandUpdate::Hoist(f64::NAN), src.clone(), 0)
            .expect_err("NaN");
        assert!(matches!(e, Rejection::Invalid(ref c) if c.field == "hoist_length"));
        assert_eq!(
            h.base(),
            paper_start(),
            "a refused value leaves the base alone"
        );
        h.submit(CommandUpdate::Drag(5.0), src.clone(), 0)
            .expect("in range");
        match next_final(&mut rx) {
            WorkerEvent::Rejected {
                rejection: Rejection::Unreachable { reason, .. },
                ..
            } => assert!(reason.contains("fake engine failure"), "{reason}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(h.base(), paper_start(), "back to the last good command");
        h.submit(CommandUpdate::Hoist(8.2), src, 0).expect("valid");
        match next_final(&mut rx) {
            WorkerEvent::Settled { equilibrium, .. } => {
                assert_eq!(equilibrium.command.hoist_length_m, 8.2);
                assert_eq!(
                    equilibrium.command.drag_length_m,
                    paper_start().drag_length_m
                );
            }
            other => panic!("{other:?}"),
        }
        w.shutdown();
    }
}
