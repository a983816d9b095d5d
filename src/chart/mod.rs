//! Static pose charts: the equilibrium at every point of a grid of hoist and drag lengths (the
//! paper's pose chart, its figures 11-14). Each hoist length is one cycle, its drag lengths
//! swept in order by one `Simulator`, every point warm-started from the one before; the cycles
//! run in parallel on the caller's rayon pool. Pure: numbers in, points out; no files, no
//! terminal. [`ChartSpec::paper_three_cycles`] is the paper's three cycles (what
//! `dragline chart --hoist 31ft,28.8ft,26.9ft --drag 11ft:15ft:0.25ft` charts, and the chart
//! benchmark).
//!
//! ```no_run
//! use dragline::chart::{run, ChartSpec};
//! use dragline::rig::reference_rig;
//! use dragline::settle::{find_preset, Method};
//! let rig = reference_rig();
//! let preset = find_preset(&rig, None).expect("preset");
//! let spec = ChartSpec {
//!     hoist_m: vec![9.4488, 8.77824, 8.19912],
//!     drag_m: vec![3.3528, 3.429, 3.5052],
//!     azimuth_rad: 0.0,
//!     payload: None,
//!     method: Method::Static,
//!     rest_hold_s: None,
//!     max_wall_s: 120.0,
//! };
//! let chart = run(&rig, &preset, &spec, &|_| {}).expect("chart");
//! println!("{} cycles", chart.cycles.len());
//! ```

pub mod compare;
pub mod lengths;
mod nulls;
pub mod point;
pub mod shard;
pub mod sweep;
pub mod table;

pub use compare::{compare, Comparison, CycleAgreement, Difference, PredictError, Unmatched};
pub use lengths::{Lengths, LengthsError, MAX_POINTS};
pub use point::{ChartPoint, SegmentPoint, Status};
pub use shard::{merge, Part, Shard, ShardError};
pub use sweep::{run, Chart, ChartError, ChartSpec, Cycle, MachinePoint};
