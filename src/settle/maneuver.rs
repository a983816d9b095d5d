//! Manoeuvres: a table of moves and holds run through the simulator, with what each hold
//! reached. The paper's example (its figures 6-8): hoist 26.25 ft held; drag 15.1 ft stepping to
//! 13.1 ft by 0.5 ft, each move in 1 s then held 10 s.

use super::schedule::{Command, Knot};
use super::simulator::{Equilibrium, Simulator};
use super::time_factor::Phase;
use serde::Serialize;

const FT: f64 = 0.3048;
/// Hoist length of the paper's example (m).
pub const PAPER_HOIST_M: f64 = 26.25 * FT;
/// Drag lengths of the paper's example (m).
pub const PAPER_DRAG_M: [f64; 5] = [15.1 * FT, 14.6 * FT, 14.1 * FT, 13.6 * FT, 13.1 * FT];
/// Carry angles the paper reports (deg, "about").
pub const PAPER_CARRY_DEG: [f64; 5] = [-65.0, -50.0, -34.0, -17.0, -3.0];
/// Each move of the paper's example takes this long (s) ...
pub const PAPER_MOVE_S: f64 = 1.0;
/// ... and is then held this long (s).
pub const PAPER_HOLD_S: f64 = 10.0;

/// Simulated time of the paper's moves and holds after the settled start (s).
pub fn paper_duration_s() -> f64 {
    (PAPER_DRAG_M.len() - 1) as f64 * (PAPER_MOVE_S + PAPER_HOLD_S)
}

/// The paper's first command (the state the manoeuvre starts from, settled).
pub fn paper_start() -> Command {
    Command {
        hoist_length_m: PAPER_HOIST_M,
        drag_length_m: PAPER_DRAG_M[0],
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

/// The paper's table from t = 0: move/hold four times.
pub fn paper_knots() -> Vec<Knot> {
    let knot = |t_s, drag_m| Knot {
        t_s,
        hoist_m: PAPER_HOIST_M,
        drag_m,
        azimuth_rad: 0.0,
    };
    let mut k = vec![knot(0.0, PAPER_DRAG_M[0])];
    for (i, &d) in PAPER_DRAG_M.iter().enumerate().skip(1) {
        let t0 = (i - 1) as f64 * (PAPER_MOVE_S + PAPER_HOLD_S);
        k.push(knot(t0 + PAPER_MOVE_S, d));
        k.push(knot(t0 + PAPER_MOVE_S + PAPER_HOLD_S, d));
    }
    k
}

/// What one hold reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoldResult {
    pub drag_m: f64,
    /// Carry angle at the end of the hold (deg).
    pub carry_deg: f64,
    /// Bucket CG at the end of the hold (world, m).
    pub bucket_cg_m: [f64; 3],
    /// Simulated time from the end of the move to the accepted rest, if reached in the hold.
    pub time_to_rest_s: Option<f64>,
    /// Whether the state at the end of the hold is at rest by the criterion.
    pub at_rest_at_end: bool,
    /// Largest |y| of the bucket CG during the move and hold (m).
    pub max_lateral_m: f64,
    /// Every segment's smallest element tension at the end of the hold (N).
    pub min_tension_n: f64,
}

impl HoldResult {
    /// What an equilibrium answer says about a hold at drag `drag_m`.
    pub fn of(eq: &Equilibrium, drag_m: f64, time_to_rest_s: Option<f64>) -> HoldResult {
        HoldResult {
            drag_m,
            carry_deg: eq.pose.carry_or_nan_deg(),
            bucket_cg_m: eq.pose.bucket_or_nan().cg_m,
            time_to_rest_s,
            at_rest_at_end: eq.report.converged,
            max_lateral_m: eq.pose.bucket_or_nan().cg_m[1].abs(),
            min_tension_n: eq
                .pose
                .segments
                .iter()
                .map(|s| s.tension_min_n)
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// The simulation diverged (the state is the last finite one).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the simulation diverged (non-finite state) at t = {t_s} s")]
pub struct Diverged {
    pub t_s: f64,
}

/// Run the paper's moves and holds from the simulator's current (settled) state. `sample` is
/// called every `sample_s` of simulated time with the simulator and the time since the start,
/// and returns whether to go on: stopped (a wall-clock budget), the run returns the holds it
/// finished, fewer than the paper's four.
pub fn run_paper(
    sim: &mut Simulator,
    sample_s: f64,
    mut sample: impl FnMut(&mut Simulator, f64) -> bool,
) -> Result<Vec<HoldResult>, Diverged> {
    let t_start = sim.time_s();
    sim.follow(&paper_knots())
        .map_err(|_| Diverged { t_s: t_start })?;
    let period = PAPER_MOVE_S + PAPER_HOLD_S;
    let mut holds = Vec::new();
    let mut rest: Option<f64> = None;
    let mut lateral: f64 = 0.0;
    let mut next_sample = 0.0;
    let mut hold = 0usize;
    loop {
        let t = sim.time_s() - t_start;
        if t >= next_sample - 1e-12 {
            if !sample(sim, t) {
                return Ok(holds);
            }
            next_sample += sample_s;
        }
        lateral = lateral.max(sim.transient().bucket_cg_m[1].abs());
        if let (Phase::Rest { t_s }, None) = (sim.phase(), rest) {
            rest = Some(t_s - t_start - (hold as f64 * period + PAPER_MOVE_S));
        }
        if t >= (hold + 1) as f64 * period - 1e-9 {
            let at_rest = matches!(sim.phase(), Phase::Rest { .. });
            let mut h = HoldResult::of(&sim.equilibrium(), PAPER_DRAG_M[hold + 1], rest.take());
            h.at_rest_at_end = at_rest;
            h.max_lateral_m = lateral;
            holds.push(h);
            lateral = 0.0;
            hold += 1;
            if hold >= PAPER_DRAG_M.len() - 1 {
                return Ok(holds);
            }
        }
        if !sim.step() {
            return Err(Diverged { t_s: sim.time_s() });
        }
    }
}
