//! `dragline plot-maneuver`: pictures (SVG, PNG) of the time histories `dragline maneuver
//! --csv` writes: bucket CG x, z and carry angle against time, one line per file.

use super::Failure;
use clap::Args;
use dragline::plot::maneuver::{History, HistoryFigure, Quantity};
use dragline::plot::save;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct PlotManeuverArgs {
    /// A time history from `dragline maneuver --csv` (repeat for more lines).
    #[arg(long, value_name = "FILE", required = true)]
    pub csv: Vec<PathBuf>,
    /// Legend name of each `--csv`, in order (default: the file name).
    #[arg(long, value_name = "TEXT")]
    pub label: Vec<String>,
    /// Directory for the pictures (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The columns drawn, in the order of `History`'s fields.
const COLUMNS: [&str; 4] = [
    "time_s",
    "bucket_cg_x_m",
    "bucket_cg_z_m",
    "carry_angle_deg",
];

/// Read one time history.
fn read(path: &Path, label: String) -> Result<History, Failure> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("--csv {name}: cannot read it: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Err(Failure::input(format!(
            "--csv {name}: the file is empty (write it with `dragline maneuver --paper-example --csv FILE`)"
        )));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut at = [0usize; 4];
    for (slot, col) in at.iter_mut().zip(COLUMNS) {
        *slot = names.iter().position(|n| *n == col).ok_or_else(|| {
            Failure::input(format!(
                "--csv {name}: no column `{col}` in the header (a time history from `dragline maneuver --csv` has {})",
                COLUMNS.join(", ")
            ))
        })?;
    }
    let mut cols: [Vec<f64>; 4] = Default::default();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        for (k, &c) in at.iter().enumerate() {
            let cell = cells.get(c).copied().unwrap_or("");
            let v: f64 = cell.parse().map_err(|_| {
                Failure::input(format!(
                    "--csv {name}, line {}, column `{}`: `{cell}` is not a number",
                    i + 1,
                    COLUMNS[k]
                ))
            })?;
            cols[k].push(v);
        }
    }
    if cols[0].is_empty() {
        return Err(Failure::input(format!(
            "--csv {name}: the file has a header but no rows"
        )));
    }
    let [time_s, bucket_cg_x_m, bucket_cg_z_m, carry_angle_deg] = cols;
    Ok(History {
        label,
        time_s,
        bucket_cg_x_m,
        bucket_cg_z_m,
        carry_angle_deg,
    })
}

pub fn run(a: &PlotManeuverArgs) -> Result<(), Failure> {
    if !a.label.is_empty() && a.label.len() != a.csv.len() {
        return Err(Failure::input(format!(
            "--label given {} times for {} --csv files: give one label per file, or none",
            a.label.len(),
            a.csv.len()
        )));
    }
    let runs: Vec<History> = a
        .csv
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let label = a.label.get(i).cloned().unwrap_or_else(|| {
                p.file_name()
                    .map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into())
            });
            read(p, label)
        })
        .collect::<Result<_, _>>()?;
    std::fs::create_dir_all(&a.out).map_err(|e| {
        Failure::input(format!(
            "--out {}: cannot create the directory: {e}",
            a.out.display()
        ))
    })?;
    println!("dragline plot-maneuver: {} time histories", runs.len());
    for r in &runs {
        let t = r.time_s.last().copied().unwrap_or(0.0) - r.time_s[0];
        println!("  {}: {} rows, {t:.2} s", r.label, r.time_s.len());
    }
    println!("written:");
    for q in Quantity::ALL {
        let fig = HistoryFigure {
            runs: &runs,
            quantity: q,
            title: q.title().into(),
        };
        let files = save(&fig, &a.out.join(q.stem()))
            .map_err(|e| Failure::other(format!("drawing: {e}")))?;
        for f in files {
            println!("  {}", f.display());
        }
    }
    Ok(())
}
