//! `dragline replay BAG.mcap`: the bag's commands through the engine again, every recorded
//! equilibrium checked (a thin adapter over `dragline::replay`); `--publish` plays the bag's
//! outputs back onto DDS instead.

use super::common::{checked, load_rig_arg};
use super::progress::Progress;
use super::Failure;
use clap::Args;
use dragline::ranges::{
    REPLAY_CARRY_TOL, REPLAY_POSITION_TOL, REPLAY_TENSION_ABS, REPLAY_TENSION_REL,
};
use dragline::record::rosbag2::run_files;
use dragline::replay::bag::{self, BagContent};
use dragline::replay::compare::{
    DEFAULT_CARRY_ANGLE_DEG, DEFAULT_POSITION_M, DEFAULT_TENSION_ABS_N, DEFAULT_TENSION_REL,
};
use dragline::replay::plan::{Fate, Plan};
use dragline::replay::play::{play, PlayOptions};
use dragline::replay::run::{run as run_plan, ReplayRun, SettleResult, Verdict};
use dragline::replay::{Overrides, Setup, Tolerances};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;

/// Exit code when some recorded equilibrium is not reproduced.
pub const EXIT_MISMATCH: u8 = 5;

#[derive(Debug, Args)]
#[command(
    after_help = "Exit codes: 0 every recorded equilibrium matches; 5 some do not; 2 bad input \
(not MCAP, unreadable, no commands, nothing to compare, bad option); 1 DDS failure with --publish.\n\n\
Default tolerances follow from the rest criterion (speeds < 1e-4 m/s, net forces < 1e-6 of the \
rig weight): a settle along another path (a command superseded mid-settle) stays within 0.1 mm, \
0.01 deg and 1e-4 of each tension; a replay along the node's own path matches exactly."
)]
pub struct ReplayArgs {
    /// The bag: a bag directory (as the node records, metadata.yaml and its .mcap files, read
    /// in roll-over order) or one .mcap file (from the node, or any rosbag2 MCAP bag with the
    /// node's topics and types).
    pub bag: PathBuf,
    /// Rig file to replay with instead of the rig recorded in the bag's metadata.
    #[arg(long, value_name = "FILE")]
    pub rig: Option<PathBuf>,
    /// Artificial-load preset instead of the recorded one (`project`, `paper`, `none`).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// The node's namespace in the bag (`/dragline`); needed only when several have commands.
    #[arg(long, value_name = "NS")]
    pub namespace: Option<String>,
    /// Print stable JSON (schema `dragline-replay/1`) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Bucket position tolerance, m.
    #[arg(long, value_name = "M", default_value_t = DEFAULT_POSITION_M)]
    pub position_tol: f64,
    /// Carry angle tolerance, degrees.
    #[arg(long, value_name = "DEG", default_value_t = DEFAULT_CARRY_ANGLE_DEG)]
    pub carry_tol: f64,
    /// Tension tolerance, fraction of the recorded tension.
    #[arg(long, value_name = "F", default_value_t = DEFAULT_TENSION_REL)]
    pub tension_rel: f64,
    /// Tension differences below this always pass, N (for slack segments).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_TENSION_ABS_N)]
    pub tension_abs: f64,
    /// Instead of replaying, publish the bag's recorded outputs onto DDS at recorded timing.
    #[arg(long)]
    pub publish: bool,
    /// With --publish: speed factor (2 = twice as fast).
    #[arg(long, value_name = "F", default_value_t = 1.0, requires = "publish")]
    pub rate: f64,
    /// With --publish: seconds to wait for subscribers before the first message.
    #[arg(long, value_name = "S", default_value_t = 1.0, requires = "publish")]
    pub delay: f64,
    /// With --publish: seconds to keep the latched samples available after the last message.
    #[arg(long, value_name = "S", default_value_t = 0.5, requires = "publish")]
    pub linger: f64,
}

impl ReplayArgs {
    fn tolerances(&self) -> Result<Tolerances, Failure> {
        Ok(Tolerances {
            position_m: checked("position-tol", self.position_tol, REPLAY_POSITION_TOL)?,
            carry_angle_rad: checked("carry-tol", self.carry_tol, REPLAY_CARRY_TOL)?.to_radians(),
            tension_rel: checked("tension-rel", self.tension_rel, REPLAY_TENSION_REL)?,
            tension_abs_n: checked("tension-abs", self.tension_abs, REPLAY_TENSION_ABS)?,
        })
    }
}

/// The JSON document `dragline replay --json` prints.
#[derive(Debug, Serialize)]
struct ReplayOutput<'a> {
    schema: &'static str,
    bag: String,
    /// `match`, `mismatch`.
    status: &'static str,
    namespace: &'a str,
    rig: &'a str,
    rig_name: &'a str,
    preset: &'a str,
    initial: &'a dragline::settle::Command,
    initial_source: &'a str,
    tolerances: TolerancesOut,
    commands: CommandsOut,
    topics_used: &'a [String],
    unknown_topics: &'a [String],
    warnings: Vec<String>,
    plan: &'a Plan,
    run: &'a ReplayRun,
}

#[derive(Debug, Serialize)]
struct TolerancesOut {
    position_m: f64,
    carry_angle_deg: f64,
    tension_rel: f64,
    tension_abs_n: f64,
}

#[derive(Debug, Serialize)]
struct CommandsOut {
    messages: usize,
    accepted: usize,
    rejected: usize,
    superseded: usize,
    unanswered: usize,
    answers: usize,
}

pub fn run(a: &ReplayArgs) -> Result<(), Failure> {
    if a.publish {
        return publish(a);
    }
    let tol = a.tolerances()?;
    let content =
        bag::read_run(&a.bag, a.namespace.as_deref()).map_err(|e| Failure::input(e.to_string()))?;
    let overrides = Overrides {
        rig: match &a.rig {
            Some(p) => Some((Arc::new(load_rig_arg(p)?), p.display().to_string())),
            None => None,
        },
        preset: a.preset.clone(),
    };
    let mut setup = Setup::from_metadata(&bag::node_metadata(&content.info), &overrides)
        .map_err(|e| Failure::input(e.to_string()))?;
    setup.adopt_first_answer(
        content.answers.first().map(|a| (a.log_time_ns, a.command)),
        content.commands.first().map(|c| c.log_time_ns),
    );
    let answers: Vec<_> = content
        .answers
        .iter()
        .map(|r| dragline::replay::plan::AnswerEvent {
            log_time_ns: r.log_time_ns,
            command: r.command,
            command_stamp_ns: r.command_stamp_ns,
        })
        .collect();
    if content.answers.is_empty() {
        return Err(Failure::input(format!(
            "{}: {} command messages but no recorded equilibrium ({}/state, dragline_msgs/msg/EquilibriumState) to compare with{}",
            a.bag.display(),
            content.commands.len(),
            content.namespace,
            content.damage_note(&format!("{}/state", content.namespace))
        )));
    }
    let plan = Plan::build(
        setup.initial,
        &content.commands,
        &answers,
        &setup.rig.limits,
    );
    let mut warnings: Vec<String> = setup.warnings.clone();
    warnings.extend(content.warnings.iter().cloned());
    for s in plan.steps.iter().filter(|s| s.target_seq.is_none()) {
        warnings.push(format!(
            "an answer for hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad matches no command in the bag \
             (commands missing from the recording, or a base reset after a refused settle): settled at the answer's own command",
            s.command.hoist_length_m, s.command.drag_length_m, s.command.boom_azimuth_rad
        ));
    }
    for t in &content.unknown_topics {
        warnings.push(format!(
            "topic {t} is not part of the node's interface: ignored"
        ));
    }
    if !a.json {
        print_header(a, &content, &setup, &plan, &tol);
    }
    let total = plan.steps.len();
    let json = a.json;
    let mut n = 0usize;
    let progress = Progress::bar(
        total as u64,
        "replay {bar:40} {pos}/{len} settles  {elapsed_precise}",
    );
    let result = run_plan(&setup, &plan, &content.answers, &tol, |r| {
        n += 1;
        progress.set(n as u64);
        if !json {
            progress.suspend(|| print_settle(n, total, r));
        }
    })
    .map_err(|e| Failure::input(format!("cannot start the engine: {e}")))?;
    progress.clear();
    let status = if result.all_match() {
        "match"
    } else {
        "mismatch"
    };
    if a.json {
        let out = ReplayOutput {
            schema: "dragline-replay/1",
            bag: a.bag.display().to_string(),
            status,
            namespace: &content.namespace,
            rig: &setup.rig_source,
            rig_name: &setup.rig.name,
            preset: &setup.preset.name,
            initial: &setup.initial,
            initial_source: &setup.initial_source,
            tolerances: TolerancesOut {
                position_m: tol.position_m,
                carry_angle_deg: tol.carry_angle_rad.to_degrees(),
                tension_rel: tol.tension_rel,
                tension_abs_n: tol.tension_abs_n,
            },
            commands: commands_out(&content, &plan),
            topics_used: &content.topics_used,
            unknown_topics: &content.unknown_topics,
            warnings: warnings.clone(),
            plan: &plan,
            run: &result,
        };
        let text = serde_json::to_string_pretty(&out)
            .map_err(|e| Failure::other(format!("cannot write JSON: {e}")))?;
        println!("{text}");
    } else {
        println!(
            "result:   {} of {} compared equilibria match ({} not compared); replay wall time {:.2} s",
            result.matched,
            result.compared,
            result.settles.len() - result.compared,
            result.wall_time_s
        );
        if !warnings.is_empty() {
            println!("warnings:");
            for w in &warnings {
                println!("  - {w}");
            }
        }
    }
    if result.all_match() {
        Ok(())
    } else {
        let why = if result.compared == 0 {
            "no recorded equilibrium could be compared".to_owned()
        } else {
            format!(
                "{} of {} recorded equilibria not reproduced",
                result.mismatched, result.compared
            )
        };
        Err(Failure {
            code: EXIT_MISMATCH,
            message: why,
        })
    }
}

fn commands_out(content: &BagContent, plan: &Plan) -> CommandsOut {
    CommandsOut {
        messages: content.commands.len(),
        accepted: plan.targets.len() - 1,
        rejected: plan.rejected.len(),
        superseded: plan.superseded(),
        unanswered: plan
            .targets
            .iter()
            .skip(1)
            .filter(|t| t.fate == Fate::Unanswered)
            .count(),
        answers: content.answers.len(),
    }
}

fn print_header(
    a: &ReplayArgs,
    content: &BagContent,
    setup: &Setup,
    plan: &Plan,
    tol: &Tolerances,
) {
    let c = commands_out(content, plan);
    println!(
        "dragline replay: {} (namespace {}; rig '{}' from {}; preset {})",
        a.bag.display(),
        if content.namespace.is_empty() {
            "/"
        } else {
            &content.namespace
        },
        setup.rig.name,
        setup.rig_source,
        setup.preset.name
    );
    println!(
        "initial:  hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad ({})",
        setup.initial.hoist_length_m,
        setup.initial.drag_length_m,
        setup.initial.boom_azimuth_rad,
        setup.initial_source
    );
    println!(
        "commands: {} message(s), {} accepted, {} rejected by the limits, {} superseded mid-settle (latest wins), {} unanswered at the end; {} recorded answers",
        c.messages, c.accepted, c.rejected, c.superseded, c.unanswered, c.answers
    );
    println!(
        "tolerance: position {} mm, carry angle {} deg, tension {:e} relative (at least {} N)",
        tol.position_m * 1e3,
        tol.carry_angle_rad.to_degrees(),
        tol.tension_rel,
        tol.tension_abs_n
    );
    println!(
        "  #   hoist (m)  drag (m)  az (rad)  recorded         replayed             d pos (mm)  d carry (deg)  d tension (rel)  verdict"
    );
}

fn print_settle(n: usize, total: usize, r: &SettleResult) {
    let c = &r.step.command;
    let recorded = match &r.recorded {
        Some(a) if a.converged => "converged",
        Some(_) => "NOT converged",
        None => "(no answer)",
    };
    let replayed = format!("{}, {:.2} s sim", r.replayed_outcome, r.simulated_time_s);
    let (dp, dc, dt) = match &r.comparison {
        Some(k) => (
            format!("{:.6}", k.max_position_m * 1e3),
            format!("{:.6}", k.max_carry_angle_deg),
            format!("{:.2e}", k.max_tension_rel),
        ),
        None => ("-".into(), "-".into(), "-".into()),
    };
    let verdict = match r.verdict {
        Verdict::Match => "match",
        Verdict::Mismatch => "MISMATCH",
        Verdict::NotCompared => "not compared",
    };
    println!(
        "{n:>3}/{total:<3} {:>8.4} {:>9.4} {:>9.4}  {recorded:<16} {replayed:<20} {dp:>10} {dc:>14} {dt:>16}  {verdict}",
        c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad
    );
    if let Some(k) = &r.comparison {
        for f in k.failures() {
            println!(
                "         {}: recorded {:?}, replayed {:?}, off by {:.3e} {} (tolerance {:.3e})",
                f.quantity, f.recorded, f.replayed, f.deviation, f.unit, f.tolerance
            );
        }
        for s in &k.missing_segments {
            println!("         segment {s} is in the bag but not in the replayed rig");
        }
    }
    if let Some(note) = &r.note {
        println!("         {note}");
    }
}

fn publish(a: &ReplayArgs) -> Result<(), Failure> {
    let opts = PlayOptions {
        rate: a.rate,
        delay_s: a.delay,
        linger_s: a.linger,
    };
    // `play` checks the options first (PlayOptions::check) and refuses them as input errors.
    let json = a.json;
    let files = run_files(&a.bag).map_err(|e| Failure::input(e.to_string()))?;
    let [file] = files.as_slice() else {
        let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
        return Err(Failure::input(format!(
            "{}: --publish plays one file, and this bag directory holds {}: give one of {}",
            a.bag.display(),
            files.len(),
            names.join(", ")
        )));
    };
    let report = play(file, &opts, |topics| {
        if !json {
            eprintln!(
                "dragline replay --publish: {} topics at rate {}; first message in {} s",
                topics.len(),
                opts.rate,
                opts.delay_s
            );
        }
    })
    .map_err(|e| match e {
        dragline::replay::play::PlayError::Dds(m) => Failure::other(format!("DDS: {m}")),
        other => Failure::input(other.to_string()),
    })?;
    if json {
        let text = serde_json::to_string_pretty(&serde_json::json!({
            "schema": "dragline-replay-publish/1",
            "bag": a.bag.display().to_string(),
            "rate": a.rate,
            "report": report,
        }))
        .map_err(|e| Failure::other(format!("cannot write JSON: {e}")))?;
        println!("{text}");
    } else {
        println!(
            "published {} messages on {} topics: {:.3} s recorded in {:.3} s wall (rate {}), at most {:.1} ms late",
            report.published,
            report.topics.len(),
            report.recorded_span_s,
            report.wall_span_s,
            a.rate,
            report.max_late_s * 1e3
        );
        for t in &report.topics {
            println!(
                "  {:<48} {:<40} {:>6}  {}{}, depth {}",
                t.topic,
                t.type_name,
                t.published,
                if t.reliable {
                    "reliable"
                } else {
                    "best effort"
                },
                if t.transient_local {
                    ", transient local"
                } else {
                    ""
                },
                t.depth
            );
        }
        for w in &report.warnings {
            println!("warning: {w}");
        }
    }
    Ok(())
}
