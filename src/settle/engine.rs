//! The seam between a settle method and whoever drives it (the node's worker, its `~/settle`
//! service, the replay): a trait that takes a command at any time, advances in small chunks and
//! reports, so the caller does not care how the equilibrium is found. The [`Simulator`] is the
//! dynamic method; [`crate::settle::StaticPath`] the static one.

use super::schedule::{Command, CommandError};
use super::simulator::{Equilibrium, SettleReport, Simulator, Transient};
use crate::model::{Pose, System};
use crate::rig::{ArtificialPreset, RigSpec, SettleSpec};

/// Something that settles a rig: takes a command at any time, advances in small chunks (so the
/// caller can look at its inbox, its clock and its stop flag in between), and reports.
pub trait SettleEngine: Send {
    /// Retarget from the current state. A bad command leaves state and target unchanged.
    fn command(&mut self, cmd: &Command) -> Result<(), CommandError>;

    /// Advance by at most `max_steps` integration steps (or the method's own unit of work).
    /// Returns `true` once the settle has ended (at rest, timed out or diverged).
    fn advance(&mut self, max_steps: u32) -> bool;

    /// Whether the settle has ended.
    fn done(&self) -> bool;

    /// A cheap snapshot of the bucket while settling.
    fn transient(&self) -> Transient;

    /// The settle report so far (cheap).
    fn report(&self) -> SettleReport;

    /// The full answer for the current state (poses, tensions, report, reachability).
    fn equilibrium(&mut self) -> Equilibrium;

    /// Every body's pose and every segment's tensions and beads, now (for `/tf` while settling).
    fn pose(&mut self) -> Pose;

    /// The command the engine is settling at (or rests at).
    fn current_command(&self) -> Command;

    /// The rig the engine runs on, as loaded (its settle options are set apart, below).
    fn rig(&self) -> &RigSpec;

    /// Replace the settle options (rest criterion, time limit, manoeuvre speeds); the rig is
    /// kept as loaded. Call it before the next command.
    fn set_settle_spec(&mut self, spec: SettleSpec);

    /// Replace the artificial-load preset from now on (the state is kept).
    fn set_preset(&mut self, preset: ArtificialPreset);

    /// Name of the preset in use.
    fn preset_name(&self) -> &str;

    /// An independent copy with the same state, for answering "what if" questions.
    fn boxed_clone(&self) -> Box<dyn SettleEngine>;

    /// The model and its state vector now, for analyses beside the settle (the tight line's
    /// margins, a payload estimate warm from here). `None` for an engine without them.
    fn model_state(&self) -> Option<(System, Vec<f64>)> {
        None
    }
}

impl SettleEngine for Simulator {
    fn command(&mut self, cmd: &Command) -> Result<(), CommandError> {
        Simulator::command(self, cmd)
    }

    fn advance(&mut self, max_steps: u32) -> bool {
        for _ in 0..max_steps {
            if Simulator::done(self) || !self.step() {
                break;
            }
        }
        Simulator::done(self)
    }

    fn done(&self) -> bool {
        Simulator::done(self)
    }

    fn transient(&self) -> Transient {
        Simulator::transient(self)
    }

    fn report(&self) -> SettleReport {
        Simulator::report(self)
    }

    fn equilibrium(&mut self) -> Equilibrium {
        Simulator::equilibrium(self)
    }

    fn pose(&mut self) -> Pose {
        Simulator::pose(self)
    }

    fn current_command(&self) -> Command {
        Simulator::current_command(self)
    }

    fn rig(&self) -> &RigSpec {
        Simulator::rig(self)
    }

    fn set_settle_spec(&mut self, spec: SettleSpec) {
        Simulator::set_settle_spec(self, spec)
    }

    fn set_preset(&mut self, preset: ArtificialPreset) {
        Simulator::set_preset(self, preset)
    }

    fn preset_name(&self) -> &str {
        &self.preset().name
    }

    fn boxed_clone(&self) -> Box<dyn SettleEngine> {
        Box::new(self.clone())
    }

    fn model_state(&self) -> Option<(System, Vec<f64>)> {
        Some((self.sys.clone(), self.state().to_vec()))
    }
}
