//! Runs a [`Plan`] through the node's settle engine, offline and as fast as it goes, and
//! compares each settle with the bag's answer to it.
//!
//! The engine is the node's (the [`crate::settle::Method`] its recorded `engine` parameter
//! names, with the node's settle parameters laid over the rig's by [`merged_spec`]), handled as
//! the node's worker handles it: a cold start at the initial command that is settled without a
//! retarget, then each target taken from the state the last one left;
//! a settle the rig cannot take (unreachable) or that diverged goes back to the last good state.

use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use crate::replay::bag::RecordedAnswer;
use crate::replay::compare::{compare, Comparison, Tolerances};
use crate::replay::plan::{Plan, Step};
use crate::replay::setup::Setup;
use crate::settle::simulator::PROGRESS_EVERY;
use crate::settle::{merged_spec, Command, Outcome, SettleEngine, SimError};
use crate::wall::WallBudget;

/// How one settle of the replay compares with the bag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every value within tolerance.
    Match,
    /// Some value outside tolerance, or a different outcome (converged / not / refused).
    Mismatch,
    /// Nothing to compare: no recorded answer, or neither run converged.
    NotCompared,
}

/// One settle of the replay.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleResult {
    /// The plan's step.
    pub step: Step,
    /// The recorded answer, if any.
    pub recorded: Option<RecordedAnswer>,
    /// How the replayed settle ended: `rest`, `timeout`, `diverged` or `unreachable` (refused
    /// after the settle), `refused` (the engine did not take the command).
    pub replayed_outcome: String,
    /// The replayed settle converged to a reachable state.
    pub replayed_converged: bool,
    /// Simulated time of the replayed settle, s.
    pub simulated_time_s: f64,
    /// RK4 steps of the replayed settle.
    pub steps: u64,
    /// Wall time of the replayed settle, s.
    pub wall_time_s: f64,
    /// The comparison of the values (when both converged).
    pub comparison: Option<Comparison>,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in words, when it is not a plain match.
    pub note: Option<String>,
}

/// Everything a replay did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayRun {
    /// One per step of the plan.
    pub settles: Vec<SettleResult>,
    /// Steps compared (verdict match or mismatch).
    pub compared: usize,
    /// Steps that matched.
    pub matched: usize,
    /// Steps that did not.
    pub mismatched: usize,
    /// Wall time of the whole replay, s.
    pub wall_time_s: f64,
}

impl ReplayRun {
    /// Every compared equilibrium matched (and at least one was compared).
    pub fn all_match(&self) -> bool {
        self.mismatched == 0 && self.compared > 0
    }
}

/// Runs `plan` on the engine `setup` describes; `answers` are the bag's (indexed by the plan);
/// `progress` is told after each settle.
pub fn run(
    setup: &Setup,
    plan: &Plan,
    answers: &[RecordedAnswer],
    tol: &Tolerances,
    mut progress: impl FnMut(&SettleResult),
) -> Result<ReplayRun, SimError> {
    let started = Instant::now();
    let mut engine: Option<Box<dyn SettleEngine>> = None;
    let mut last_good: Option<Box<dyn SettleEngine>> = None;
    let mut settles = Vec::new();
    for step in &plan.steps {
        let recorded = step.answer.and_then(|i| answers.get(i)).cloned();
        let budget = WallBudget::start(setup.max_wall_s);
        match engine.as_mut() {
            Some(e) if !step.cold_start => {
                let spec = merged_spec(e.rig(), &setup.settle);
                e.set_settle_spec(spec);
                if let Err(err) = e.command(&step.command) {
                    let r = refused(
                        step,
                        recorded,
                        format!("the engine refused the command: {err}"),
                    );
                    progress(&r);
                    settles.push(r);
                    continue;
                }
            }
            _ => {
                let mut e = setup.engine.factory()(
                    Arc::clone(&setup.rig),
                    setup.preset.clone(),
                    &setup.initial,
                )?;
                let spec = merged_spec(e.rig(), &setup.settle);
                e.set_settle_spec(spec);
                engine = Some(e);
            }
        }
        let Some(e) = engine.as_mut() else {
            continue;
        };
        // The budget is looked at as often as a settle reports progress.
        while !e.advance(PROGRESS_EVERY as u32) {
            if !budget.left() {
                break;
            }
        }
        let mut eq = e.equilibrium();
        eq.report.stopped();
        let wall = budget.elapsed_s();
        let (outcome, converged) = match (&eq.unreachable, eq.report.outcome) {
            (Some(_), _) => ("unreachable", false),
            (None, Outcome::Rest) => ("rest", eq.report.converged),
            (None, Outcome::Timeout) => ("timeout", false),
            (None, Outcome::OverBudget) => ("over_budget", false),
            (None, Outcome::Diverged) => ("diverged", false),
            (None, Outcome::InProgress) => ("in_progress", false),
        };
        let unreachable = eq.unreachable.take();
        if unreachable.is_some() || eq.report.outcome == Outcome::Diverged {
            if let Some(g) = &last_good {
                *e = g.boxed_clone();
            }
        } else if converged {
            last_good = Some(e.boxed_clone());
        }
        let mut result = SettleResult {
            step: step.clone(),
            replayed_outcome: outcome.into(),
            replayed_converged: converged,
            simulated_time_s: eq.report.simulated_time_s,
            steps: eq.report.steps,
            wall_time_s: wall,
            comparison: None,
            verdict: Verdict::NotCompared,
            note: unreachable.map(|u| u.reason),
            recorded,
        };
        judge(&mut result, &eq.pose, &eq.command, tol);
        progress(&result);
        settles.push(result);
    }
    let compared = settles
        .iter()
        .filter(|s| s.verdict != Verdict::NotCompared)
        .count();
    let matched = settles
        .iter()
        .filter(|s| s.verdict == Verdict::Match)
        .count();
    Ok(ReplayRun {
        compared,
        matched,
        mismatched: compared - matched,
        settles,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

fn refused(step: &Step, recorded: Option<RecordedAnswer>, why: String) -> SettleResult {
    let verdict = if recorded.as_ref().is_some_and(|r| r.converged) {
        Verdict::Mismatch
    } else {
        Verdict::NotCompared
    };
    SettleResult {
        step: step.clone(),
        recorded,
        replayed_outcome: "refused".into(),
        replayed_converged: false,
        simulated_time_s: 0.0,
        steps: 0,
        wall_time_s: 0.0,
        comparison: None,
        verdict,
        note: Some(why),
    }
}

/// Sets the verdict: both converged → compare values; one converged → mismatch; neither →
/// not compared.
fn judge(r: &mut SettleResult, pose: &crate::model::Pose, command: &Command, tol: &Tolerances) {
    let Some(rec) = &r.recorded else {
        return;
    };
    match (rec.converged, r.replayed_converged) {
        (true, true) => {
            let c = compare(&rec.values, pose, tol);
            r.verdict = if c.matches() {
                Verdict::Match
            } else {
                Verdict::Mismatch
            };
            r.comparison = Some(c);
        }
        (true, false) => {
            r.verdict = Verdict::Mismatch;
            let why = r.note.take().unwrap_or_else(|| r.replayed_outcome.clone());
            r.note = Some(format!(
                "recorded converged, replay did not ({why}) for hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad",
                command.hoist_length_m, command.drag_length_m, command.boom_azimuth_rad
            ));
        }
        (false, true) => {
            r.verdict = Verdict::Mismatch;
            r.note = Some(format!(
                "recorded NOT converged ({}), replay converged",
                rec.message
            ));
        }
        (false, false) => {
            r.note = Some("not converged in the bag nor in the replay: not compared".into());
        }
    }
}
