//! `dragline settle`: the equilibrium for commanded hoist and drag lengths.

use super::common::{checked, method_parser, PayloadArgs, RigArgs, TypedCommand};
use super::progress::Progress;
use super::units::{angle_arg, length_arg, Typed};
use super::Failure;
use clap::Args;
use dragline::answer::{self, Verdict};
use dragline::model::{BodyPose, Pose};
use dragline::ranges::{show, DEFAULT_MAX_WALL_S, MAX_STEPS, MAX_WALL};
use dragline::rig::{ArtificialPreset, Reel, RigSpec};
use dragline::settle::{Command, Equilibrium, Method, Outcome};
use dragline::tight_line::{Margin, MarginEnd, Margins, OverRating};
use serde::Serialize;

#[derive(Debug, Args)]
pub struct SettleArgs {
    /// Commanded hoist rope length from the drum (m, or `ft` suffix); required when the rig
    /// reels a hoist rope, refused when it reels none (a line between fixed points).
    #[arg(long, value_parser = length_arg, allow_hyphen_values = true)]
    pub hoist: Option<Typed<f64>>,
    /// Commanded drag rope length from the drum (m, or `ft` suffix); as `--hoist`.
    #[arg(long, value_parser = length_arg, allow_hyphen_values = true)]
    pub drag: Option<Typed<f64>>,
    /// Boom azimuth (rad, or `deg` suffix).
    #[arg(long, default_value = "0", value_parser = angle_arg, allow_hyphen_values = true)]
    pub azimuth: Typed<f64>,
    #[command(flatten)]
    pub rig: RigArgs,
    #[command(flatten)]
    pub payload: PayloadArgs,
    /// Print stable JSON (schema `dragline-settle/1`) instead of text.
    #[arg(long)]
    pub json: bool,
    /// `static` (the default): solve the static equilibrium directly (Newton), then certify it
    /// at rest (balanced and stable); `dynamic`: the paper's damped settle loop from a slack start.
    #[arg(long, value_parser = method_parser(), default_value_t = Method::Static)]
    pub method: Method,
    /// Stop a settle that has not come to rest after this much wall time (s): reported not
    /// converged, over budget [node: settle.max_wall].
    #[arg(long, value_name = "S", default_value_t = DEFAULT_MAX_WALL_S)]
    pub max_wall: f64,
    /// `refuse` (the default): an equilibrium that puts a segment past its rated load is
    /// refused (exit 3), naming the segment; `warn`: it is reported with a warning [node:
    /// over_rating].
    #[arg(long, value_name = "POLICY", value_parser = over_rating_parser(), default_value = "refuse")]
    pub over_rating: OverRating,
}

fn over_rating_parser() -> impl clap::builder::TypedValueParser<Value = OverRating> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(OverRating::ALL.map(OverRating::as_str))
        .try_map(|name| name.parse::<OverRating>())
}

/// The JSON document `dragline settle --json` prints.
#[derive(Debug, Serialize)]
pub struct SettleOutput<'a> {
    pub schema: &'static str,
    pub rig: String,
    pub rig_name: &'a str,
    /// "converged", "unreachable" or "not_converged".
    pub status: &'static str,
    pub message: Option<String>,
    pub equilibrium: &'a Equilibrium,
    /// How far each reeled rope can be reeled in before a segment reaches its rating
    /// (continuation from the answer); null when the answer is not a state the rig can take.
    pub margins: Option<&'a Margins>,
}

/// Settle one command from a cold start, a spinner with the simulated time on a terminal.
fn solve(
    rig: RigSpec,
    preset: ArtificialPreset,
    cmd: &Command,
    method: Method,
    max_wall_s: f64,
) -> Result<(Equilibrium, Option<Margins>), Failure> {
    let progress = Progress::spinner("settle {spinner} {msg}  wall {elapsed}");
    let tick = |t_s: f64| progress.message(format!("{t_s:.2} s simulated"));
    let eq = answer::settle_with_margins(rig, preset, cmd, method, max_wall_s, &tick)
        .map_err(|e| Failure::input(e.to_string()));
    progress.clear();
    eq
}

/// A reeled rope's commanded length (m) and its text as typed: the flag is required when the
/// rig reels the rope, and refused when it reels none (the length would not be used, docs/rig.md);
/// then the command carries 0 m.
fn reel_length<'a>(
    flag: &str,
    given: &'a Option<Typed<f64>>,
    rig: &RigSpec,
    reel: Reel,
) -> Result<(f64, &'a str), Failure> {
    match (given, rig.reels(reel)) {
        (Some(t), true) => Ok((t.si, &t.text)),
        (None, false) => Ok((0.0, "")),
        (None, true) => Err(Failure::input(format!(
            "{flag} is required: the rig reels a {} rope (give its commanded length from the \
             drum, m or ft)",
            reel.word()
        ))),
        (Some(t), false) => Err(Failure::input(format!(
            "{flag} {} does not apply: the rig reels no {} rope (its lines have the fixed \
             lengths of the rig file); leave {flag} out",
            t.text,
            reel.word()
        ))),
    }
}

pub fn run(a: &SettleArgs) -> Result<(), Failure> {
    let (rig, preset) = a.rig.load()?;
    let (hoist_m, hoist_text) = reel_length("--hoist", &a.hoist, &rig, Reel::Hoist)?;
    let (drag_m, drag_text) = reel_length("--drag", &a.drag, &rig, Reel::Drag)?;
    let cmd = Command {
        hoist_length_m: hoist_m,
        drag_length_m: drag_m,
        boom_azimuth_rad: a.azimuth.si,
        payload: a.payload.payload(&rig)?,
    };
    let typed = TypedCommand {
        hoist: hoist_text,
        drag: drag_text,
        azimuth: &a.azimuth.text,
        payload: &a.payload,
    };
    cmd.validate(&rig.limits)
        .map_err(|e| Failure::input(typed.refused(&e)))?;
    let max_wall_s = checked("max-wall", a.max_wall, MAX_WALL)?;
    let rig_name = rig.name.clone();
    let reels = rig.reels(Reel::Hoist) || rig.reels(Reel::Drag);
    let (eq, margins) = solve(rig, preset, &cmd, a.method, max_wall_s)?;
    let verdict = answer::verdict(&eq);
    let (message, failure) = match &verdict {
        Verdict::NotConverged(m) => {
            let mut m = format!("{m}: the pose below is NOT an equilibrium");
            if eq.report.outcome == Outcome::OverBudget {
                m += &format!(
                    "; stopped at {:.2} s of wall time and {} RK4 steps, by --max-wall {} s or the \
                     budget of {MAX_STEPS} steps (raise --max-wall, or try --method static)",
                    eq.report.wall_time_s,
                    eq.report.steps,
                    show(max_wall_s)
                );
            }
            (Some(m.clone()), Some(Failure::not_converged(m)))
        }
        Verdict::Unreachable(m) => (Some(m.clone()), Some(Failure::refused(m.clone()))),
        Verdict::OverRating(m) if a.over_rating == OverRating::Refuse => {
            (Some(m.clone()), Some(Failure::refused(m.clone())))
        }
        Verdict::OverRating(m) => {
            let m = m.replacen("command refused: ", "warning (--over-rating warn): ", 1);
            eprintln!("{m}");
            (Some(m), None)
        }
        Verdict::Converged => (None, None),
    };
    let status = verdict.status();
    if a.json {
        let out = SettleOutput {
            schema: "dragline-settle/1",
            rig: a.rig.source(),
            rig_name: &rig_name,
            status,
            message,
            equilibrium: &eq,
            margins: margins.as_ref(),
        };
        let text = serde_json::to_string_pretty(&out).map_err(|e| Failure::other(e.to_string()))?;
        println!("{text}");
    } else if failure.is_none() || matches!(status, "not_converged" | "over_rating") {
        print_human(&a.rig.source(), &eq, reels);
        print_ratings(&eq, margins.as_ref());
    }
    match failure {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

fn deg(r: f64) -> f64 {
    r.to_degrees()
}

/// The human-readable report; `reels`: the rig reels a hoist or drag rope (without, the command
/// has only the azimuth).
pub fn print_human(source: &str, eq: &Equilibrium, reels: bool) {
    let c = &eq.command;
    let r = &eq.report;
    if reels {
        println!(
            "dragline settle: hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad, payload {:.3} kg  [{source}, preset {}]",
            c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad, eq.payload.mass_kg, r.preset
        );
    } else {
        println!(
            "dragline settle: no reeled rope (lines of fixed length), azimuth {:.4} rad  [{source}, preset {}]",
            c.boom_azimuth_rad, r.preset
        );
    }
    let state = if r.converged {
        "converged (at rest, f_T = 0)"
    } else {
        "NOT CONVERGED"
    };
    if let Some(n) = r.static_iterations {
        match &r.certificate {
            Some(c) if c.at_rest() => println!(
                "static:  equilibrium solved directly ({n} iterations), certified at rest: residual {:.2e} of weight (at {}), stiffness positive definite, smallest omega^2 {}",
                c.residual,
                c.worst_mass,
                c.smallest_eigenvalue_s2
                    .map_or_else(|| "not estimated".to_owned(), |w| format!("{w:.4e} 1/s^2"))
            ),
            _ => println!("static:  equilibrium solved directly ({n} iterations), then held by the settle loop's rest check:"),
        }
    }
    println!(
        "settle:  {state}: {:.3} s simulated, {} RK4 steps of {:.2} us (limited by {}), wall {:.3} s",
        r.simulated_time_s,
        r.steps,
        r.time_step.dt_s * 1e6,
        r.time_step.limited_by,
        r.wall_time_s
    );
    println!(
        "         final max speed {:.2e} m/s, angular rate {:.2e} rad/s, force residual {:.2e} of weight",
        r.motion.max_speed_m_s, r.motion.max_angular_rate_rad_s, r.motion.force_residual
    );
    if let (None, Some(c)) = (r.static_iterations, &r.certificate) {
        let stiffness = match c.smallest_eigenvalue_s2 {
            Some(w) if c.positive_definite => {
                format!("stiffness positive definite, smallest omega^2 {w:.4e} 1/s^2")
            }
            _ if c.positive_definite => "stiffness positive definite".to_owned(),
            _ => "stiffness NOT positive definite: an unstable equilibrium".to_owned(),
        };
        println!("         certified when the rest hold completed: {stiffness}");
    }
    let p = &eq.pose;
    match (&p.bucket, p.carry_angle_deg) {
        (Some(b), Some(carry_deg)) => print_bucket(b, carry_deg),
        _ => println!("bucket:  none (a rig with no bodies: a line between fixed points)"),
    }
    print_bodies_and_ropes(p);
    if let Some(u) = &eq.unreachable {
        println!("REFUSED: {}", u.reason);
    }
}

/// The bucket's pose and carry angle (deg).
fn print_bucket(b: &BodyPose, carry_deg: f64) {
    println!(
        "bucket:  CG              ({:9.5}, {:9.5}, {:9.5}) m",
        b.cg_m[0], b.cg_m[1], b.cg_m[2]
    );
    println!(
        "         reference point ({:9.5}, {:9.5}, {:9.5}) m",
        b.reference_point_m[0], b.reference_point_m[1], b.reference_point_m[2]
    );
    let q = b.quaternion_wxyz;
    println!(
        "         quaternion (w, x, y, z) ({:.6}, {:.6}, {:.6}, {:.6})",
        q[0], q[1], q[2], q[3]
    );
    println!(
        "         pitch {:.3} deg, roll {:.3} deg, yaw {:.3} deg; carry angle {:.3} deg (lip up positive)",
        deg(b.attitude.pitch_rad),
        deg(b.attitude.roll_rad),
        deg(b.attitude.yaw_rad),
        carry_deg
    );
}

/// Every body, every segment's tensions, the machine points' loads and the global balance.
fn print_bodies_and_ropes(p: &Pose) {
    if p.bodies.is_empty() {
        println!("bodies:  none");
    } else {
        println!(
            "bodies:  {:<14} {:>30}  {:>26}",
            "", "reference point (m)", "pitch/roll/yaw (deg)"
        );
    }
    for body in &p.bodies {
        let x = body.reference_point_m;
        println!(
            "         {:<14} ({:8.4}, {:8.4}, {:8.4})  {:8.3} {:8.3} {:8.3}",
            body.name,
            x[0],
            x[1],
            x[2],
            deg(body.attitude.pitch_rad),
            deg(body.attitude.roll_rad),
            deg(body.attitude.yaw_rad)
        );
    }
    println!(
        "ropes:   {:<24} {:>10} {:>10} {:>10}  state",
        "segment", "T from (N)", "T to (N)", "T max (N)"
    );
    for s in &p.segments {
        let state = if s.slack {
            "SLACK element"
        } else if s.sagging {
            "taut, sagging (lowest tension < own weight)"
        } else {
            "taut"
        };
        println!(
            "         {:<24} {:10.4} {:10.4} {:10.4}  {state}",
            s.name, s.tension_start_n, s.tension_end_n, s.tension_max_n
        );
    }
    for m in &p.machine {
        println!(
            "machine: {:<12} pulled with ({:9.4}, {:9.4}, {:9.4}) N",
            m.name, m.force_n[0], m.force_n[1], m.force_n[2]
        );
    }
    println!(
        "balance: weight {:.4} N; vertical pull - weight = {:.2e} of weight, horizontal pull = {:.2e} of weight",
        p.balance.total_weight_n, p.balance.vertical_error, p.balance.horizontal_error
    );
}

/// Each segment's load against its rating with the load's rates, the tight-line measure, and
/// the margins to the ratings.
fn print_ratings(eq: &Equilibrium, margins: Option<&Margins>) {
    let Some(t) = &eq.tight_line else { return };
    println!(
        "loads:   {:<24} {:>10} {:>10} {:>7} {:>15} {:>15}",
        "segment", "load (N)", "rated (N)", "ratio", "dT/dhoist (N/m)", "dT/ddrag (N/m)"
    );
    for s in &t.segments {
        let rated = s
            .rated_load_n
            .map_or_else(|| "-".to_owned(), |r| format!("{r:.1}"));
        let ratio = s
            .ratio
            .map_or_else(|| "-".to_owned(), |r| format!("{r:.3}"));
        println!(
            "         {:<24} {:10.4} {:>10} {:>7} {:15.4} {:15.4}",
            s.name, s.load_n, rated, ratio, s.rate_hoist_n_per_m, s.rate_drag_n_per_m
        );
    }
    println!(
        "tight:   largest load {:.4} N in {} = {:.3} x the weight {:.4} N ({}; tight-lined from {} x); d/dhoist {:.4} N/m, d/ddrag {:.4} N/m",
        t.largest_load_n,
        t.largest_segment,
        t.load_factor,
        t.weight_n,
        if t.tight { "TIGHT-LINED" } else { "not tight-lined" },
        t.tight_line_load_factor,
        t.largest_rate_hoist_n_per_m,
        t.largest_rate_drag_n_per_m
    );
    if let Some(over) = t.over_rating() {
        println!("OVER RATING: {}", over.refusal());
    }
    if let Some(m) = margins {
        for margin in [&m.drag, &m.hoist] {
            println!("margin:  {}", margin_text(margin));
        }
    }
}

/// One margin in words.
fn margin_text(m: &Margin) -> String {
    let rope = m.reel.word();
    let seg = m.segment.as_deref().unwrap_or("?");
    match m.end {
        MarginEnd::Rating => format!(
            "the {rope} can be reeled in {:.4} m (to {:.4} m) before {seg} reaches its rated load",
            m.margin_m, m.to_length_m
        ),
        MarginEnd::OverNow => format!("{rope}: {seg} is past its rated load already"),
        MarginEnd::Limit => format!(
            "the {rope} can be reeled in {:.4} m to its limit ({:.4} m) with no segment reaching its rating",
            m.margin_m, m.to_length_m
        ),
        MarginEnd::Unreachable | MarginEnd::NotSolved => format!(
            "the {rope} can be reeled in {:.4} m (to {:.4} m) with no segment reaching its rating; then {}",
            m.margin_m,
            m.to_length_m,
            m.reason.as_deref().unwrap_or("the search stopped")
        ),
        MarginEnd::Unrated => format!(
            "{rope}: no margin ({})",
            m.reason.as_deref().unwrap_or("no rating")
        ),
    }
}
