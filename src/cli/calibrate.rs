//! `dragline calibrate`: fit named rig parameters to measured poses and write the calibrated rig.

use super::common::in_range;
use super::common::RigArgs;
use super::progress::Progress;
use super::units::{parse_length, FT};
use super::Failure;
use clap::Args;
use dragline::calibrate::{
    fit, largest_difference, resolve_spec, settle_all, settled_rms, EvalError, Evaluator, FitError,
    FitOptions, FitReport, FitStep, Noise, Parameter, Rms, Settled,
};
use dragline::ranges::{SIGMA_ANGLE, SIGMA_POSITION};
use dragline::rig::REFERENCE_RIG_YAML;
use dragline::units::parse_angle_deg;
use serde::Serialize;
use std::path::PathBuf;

/// Noise assumed when neither a flag nor a column states it (the covariance is then scaled by
/// the reduced chi-square).
const DEFAULT_NOISE: Noise = Noise {
    position_m: 0.005,
    angle_rad: std::f64::consts::PI / 180.0,
};

#[derive(Debug, Args)]
pub struct CalibrateArgs {
    /// Measured poses (CSV: hoist_m, drag_m, [azimuth_rad], bucket_cg_x_m / _y_m / _z_m and/or
    /// carry_angle_deg, optional sigma_position_m, sigma_angle_deg; cells may carry units).
    #[arg(long, value_name = "FILE.csv")]
    pub measured: PathBuf,
    /// Parameters to fit: dotted rig-file paths, comma separated, e.g.
    /// `bodies.bucket.points.arch.x,machine.drag_reel_offset` (`*` ties left/right points:
    /// `bodies.bucket.points.drag_hitch_*.z`); `NAME=LO:HI` gives a parameter its own bounds.
    #[arg(
        long,
        value_name = "NAME,NAME,...",
        value_delimiter = ',',
        required = true
    )]
    pub fit: Vec<String>,
    #[command(flatten)]
    pub rig: RigArgs,
    /// Where to write the calibrated rig file (YAML, loadable with --rig).
    #[arg(long, value_name = "RIG.yaml")]
    pub out: PathBuf,
    /// 1-sigma noise of the measured CG coordinates for rows without sigma_position_m (m, or `ft`).
    #[arg(long, value_name = "M", value_parser = parse_length)]
    pub sigma_position: Option<f64>,
    /// 1-sigma noise of the measured carry angles for rows without sigma_angle_deg (deg, or `rad`).
    #[arg(long, value_name = "DEG", value_parser = parse_angle_deg)]
    pub sigma_angle: Option<f64>,
    /// Print stable JSON (schema `dragline-calibrate/1`) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// The JSON document `dragline calibrate --json` prints.
#[derive(Debug, Serialize)]
struct Output<'a> {
    schema: &'static str,
    rig: String,
    measured: String,
    out: String,
    noise: NoiseOut,
    fit: &'a FitReport,
    settled: &'a [Settled],
    settled_rms_after: Rms,
    settled_vs_static_largest: [f64; 2],
}

#[derive(Debug, Serialize)]
struct NoiseOut {
    position_m: f64,
    angle_deg: f64,
    stated: bool,
}

/// The measured-pose column that sets a command field (the field itself if none does).
fn column_of(field: &'static str) -> &'static str {
    use dragline::measured::columns;
    match field {
        "hoist_length" => columns::HOIST,
        "drag_length" => columns::DRAG,
        "boom_azimuth" => columns::AZIMUTH,
        _ => field,
    }
}

pub fn run(a: &CalibrateArgs) -> Result<(), Failure> {
    let (rig, _) = a.rig.load_dragline("`dragline calibrate`")?;
    let source_text = match &a.rig.rig {
        Some(p) => std::fs::read_to_string(p)
            .map_err(|e| Failure::input(format!("cannot read rig file {}: {e}", p.display())))?,
        None => REFERENCE_RIG_YAML.to_string(),
    };
    let poses = dragline::measured::read(&a.measured).map_err(|e| Failure::input(e.to_string()))?;
    let params: Vec<Parameter> = a
        .fit
        .iter()
        .map(|n| resolve_spec(&rig, n.trim()))
        .collect::<Result<_, _>>()
        .map_err(|e| Failure::input(e.to_string()))?;
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.target == p.target) {
            return Err(Failure::input(format!(
                "--fit names `{}` twice (or two names for the same value)",
                p.name
            )));
        }
    }
    let sp = in_range("sigma-position", a.sigma_position, SIGMA_POSITION)?;
    let sa = in_range("sigma-angle", a.sigma_angle, SIGMA_ANGLE)?;
    let stated_rows = poses.iter().all(|p| {
        let pos = p.cg_x_m.is_some() || p.cg_y_m.is_some() || p.cg_z_m.is_some();
        (!pos || p.sigma_position_m.is_some() || sp.is_some())
            && (p.carry_angle_rad.is_none() || p.sigma_angle_rad.is_some() || sa.is_some())
    });
    let noise = Noise {
        position_m: sp.unwrap_or(DEFAULT_NOISE.position_m),
        angle_rad: sa.unwrap_or(DEFAULT_NOISE.angle_rad),
    };
    let opts = FitOptions {
        noise,
        noise_stated: stated_rows,
        lm: Default::default(),
    };
    let progress = Progress::bar(
        opts.lm.max_iterations as u64,
        "calibrate {bar:30} step {pos} of at most {len}, {msg}",
    );
    let step = |s: FitStep| {
        progress.set(s.iteration as u64);
        progress.message(format!("cost {:.4e}", s.cost));
    };
    let fitted = fit(&rig, &params, poses.clone(), &opts, &step);
    progress.clear();
    let (fitted_rig, report) = fitted.map_err(|e| match e {
        FitError::Failed(m) => Failure::other(format!("the fit failed: {m}")),
        FitError::Start(EvalError::Command { line, error }) => Failure::input(format!(
            "calibrate refused: {}: line {line}: {}",
            a.measured.display(),
            error.worded(column_of(error.field), None)
        )),
        e => Failure::input(format!("calibrate refused: {e}")),
    })?;
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let settled =
        settle_all(&fitted_rig, &poses, threads).map_err(|e| Failure::other(e.to_string()))?;
    let statics = Evaluator::new(poses.clone())
        .predict(&fitted_rig)
        .map_err(|e| Failure::other(e.to_string()))?
        .0;
    let (dp, da) = largest_difference(&settled, &statics);
    let srms = settled_rms(&poses, &settled);
    let rig_src = a.rig.source();
    let measured = a.measured.display().to_string();
    if a.json {
        let out = Output {
            schema: "dragline-calibrate/1",
            rig: rig_src.clone(),
            measured: measured.clone(),
            out: a.out.display().to_string(),
            noise: NoiseOut {
                position_m: noise.position_m,
                angle_deg: noise.angle_rad.to_degrees(),
                stated: stated_rows,
            },
            fit: &report,
            settled: &settled,
            settled_rms_after: srms,
            settled_vs_static_largest: [dp, da],
        };
        let text = serde_json::to_string_pretty(&out).map_err(|e| Failure::other(e.to_string()))?;
        println!("{text}");
    } else {
        print_human(&rig_src, &measured, &report, noise, stated_rows);
        print_settled(&settled, srms, dp, da);
    }
    if let Some(bad) = settled.iter().find(|s| !s.converged) {
        return Err(Failure::not_converged(format!(
            "the dynamic settle of the fitted rig did not converge at measured line {}: not written",
            bad.line
        )));
    }
    if let Some(bad) = settled.iter().find(|s| !s.ok()) {
        let why = bad
            .unreachable
            .clone()
            .unwrap_or_else(|| format!("slack segment(s) {}", bad.slack.join(", ")));
        return Err(Failure::refused(format!(
            "the fitted rig is not acceptable at measured line {}: {why}; {} not written (fit fewer parameters or narrower ones)",
            bad.line,
            a.out.display()
        )));
    }
    let header = file_header(&rig_src, &measured, &report, &srms);
    let text = dragline::calibrate::rigfile::calibrated_text(
        &source_text,
        &fitted_rig,
        &params,
        &report.parameters,
        &header,
    )
    .map_err(|e| Failure::other(format!("cannot write the calibrated rig: {e}")))?;
    std::fs::write(&a.out, text)
        .map_err(|e| Failure::other(format!("cannot write {}: {e}", a.out.display())))?;
    if !a.json {
        println!("wrote {} (load it with --rig)", a.out.display());
    }
    Ok(())
}

fn fmt_rms(r: &Rms) -> String {
    let mut parts = Vec::new();
    if let Some(p) = r.position_m {
        parts.push(format!("position {p:.4} m"));
    }
    if let Some(a) = r.carry_angle_deg {
        parts.push(format!("carry angle {a:.3} deg"));
    }
    parts.join(", ")
}

fn sigma_text(s: Option<f64>) -> String {
    s.map_or("n/a".into(), |s| format!("{s:.6}"))
}

/// The comment lines at the top of the calibrated rig file.
fn file_header(rig: &str, measured: &str, r: &FitReport, srms: &Rms) -> Vec<String> {
    let mut h = vec![
        format!("Calibrated by `dragline calibrate` from {rig} against {measured}"),
        format!(
            "({} observations, {} parameters). Fitted values (SI: m, kg), 1-sigma uncertainty{}:",
            r.observations,
            r.parameters.len(),
            if r.covariance_scaled_by_reduced_chi2 {
                " scaled by the reduced chi-square"
            } else {
                " from the stated noise"
            }
        ),
    ];
    for p in &r.parameters {
        h.push(format!(
            "  {}: {:.6} -> {:.6} +- {} {}",
            p.name,
            p.initial,
            p.value,
            sigma_text(p.sigma),
            p.unit
        ));
    }
    h.push(format!(
        "RMS before: {}; after (static): {}; after (dynamic settle): {}",
        fmt_rms(&r.rms_before),
        fmt_rms(&r.rms_after),
        fmt_rms(srms)
    ));
    h.push("Lines marked `fitted by dragline calibrate` hold the fitted values.".into());
    h
}

fn print_human(rig: &str, measured: &str, r: &FitReport, noise: Noise, stated: bool) {
    println!(
        "dragline calibrate: {} observations from {measured}, {} parameters of {rig}",
        r.observations,
        r.parameters.len()
    );
    println!(
        "noise:   position {:.4} m, carry angle {:.3} deg (rows without their own sigma); {}",
        noise.position_m,
        noise.angle_rad.to_degrees(),
        if stated {
            "stated: covariance from the stated noise"
        } else {
            "not stated (defaults): covariance scaled by the reduced chi-square"
        }
    );
    println!(
        "fit:     {} steps, {} Jacobians ({}); chi-square {:.4} -> {:.4}, {} dof, reduced {}; condition number {:.3e} -> {:.3e}",
        r.iterations,
        r.jacobians,
        r.stop,
        r.chi2_before,
        r.chi2_after,
        r.dof,
        r.reduced_chi2.map_or("n/a".into(), |x| format!("{x:.4}")),
        r.condition_start,
        r.condition_end
    );
    println!(
        "{:<44} {:>12} {:>12} {:>12} {:>12}  unit  bounds",
        "parameter", "initial", "fitted", "1 sigma", "x sqrt(chi2r)"
    );
    for p in &r.parameters {
        println!(
            "{:<44} {:12.6} {:12.6} {:>12} {:>12}  {:<4}  [{:.4}, {:.4}]{}",
            p.name,
            p.initial,
            p.value,
            sigma_text(p.sigma),
            sigma_text(p.sigma_scaled),
            p.unit,
            p.bounds[0],
            p.bounds[1],
            if p.at_bound { "  AT BOUND" } else { "" }
        );
    }
    println!("residuals (model - measured), static solves:");
    println!(
        "{:>5} {:>8} {:>8} {:>8} {:<16} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "line",
        "hoist_m",
        "(ft)",
        "drag_m",
        "quantity",
        "measured",
        "before",
        "after",
        "res before",
        "res after"
    );
    for p in &r.residuals {
        println!(
            "{:>5} {:8.4} {:8.3} {:8.4} {:<16} {:10.4} {:10.4} {:10.4} {:10.4} {:10.4}",
            p.line,
            p.hoist_m,
            p.hoist_m / FT,
            p.drag_m,
            p.quantity,
            p.measured,
            p.model_before,
            p.model_after,
            p.model_before - p.measured,
            p.model_after - p.measured
        );
    }
    println!("RMS before: {}", fmt_rms(&r.rms_before));
    println!("RMS after:  {}  (static)", fmt_rms(&r.rms_after));
    for w in &r.warnings {
        println!("WARNING: {w}");
    }
}

fn print_settled(settled: &[Settled], srms: Rms, dp: f64, da: f64) {
    let ok = settled.iter().filter(|s| s.ok()).count();
    println!(
        "check:   dynamic settle of the fitted rig at every pose: {ok} of {} at rest, reachable, every segment taut",
        settled.len()
    );
    for s in settled.iter().filter(|s| !s.ok()) {
        println!(
            "         line {}: converged {}, {}{}",
            s.line,
            s.converged,
            s.unreachable.clone().unwrap_or_default(),
            if s.slack.is_empty() {
                String::new()
            } else {
                format!(" slack: {}", s.slack.join(", "))
            }
        );
    }
    println!("RMS after:  {}  (dynamic settle)", fmt_rms(&srms));
    println!(
        "         dynamic vs static: largest CG difference {:.2e} m, carry angle {:.2e} deg",
        dp, da
    );
}
