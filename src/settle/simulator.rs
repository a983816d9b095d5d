//! The simulator the command line, the node and the tools share: it holds the rig's state,
//! takes a new command at any time (also mid-settle), steps, reports its transient, and settles
//! warm-started from wherever it is. It reads no clock: wall time is the caller's business.

use super::method::Method;
use super::rk4::Rk4;
use super::schedule::{Command, CommandError, Knot, Schedule};
use super::time_factor::{Phase, TimeFactor};
use crate::model::initial::slack_state;
use crate::model::{
    step_bound, unreachable, Drive, Limiter, Motion, Pose, Scratch, StepBound, StepScratch, System,
    TimeStep, Unreachable,
};
use crate::ranges::{OutOfRange, MAX_STEPS, MIN_TIME_STEP_S};
use crate::rig::{ArtificialPreset, Payload, RigSpec, SettleSpec};
use crate::statics::{certify, solve_cold, solve_from, Certificate, StaticOptions};
use crate::tight_line::{assess, TightLine};
use serde::Serialize;

/// How a settle ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// At rest by the criterion of docs/model.md §7, with f_T = 0.
    Rest,
    /// Not at rest within the rig's `settle.max_time`.
    Timeout,
    /// The state became non-finite; it was rolled back to the last good state.
    Diverged,
    /// Not at rest within the step budget ([`MAX_STEPS`], or [`Simulator::set_step_budget`]),
    /// or within its caller's wall-clock budget ([`SettleReport::stopped`]).
    OverBudget,
    /// Still settling (a report of a settle in progress).
    InProgress,
}

/// How the settle went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleReport {
    pub converged: bool,
    pub outcome: Outcome,
    /// Simulated time since the command (s).
    pub simulated_time_s: f64,
    /// Simulated time from the end of the rope move to the accepted rest (s).
    pub time_to_rest_after_move_s: Option<f64>,
    /// RK4 steps since the command.
    pub steps: u64,
    pub time_step: TimeStep,
    /// Name of the artificial-load preset.
    pub preset: String,
    /// Largest speed, angular rate and force residual of the final state.
    pub motion: Motion,
    /// Wall time (s), filled in by the caller that measured it (the core reads no clock).
    pub wall_time_s: f64,
    /// `dynamic` (the settle loop alone) or `static` (a static solve confirmed by the loop's
    /// rest check).
    pub method: Method,
    /// Iterations of the static solve, for the `static` method.
    pub static_iterations: Option<usize>,
    /// The rest certificate (docs/model.md §11) of the answer: of the static solution when the
    /// static method certified it, else of the state the settle loop's rest hold accepted
    /// (made when the hold completed). A static solution the certificate refused keeps its
    /// certificate until the dynamic settle that carries on reaches rest.
    pub certificate: Option<Certificate>,
}

impl SettleReport {
    /// A settle its caller stopped before the engine was done (a wall-clock budget): over
    /// budget and not converged. A finished report is left as it is.
    pub fn stopped(&mut self) {
        if self.outcome == Outcome::InProgress {
            self.outcome = Outcome::OverBudget;
            self.converged = false;
        }
    }
}

/// How the static method confirms a solved state at rest before reporting it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RestCheck {
    /// The rest certificate (`statics::certify`, docs/model.md §11): the rest criterion of §7
    /// met by the real model's loads at zero velocity, and the reduced tangent stiffness
    /// positive definite. No step is taken. A refused state is not used: the dynamic settle
    /// carries on from the state before the solve.
    #[default]
    Certificate,
    /// The settle loop's rest hold (§7): f_T = 0, stepped with the real masses until the rest
    /// criterion has held for `settle.rest_hold_s` (0.1 s simulated in the reference rig).
    Hold,
}

/// The answer to a command: what it was, where everything is, how the settle went.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Equilibrium {
    pub command: Command,
    pub payload: Payload,
    pub pose: Pose,
    pub report: SettleReport,
    /// Set when the settled state is one the rig cannot really take (bucket below ground,
    /// slack hoist): the command is to be refused.
    pub unreachable: Option<Unreachable>,
    /// The loads against the rig's ratings and weight, with their rates (`tight_line::assess`),
    /// when the settle converged; `None` otherwise, or if the Jacobian is singular there.
    pub tight_line: Option<TightLine>,
}

/// A light snapshot while settling, for `~/transient` and time histories.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Transient {
    pub time_s: f64,
    pub f_t: f64,
    pub phase: Phase,
    pub hoist_length_m: f64,
    pub drag_length_m: f64,
    pub boom_azimuth_rad: f64,
    /// Bucket CG and reference point (world, m); these, the quaternion and the carry angle
    /// are NaN on a rig with no bucket.
    pub bucket_cg_m: [f64; 3],
    pub bucket_reference_m: [f64; 3],
    pub bucket_quaternion_wxyz: [f64; 4],
    pub carry_angle_rad: f64,
    pub motion: Motion,
}

/// How many RK4 steps pass between two calls of a settle's progress callback (about 10 ms of
/// computing on the reference rig).
pub const PROGRESS_EVERY: u64 = 1024;

/// What went wrong in building or commanding a simulator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("bad command: {0}")]
    Command(#[from] CommandError),
    #[error("no artificial-load preset named `{0}` in the rig (known: {1})")]
    UnknownPreset(String, String),
    /// A settle option out of its range.
    #[error("settle.{0} = {1}")]
    Settle(&'static str, OutOfRange),
    /// The rig's stiffest element needs a smaller RK4 step than [`MIN_TIME_STEP_S`].
    #[error(
        "{limited_by} needs an RK4 step of {dt_s:.3e} s, below the smallest allowed ({} s): \
         its stiffness is too high or its mass too low for a rig (check its EA, length and \
         particle count, or the settle.time_step_safety)",
        crate::ranges::show(MIN_TIME_STEP_S)
    )]
    TimeStep { dt_s: f64, limited_by: String },
}

/// Cold start: how many times the reeled ropes are paid out to find a slack start, and by
/// what fraction of their free length each time.
const MAX_SLACK_TRIES: usize = 20;
const SLACK_PAYOUT: f64 = 0.03;

/// Steps between non-finite checks and rollback snapshots.
const GUARD_EVERY: u64 = 200;

/// Most nudges per command off a rest the certificate finds unstable (docs/model.md §11).
const MAX_NUDGES: u32 = 3;
/// Angular rate given to every body to nudge it off an unstable rest (rad/s): ten times the
/// reference rig's rest tolerance, so the rest check fails and the settle goes on.
const NUDGE_RAD_S: f64 = 1e-2;

/// The settle engine. `pose`, `equilibrium` and `transient` need a rig with a bucket; stepping
/// and settling work for any rig (a rope between two machine points, say).
#[derive(Debug, Clone)]
pub struct Simulator {
    /// The rig as loaded; never changed (the settle options in use are `settle`).
    rig: RigSpec,
    /// The settle options it runs with: rest criterion, time limit, manoeuvre speeds, time-step
    /// safety (the rig's `settle` section unless replaced).
    settle: SettleSpec,
    pub sys: System,
    preset: ArtificialPreset,
    y: Vec<f64>,
    good: Vec<f64>,
    t_s: f64,
    schedule: Schedule,
    ctl: TimeFactor,
    rk: Rk4,
    sc: Scratch,
    sc_stage: Scratch,
    /// The step in use; named for reports only (`StepBound::time_step`).
    step: StepBound,
    /// Rows of the step bound, re-checked every `GUARD_EVERY` steps without allocating.
    bound: StepScratch,
    command: Command,
    command_t_s: f64,
    steps: u64,
    motion: Motion,
    diverged: bool,
    static_iterations: Option<usize>,
    certificate: Option<Certificate>,
    /// Nudges off an unstable rest since the last command (see [`Simulator::confirm_stable`]).
    nudges: u32,
    /// Most RK4 steps a settle may take ([`MAX_STEPS`] unless set).
    step_budget: u64,
    /// The state is still the slack start of [`Simulator::new`]: no step taken, no state
    /// placed or set. It is no equilibrium, so a static solve from it starts cold.
    slack_start: bool,
}

fn knot(t_s: f64, c: &Command) -> Knot {
    Knot {
        t_s,
        hoist_m: c.hoist_length_m,
        drag_m: c.drag_length_m,
        azimuth_rad: c.boom_azimuth_rad,
    }
}

/// Find a preset by name, or the rig's default.
pub fn find_preset(rig: &RigSpec, name: Option<&str>) -> Result<ArtificialPreset, SimError> {
    match name {
        None => Ok(rig.presets[rig.default_preset].clone()),
        Some("none") => Ok(ArtificialPreset::none(rig.ropes.len(), rig.bodies.len())),
        Some(n) => rig.preset(n).cloned().ok_or_else(|| {
            let mut known: Vec<&str> = rig.presets.iter().map(|p| p.name.as_str()).collect();
            known.push("none");
            SimError::UnknownPreset(n.to_string(), known.join(", "))
        }),
    }
}

impl Simulator {
    /// A simulator cold-started at `initial`: every rope slightly slack, everything at rest;
    /// settled by the rig's own `settle` section.
    pub fn new(
        rig: RigSpec,
        preset: ArtificialPreset,
        initial: &Command,
    ) -> Result<Simulator, SimError> {
        let settle = rig.settle;
        Simulator::with_settle_spec(rig, preset, initial, settle)
    }

    /// [`Simulator::new`] with other settle options than the rig's (the rig is kept as given).
    pub fn with_settle_spec(
        rig: RigSpec,
        preset: ArtificialPreset,
        initial: &Command,
        settle: SettleSpec,
    ) -> Result<Simulator, SimError> {
        initial.validate(&rig.limits)?;
        settle.check().map_err(|(k, e)| SimError::Settle(k, e))?;
        let mut sys = System::new(&rig, Some(&preset));
        if let Some(p) = &initial.payload {
            sys.set_payload(p, &rig);
        }
        let schedule = Schedule::hold(knot(0.0, initial));
        let mut sim = Simulator {
            sc: sys.scratch(),
            sc_stage: sys.scratch(),
            rk: Rk4::new(sys.n_states),
            y: vec![],
            good: vec![],
            t_s: 0.0,
            ctl: TimeFactor::new(&preset),
            step: StepBound {
                dt_s: 0.0,
                omega_max_rad_s: 0.0,
                limited_by: Limiter::Segment(0),
            },
            bound: StepScratch::new(&sys),
            command: *initial,
            command_t_s: 0.0,
            steps: 0,
            motion: Motion::default(),
            diverged: false,
            static_iterations: None,
            certificate: None,
            nudges: 0,
            step_budget: MAX_STEPS,
            slack_start: true,
            schedule,
            preset,
            sys,
            rig,
            settle,
        };
        // Start slack, as the paper does: where the commanded lengths leave no slack hanging
        // (a tight line), start with the reeled ropes paid out a little longer and reel in.
        let mut start = *initial;
        for _ in 0..MAX_SLACK_TRIES {
            sim.schedule = Schedule::hold(knot(0.0, &start));
            let drive = sim.drive(0.0, 0.0);
            sim.y = slack_state(&sim.sys, &drive);
            if sim.largest_tension() <= sim.sys.total_weight(&sim.sc) {
                break;
            }
            start.hoist_length_m +=
                SLACK_PAYOUT * (start.hoist_length_m - sim.sys.hoist_reel_offset_m);
            start.drag_length_m +=
                SLACK_PAYOUT * (start.drag_length_m - sim.sys.drag_reel_offset_m);
        }
        sim.good = sim.y.clone();
        if start != *initial {
            let from = knot(0.0, &start);
            sim.schedule = Schedule::ramp(
                from,
                initial,
                sim.settle.reel_speed_m_s,
                sim.settle.swing_speed_rad_s,
            );
        }
        sim.begin(initial);
        if sim.step.dt_s.is_nan() || sim.step.dt_s < MIN_TIME_STEP_S {
            return Err(SimError::TimeStep {
                dt_s: sim.step.dt_s,
                limited_by: sim.step.time_step(&sim.sys).limited_by,
            });
        }
        Ok(sim)
    }

    /// Largest static element tension of the current state (N); fills `sc`.
    fn largest_tension(&mut self) -> f64 {
        let d = self.drive(self.t_s, 0.0);
        self.sys.real_loads(&d, &self.y, &mut self.sc, None);
        self.sc.tensions_n().iter().fold(0.0, |m: f64, t| m.max(*t))
    }

    /// The reference rig, cold-started at `initial`, with the named preset (`None`: default).
    pub fn with_preset_name(
        rig: RigSpec,
        preset: Option<&str>,
        initial: &Command,
    ) -> Result<Simulator, SimError> {
        let p = find_preset(&rig, preset)?;
        Simulator::new(rig, p, initial)
    }

    /// The prescribed inputs at time `t` with time factor `f_t`.
    fn drive(&self, t: f64, f_t: f64) -> Drive {
        let s = self.schedule.at(t);
        Drive {
            hoist_rate_m_s: s.hoist_rate,
            drag_rate_m_s: s.drag_rate,
            azimuth_rate_rad_s: s.azimuth_rate,
            f_t,
            ..self
                .sys
                .held(s.knot.hoist_m, s.knot.drag_m, s.knot.azimuth_rad)
        }
    }

    /// Take a new command now, from the current state: reel at the rig's speeds, then settle.
    pub fn command(&mut self, cmd: &Command) -> Result<(), CommandError> {
        cmd.validate(&self.rig.limits)?;
        if let Some(p) = &cmd.payload {
            self.sys.set_payload(p, &self.rig);
        }
        let now = self.schedule.at(self.t_s).knot;
        self.schedule = Schedule::ramp(
            Knot {
                t_s: self.t_s,
                ..now
            },
            cmd,
            self.settle.reel_speed_m_s,
            self.settle.swing_speed_rad_s,
        );
        self.begin(cmd);
        Ok(())
    }

    /// Follow a prescribed table instead (the paper's manoeuvre); times relative to now.
    pub fn follow(&mut self, knots: &[Knot]) -> Result<(), CommandError> {
        let mut ks: Vec<Knot> = knots.to_vec();
        for k in ks.iter_mut() {
            let c = Command {
                hoist_length_m: k.hoist_m,
                drag_length_m: k.drag_m,
                boom_azimuth_rad: k.azimuth_rad,
                payload: None,
            };
            c.validate(&self.rig.limits)?;
            k.t_s += self.t_s;
        }
        let Some(last) = ks.last().copied() else {
            return Ok(());
        };
        self.schedule = Schedule { knots: ks };
        self.begin(&Command {
            hoist_length_m: last.hoist_m,
            drag_length_m: last.drag_m,
            boom_azimuth_rad: last.azimuth_rad,
            payload: None,
        });
        Ok(())
    }

    fn begin(&mut self, cmd: &Command) {
        self.command = *cmd;
        self.command_t_s = self.t_s;
        self.steps = 0;
        self.diverged = false;
        self.static_iterations = None;
        self.certificate = None;
        self.nudges = 0;
        self.ctl.restart();
        // The step must resolve the stiffest element over the whole move: check both ends.
        let a = step_bound(
            &self.sys,
            &self.drive(self.t_s, 0.0),
            &self.y,
            self.settle.time_step_safety,
            &mut self.bound,
        );
        let end = self.schedule.end_s();
        let b = step_bound(
            &self.sys,
            &self.drive(end, 0.0),
            &self.y,
            self.settle.time_step_safety,
            &mut self.bound,
        );
        self.step = if a.dt_s <= b.dt_s { a } else { b };
    }

    /// One RK4 step, whatever the phase. Returns false (and takes no step) once the state has
    /// diverged; the state is then the last finite one.
    pub fn step(&mut self) -> bool {
        if self.diverged {
            return false;
        }
        let dt = self.step.dt_s;
        let t = self.t_s;
        let f_t = self.ctl.f_t;
        let d0 = self.drive(t, f_t);
        let d1 = self.drive(t + 0.5 * dt, f_t);
        let d2 = self.drive(t + dt, f_t);
        // The motion is that of the state at t, judged from the first stage's real loads.
        self.motion = self.rk.step(
            &self.sys,
            [&d0, &d1, &d2],
            dt,
            &mut self.y,
            &mut self.sc,
            &mut self.sc_stage,
        );
        self.t_s += dt;
        self.steps += 1;
        self.slack_start = false;
        if self.steps % GUARD_EVERY == 0 && !self.sys.sheaves.is_empty() {
            // A sliding sheave split shortens one side: shrink the step if it now must be
            // smaller (never grow it within a settle).
            let d = self.drive(self.t_s, 0.0);
            let now = step_bound(
                &self.sys,
                &d,
                &self.y,
                self.settle.time_step_safety,
                &mut self.bound,
            );
            if now.dt_s < self.step.dt_s {
                self.step = now;
            }
        }
        if self.steps % GUARD_EVERY == 0 || !self.motion.force_residual.is_finite() {
            if System::is_finite(&self.y) && self.motion.force_residual.is_finite() {
                self.good.copy_from_slice(&self.y);
            } else {
                self.y.copy_from_slice(&self.good);
                self.diverged = true;
                return false;
            }
        }
        let moving = self.schedule.moving(self.t_s);
        let weight_n = self.sys.total_weight(&self.sc);
        let was_at_rest = self.ctl.at_rest();
        self.ctl
            .update(self.t_s, moving, &self.motion, &self.settle, weight_n);
        if !was_at_rest && self.ctl.at_rest() {
            self.confirm_stable();
        }
        true
    }

    /// The rest check has just held: if the state is balanced but its reduced tangent stiffness
    /// is not positive definite (an unstable equilibrium the hold cannot see fall within
    /// 0.1 s, docs/model.md §11), nudge every body by [`NUDGE_RAD_S`] and settle on, at most
    /// [`MAX_NUDGES`] times per command. Otherwise the certificate is the report's. A state the
    /// certificate cannot judge is left as the hold found it.
    fn confirm_stable(&mut self) {
        let drive = self.drive(self.t_s, 0.0);
        let Ok(cert) = certify(&self.sys, &drive, &self.y, self.settle.rest_force_residual) else {
            return;
        };
        let unstable = !cert.positive_definite && cert.residual <= cert.tolerance;
        if unstable && self.nudges < MAX_NUDGES && !self.sys.bodies.is_empty() {
            self.nudges += 1;
            self.sys.nudge_bodies(&mut self.y, NUDGE_RAD_S);
            self.ctl.restart();
            return;
        }
        self.certificate = Some(cert);
    }

    /// At rest, and at the commanded lengths and azimuth: the move is over. Only this is
    /// reported as rest, so that a rest found while the ropes still reel (a reel too slow to
    /// move them, say) is never published as the answer to the command.
    fn at_commanded_rest(&self) -> bool {
        self.ctl.at_rest() && self.t_s >= self.schedule.end_s()
    }

    /// Whether this settle has ended: at rest with no move left, timed out, diverged, or out
    /// of its step budget.
    pub fn done(&self) -> bool {
        self.diverged
            || self.at_commanded_rest()
            || self.elapsed() > self.settle.max_time_s
            || self.steps >= self.step_budget
    }

    /// Stop each settle after `steps` RK4 steps, reported [`Outcome::OverBudget`] (default
    /// [`MAX_STEPS`]; a larger value is taken as that).
    pub fn set_step_budget(&mut self, steps: u64) {
        self.step_budget = steps.min(MAX_STEPS);
    }

    /// Simulated time since the last command (s).
    pub fn elapsed(&self) -> f64 {
        self.t_s - self.command_t_s
    }

    /// Step until rest, timeout or divergence.
    pub fn settle(&mut self) -> SettleReport {
        self.settle_with(&|_| true)
    }

    /// [`Simulator::settle`], calling `progress` with the simulated time since the command (s)
    /// every [`PROGRESS_EVERY`] steps (for a caller that shows progress or keeps a wall-clock
    /// budget): it returns whether to go on. Stopped by it, the report is
    /// [`Outcome::InProgress`] (see [`SettleReport::stopped`]).
    pub fn settle_with(&mut self, progress: &dyn Fn(f64) -> bool) -> SettleReport {
        while !self.done() && self.step() {
            if self.steps % PROGRESS_EVERY == 0 && !progress(self.elapsed()) {
                break;
            }
        }
        self.report()
    }

    /// The fast path: solve the static equilibrium of the current command directly
    /// (`statics::solve_from`, Newton with a robust fallback, warm-started from the current
    /// state moved along the solution path from where the move starts)
    /// and certify it at rest ([`RestCheck::Certificate`]): no step is taken. The report says
    /// `converged` and carries the certificate; if the solve fails or the certificate refuses,
    /// the dynamic settle continues from the state before the solve.
    pub fn settle_static(&mut self, opts: &StaticOptions) -> SettleReport {
        self.settle_static_with(opts, RestCheck::Certificate)
    }

    /// [`Simulator::settle_static`] with the rest confirmed as `check` says.
    pub fn settle_static_with(&mut self, opts: &StaticOptions, check: RestCheck) -> SettleReport {
        self.settle_static_reporting(opts, check, &|_| true)
    }

    /// [`Simulator::settle_static_with`], calling `progress` as [`Simulator::settle_with`] does
    /// whenever it steps (the hold, or the dynamic settle after a refusal).
    pub fn settle_static_reporting(
        &mut self,
        opts: &StaticOptions,
        check: RestCheck,
        progress: &dyn Fn(f64) -> bool,
    ) -> SettleReport {
        self.place_static_with(opts, check);
        self.settle_with(progress)
    }

    /// The first half of [`Simulator::settle_static`]: solve the current command's static
    /// equilibrium, certify it and put the simulator there at rest, at the end of its move.
    /// Returns whether it did; if not, nothing changes but the report's certificate, and
    /// stepping continues the dynamic settle.
    pub fn place_static(&mut self, opts: &StaticOptions) -> bool {
        self.place_static_with(opts, RestCheck::Certificate)
    }

    /// [`Simulator::place_static`] with the rest confirmed as `check` says: for
    /// [`RestCheck::Hold`] the state is put there with the rest check starting now, and
    /// stepping afterwards (to `done`) is the hold.
    pub fn place_static_with(&mut self, opts: &StaticOptions, check: RestCheck) -> bool {
        let target = self.command;
        let end = self.schedule.end_s().max(self.t_s);
        let drive = self.sys.held(
            target.hoist_length_m,
            target.drag_length_m,
            target.boom_azimuth_rad,
        );
        // The state is where the move starts: moved along the solution path from there. From
        // the slack start, which is no equilibrium and has no path to move along, the cold
        // path's softened energies come first (74 iterations by `solve_from` for the
        // reference rig at 14.6 ft drag, 39 by `solve_cold`).
        let from = self.drive(self.t_s, 0.0);
        let warm = || solve_from(&self.sys, &from, &self.y, &drive, opts);
        let cold = || solve_cold(&self.sys, &drive, opts);
        let solved = if self.slack_start {
            cold().or_else(|_| warm())
        } else {
            warm().or_else(|_| cold())
        };
        let Ok(sol) = solved else {
            return false;
        };
        if check == RestCheck::Certificate {
            let Ok(cert) = certify(
                &self.sys,
                &drive,
                &sol.state,
                self.settle.rest_force_residual,
            ) else {
                return false;
            };
            // The rest criterion by the real model's loads too (its global balance included).
            self.sys
                .real_loads(&drive, &sol.state, &mut self.sc_stage, None);
            let motion = self.sys.motion(&sol.state, &self.sc_stage);
            let at_rest = cert.at_rest() && TimeFactor::quiet(&motion, &self.settle, 1.0);
            self.certificate = Some(cert);
            if !at_rest {
                return false;
            }
            self.motion = motion;
        }
        self.static_iterations = Some(sol.iterations);
        self.slack_start = false;
        self.y.copy_from_slice(&sol.state);
        self.good.copy_from_slice(&sol.state);
        self.t_s = end;
        // The state jumps to the end of the move: no simulated time passes for the report
        // (a 0.5 ft step reported "1.0 s simulated, 0 steps" before).
        self.command_t_s = end;
        self.schedule = Schedule::hold(knot(end, &target));
        match check {
            RestCheck::Certificate => self.ctl.accept(end),
            RestCheck::Hold => self.ctl.check_now(end),
        }
        true
    }

    /// The settle loop's rest hold of the current state, now (docs/model.md §7): f_T = 0,
    /// stepped with the real masses until the rest criterion has held for `settle.rest_hold_s`
    /// (true) or has failed after the check's 0.1 s (false: f_T is raised again, as in a
    /// settle, and stepping continues the dynamic settle).
    pub fn hold_rest(&mut self) -> bool {
        self.ctl.check_now(self.t_s);
        while !self.done() && self.step() {
            if !matches!(self.ctl.phase, Phase::Check { .. }) {
                break;
            }
        }
        self.ctl.at_rest()
    }

    /// Step for `seconds` of simulated time whatever the phase (a manoeuvre's time history).
    /// Returns false if the state diverged.
    pub fn run_for(&mut self, seconds: f64) -> bool {
        let end = self.t_s + seconds;
        while self.t_s < end {
            if !self.step() {
                return false;
            }
        }
        true
    }

    /// The settle report so far.
    pub fn report(&self) -> SettleReport {
        let outcome = if self.diverged {
            Outcome::Diverged
        } else if self.at_commanded_rest() {
            Outcome::Rest
        } else if self.elapsed() > self.settle.max_time_s {
            Outcome::Timeout
        } else if self.steps >= self.step_budget {
            Outcome::OverBudget
        } else {
            Outcome::InProgress
        };
        let rest_t = match self.ctl.phase {
            Phase::Rest { t_s } => Some(t_s - self.schedule.move_end_s(t_s).max(self.command_t_s)),
            _ => None,
        };
        SettleReport {
            converged: outcome == Outcome::Rest,
            outcome,
            simulated_time_s: self.elapsed(),
            time_to_rest_after_move_s: rest_t,
            steps: self.steps,
            time_step: self.step.time_step(&self.sys),
            preset: self.preset.name.clone(),
            motion: self.motion,
            wall_time_s: 0.0,
            method: if self.static_iterations.is_some() {
                Method::Static
            } else {
                Method::Dynamic
            },
            static_iterations: self.static_iterations,
            certificate: self.certificate.clone(),
        }
    }

    /// The current pose (runs the force model once).
    pub fn pose(&mut self) -> Pose {
        let d = self.drive(self.t_s, 0.0);
        self.sys.pose(&d, &self.y, &mut self.sc_stage)
    }

    /// The equilibrium answer for the current command (call after `settle`).
    pub fn equilibrium(&mut self) -> Equilibrium {
        let pose = self.pose();
        let unreachable = unreachable(&self.rig, &pose);
        let report = self.report();
        let tight_line = report
            .converged
            .then(|| assess(&self.rig, &self.sys, &self.drive(self.t_s, 0.0), &self.y).ok())
            .flatten();
        Equilibrium {
            command: self.command,
            payload: self.sys.payload,
            pose,
            report,
            unreachable,
            tight_line,
        }
    }

    /// A light snapshot of the current state.
    pub fn transient(&self) -> Transient {
        let k = self.schedule.at(self.t_s).knot;
        let b = match self.sys.bucket {
            Some(i) => self.sys.body_pose(&self.y, i, k.azimuth_rad),
            None => crate::model::BodyPose::nan("bucket"),
        };
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            b.quaternion_wxyz[0],
            b.quaternion_wxyz[1],
            b.quaternion_wxyz[2],
            b.quaternion_wxyz[3],
        ));
        Transient {
            time_s: self.t_s,
            f_t: self.ctl.f_t,
            phase: self.ctl.phase,
            hoist_length_m: k.hoist_m,
            drag_length_m: k.drag_m,
            boom_azimuth_rad: k.azimuth_rad,
            bucket_cg_m: b.cg_m,
            bucket_reference_m: b.reference_point_m,
            bucket_quaternion_wxyz: b.quaternion_wxyz,
            carry_angle_rad: crate::model::report::carry_angle(
                &q.to_rotation_matrix().into_inner(),
            ),
            motion: self.motion,
        }
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.t_s
    }

    /// The current command.
    pub fn current_command(&self) -> Command {
        self.command
    }

    /// The raw state vector (for the static solver and tests).
    pub fn state(&self) -> &[f64] {
        &self.y
    }

    /// Replace the state (for tests and warm starts from a static solve).
    pub fn set_state(&mut self, y: &[f64]) {
        self.slack_start = false;
        self.y.copy_from_slice(y);
        self.good.copy_from_slice(y);
    }

    /// The drive (prescribed inputs, f_T = 0) at the current time.
    pub fn current_drive(&self) -> Drive {
        self.drive(self.t_s, 0.0)
    }

    /// The current f_T phase.
    pub fn phase(&self) -> Phase {
        self.ctl.phase
    }

    /// The rig as loaded (whatever settle options it runs with).
    pub fn rig(&self) -> &RigSpec {
        &self.rig
    }

    /// The settle options in use.
    pub fn settle_spec(&self) -> &SettleSpec {
        &self.settle
    }

    /// Replace the settle options: the rest criterion and the time limit apply at once, the
    /// manoeuvre speeds and the time-step safety factor from the next command on (and the
    /// safety factor at the sliding-sheave step re-check).
    pub fn set_settle_spec(&mut self, spec: SettleSpec) {
        self.settle = spec;
    }

    /// The preset in use.
    pub fn preset(&self) -> &ArtificialPreset {
        &self.preset
    }

    /// Change the artificial-load preset from now on (the state is kept).
    pub fn set_preset(&mut self, preset: ArtificialPreset) {
        self.sys.set_preset(&preset);
        self.ctl = TimeFactor::new(&preset);
        self.preset = preset;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settle_progress_reports_increasing_simulated_time() {
        let rig = crate::rig::reference_rig();
        let preset = find_preset(&rig, None).expect("default preset");
        let cmd = crate::settle::maneuver::paper_start();
        let mut sim = Simulator::new(rig, preset, &cmd).expect("the paper's start");
        let seen = std::cell::RefCell::new(Vec::new());
        let report = sim.settle_with(&|t| {
            seen.borrow_mut().push(t);
            true
        });
        let seen = seen.into_inner();
        assert!(report.converged, "{:?}", report.outcome);
        assert_eq!(
            seen.len() as u64,
            report.steps / PROGRESS_EVERY,
            "{report:?}"
        );
        assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
        assert!(
            seen.last()
                .is_some_and(|t| *t > 0.0 && *t <= report.simulated_time_s),
            "{seen:?}"
        );
    }

    #[test]
    fn a_settle_its_caller_stops_is_over_budget_not_converged() {
        let rig = crate::rig::reference_rig();
        let preset = find_preset(&rig, None).expect("default preset");
        let cmd = crate::settle::maneuver::paper_start();
        let mut sim = Simulator::new(rig, preset, &cmd).expect("the paper's start");
        let calls = std::cell::Cell::new(0);
        let mut report = sim.settle_with(&|_| {
            calls.set(calls.get() + 1);
            calls.get() < 3
        });
        assert_eq!(report.outcome, Outcome::InProgress);
        assert_eq!(report.steps, 3 * PROGRESS_EVERY);
        report.stopped();
        assert_eq!(report.outcome, Outcome::OverBudget);
        assert!(!report.converged);
        // A finished settle is left as it is.
        let mut done = sim.settle();
        assert!(done.converged, "{:?}", done.outcome);
        done.stopped();
        assert_eq!(done.outcome, Outcome::Rest);
    }
}
