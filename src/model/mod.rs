//! The physics of the rig (docs/model.md §2-§6): rope strands of beads, rigid bodies, sheaves, the
//! artificial loads, and the state derivative over one flat state vector. No I/O, no clock.

pub mod artificial;
pub mod body;
pub mod initial;
pub mod reachable;
pub mod report;
pub mod rope;
pub mod step;
pub mod system;

/// A 3-vector (m, m/s, N, ... as the name says).
pub type Vec3 = nalgebra::Vector3<f64>;

pub use reachable::{unreachable, Unreachable};
pub use report::{Attitude, Balance, BodyPose, MachineLoad, Pose, SegmentLoads};
pub use step::{stable_time_step, step_bound, Limiter, StepBound, StepScratch, TimeStep};
pub use system::{Drive, Motion, Scratch, System};
