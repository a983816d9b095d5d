//! `dragline replay`: a bag's commands run again through the node's engine, offline, and each
//! recorded equilibrium checked against the new result (a regression check after a model
//! change); or the bag's outputs played back onto DDS.
//!
//! - [`bag`]: the commands and `state` answers of a bag (the node's or any rosbag2 MCAP bag
//!   with those topics and types), read with [`crate::record::BagReader`];
//! - [`setup`]: the rig, preset, settle parameters and initial command the node ran with;
//! - [`plan`]: which settles the node ran, by its latest-wins rules (pure);
//! - [`compare`]: does a replayed equilibrium match a recorded one (pure);
//! - [`run`]: the plan through the engine, compared step by step;
//! - [`play`]: `--publish`, the recorded outputs back onto DDS at recorded timing.

pub mod bag;
pub mod compare;
pub mod plan;
pub mod play;
pub mod run;
pub mod setup;

pub use compare::{Comparison, Tolerances};
pub use plan::Plan;
pub use run::{ReplayRun, SettleResult, Verdict};
pub use setup::{Overrides, Setup};
