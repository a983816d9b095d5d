//! The ROS 2 adapter: command line, names, environment, message types, and the node itself
//! (`dragline node`): length commands in, equilibrium out, over DDS.
//!
//! One concept per file:
//! - [`rcl`]: the ROS command line (`--ros-args`: remaps, parameters, params files, log levels);
//! - [`interface`]: node name, namespace, every topic and service name, their QoS;
//! - [`params`]: the declared parameters; [`settings`]: the [`settings::Settings`] they make up;
//!   [`param_services`]: `ros2 param` (the rcl_interfaces services) and `/parameter_events`;
//! - [`worker`]: the settle loop on its own thread, latest-wins inbox, transients;
//! - [`publish`]: equilibrium → ROS messages (SI, REP 103, frame `world`);
//! - [`outputs`]: the publishers and when they publish; [`rosout`]: log lines;
//! - [`inputs`]: the command subscriptions; [`service`]: `~/settle`; [`rpc`]: services in
//!   every client layout (rmw_fastrtps, rmw_cyclonedds, basic);
//! - [`events`]: what those two report to the publishers;
//! - [`analysis`]: the tight line's margins and the payload estimate, beside the settle;
//! - [`tap`]: the one point every received and published message passes through;
//! - [`recording`]: the MCAP recorder on the tap point, its metadata and its reports;
//! - [`run`]: startup, the event loop, shutdown on SIGINT/SIGTERM; [`error`]: why it stopped;
//! - [`banner`]: the startup banner (what the node offers, two commands to try);
//! - [`client`]: ROS-free clients of a running node (`dragline cmd`, `watch`, `call-settle`).

pub mod analysis;
pub mod banner;
pub mod client;
pub mod context;
pub mod error;
pub mod events;
pub mod inputs;
pub mod interface;
pub mod msgs;
pub mod names;
pub mod outputs;
pub mod param_services;
pub mod params;
pub mod peers;
pub mod publish;
pub mod rcl;
pub mod recording;
pub mod rosout;
pub mod rpc;
pub mod run;
pub mod service;
pub mod settings;
pub mod tap;
pub mod worker;
pub mod writer_types;

pub use error::NodeError;
pub use run::NodeArgs;
