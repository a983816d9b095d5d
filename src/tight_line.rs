//! Rated loads and the tight line (docs/model.md §12): what a supervisory stack needs to keep
//! hoist and drag from pulling against each other.
//!
//! - [`assess`]: per segment its load (largest element tension), its ratio to the rig file's
//!   `rated_load`, and the load's rates with respect to the commanded hoist and drag lengths,
//!   from the equilibrium's own Jacobian (`statics::sensitivities`); for the rig, the largest
//!   load over the rig weight and whether that passes `limits.tight_line_load_factor`.
//! - [`margin`]: how far one rope can be reeled in from the current command before some
//!   segment reaches its rating, by continuation along the length: warm static solves started
//!   on the tangent, steps sized by the predicted distance to the rating, the crossing found
//!   by safeguarded Newton steps to within [`MarginOptions::ratio_tolerance`].

use crate::model::{unreachable, Drive, System};
use crate::rig::{Reel, RigSpec};
use crate::statics::{
    element_tensions, segment_tensions, sensitivities, solve, Equations, Parameter, Sensitivity,
    StaticError, StaticOptions,
};
use serde::Serialize;

/// One segment's load at an equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentLoad {
    pub name: String,
    /// Its largest element tension (N).
    pub load_n: f64,
    /// Its rating (N), if the rig file gives one.
    pub rated_load_n: Option<f64>,
    /// load / rating.
    pub ratio: Option<f64>,
    /// d load / d commanded hoist length (N/m): reeling the hoist in changes the load by
    /// minus this per metre.
    pub rate_hoist_n_per_m: f64,
    /// d load / d commanded drag length (N/m).
    pub rate_drag_n_per_m: f64,
}

/// The segment nearest its rating.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Rated {
    pub segment: String,
    pub load_n: f64,
    pub rated_load_n: f64,
    pub ratio: f64,
}

/// The loads of one equilibrium against the rig's ratings and weight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TightLine {
    /// Weight the model carries, payload included (N).
    pub weight_n: f64,
    /// The most loaded segment and its load (N).
    pub largest_segment: String,
    pub largest_load_n: f64,
    /// largest load / weight: about 1 hanging, tens when tight-lined.
    pub load_factor: f64,
    /// Whether `load_factor` is at least the rig's `limits.tight_line_load_factor`.
    pub tight: bool,
    /// The rig's threshold for `tight`.
    pub tight_line_load_factor: f64,
    /// Rates of the largest load with respect to the commanded lengths (N/m).
    pub largest_rate_hoist_n_per_m: f64,
    pub largest_rate_drag_n_per_m: f64,
    /// The rated segment with the highest ratio, if any segment is rated.
    pub highest_ratio: Option<Rated>,
    pub segments: Vec<SegmentLoad>,
}

impl Rated {
    /// "the hoist_rope would carry 3698.5 N, past its rated load of 1500 N (ratio 2.47):
    /// lengthen the drag or the hoist rope": why an equilibrium past a rating is refused, for
    /// the command line, the Python package and the node alike.
    pub fn refusal(&self) -> String {
        format!(
            "the {} would carry {:.1} N, past its rated load of {} N (ratio {:.2}): lengthen the \
             drag or the hoist rope",
            self.segment,
            self.load_n,
            crate::ranges::show(self.rated_load_n),
            self.ratio
        )
    }
}

impl TightLine {
    /// The segment past its rating, if one is.
    pub fn over_rating(&self) -> Option<&Rated> {
        self.highest_ratio.as_ref().filter(|r| r.ratio > 1.0)
    }
}

/// The loads of the equilibrium `y` of `sys` (built from `rig`) under `drive`.
pub fn assess(
    rig: &RigSpec,
    sys: &System,
    drive: &Drive,
    y: &[f64],
) -> Result<TightLine, StaticError> {
    let rates = sensitivities(
        sys,
        rig,
        drive,
        y,
        &[Parameter::HoistLength, Parameter::DragLength],
    )?;
    let eq = Equations::new(sys, drive);
    let cfg = eq.read(y);
    let weight_n = eq.residual(&cfg).weight_n;
    let loads = segment_tensions(&element_tensions(&eq, &cfg));
    let segments: Vec<SegmentLoad> = sys
        .segments
        .iter()
        .enumerate()
        .map(|(i, seg)| {
            let rated = rated_load(rig, &seg.name);
            let load_n = loads[i].max_n;
            SegmentLoad {
                name: seg.name.clone(),
                load_n,
                rated_load_n: rated,
                ratio: rated.map(|r| load_n / r),
                rate_hoist_n_per_m: rates[0].tension_rate[i].max_n,
                rate_drag_n_per_m: rates[1].tension_rate[i].max_n,
            }
        })
        .collect();
    let largest = segments
        .iter()
        .max_by(|a, b| a.load_n.total_cmp(&b.load_n))
        .ok_or(StaticError::Singular)?
        .clone();
    let highest_ratio = segments
        .iter()
        .filter_map(|s| Some((s, s.ratio?, s.rated_load_n?)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(s, ratio, rated)| Rated {
            segment: s.name.clone(),
            load_n: s.load_n,
            rated_load_n: rated,
            ratio,
        });
    let load_factor = largest.load_n / weight_n;
    Ok(TightLine {
        weight_n,
        largest_segment: largest.name.clone(),
        largest_load_n: largest.load_n,
        load_factor,
        tight: load_factor >= rig.limits.tight_line_load_factor,
        tight_line_load_factor: rig.limits.tight_line_load_factor,
        largest_rate_hoist_n_per_m: largest.rate_hoist_n_per_m,
        largest_rate_drag_n_per_m: largest.rate_drag_n_per_m,
        highest_ratio,
        segments,
    })
}

/// What to do with a command whose equilibrium puts a segment past its rating.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OverRating {
    /// Refuse it, as an unreachable one (the default).
    #[default]
    Refuse,
    /// Accept it, with a warning.
    Warn,
}

impl OverRating {
    pub const ALL: [OverRating; 2] = [OverRating::Refuse, OverRating::Warn];

    /// `refuse` or `warn`.
    pub fn as_str(self) -> &'static str {
        match self {
            OverRating::Refuse => "refuse",
            OverRating::Warn => "warn",
        }
    }
}

impl std::str::FromStr for OverRating {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        OverRating::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| format!("`{s}` is not a policy: give `refuse` or `warn`"))
    }
}

/// The rating of the segment named `name`, if the rig file gives one.
fn rated_load(rig: &RigSpec, name: &str) -> Option<f64> {
    rig.ropes
        .iter()
        .find(|r| r.name == name)
        .and_then(|r| r.rated_load_n)
}

/// How a margin search runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginOptions {
    /// Longest continuation step (m). Default 0.2 m: each step starts on the tangent, and
    /// `tests/tight_line.rs`'s three margins come out the same to 1e-5 m as with 0.1 m in 19
    /// solves instead of 28.
    pub max_step_m: f64,
    /// The crossing is found when the highest ratio is within this of 1. Default 1e-6.
    pub ratio_tolerance: f64,
    /// Most static solves, all steps together. Default 200.
    pub max_solves: usize,
}

impl Default for MarginOptions {
    fn default() -> Self {
        MarginOptions {
            max_step_m: 0.2,
            ratio_tolerance: 1e-6,
            max_solves: 200,
        }
    }
}

/// How a margin search ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MarginEnd {
    /// A segment reaches its rating `margin_m` in from the command.
    Rating,
    /// Already past a rating at the command (`margin_m` 0).
    OverNow,
    /// The length's limit comes first: no rating is reached within it.
    Limit,
    /// Reeling in reaches a state the rig cannot take (bucket below ground, slack hoist)
    /// before any rating; `reason` says which.
    Unreachable,
    /// A static solve failed on the way; `reason` says where.
    NotSolved,
    /// No segment of the rig is rated, or the rope is not reeled.
    Unrated,
}

/// How far one rope can be reeled in before some segment reaches its rating.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margin {
    pub reel: Reel,
    pub end: MarginEnd,
    /// Commanded length (m) the search started from.
    pub from_length_m: f64,
    /// Commanded length (m) where it ended: the rating's crossing, the limit, or the last
    /// state reached.
    pub to_length_m: f64,
    /// from − to (m): how far the rope can be reeled in.
    pub margin_m: f64,
    /// The segment that reaches its rating (`Rating`, `OverNow`).
    pub segment: Option<String>,
    /// Why the search stopped short (`Unreachable`, `NotSolved`, `Unrated`).
    pub reason: Option<String>,
    /// Static solves taken.
    pub solves: usize,
}

/// A point of the continuation: reeled in `s_m` from the command.
struct Point {
    s_m: f64,
    y: Vec<f64>,
    /// Highest ratio, its segment index, and its rate per metre reeled in.
    ratio: f64,
    segment: usize,
    rate_per_m: f64,
    /// Every rated segment's (ratio, rate per metre reeled in).
    rated: Vec<(f64, f64)>,
    /// Move of the static unknowns per metre reeled in.
    tangent: Sensitivity,
}

/// The margin search along one reel.
struct Search<'a> {
    rig: &'a RigSpec,
    sys: &'a System,
    reel: Reel,
    param: Parameter,
    from_m: f64,
    base: Drive,
    ratings: Vec<Option<f64>>,
    opts: MarginOptions,
    statics: StaticOptions,
    solves: usize,
}

impl<'a> Search<'a> {
    fn drive_at(&self, s_m: f64) -> Drive {
        let mut d = self.base;
        match self.reel {
            Reel::Hoist => d.hoist_free_m -= s_m,
            Reel::Drag => d.drag_free_m -= s_m,
        }
        d
    }

    /// The point at `s_m` from the equilibrium `y` there.
    fn point(&self, s_m: f64, y: Vec<f64>) -> Result<Point, String> {
        let drive = self.drive_at(s_m);
        let mut rates = sensitivities(self.sys, self.rig, &drive, &y, &[self.param])
            .map_err(|e| e.to_string())?;
        let tangent = rates.remove(0);
        let eq = Equations::new(self.sys, &drive);
        let loads = segment_tensions(&element_tensions(&eq, &eq.read(&y)));
        let rated: Vec<(f64, f64)> = self
            .ratings
            .iter()
            .enumerate()
            .map(|(i, r)| match r {
                // Reeling in lowers the length: d ratio / ds = −(d load / dL) / rating.
                Some(r) => (loads[i].max_n / r, -tangent.tension_rate[i].max_n / r),
                None => (f64::NEG_INFINITY, 0.0),
            })
            .collect();
        let segment = (0..rated.len())
            .max_by(|&a, &b| rated[a].0.total_cmp(&rated[b].0))
            .unwrap_or(0);
        Ok(Point {
            s_m,
            y,
            ratio: rated[segment].0,
            segment,
            rate_per_m: rated[segment].1,
            rated,
            tangent,
        })
    }

    /// The equilibrium `s_m` in, from `from` moved along its tangent; `Err` says why not.
    fn solve_at(&mut self, from: &Point, s_m: f64) -> Result<Point, String> {
        if self.solves >= self.opts.max_solves {
            return Err(format!("{} static solves spent", self.opts.max_solves));
        }
        self.solves += 1;
        let drive = self.drive_at(s_m);
        let eq = Equations::new(self.sys, &drive);
        // d z / d length × the change of length (−(s − s_from)).
        let dz = -(s_m - from.s_m) * &from.tangent.config_rate;
        let guess = eq.state(&eq.retract(&eq.read(&from.y), dz.as_slice()));
        let sol = solve(self.sys, &drive, &guess, &self.statics)
            .or_else(|_| solve(self.sys, &drive, &from.y, &self.statics))
            .map_err(|e| e.to_string())?;
        let mut sc = self.sys.scratch();
        let pose = self.sys.pose(&drive, &sol.state, &mut sc);
        if let Some(u) = unreachable(self.rig, &pose) {
            return Err(format!("unreachable: {}", u.reason));
        }
        self.point(s_m, sol.state)
    }

    /// Distance from `p` to the first predicted crossing of a rating (m), if one is ahead.
    fn predicted(&self, p: &Point) -> Option<f64> {
        p.rated
            .iter()
            .filter(|(_, rate)| *rate > 0.0)
            .map(|(ratio, rate)| (1.0 - ratio) / rate)
            .min_by(f64::total_cmp)
    }

    fn margin(&self, end: MarginEnd, at: &Point, why: Option<String>) -> Margin {
        Margin {
            reel: self.reel,
            end: end.clone(),
            from_length_m: self.from_m,
            to_length_m: self.from_m - at.s_m,
            margin_m: at.s_m,
            segment: matches!(end, MarginEnd::Rating | MarginEnd::OverNow)
                .then(|| self.sys.segments[at.segment].name.clone()),
            reason: why,
            solves: self.solves,
        }
    }

    /// Safeguarded Newton on ratio(s) = 1 inside the bracket [lo, hi] (ratio(lo) < 1 ≤
    /// ratio(hi)).
    fn refine(&mut self, mut lo: Point, mut hi: Point) -> Margin {
        while (hi.ratio - 1.0).abs() > self.opts.ratio_tolerance && hi.s_m - lo.s_m > 1e-9 {
            let newton = hi.s_m - (hi.ratio - 1.0) / hi.rate_per_m;
            let inside = hi.rate_per_m > 0.0 && newton > lo.s_m && newton < hi.s_m;
            let s = if inside {
                newton
            } else {
                0.5 * (lo.s_m + hi.s_m)
            };
            let next = match self.solve_at(&hi, s) {
                Ok(p) => p,
                Err(why) => return self.margin(MarginEnd::NotSolved, &lo, Some(why)),
            };
            if next.ratio >= 1.0 {
                hi = next;
            } else {
                lo = next;
            }
        }
        self.margin(MarginEnd::Rating, &hi, None)
    }
}

/// How far `reel` can be reeled in from the equilibrium `y` of the command (`hoist_m`,
/// `drag_m` commanded, m; `azimuth_rad`) before a segment reaches its `rated_load`, by
/// continuation (see the module's doc). Stops at the reel's lower limit, at a state the rig
/// cannot take, or after `opts.max_solves` solves.
pub fn margin(
    rig: &RigSpec,
    sys: &System,
    (hoist_m, drag_m, azimuth_rad): (f64, f64, f64),
    y: &[f64],
    reel: Reel,
    opts: &MarginOptions,
) -> Margin {
    let (from_m, limit) = match reel {
        Reel::Hoist => (hoist_m, rig.limits.hoist_length_m),
        Reel::Drag => (drag_m, rig.limits.drag_length_m),
    };
    let ratings: Vec<Option<f64>> = sys
        .segments
        .iter()
        .map(|s| rated_load(rig, &s.name))
        .collect();
    let mut search = Search {
        rig,
        sys,
        reel,
        param: match reel {
            Reel::Hoist => Parameter::HoistLength,
            Reel::Drag => Parameter::DragLength,
        },
        from_m,
        base: sys.held(hoist_m, drag_m, azimuth_rad),
        ratings,
        opts: *opts,
        statics: StaticOptions::default(),
        solves: 0,
    };
    let unrated = |why: &str| Margin {
        reel,
        end: MarginEnd::Unrated,
        from_length_m: from_m,
        to_length_m: from_m,
        margin_m: 0.0,
        segment: None,
        reason: Some(why.to_string()),
        solves: 0,
    };
    let Some([lo_limit, _]) = limit.filter(|_| rig.reels(reel)) else {
        return unrated(&format!("the rig reels no {} rope", reel.word()));
    };
    if search.ratings.iter().all(Option::is_none) {
        return unrated("no segment of the rig has a rated_load");
    }
    let mut p = match search.point(0.0, y.to_vec()) {
        Ok(p) => p,
        Err(why) => {
            let mut m = unrated(&why);
            m.end = MarginEnd::NotSolved;
            return m;
        }
    };
    if p.ratio >= 1.0 {
        return search.margin(MarginEnd::OverNow, &p, None);
    }
    let room = (from_m - lo_limit).max(0.0);
    loop {
        if p.s_m >= room {
            return search.margin(MarginEnd::Limit, &p, None);
        }
        let ahead = search.predicted(&p).unwrap_or(f64::INFINITY);
        let mut step = ahead.clamp(1e-6, opts.max_step_m).min(room - p.s_m);
        let next = loop {
            match search.solve_at(&p, p.s_m + step) {
                Ok(n) => break Ok(n),
                // A failed or unreachable step is halved, down to 0.1 mm: the margin ends
                // within that of where the rig stops being able to go.
                Err(_) if step > 1e-4 && search.solves < opts.max_solves => step *= 0.5,
                Err(why) => break Err(why),
            }
        };
        let next = match next {
            Ok(n) => n,
            Err(why) => {
                let end = if why.starts_with("unreachable") {
                    MarginEnd::Unreachable
                } else {
                    MarginEnd::NotSolved
                };
                return search.margin(end, &p, Some(why));
            }
        };
        if next.ratio >= 1.0 {
            return search.refine(p, next);
        }
        p = next;
    }
}

/// The margins along both reels.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margins {
    pub drag: Margin,
    pub hoist: Margin,
}

/// [`margin`] for the drag and then the hoist.
pub fn margins(
    rig: &RigSpec,
    sys: &System,
    command: (f64, f64, f64),
    y: &[f64],
    opts: &MarginOptions,
) -> Margins {
    Margins {
        drag: margin(rig, sys, command, y, Reel::Drag, opts),
        hoist: margin(rig, sys, command, y, Reel::Hoist, opts),
    }
}
