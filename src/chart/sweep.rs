//! The sweep: one warm-started `Simulator` per hoist length, the hoist lengths in parallel.

use super::nulls;
use super::point::{ChartPoint, Status};
use crate::model::System;
use crate::ranges::DEFAULT_MAX_WALL_S;
use crate::rig::{ArtificialPreset, Payload, Reel, RigSpec, SettleSpec};
use crate::settle::{Command, CommandError, Method, RestCheck, SimError, Simulator};
use crate::statics::{solve_from, StaticOptions};
use crate::tight_line::{margin, MarginEnd, MarginOptions};
use crate::units::FT;
use crate::wall::WallBudget;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What to chart.
#[derive(Debug, Clone, PartialEq)]
pub struct ChartSpec {
    /// Hoist lengths from the drum (m), one cycle each.
    pub hoist_m: Vec<f64>,
    /// Drag lengths from the drum (m), swept in this order in every cycle.
    pub drag_m: Vec<f64>,
    /// Boom azimuth (rad).
    pub azimuth_rad: f64,
    /// Payload in the bucket; `None`: the rig file's.
    pub payload: Option<Payload>,
    /// How every point's equilibrium is found: [`Method::Static`] runs
    /// `Simulator::settle_static_reporting` (the static solve, warm from the previous point,
    /// cold from slack if that fails, then the rest check of `rest_hold_s`);
    /// [`Method::Dynamic`] runs `Simulator::settle` (the damped RK4 settle from the previous
    /// point's rest).
    pub method: Method,
    /// The rest check. `None`: with the static method the rest certificate
    /// ([`RestCheck::Certificate`], docs/model.md §11: the residual, and a positive-definite
    /// reduced stiffness, no step taken), with the dynamic method the rig's
    /// `settle.rest_hold_s` (0.1 s). `Some(s)`: the settle loop's rest check held for `s`
    /// seconds with f_T = 0 ([`RestCheck::Hold`]), for either method; `Some(0.0)` checks one
    /// RK4 step.
    pub rest_hold_s: Option<f64>,
    /// Wall time after which one point's settle is stopped (s): the point is reported not
    /// converged, outcome over budget, and the cycle goes on from where it stopped.
    pub max_wall_s: f64,
}

impl ChartSpec {
    /// The hold every point's rest check runs (s), `rig_hold_s` (the rig's
    /// `settle.rest_hold_s`) unless `rest_hold_s` says otherwise; `None`: every point certified
    /// instead (the static method without a hold).
    pub fn hold_s(&self, rig_hold_s: f64) -> Option<f64> {
        match (self.method, self.rest_hold_s) {
            (Method::Static, None) => None,
            (_, hold) => Some(hold.unwrap_or(rig_hold_s)),
        }
    }

    /// The paper's three cycles on the static method: hoist 31, 28.8 and 26.9 ft; drag 11 to
    /// 15 ft by 0.25 ft (17 points a cycle; `dragline chart --hoist 31ft,28.8ft,26.9ft --drag
    /// 11ft:15ft:0.25ft`), boom azimuth 0, the rig's payload; `rest_hold_s` as in the field.
    pub fn paper_three_cycles(rest_hold_s: Option<f64>) -> ChartSpec {
        ChartSpec {
            hoist_m: [31.0, 28.8, 26.9].iter().map(|f| f * FT).collect(),
            drag_m: (0..=16).map(|k| (11.0 + 0.25 * k as f64) * FT).collect(),
            azimuth_rad: 0.0,
            payload: None,
            method: Method::Static,
            rest_hold_s,
            max_wall_s: DEFAULT_MAX_WALL_S,
        }
    }
}

/// A machine point (boom point, fairlead) at the chart's azimuth (world, m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MachinePoint {
    pub name: String,
    #[serde(deserialize_with = "nulls::numbers3")]
    pub position_m: [f64; 3],
}

/// Where a cycle's highest load ratio crosses 1 between two of its points: the rating contour
/// (`tight_line::margin` from the point under the rating).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatingCrossing {
    /// Commanded drag length at the crossing (m).
    #[serde(deserialize_with = "nulls::number")]
    pub drag_m: f64,
    /// The segment that reaches its rating there.
    pub segment: String,
    /// Bucket CG (world, m) and carry angle (deg) there.
    #[serde(deserialize_with = "nulls::numbers3")]
    pub bucket_cg_m: [f64; 3],
    #[serde(deserialize_with = "nulls::number")]
    pub carry_angle_deg: f64,
}

/// The points of one hoist length, in sweep order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    pub hoist_m: f64,
    pub points: Vec<ChartPoint>,
    /// Where the cycle passes a segment's rating, in sweep order.
    #[serde(default)]
    pub rating_crossings: Vec<RatingCrossing>,
}

/// A pose chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chart {
    pub method: Method,
    pub azimuth_rad: f64,
    /// The rest check's hold used at every point (s); `None`: every point certified at rest
    /// instead (the static method's default, docs/model.md §11).
    pub rest_hold_s: Option<f64>,
    /// The rig's segments, in the order of every point's `segments`.
    pub segment_names: Vec<String>,
    pub machine: Vec<MachinePoint>,
    /// One per hoist length, in the order given.
    pub cycles: Vec<Cycle>,
}

impl Chart {
    /// Every point, cycle by cycle.
    pub fn points(&self) -> impl Iterator<Item = &ChartPoint> {
        self.cycles.iter().flat_map(|c| c.points.iter())
    }
}

/// Why a chart could not be run at all (a point that fails is marked, not an error).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChartError {
    #[error("no hoist length to chart")]
    NoHoist,
    #[error("no drag length to chart")]
    NoDrag,
    #[error("hoist {hoist_m} m, drag {drag_m} m: {error}")]
    Command {
        hoist_m: f64,
        drag_m: f64,
        error: CommandError,
    },
    #[error(transparent)]
    Simulator(#[from] SimError),
}

fn command(spec: &ChartSpec, hoist_m: f64, drag_m: f64) -> Command {
    Command {
        hoist_length_m: hoist_m,
        drag_length_m: drag_m,
        boom_azimuth_rad: spec.azimuth_rad,
        payload: spec.payload,
    }
}

/// Check every command against the rig's limits before any settle.
fn validate(rig: &RigSpec, spec: &ChartSpec) -> Result<(), ChartError> {
    if spec.hoist_m.is_empty() {
        return Err(ChartError::NoHoist);
    }
    if spec.drag_m.is_empty() {
        return Err(ChartError::NoDrag);
    }
    for &h in &spec.hoist_m {
        for &d in &spec.drag_m {
            command(spec, h, d)
                .validate(&rig.limits)
                .map_err(|error| ChartError::Command {
                    hoist_m: h,
                    drag_m: d,
                    error,
                })?;
        }
    }
    Ok(())
}

/// The machine points and segment names, from a simulator at the chart's azimuth.
fn layout(sim: &mut Simulator) -> (Vec<String>, Vec<MachinePoint>) {
    let pose = sim.pose();
    let names = pose.segments.iter().map(|s| s.name.clone()).collect();
    let machine = pose
        .machine
        .iter()
        .map(|m| MachinePoint {
            name: m.name.clone(),
            position_m: m.position_m,
        })
        .collect();
    (names, machine)
}

/// One cycle: the drag lengths in order, each warm-started from the last.
fn cycle(
    rig: &RigSpec,
    settle: SettleSpec,
    preset: &ArtificialPreset,
    spec: &ChartSpec,
    hoist_m: f64,
    done: &(dyn Fn(&ChartPoint) + Sync),
) -> Result<Cycle, ChartError> {
    let first = command(spec, hoist_m, spec.drag_m[0]);
    let mut sim = Simulator::with_settle_spec(rig.clone(), preset.clone(), &first, settle)?;
    let opts = StaticOptions::default();
    let check = match spec.rest_hold_s {
        None => RestCheck::Certificate,
        Some(_) => RestCheck::Hold,
    };
    let mut points = Vec::with_capacity(spec.drag_m.len());
    let mut crossings = Vec::new();
    let mut contour = Contour::new(rig, &sim, hoist_m, spec.azimuth_rad);
    for (k, &d) in spec.drag_m.iter().enumerate() {
        if k > 0 {
            let cmd = command(spec, hoist_m, d);
            sim.command(&cmd).map_err(|error| ChartError::Command {
                hoist_m,
                drag_m: d,
                error,
            })?;
        }
        let budget = WallBudget::start(spec.max_wall_s);
        let go_on = |_| budget.left();
        match spec.method {
            Method::Static => sim.settle_static_reporting(&opts, check, &go_on),
            Method::Dynamic => sim.settle_with(&go_on),
        };
        let mut eq = sim.equilibrium();
        eq.report.stopped();
        let p = ChartPoint::from_equilibrium(&eq);
        crossings.extend(contour.next(&p, sim.state()));
        done(&p);
        points.push(p);
    }
    Ok(Cycle {
        hoist_m,
        points,
        rating_crossings: crossings,
    })
}

/// The rating contour along one cycle: between two converged points whose highest ratios lie
/// either side of 1, the crossing by continuation from the one under the rating, reeling the
/// drag in (so a crossing is found where the ratio rises as the drag shortens, the tight line).
struct Contour<'a> {
    rig: &'a RigSpec,
    sys: System,
    hoist_m: f64,
    azimuth_rad: f64,
    /// The last converged point: drag (m), highest ratio, state.
    last: Option<(f64, f64, Vec<f64>)>,
}

impl<'a> Contour<'a> {
    fn new(rig: &'a RigSpec, sim: &Simulator, hoist_m: f64, azimuth_rad: f64) -> Contour<'a> {
        Contour {
            rig,
            sys: sim.sys.clone(),
            hoist_m,
            azimuth_rad,
            last: None,
        }
    }

    /// The crossing between the last converged point and `p` (state `y`), if there is one.
    fn next(&mut self, p: &ChartPoint, y: &[f64]) -> Option<RatingCrossing> {
        if p.status != Status::Converged || !p.highest_ratio.is_finite() {
            return None;
        }
        let here = (p.drag_m, p.highest_ratio, y.to_vec());
        let last = self.last.replace(here.clone())?;
        let (under, over) = match (last.1 < 1.0, here.1 < 1.0) {
            (true, false) => (last, here),
            (false, true) => (here, last),
            _ => return None,
        };
        if under.0 <= over.0 {
            return None;
        }
        let m = margin(
            self.rig,
            &self.sys,
            (self.hoist_m, under.0, self.azimuth_rad),
            &under.2,
            Reel::Drag,
            &MarginOptions::default(),
        );
        if m.end != MarginEnd::Rating || m.to_length_m < over.0 {
            return None;
        }
        let from = self.sys.held(self.hoist_m, under.0, self.azimuth_rad);
        let drive = self.sys.held(self.hoist_m, m.to_length_m, self.azimuth_rad);
        let sol = solve_from(
            &self.sys,
            &from,
            &under.2,
            &drive,
            &StaticOptions::default(),
        )
        .ok()?;
        let pose = self.sys.pose(&drive, &sol.state, &mut self.sys.scratch());
        Some(RatingCrossing {
            drag_m: m.to_length_m,
            segment: m.segment.unwrap_or_default(),
            bucket_cg_m: pose.bucket_or_nan().cg_m,
            carry_angle_deg: pose.carry_or_nan_deg(),
        })
    }
}

/// Run the chart: every hoist length's cycle, in parallel on the current rayon pool (install
/// one to choose the number of threads). `done` is called after every point, from the worker
/// threads.
pub fn run(
    rig: &RigSpec,
    preset: &ArtificialPreset,
    spec: &ChartSpec,
    done: &(dyn Fn(&ChartPoint) + Sync),
) -> Result<Chart, ChartError> {
    validate(rig, spec)?;
    let settle = SettleSpec {
        rest_hold_s: spec.rest_hold_s.unwrap_or(rig.settle.rest_hold_s),
        ..rig.settle
    };
    let hold = spec.hold_s(rig.settle.rest_hold_s);
    let cycles: Vec<Cycle> = spec
        .hoist_m
        .par_iter()
        .map(|&h| cycle(rig, settle, preset, spec, h, done))
        .collect::<Result<_, _>>()?;
    let first = command(spec, spec.hoist_m[0], spec.drag_m[0]);
    let mut sim = Simulator::with_settle_spec(rig.clone(), preset.clone(), &first, settle)?;
    let (segment_names, machine) = layout(&mut sim);
    Ok(Chart {
        method: spec.method,
        azimuth_rad: spec.azimuth_rad,
        rest_hold_s: hold,
        segment_names,
        machine,
        cycles,
    })
}
