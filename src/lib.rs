//! dragline-equilibrium: static equilibrium of a dragline excavator's bucket and rigging,
//! found by damped dynamic simulation (the 2004 paper's method; see `docs/model.md`).
//!
//! Layering: `model`, `settle`, `statics`, `tight_line`, `payload`, `catenary` and `rig` are the
//! physics core (plain data in, plain data out; no ROS, tokio, clock or file I/O apart from
//! `rig`'s file reader).
//! `node` (ROS 2 adapter) and `record` (MCAP recorder) are thin adapters behind the `node` feature.

pub mod answer;
pub mod bounded;
pub mod calibrate;
pub mod catenary;
pub mod chart;
pub mod measured;
pub mod model;
pub mod payload;
pub mod ranges;
pub mod rig;
pub mod settle;
pub mod statics;
pub mod tight_line;
pub mod units;
pub mod wall;

#[cfg(feature = "node")]
pub mod node;
#[cfg(feature = "cli")]
pub mod plot;
#[cfg(feature = "python")]
pub mod python;
#[cfg(feature = "node")]
pub mod record;
#[cfg(feature = "node")]
pub mod replay;
