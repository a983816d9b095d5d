//! ROS-free clients of a running node (`dragline cmd`, `dragline watch`, `dragline call-settle`),
//! over the same DDS and message types as the node itself:
//!
//! - [`endpoints`]: which node to talk to and its topic and service names, resolved from the
//!   client's own `--ros-args` exactly as the node resolves them from its own;
//! - [`answer`]: what the node's outputs say about one command (pure: the `state` stamp match,
//!   the `/diagnostics` refusal match, the `~/settle` response's verdict);
//! - [`session`]: the DDS side (participant from the environment, publishers, subscriptions,
//!   the service client) and the three operations.

pub mod answer;
pub mod endpoints;
pub mod session;

pub use answer::{Answer, Refusal, Verdict};
pub use endpoints::{client_ros_args, Endpoints};
pub use session::{ClientError, Session};
