//! One command's answer from a cold start, under a wall-clock budget: what `dragline settle`
//! prints and the Python package's `settle` returns, from one place so they cannot disagree.

use crate::rig::{ArtificialPreset, RigSpec};
use crate::settle::{Command, Equilibrium, Method, RestCheck, SimError, Simulator};
use crate::statics::StaticOptions;
use crate::tight_line::{margins, MarginOptions, Margins};
use crate::wall::WallBudget;

/// How an answer ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// At rest, and a state the rig can take.
    Converged,
    /// At rest, but the rig cannot take it (bucket below the ground, slack hoist): the reason.
    Unreachable(String),
    /// At rest, but a segment carries more than its rated load: which, how much, the rating.
    OverRating(String),
    /// Not at rest: what the settle reached, in one line.
    NotConverged(String),
}

impl Verdict {
    /// `converged`, `unreachable` or `not_converged` (the JSON `status`).
    pub fn status(&self) -> &'static str {
        match self {
            Verdict::Converged => "converged",
            Verdict::Unreachable(_) => "unreachable",
            Verdict::OverRating(_) => "over_rating",
            Verdict::NotConverged(_) => "not_converged",
        }
    }
}

/// Settle `cmd` from a slack start by `method` (the static path certifies its answer, see
/// `Simulator::settle_static`), stopped after `max_wall_s` of wall time. `progress` gets the
/// simulated time (s) whenever the settle reports. The report's wall time is filled in.
pub fn settle(
    rig: RigSpec,
    preset: ArtificialPreset,
    cmd: &Command,
    method: Method,
    max_wall_s: f64,
    progress: &dyn Fn(f64),
) -> Result<Equilibrium, SimError> {
    settle_simulator(rig, preset, cmd, method, max_wall_s, progress).map(|(eq, _)| eq)
}

/// [`settle`], and the margins to the ratings (`tight_line::margins`) from the answer when it
/// converged to a state the rig can take. The margins' wall time is not in the report's.
pub fn settle_with_margins(
    rig: RigSpec,
    preset: ArtificialPreset,
    cmd: &Command,
    method: Method,
    max_wall_s: f64,
    progress: &dyn Fn(f64),
) -> Result<(Equilibrium, Option<Margins>), SimError> {
    let (eq, sim) = settle_simulator(rig, preset, cmd, method, max_wall_s, progress)?;
    let margins = (eq.report.converged && eq.unreachable.is_none()).then(|| {
        let c = &eq.command;
        margins(
            sim.rig(),
            &sim.sys,
            (c.hoist_length_m, c.drag_length_m, c.boom_azimuth_rad),
            sim.state(),
            &MarginOptions::default(),
        )
    });
    Ok((eq, margins))
}

/// [`settle`], keeping the simulator.
fn settle_simulator(
    rig: RigSpec,
    preset: ArtificialPreset,
    cmd: &Command,
    method: Method,
    max_wall_s: f64,
    progress: &dyn Fn(f64),
) -> Result<(Equilibrium, Simulator), SimError> {
    let budget = WallBudget::start(max_wall_s);
    let mut sim = Simulator::new(rig, preset, cmd)?;
    let tick = |t_s: f64| {
        progress(t_s);
        budget.left()
    };
    match method {
        Method::Dynamic => sim.settle_with(&tick),
        Method::Static => {
            sim.settle_static_reporting(&StaticOptions::default(), RestCheck::Certificate, &tick)
        }
    };
    let mut eq = sim.equilibrium();
    eq.report.stopped();
    eq.report.wall_time_s = budget.elapsed_s();
    Ok((eq, sim))
}

/// How `eq` ended, worded.
pub fn verdict(eq: &Equilibrium) -> Verdict {
    let r = &eq.report;
    if !r.converged {
        Verdict::NotConverged(format!(
            "the settle did not converge ({:?} after {:.2} s simulated; final speed {:.2e} m/s, residual {:.2e} of weight)",
            r.outcome, r.simulated_time_s, r.motion.max_speed_m_s, r.motion.force_residual
        ))
    } else if let Some(u) = &eq.unreachable {
        Verdict::Unreachable(format!("command refused: {}", u.reason))
    } else if let Some(over) = eq.tight_line.as_ref().and_then(|t| t.over_rating()) {
        Verdict::OverRating(format!("command refused: {}", over.refusal()))
    } else {
        Verdict::Converged
    }
}
