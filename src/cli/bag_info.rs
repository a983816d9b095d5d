//! `dragline bag-info BAG.mcap`: topics, types, counts and time span of a bag, in the manner of
//! `ros2 bag info` (a thin adapter over `record::BagReader`).

use super::Failure;
use clap::Args;
use dragline::record::BagReader;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct BagInfoArgs {
    /// The MCAP file (from this node or any rosbag2 MCAP bag).
    pub bag: PathBuf,
}

pub fn run(a: &BagInfoArgs) -> Result<(), Failure> {
    // The reader's errors name the file and say what is wrong with it.
    let reader = BagReader::open(&a.bag).map_err(|e| Failure::input(e.to_string()))?;
    let info = reader.info().map_err(|e| Failure::input(e.to_string()))?;
    print!("{info}");
    Ok(())
}
