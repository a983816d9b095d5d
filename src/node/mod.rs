//! The ROS 2 adapter: command line, names, environment, message types, and (later) the node.

pub mod context;
pub mod msgs;
pub mod names;
pub mod ros_args;
