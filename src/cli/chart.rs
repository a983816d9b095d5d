//! `dragline chart`: the static pose chart over lists or ranges of hoist and drag lengths,
//! written as CSV (the columns of `dragline::chart::table`), JSON and pictures (SVG and PNG).
//! `--shard K/N` runs one block of the cycles and writes a shard file; `dragline chart-merge`
//! joins a whole set of them into the very files one unsharded run writes.

use super::common::{checked, method_parser, PayloadArgs, RigArgs, TypedCommand};
use super::progress::Progress;
use super::units::{angle_arg, lengths_arg, Typed, FT};
use super::Failure;
use clap::Args;
use dragline::chart::{
    compare, merge, run as run_chart, Chart, ChartError, ChartPoint, ChartSpec, Comparison,
    Lengths, Part, Shard, Status,
};
use dragline::measured::MeasuredPose;
use dragline::plot::chart::MeasuredMark;
use dragline::plot::chart::{CarryFigure, PoseFigure, TensionFigure};
use dragline::plot::save;
use dragline::ranges::{DEFAULT_MAX_WALL_S, MAX_WALL};
use dragline::settle::Method;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

#[derive(Debug, Args)]
pub struct ChartArgs {
    /// Hoist lengths from the drum: a list `8.0,8.7,9.3` or a range `start:end:step` (m, or
    /// `ft` on every length: `31ft,28.8ft,26.9ft`). One cycle each.
    #[arg(long, value_name = "LIST", value_parser = lengths_arg, allow_hyphen_values = true)]
    pub hoist: Typed<Lengths>,
    /// Drag lengths from the drum, swept in this order in every cycle: a list or a range
    /// (`11ft:15ft:0.25ft`; the range includes its end when the span is a whole number of steps).
    #[arg(long, value_name = "RANGE", value_parser = lengths_arg, allow_hyphen_values = true)]
    pub drag: Typed<Lengths>,
    /// Boom azimuth (rad, or `deg` suffix).
    #[arg(long, default_value = "0", value_parser = angle_arg, allow_hyphen_values = true)]
    pub azimuth: Typed<f64>,
    #[command(flatten)]
    pub rig: RigArgs,
    #[command(flatten)]
    pub payload: PayloadArgs,
    /// Directory for chart.csv, chart.json and the pictures (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Threads for the hoist lengths: 1 up to the machine's cores (default: every core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// `static`: the static solve at every point, checked by the settle loop's rest check;
    /// `dynamic`: the paper's damped RK4 settle at every point (seconds each).
    #[arg(long, value_parser = method_parser(), default_value_t = Method::Static)]
    pub method: Method,
    /// Stop a point's settle that has not come to rest after this much wall time (s): the
    /// point is marked not converged, over budget [node: settle.max_wall].
    #[arg(long, value_name = "S", default_value_t = DEFAULT_MAX_WALL_S)]
    pub max_wall: f64,
    /// Measured poses to draw over the chart and compare with it (CSV: `hoist_m`, `drag_m`,
    /// optional `azimuth_rad`, any of `bucket_cg_x_m`, `bucket_cg_y_m`, `bucket_cg_z_m`,
    /// `carry_angle_deg`; cells may carry units, `31ft`, `-65deg`).
    #[arg(long, value_name = "FILE.csv")]
    pub measured: Option<PathBuf>,
    /// Run only shard K of N: a contiguous block of the cycles (hoist lengths), written to
    /// `chart-shard-K-of-N.json` in --out for `dragline chart-merge` (for batch engines:
    /// Slurm job arrays, Kubernetes indexed jobs).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
}

#[derive(Debug, Args)]
pub struct ChartMergeArgs {
    /// Shard files of one chart (`chart-shard-K-of-N.json`), or directories holding them.
    #[arg(required = true, value_name = "SHARD")]
    pub shards: Vec<PathBuf>,
    /// Directory for chart.csv, chart.json and the pictures (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Measured poses to draw over the chart and compare with it (as `dragline chart`).
    #[arg(long, value_name = "FILE.csv")]
    pub measured: Option<PathBuf>,
}

/// What a chart was run on: the same in every shard of one chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct ChartRun {
    rig: String,
    rig_name: String,
    preset: String,
    hoist_m: Vec<f64>,
    drag_m: Vec<f64>,
}

/// A shard file (`chart-shard-K-of-N.json`, schema `dragline-chart-shard/1`).
#[derive(Debug, Serialize, Deserialize)]
struct ShardFile {
    schema: String,
    shard: Shard,
    run: ChartRun,
    /// The chart of this shard's cycles only.
    chart: Chart,
}

const SHARD_SCHEMA: &str = "dragline-chart-shard/1";

/// The JSON document (`chart.json`).
#[derive(Serialize)]
struct ChartOutput<'a> {
    schema: &'static str,
    #[serde(flatten)]
    run: &'a ChartRun,
    counts: Counts,
    /// Against `--measured`, if given.
    comparison: Option<&'a Comparison>,
    #[serde(flatten)]
    chart: &'a Chart,
}

/// How many points ended which way.
#[derive(Debug, Default, Clone, Copy, Serialize)]
struct Counts {
    points: usize,
    converged: usize,
    unreachable: usize,
    not_converged: usize,
}

fn counts<'a>(points: impl Iterator<Item = &'a ChartPoint>) -> Counts {
    let mut c = Counts::default();
    for p in points {
        c.points += 1;
        match p.status {
            Status::Converged => c.converged += 1,
            Status::Unreachable => c.unreachable += 1,
            Status::NotConverged => c.not_converged += 1,
        }
    }
    c
}

fn expand(name: &str, l: &Lengths) -> Result<Vec<f64>, Failure> {
    l.expand()
        .map_err(|e| Failure::input(format!("--{name}: {e}")))
}

/// The lengths as given back in metres: a range as its ends and step, a list in full.
fn describe(l: &Lengths, v: &[f64]) -> String {
    match l {
        Lengths::Range { step_m, .. } if v.len() > 1 => format!(
            "{} to {} m by {} m ({} points)",
            v[0],
            v[v.len() - 1],
            step_m,
            v.len()
        ),
        _ => format!(
            "{} m",
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// Progress on stderr: a bar on a terminal, a plain line every tenth otherwise.
struct ChartProgress {
    bar: Progress,
    total: usize,
    done: AtomicUsize,
    start: Instant,
}

impl ChartProgress {
    fn new(total: usize) -> ChartProgress {
        ChartProgress {
            bar: Progress::bar(
                total as u64,
                "chart {bar:40} {pos}/{len} points  {elapsed_precise}  {msg}",
            ),
            total,
            done: AtomicUsize::new(0),
            start: Instant::now(),
        }
    }

    fn point(&self, p: &ChartPoint) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.bar.on_terminal() {
            self.bar
                .message(format!("hoist {:.4} m, drag {:.4} m", p.hoist_m, p.drag_m));
            self.bar.inc(1);
        } else {
            let tenth = |k: usize| k * 10 / self.total.max(1);
            if n == self.total || tenth(n) != tenth(n - 1) {
                eprintln!(
                    "chart: {n}/{} points, {:.2} s",
                    self.total,
                    self.start.elapsed().as_secs_f64()
                );
            }
        }
    }
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text)
        .map_err(|e| Failure::other(format!("writing {}: {e}", path.display())))
}

/// `--threads`: at least one and at most the machine's cores (more only add overhead; a
/// huge count would spend minutes starting threads), every core when not given.
fn threads(a: &ChartArgs) -> Result<usize, Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match a.threads {
        Some(0) => Err(Failure::input(
            "--threads 0: give at least one thread (or leave it out for every core)",
        )),
        Some(n) if n > cores => Err(Failure::input(format!(
            "--threads {n}: this machine has {cores} core(s); give at most {cores} \
             (or leave it out for every core)"
        ))),
        Some(n) => Ok(n),
        None => Ok(cores),
    }
}

fn create_dir(out: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(out).map_err(|e| {
        Failure::input(format!(
            "--out {}: cannot create the directory: {e}",
            out.display()
        ))
    })
}

fn read_measured(path: Option<&Path>) -> Result<Option<Vec<MeasuredPose>>, Failure> {
    path.map(|p| {
        dragline::measured::read(p).map_err(|e| Failure::input(format!("--measured: {e}")))
    })
    .transpose()
}

pub fn run(a: &ChartArgs) -> Result<(), Failure> {
    let (rig, preset) = a.rig.load_dragline("`dragline chart`")?;
    let hoist = expand("hoist", &a.hoist.si)?;
    let drag = expand("drag", &a.drag.si)?;
    let n_threads = threads(a)?;
    if a.shard.is_some() && a.measured.is_some() {
        return Err(Failure::input(
            "--measured with --shard: give --measured to `dragline chart-merge` instead",
        ));
    }
    let cycles = match a.shard {
        Some(s) => s
            .cycles(hoist.len())
            .map_err(|e| Failure::input(format!("--shard {s}: {e}")))?,
        None => 0..hoist.len(),
    };
    let measured = read_measured(a.measured.as_deref())?;
    let spec = ChartSpec {
        hoist_m: hoist[cycles.clone()].to_vec(),
        drag_m: drag.clone(),
        azimuth_rad: a.azimuth.si,
        payload: a.payload.payload(&rig)?,
        method: a.method,
        // No `--rest-hold`: the static method certifies each point, the dynamic one holds for
        // the rig's settle.rest_hold. Given, both hold for it.
        rest_hold_s: a.rig.rest_hold,
        max_wall_s: checked("max-wall", a.max_wall, MAX_WALL)?,
    };
    create_dir(&a.out)?;
    let shard_text = a
        .shard
        .map(|s| format!(", shard {s}: cycles {} to {}", cycles.start + 1, cycles.end))
        .unwrap_or_default();
    let rest_check = spec
        .hold_s(rig.settle.rest_hold_s)
        .map_or_else(|| "certificate".to_owned(), |h| format!("hold {h} s"));
    println!(
        "dragline chart [{}, preset {}, method {}, rest check {rest_check}, {n_threads} thread(s){shard_text}]",
        a.rig.source(),
        preset.name,
        spec.method.as_str()
    );
    println!("hoist: {}", describe(&a.hoist.si, &hoist));
    println!("drag:  {}", describe(&a.drag.si, &drag));
    println!("azimuth: {} rad", a.azimuth.si);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n_threads)
        .build()
        .map_err(|e| Failure::other(format!("cannot start {n_threads} threads: {e}")))?;
    let progress = ChartProgress::new(spec.hoist_m.len() * drag.len());
    let t0 = Instant::now();
    let chart = pool
        .install(|| run_chart(&rig, &preset, &spec, &|p| progress.point(p)))
        .map_err(|e| chart_refused(a, e))?;
    let wall = t0.elapsed().as_secs_f64();
    progress.bar.finish();
    print_summary(&chart, wall);
    let run = ChartRun {
        rig: a.rig.source(),
        rig_name: rig.name.clone(),
        preset: preset.name.clone(),
        hoist_m: hoist,
        drag_m: drag,
    };
    let files = match a.shard {
        Some(shard) => vec![write_shard(&a.out, shard, run, &chart)?],
        None => write_outputs(&a.out, &run, &chart, measured.as_deref())?,
    };
    finish(&chart, &files)
}

/// List what was written; exit 4 if a point did not converge.
fn finish(chart: &Chart, files: &[PathBuf]) -> Result<(), Failure> {
    println!("written:");
    for f in files {
        println!("  {}", f.display());
    }
    let total = counts(chart.points());
    if total.not_converged > 0 {
        return Err(Failure::not_converged(format!(
            "{} of {} points did not converge (marked `not_converged` in the outputs, which are written)",
            total.not_converged, total.points
        )));
    }
    Ok(())
}

/// The shard file's name for shard `s`.
fn shard_name(s: Shard) -> String {
    format!("chart-shard-{}-of-{}.json", s.index, s.count)
}

fn write_shard(out: &Path, shard: Shard, run: ChartRun, chart: &Chart) -> Result<PathBuf, Failure> {
    let doc = ShardFile {
        schema: SHARD_SCHEMA.into(),
        shard,
        run,
        chart: chart.clone(),
    };
    let json = serde_json::to_string_pretty(&doc).map_err(|e| Failure::other(e.to_string()))?;
    let path = out.join(shard_name(shard));
    write(&path, &json)?;
    Ok(path)
}

/// chart.csv, chart.json and the pictures of a whole chart, compared with `measured` if given.
fn write_outputs(
    out: &Path,
    run: &ChartRun,
    chart: &Chart,
    measured: Option<&[MeasuredPose]>,
) -> Result<Vec<PathBuf>, Failure> {
    let comparison = measured.map(|m| compare(chart, m));
    let marks = match (&comparison, measured) {
        (Some(c), Some(m)) => marks(chart, m, c),
        _ => Vec::new(),
    };
    let csv_path = out.join("chart.csv");
    write(&csv_path, &dragline::chart::table::csv(chart))?;
    let doc = ChartOutput {
        schema: "dragline-chart/1",
        run,
        counts: counts(chart.points()),
        comparison: comparison.as_ref(),
        chart,
    };
    let json = serde_json::to_string_pretty(&doc).map_err(|e| Failure::other(e.to_string()))?;
    let json_path = out.join("chart.json");
    write(&json_path, &json)?;
    let mut files = vec![csv_path, json_path];
    files.extend(pictures(chart, &marks, out)?);
    if let Some(c) = &comparison {
        print_comparison(c);
    }
    Ok(files)
}

/// The shard files named on the command line: files as given, directories' shard files.
fn shard_paths(given: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut paths = Vec::new();
    for g in given {
        if !g.is_dir() {
            paths.push(g.clone());
            continue;
        }
        let entries = std::fs::read_dir(g).map_err(|e| {
            Failure::input(format!("{}: cannot list the directory: {e}", g.display()))
        })?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("chart-shard-") && n.ends_with(".json"))
            })
            .collect();
        if found.is_empty() {
            return Err(Failure::input(format!(
                "{}: no chart-shard-K-of-N.json in this directory (written by `dragline chart --shard K/N`)",
                g.display()
            )));
        }
        found.sort();
        paths.extend(found);
    }
    Ok(paths)
}

fn read_shard(path: &Path) -> Result<ShardFile, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))?;
    let doc: ShardFile = serde_json::from_str(&text).map_err(|e| {
        Failure::input(format!(
            "{}: not a chart shard file ({e}); shard files are written by `dragline chart --shard K/N`",
            path.display()
        ))
    })?;
    if doc.schema != SHARD_SCHEMA {
        return Err(Failure::input(format!(
            "{}: schema `{}`, expected `{SHARD_SCHEMA}`",
            path.display(),
            doc.schema
        )));
    }
    Ok(doc)
}

/// `dragline chart-merge`: a whole set of shards into one chart's files.
pub fn run_merge(a: &ChartMergeArgs) -> Result<(), Failure> {
    let paths = shard_paths(&a.shards)?;
    let mut docs = Vec::with_capacity(paths.len());
    for p in &paths {
        docs.push((p, read_shard(p)?));
    }
    let measured = read_measured(a.measured.as_deref())?;
    let run = docs
        .first()
        .map(|(_, d)| d.run.clone())
        .ok_or_else(|| Failure::input("no shard file given"))?;
    if let Some((p, d)) = docs.iter().find(|(_, d)| d.run != run) {
        return Err(Failure::input(format!(
            "{} (shard {}) charts another grid, rig or preset than {}: merge the shards of one chart",
            p.display(),
            d.shard,
            paths[0].display()
        )));
    }
    let parts = docs
        .into_iter()
        .map(|(_, d)| Part {
            shard: d.shard,
            chart: d.chart,
        })
        .collect();
    let chart = merge(&run.hoist_m, parts).map_err(|e| Failure::input(e.to_string()))?;
    create_dir(&a.out)?;
    println!(
        "dragline chart-merge [{}, preset {}, {} shard file(s)]",
        run.rig,
        run.preset,
        paths.len()
    );
    let files = write_outputs(&a.out, &run, &chart, measured.as_deref())?;
    finish(&chart, &files)
}

/// Why the chart could not run, naming the flag for a value the rig refuses.
fn chart_refused(a: &ChartArgs, e: ChartError) -> Failure {
    match &e {
        ChartError::Command { error, .. } => Failure::input(
            TypedCommand {
                hoist: &a.hoist.text,
                drag: &a.drag.text,
                azimuth: &a.azimuth.text,
                payload: &a.payload,
            }
            .refused(error),
        ),
        _ => Failure::input(e.to_string()),
    }
}

/// Draw the three pictures, SVG and PNG each.
fn pictures(chart: &Chart, marks: &[MeasuredMark], out: &Path) -> Result<Vec<PathBuf>, Failure> {
    let fail = |e: dragline::plot::PlotError| Failure::other(format!("drawing: {e}"));
    let mut files = save(
        &PoseFigure {
            chart,
            measured: marks,
            title: "Static pose chart: bucket CG in the vertical boom plane".into(),
        },
        &out.join("chart-pose"),
    )
    .map_err(fail)?;
    files.extend(
        save(
            &CarryFigure {
                chart,
                measured: marks,
                title: "Bucket carry angle against drag rope length".into(),
            },
            &out.join("chart-carry-angle"),
        )
        .map_err(fail)?,
    );
    files.extend(
        save(
            &TensionFigure {
                chart,
                title: "Largest element tension in every segment against drag rope length".into(),
            },
            &out.join("chart-tensions"),
        )
        .map_err(fail)?,
    );
    Ok(files)
}

fn print_summary(chart: &Chart, wall_s: f64) {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>10} {:>7} {:>9} {:>11} {:>13} {:>19} {:>19}",
        "hoist (m)",
        "(ft)",
        "points",
        "unreachable",
        "not converged",
        "carry (deg)",
        "bucket CG x (m)"
    );
    for c in &chart.cycles {
        let n = counts(c.points.iter());
        let ok: Vec<&ChartPoint> = c
            .points
            .iter()
            .filter(|p| p.status == Status::Converged)
            .collect();
        let range = |f: &dyn Fn(&ChartPoint) -> f64| {
            dragline::plot::extent(ok.iter().map(|p| f(p)))
                .map_or("-".to_string(), |(lo, hi)| format!("{lo:.2} to {hi:.2}"))
        };
        let _ = writeln!(
            s,
            "{:>10.5} {:>7.2} {:>9} {:>11} {:>13} {:>19} {:>19}",
            c.hoist_m,
            c.hoist_m / FT,
            n.points,
            n.unreachable,
            n.not_converged,
            range(&|p| p.carry_angle_deg),
            range(&|p| p.bucket_cg_m[0])
        );
    }
    for p in chart.points().filter(|p| p.status != Status::Converged) {
        let _ = writeln!(
            s,
            "  {} at hoist {} m, drag {} m: {}",
            p.status.as_str(),
            p.hoist_m,
            p.drag_m,
            p.message.as_deref().unwrap_or("")
        );
    }
    let n = counts(chart.points());
    let _ = write!(
        s,
        "{} points in {wall_s:.3} s wall ({} converged, {} unreachable, {} not converged)",
        n.points, n.converged, n.unreachable, n.not_converged
    );
    println!("{s}");
}

/// The measured rows that were compared, as marks on the pictures.
fn marks(chart: &Chart, measured: &[MeasuredPose], c: &Comparison) -> Vec<MeasuredMark> {
    let a = chart.azimuth_rad;
    c.differences
        .iter()
        .filter_map(|d| {
            let m = measured.iter().find(|m| m.line == d.line)?;
            Some(MeasuredMark {
                cycle: d.cycle,
                drag_m: m.drag_m,
                cg_r_m: m
                    .cg_x_m
                    .map(|x| x * a.cos() + m.cg_y_m.unwrap_or(0.0) * a.sin()),
                cg_z_m: m.cg_z_m,
                carry_deg: m.carry_angle_rad.map(f64::to_degrees),
            })
        })
        .collect()
}

/// The largest differences per cycle, as the paper states its agreement.
fn print_comparison(c: &Comparison) {
    println!("measured against predicted (largest difference per cycle):");
    println!(
        "{:>10} {:>7} {:>9} {:>22} {:>20}",
        "hoist (m)", "(ft)", "measured", "position (m)   (in)", "carry angle (deg)"
    );
    for cy in &c.cycles {
        let pos = cy
            .max_position_m
            .map_or("-".to_string(), |p| format!("{p:.4} {:>6.2}", p / 0.0254));
        let ang = cy
            .max_carry_deg
            .map_or("-".to_string(), |d| format!("{d:+.2}"));
        println!(
            "{:>10.5} {:>7.2} {:>9} {:>22} {:>20}",
            cy.hoist_m,
            cy.hoist_m / FT,
            cy.points,
            pos,
            ang
        );
    }
    for u in &c.unmatched {
        println!("  not compared: line {}: {}", u.line, u.reason);
    }
}
