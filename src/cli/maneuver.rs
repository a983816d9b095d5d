//! `dragline maneuver --paper-example`: the paper's example manoeuvre as a time history (its
//! figures 6-8), with or without the artificial loads.

use super::common::{checked, RigArgs};
use super::progress::Progress;
use super::units::FT;
use super::Failure;
use clap::Args;
use dragline::settle::maneuver::{
    paper_duration_s, paper_start, run_paper, HoldResult, PAPER_CARRY_DEG, PAPER_DRAG_M,
    PAPER_HOLD_S,
};
use dragline::settle::{find_preset, Phase, Simulator};
use std::io::Write;
use std::path::PathBuf;

use dragline::ranges::{show, DEFAULT_MAX_WALL_S, MANEUVER_SAMPLE, MAX_WALL};
use dragline::wall::WallBudget;

#[derive(Debug, Args)]
pub struct ManeuverArgs {
    /// Run the paper's example manoeuvre (the only one built in).
    #[arg(long, required = true)]
    pub paper_example: bool,
    /// No artificial load during the manoeuvre (the initial state is still settled with them,
    /// as in the paper).
    #[arg(long, conflicts_with = "preset")]
    pub no_artificial: bool,
    #[command(flatten)]
    pub rig: RigArgs,
    /// Write the time history here (CSV, SI units, one row per `--sample` seconds).
    #[arg(long, value_name = "FILE")]
    pub csv: PathBuf,
    /// Sampling interval of the time history (s).
    #[arg(long, default_value_t = 0.01)]
    pub sample: f64,
    /// Stop after this much wall time (s), the start's settle and the manoeuvre together:
    /// the time history so far is written, and the run reported not converged.
    #[arg(long, value_name = "S", default_value_t = DEFAULT_MAX_WALL_S)]
    pub max_wall: f64,
}

fn phase_name(p: &Phase) -> &'static str {
    match p {
        Phase::Moving => "moving",
        Phase::RampUp { .. } => "ramp_up",
        Phase::Damping { .. } => "damping",
        Phase::RampDown { .. } => "ramp_down",
        Phase::Check { .. } => "check",
        Phase::Rest { .. } => "rest",
    }
}

pub fn run(a: &ManeuverArgs) -> Result<(), Failure> {
    let (rig, preset) = a.rig.load_dragline("`dragline maneuver`")?;
    checked("sample", a.sample, MANEUVER_SAMPLE)?;
    let max_wall_s = checked("max-wall", a.max_wall, MAX_WALL)?;
    let budget = WallBudget::start(max_wall_s);
    let file = std::fs::File::create(&a.csv).map_err(|e| {
        Failure::input(format!(
            "cannot create {}: {e} (check that the directory exists and is writable)",
            a.csv.display()
        ))
    })?;
    let mut out = std::io::BufWriter::new(file);
    // The initial state is settled with the rig's default preset (the paper settles it with its
    // artificial loads from t = -19 s); the manoeuvre then runs with the chosen one.
    let default = find_preset(&rig, None).map_err(|e| Failure::input(e.to_string()))?;
    let mut sim =
        Simulator::new(rig, default, &paper_start()).map_err(|e| Failure::input(e.to_string()))?;
    let progress = Progress::bar(
        (paper_duration_s() * 100.0).round() as u64,
        "maneuver {bar:30} {msg}, ~{eta} left",
    );
    let mut first = sim.settle_with(&|t_s| {
        progress.message(format!("settling the start: {t_s:.2} s"));
        budget.left()
    });
    first.stopped();
    if !first.converged {
        let why = if first.outcome == dragline::settle::Outcome::OverBudget {
            format!(
                " (stopped at {:.2} s simulated by --max-wall {} s or the step budget)",
                first.simulated_time_s,
                show(max_wall_s)
            )
        } else {
            String::new()
        };
        return Err(Failure::not_converged(format!(
            "the initial state did not settle: {:?}{why}",
            first.outcome
        )));
    }
    let eq0 = sim.equilibrium();
    let chosen = if a.no_artificial {
        find_preset(sim.rig(), Some("none")).map_err(|e| Failure::input(e.to_string()))?
    } else {
        preset
    };
    let used = chosen.name.clone();
    sim.set_preset(chosen);
    let names: Vec<String> = sim
        .sys
        .segments
        .iter()
        .map(|s| format!("tension_max_{}_n", s.name))
        .collect();
    let io = |e: std::io::Error| Failure::other(format!("writing {}: {e}", a.csv.display()));
    let head = "time_s,hoist_length_m,drag_length_m,f_t,phase,bucket_cg_x_m,bucket_cg_y_m,bucket_cg_z_m,carry_angle_deg";
    writeln!(out, "{head},{}", names.join(",")).map_err(io)?;
    let mut write_error = None;
    let total = paper_duration_s();
    let holds = run_paper(&mut sim, a.sample, |sim, t| {
        progress.set((t * 100.0).round() as u64);
        progress.message(format!("{t:.1} of {total:.0} s simulated"));
        let pose = sim.pose();
        let tr = sim.transient();
        let mut row = format!(
            "{t:.5},{:.6},{:.6},{:.4},{},{:.7},{:.7},{:.7},{:.5}",
            tr.hoist_length_m,
            tr.drag_length_m,
            tr.f_t,
            phase_name(&tr.phase),
            tr.bucket_cg_m[0],
            tr.bucket_cg_m[1],
            tr.bucket_cg_m[2],
            tr.carry_angle_rad.to_degrees()
        );
        for s in &pose.segments {
            row.push_str(&format!(",{:.5}", s.tension_max_n));
        }
        if let Err(e) = writeln!(out, "{row}") {
            write_error.get_or_insert(e);
        }
        budget.left()
    });
    progress.finish();
    if let Some(e) = write_error {
        return Err(io(e));
    }
    out.flush().map_err(io)?;
    let holds = holds
        .map_err(|e| Failure::not_converged(format!("{e}; the time history so far is written")))?;
    if holds.len() < PAPER_DRAG_M.len() - 1 {
        return Err(Failure::not_converged(format!(
            "stopped by --max-wall {} s after {} of the {} holds; the time history so far is \
             written to {}",
            show(max_wall_s),
            holds.len(),
            PAPER_DRAG_M.len() - 1,
            a.csv.display()
        )));
    }
    println!(
        "dragline maneuver --paper-example [{}, preset {used}]: time history in {}",
        a.rig.source(),
        a.csv.display()
    );
    println!(
        "start: drag {:.4} m (15.1 ft) settled from slack in {:.2} s simulated: carry {:.2} deg (paper about {:.0})",
        PAPER_DRAG_M[0], first.simulated_time_s, eq0.pose.carry_or_nan_deg(), PAPER_CARRY_DEG[0]
    );
    print_holds(&holds);
    Ok(())
}

fn print_holds(holds: &[HoldResult]) {
    println!(
        "{:>9} {:>7} {:>12} {:>12} {:>21} {:>11} {:>18}",
        "drag (m)",
        "(ft)",
        "carry (deg)",
        "paper (deg)",
        "bucket CG x, z (m)",
        "max |y| (m)",
        "rest after move"
    );
    for (i, h) in holds.iter().enumerate() {
        let rest = match h.time_to_rest_s {
            Some(t) => format!("{t:.2} s"),
            None => format!("not within {PAPER_HOLD_S} s"),
        };
        println!(
            "{:9.4} {:7.2} {:12.2} {:12.0} {:>10.4}, {:<10.4} {:11.2e} {:>18}",
            h.drag_m,
            h.drag_m / FT,
            h.carry_deg,
            PAPER_CARRY_DEG[i + 1],
            h.bucket_cg_m[0],
            h.bucket_cg_m[2],
            h.max_lateral_m,
            rest
        );
    }
}
