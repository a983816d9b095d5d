//! The static fast path as a settle engine: each command's equilibrium solved directly, then
//! certified at rest, in the caller's chunks like the dynamic settle
//! ([`crate::settle::Method::Static`]).

use super::engine::SettleEngine;
use super::schedule::{Command, CommandError};
use super::simulator::{Equilibrium, SettleReport, SimError, Simulator, Transient};
use crate::model::Pose;
use crate::rig::{ArtificialPreset, RigSpec, SettleSpec};
use crate::statics::StaticOptions;

/// The static fast path: each command's equilibrium solved directly (`statics::solve`, warm from
/// the current state) and certified at rest (`statics::certify`: the rest criterion's residual
/// and a positive-definite reduced stiffness, docs/model.md §11), in the worker's first chunk.
/// If the solve fails or the certificate refuses, the dynamic settle carries on from the current
/// state, stepped in the worker's chunks. No reeling transient: the state jumps.
#[derive(Clone)]
pub struct StaticPath {
    sim: Simulator,
    /// Whether the current command has been solved (or tried).
    placed: bool,
}

impl SettleEngine for StaticPath {
    fn command(&mut self, cmd: &Command) -> Result<(), CommandError> {
        self.sim.command(cmd)?;
        self.placed = false;
        Ok(())
    }

    fn advance(&mut self, max_steps: u32) -> bool {
        if !self.placed {
            self.placed = true;
            self.sim.place_static(&StaticOptions::default());
        }
        SettleEngine::advance(&mut self.sim, max_steps)
    }

    fn done(&self) -> bool {
        self.placed && self.sim.done()
    }

    fn transient(&self) -> Transient {
        self.sim.transient()
    }

    fn report(&self) -> SettleReport {
        self.sim.report()
    }

    fn equilibrium(&mut self) -> Equilibrium {
        self.sim.equilibrium()
    }

    fn pose(&mut self) -> Pose {
        self.sim.pose()
    }

    fn current_command(&self) -> Command {
        self.sim.current_command()
    }

    fn rig(&self) -> &RigSpec {
        self.sim.rig()
    }

    fn set_settle_spec(&mut self, spec: SettleSpec) {
        self.sim.set_settle_spec(spec)
    }

    fn set_preset(&mut self, preset: ArtificialPreset) {
        self.sim.set_preset(preset)
    }

    fn preset_name(&self) -> &str {
        &self.sim.preset().name
    }

    fn boxed_clone(&self) -> Box<dyn SettleEngine> {
        Box::new(self.clone())
    }

    fn model_state(&self) -> Option<(crate::model::System, Vec<f64>)> {
        self.sim.model_state()
    }
}

impl StaticPath {
    /// Cold-started at `initial`, like [`Simulator::new`].
    pub fn new(
        rig: RigSpec,
        preset: ArtificialPreset,
        initial: &Command,
    ) -> Result<StaticPath, SimError> {
        Ok(StaticPath {
            sim: Simulator::new(rig, preset, initial)?,
            placed: false,
        })
    }
}
