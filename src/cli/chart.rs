//! `dragline chart`: the static pose chart over lists or ranges of hoist and drag lengths,
//! written as CSV (the columns of `dragline::chart::table`), JSON and pictures (SVG and PNG).

use super::common::{checked, method_parser, PayloadArgs, RigArgs, TypedCommand};
use super::progress::Progress;
use super::units::{angle_arg, lengths_arg, Typed, FT};
use super::Failure;
use clap::Args;
use dragline::chart::{
    compare, run as run_chart, Chart, ChartError, ChartPoint, ChartSpec, Comparison, Lengths,
    Status,
};
use dragline::measured::MeasuredPose;
use dragline::plot::chart::MeasuredMark;
use dragline::plot::chart::{CarryFigure, PoseFigure, TensionFigure};
use dragline::plot::save;
use dragline::ranges::{DEFAULT_MAX_WALL_S, MAX_WALL};
use dragline::settle::Method;
use serde::Serialize;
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
}

/// The JSON document (`chart.json`).
#[derive(Serialize)]
struct ChartOutput<'a> {
    schema: &'static str,
    rig: String,
    rig_name: &'a str,
    preset: &'a str,
    hoist_m: &'a [f64],
    drag_m: &'a [f64],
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

pub fn run(a: &ChartArgs) -> Result<(), Failure> {
    let (rig, preset) = a.rig.load()?;
    let hoist = expand("hoist", &a.hoist.si)?;
    let drag = expand("drag", &a.drag.si)?;
    let n_threads = threads(a)?;
    let measured = match &a.measured {
        Some(p) => {
            dragline::measured::read(p).map_err(|e| Failure::input(format!("--measured: {e}")))?
        }
        None => Vec::new(),
    };
    let spec = ChartSpec {
        hoist_m: hoist.clone(),
        drag_m: drag.clone(),
        azimuth_rad: a.azimuth.si,
        payload: a.payload.payload(&rig)?,
        method: a.method,
        // `--rest-hold` is already in the rig's settle section (RigArgs::load).
        rest_hold_s: None,
        max_wall_s: checked("max-wall", a.max_wall, MAX_WALL)?,
    };
    std::fs::create_dir_all(&a.out).map_err(|e| {
        Failure::input(format!(
            "--out {}: cannot create the directory: {e}",
            a.out.display()
        ))
    })?;
    println!(
        "dragline chart [{}, preset {}, method {}, {n_threads} thread(s)]",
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
    let progress = ChartProgress::new(hoist.len() * drag.len());
    let t0 = Instant::now();
    let chart = pool
        .install(|| run_chart(&rig, &preset, &spec, &|p| progress.point(p)))
        .map_err(|e| chart_refused(a, e))?;
    let wall = t0.elapsed().as_secs_f64();
    progress.bar.finish();
    let total = counts(chart.points());
    let comparison = a.measured.is_some().then(|| compare(&chart, &measured));
    let marks = comparison
        .as_ref()
        .map(|c| marks(&chart, &measured, c))
        .unwrap_or_default();
    let csv_path = a.out.join("chart.csv");
    write(&csv_path, &dragline::chart::table::csv(&chart))?;
    let doc = ChartOutput {
        schema: "dragline-chart/1",
        rig: a.rig.source(),
        rig_name: &rig.name,
        preset: &preset.name,
        hoist_m: &hoist,
        drag_m: &drag,
        counts: total,
        comparison: comparison.as_ref(),
        chart: &chart,
    };
    let json = serde_json::to_string_pretty(&doc).map_err(|e| Failure::other(e.to_string()))?;
    let json_path = a.out.join("chart.json");
    write(&json_path, &json)?;
    let mut files = vec![csv_path, json_path];
    files.extend(pictures(&chart, &marks, &a.out)?);
    print_summary(&chart, wall);
    if let Some(c) = &comparison {
        print_comparison(c);
    }
    println!("written:");
    for f in &files {
        println!("  {}", f.display());
    }
    if total.not_converged > 0 {
        return Err(Failure::not_converged(format!(
            "{} of {} points did not converge (marked `not_converged` in the outputs, which are written)",
            total.not_converged, total.points
        )));
    }
    Ok(())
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
