//! The settle loop: RK4, the prescribed-motion tables, the time factor f_T and the simulator
//! that ties them together (docs/model.md §5-§7), and the engine seam its callers drive it through
//! (a [`Method`], the [`SettleEngine`] trait, the static fast path), and how a command topic's
//! update becomes a full command ([`CommandUpdate`]). Steps a model; does no I/O
//! and reads no clock.

pub mod command_update;
pub mod engine;
pub mod factory;
pub mod maneuver;
pub mod method;
pub mod rk4;
pub mod schedule;
pub mod simulator;
pub mod static_path;
pub mod time_factor;

pub use crate::model::{unreachable, Unreachable};
pub use command_update::{limit_text, CommandUpdate, Rejection};
pub use engine::SettleEngine;
pub use factory::{dynamic_relaxation, merged_spec, static_path, EngineFactory};
pub use method::{Method, UnknownMethod};
pub use schedule::{Command, CommandError, Knot, Problem, Schedule, UnitHint};
pub use simulator::{
    find_preset, Equilibrium, Outcome, RestCheck, SettleReport, SimError, Simulator, Transient,
};
pub use static_path::StaticPath;
pub use time_factor::{Phase, TimeFactor};
