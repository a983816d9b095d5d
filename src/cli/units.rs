//! Length arguments: metres by default, feet with an `ft` suffix (`26.25ft`), printed in metres.
//! The parsing itself lives in the library (`dragline::units`), shared with the measured-pose reader.

pub use dragline::units::{parse_angle, parse_length, FT};
