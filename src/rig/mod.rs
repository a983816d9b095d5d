//! Rig files: parse, validate, and hold the rig as plain SI data (`RigSpec`).

pub mod error;
pub mod load;
pub mod names;
pub mod spec;
mod yaml;

pub use error::RigError;
pub use load::{load_rig_file, parse_rig, reference_rig, REFERENCE_RIG_YAML};
pub use names::segment_name;
pub use spec::*;
