//! `dragline bag-info BAG`: topics, types, counts and time span of a bag directory or one MCAP
//! file, in the manner of `ros2 bag info` (a thin adapter over `record::BagReader` and
//! `record::rosbag2`). `--reindex DIR` makes a killed recording's directory whole: files
//! without a summary are rewritten with one, and `metadata.yaml` is written from the files.

use super::Failure;
use clap::Args;
use dragline::record::rosbag2::{reindex, run_files, RunMetadata, METADATA_FILE};
use dragline::record::{BagInfo, BagReader};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct BagInfoArgs {
    /// A bag directory (metadata.yaml and its .mcap files, as the node and `ros2 bag record`
    /// write them) or one MCAP file (from this node or any rosbag2 MCAP bag).
    pub bag: PathBuf,
    /// Make the directory whole again (after a kill, or when metadata.yaml is missing or
    /// disagrees with the files): rewrite each .mcap file without a summary with every message
    /// that can be read (the original kept as NAME.mcap.orig), then write metadata.yaml.
    #[arg(long)]
    pub reindex: bool,
}

fn input(e: impl std::fmt::Display) -> Failure {
    // The reader's errors name the file and say what is wrong with it.
    Failure::input(e.to_string())
}

fn file_info(path: &Path) -> Result<BagInfo, Failure> {
    BagReader::open(path).map_err(input)?.info().map_err(input)
}

/// `message_count` of a `metadata.yaml`, if it can be read.
fn recorded_count(path: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_yaml_ng::Value = serde_yaml_ng::from_str(&text).ok()?;
    v["rosbag2_bagfile_information"]["message_count"].as_u64()
}

pub fn run(a: &BagInfoArgs) -> Result<(), Failure> {
    if !a.bag.is_dir() {
        if a.reindex {
            return Err(Failure::input(format!(
                "--reindex {}: give the bag directory that holds it (metadata.yaml belongs to a directory)",
                a.bag.display()
            )));
        }
        print!("{}", file_info(&a.bag)?);
        return Ok(());
    }
    let files = run_files(&a.bag).map_err(input)?;
    println!("Bag directory:     {}", a.bag.display());
    let infos = if a.reindex {
        let done = reindex(&a.bag).map_err(|e| Failure::other(e.to_string()))?;
        for (file, orig) in &done.repaired {
            println!(
                "Repaired:          {} had no summary: rewritten with every readable message (the original is kept as {})",
                file.display(),
                orig.display()
            );
        }
        println!(
            "Metadata:          {} written ({} file(s), {} messages)",
            done.metadata_path.display(),
            done.metadata.files.len(),
            done.metadata.message_count
        );
        done.infos
    } else {
        let infos = files
            .iter()
            .map(|f| file_info(f))
            .collect::<Result<Vec<_>, _>>()?;
        let held = RunMetadata::from_infos(&a.bag, &infos).message_count;
        match recorded_count(&a.bag.join(METADATA_FILE)) {
            Some(n) if n == held => {
                println!("Metadata:          {METADATA_FILE} ({n} messages, as the files hold)")
            }
            Some(n) => println!(
                "Metadata:          {METADATA_FILE} says {n} messages, the files hold {held}: \
                 `dragline bag-info --reindex {}` writes it again",
                a.bag.display()
            ),
            None => println!(
                "Metadata:          none readable (was the recording killed?): \
                 `dragline bag-info --reindex {}` repairs the files and writes it",
                a.bag.display()
            ),
        }
        infos
    };
    for info in &infos {
        println!();
        print!("{info}");
    }
    Ok(())
}
