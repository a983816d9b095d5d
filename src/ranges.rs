//! The physically sensible range of every tunable number of a settle (and of the command line's
//! other number flags), each with its unit and the reason for its bounds, in one place. The rig
//! loader (and so `dragline replay`, whose stored rig is untrusted input), the command line's
//! flags and the node's parameters all check against these, so that a value that passes one passes all, and none makes a settle
//! run for hours or report rest where there is none ("finite and > 0" let `reel_speed` =
//! 5e-324 wedge the node, and `--rest-speed 1e308` report a moving rig at rest).

/// A closed range `[lo, hi]` a number must lie in (or 0, where 0 switches something off),
/// with its unit and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound (inclusive), in `unit`.
    pub lo: f64,
    /// Upper bound (inclusive), in `unit`.
    pub hi: f64,
    /// Unit of the value ("m/s", "s"; a fraction says of what: "(of the rig weight)").
    pub unit: &'static str,
    /// Why the bounds are where they are, for the error message.
    pub reason: &'static str,
    /// Whether 0 is allowed too, below `lo` (a rate of 0: off).
    pub zero_off: bool,
}

/// A value outside its [`Range`] (or not a number).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{} {} is outside {} {}: {}", show(*.value), .range.unit, .range.bounds(), .range.unit, .range.reason)]
pub struct OutOfRange {
    pub value: f64,
    pub range: Range,
}

impl Range {
    /// Whether `v` is a number in the range.
    pub fn contains(&self, v: f64) -> bool {
        (self.zero_off && v == 0.0) || (self.lo..=self.hi).contains(&v)
    }

    /// The range as text: `[0.001, 10]`, or `0 or [0.01, 1000]`.
    pub fn bounds(&self) -> String {
        let r = format!("[{}, {}]", show(self.lo), show(self.hi));
        if self.zero_off {
            format!("0 or {r}")
        } else {
            r
        }
    }

    /// `v` if it is in the range.
    pub fn check(&self, v: f64) -> Result<f64, OutOfRange> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(OutOfRange {
                value: v,
                range: *self,
            })
        }
    }
}

/// A number as a person reads it: plain between 1e-3 and 1e6, else in exponent form (so
/// 1e308 is not printed as 309 digits, nor 5e-324 as 324 zeros).
pub fn show(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-3..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `settle.reel_speed` (m/s): how fast a length command reels.
pub const REEL_SPEED: Range = Range {
    lo: 1e-3,
    hi: 10.0,
    unit: "m/s",
    reason: "below 1 mm/s a metre of rope takes over a quarter of an hour to reel; \
             no dragline drum reels faster than 10 m/s",
    zero_off: false,
};

/// `settle.swing_speed` (rad/s): how fast an azimuth command swings the boom.
pub const SWING_SPEED: Range = Range {
    lo: 1e-3,
    hi: 2.0,
    unit: "rad/s",
    reason: "below 1 mrad/s a quarter turn takes 26 minutes; \
             draglines swing at about 0.1 to 0.3 rad/s",
    zero_off: false,
};

/// `settle.rest_speed` (m/s): every particle and body slower than this at rest.
pub const REST_SPEED: Range = Range {
    lo: 1e-9,
    hi: 1e-2,
    unit: "m/s",
    reason: "above 1 cm/s the rigging visibly moves; below 1 nm/s is round-off",
    zero_off: false,
};

/// `settle.rest_angular_rate` (rad/s): every body turning slower than this at rest.
pub const REST_ANGULAR_RATE: Range = Range {
    lo: 1e-9,
    hi: 1e-2,
    unit: "rad/s",
    reason: "above 10 mrad/s a body visibly turns; below 1 nrad/s is round-off",
    zero_off: false,
};

/// `settle.rest_force_residual` (fraction of the rig weight): the largest net force on any
/// mass at rest.
pub const REST_FORCE_RESIDUAL: Range = Range {
    lo: 1e-9,
    hi: 1e-3,
    unit: "(of the rig weight)",
    reason: "above 1e-3 of the weight an answer is not an equilibrium; \
             below 1e-9 the state's round-off (about 1e-10) cannot show rest",
    zero_off: false,
};

/// `settle.rest_hold` (s): how long the rest conditions must hold.
pub const REST_HOLD: Range = Range {
    lo: 1e-3,
    hi: 10.0,
    unit: "s",
    reason: "0 checks rest on one RK4 step (the chart's quick check); otherwise under 1 ms is \
             a few RK4 steps, too short to show rest; the slowest pendulum mode of a rig swings \
             in a few seconds",
    zero_off: true,
};

/// `settle.max_time` (s): simulated time after which a settle is not converged.
pub const MAX_TIME: Range = Range {
    lo: 1e-3,
    hi: 3600.0,
    unit: "s",
    reason: "a damped settle rests within a minute of simulated time; \
             an hour is already far beyond any rig's",
    zero_off: false,
};

/// The default wall-clock budget of one settle (s): the node's `settle.max_wall` and
/// `dragline settle --max-wall`. A cold dynamic settle of the reference rig takes about 3.6 s here.
pub const DEFAULT_MAX_WALL_S: f64 = 120.0;

/// `settle.max_wall` (s, a node parameter; `dragline settle --max-wall`): wall time after
/// which a settle is stopped, not converged.
pub const MAX_WALL: Range = Range {
    lo: 0.1,
    hi: 3600.0,
    unit: "s",
    reason: "under 0.1 s even the static method may not finish on a loaded machine; \
             an hour bounds the worst the step budget allows",
    zero_off: false,
};

/// `settle.time_step_safety` (fraction of the stability limit): the RK4 step.
pub const TIME_STEP_SAFETY: Range = Range {
    lo: 0.01,
    hi: 1.0,
    unit: "(of the stability limit)",
    reason: "above 1 the RK4 step exceeds its stability limit; \
             below 0.01 a settle takes 100 times the steps it needs",
    zero_off: false,
};

/// `transient_rate` and `tf_rate` (Hz): publication rates, 0 switching one off.
pub const RATE: Range = Range {
    lo: 0.01,
    hi: 1000.0,
    unit: "Hz",
    reason: "0 switches it off; below 0.01 Hz a message comes less than once a minute \
             (5e-324 Hz made the period overflow); above 1 kHz no viewer keeps up",
    zero_off: true,
};

/// `dragline replay --publish --rate`: the speed factor of a replay (1 = recorded speed).
pub const PLAY_RATE: Range = Range {
    lo: 0.01,
    hi: 1000.0,
    unit: "(of recorded speed)",
    reason: "below 0.01 a minute of bag takes almost two hours; \
             above 1000 the messages go out as fast as DDS takes them anyway",
    zero_off: false,
};

/// `dragline replay --publish --delay` and `--linger` (s): waits before and after a replay.
pub const PLAY_WAIT: Range = Range {
    lo: 0.0,
    hi: 3600.0,
    unit: "s",
    reason: "discovery takes seconds; an hour is past any use",
    zero_off: false,
};

/// `dragline maneuver --sample` (s): the time history's sampling interval.
pub const MANEUVER_SAMPLE: Range = Range {
    lo: 1e-4,
    hi: 10.0,
    unit: "s",
    reason: "below 0.1 ms a row per few RK4 steps says nothing more; \
             above 10 s the paper's 44 s manoeuvre has four rows",
    zero_off: false,
};

/// `dragline calibrate --sigma-position` (m): the measured CG coordinates' 1-sigma noise.
pub const SIGMA_POSITION: Range = Range {
    lo: 1e-6,
    hi: 1.0,
    unit: "m",
    reason: "no pose is measured to better than 1 µm; \
             a 1 m error is larger than the reference rig's bucket",
    zero_off: false,
};

/// `dragline calibrate --sigma-angle` (rad): the measured carry angles' 1-sigma noise.
pub const SIGMA_ANGLE: Range = Range {
    lo: 1e-6,
    hi: 0.5,
    unit: "rad",
    reason: "no angle is measured to better than 1 µrad; \
             beyond about 30 degrees a carry angle tells nothing",
    zero_off: false,
};

/// `dragline replay --position-tol` (m): how far a replayed bucket may be from the recorded.
pub const REPLAY_POSITION_TOL: Range = Range {
    lo: 0.0,
    hi: 0.1,
    unit: "m",
    reason: "a 10 cm tolerance already passes a different equilibrium of the reference rig",
    zero_off: false,
};

/// `dragline replay --carry-tol` (degrees).
pub const REPLAY_CARRY_TOL: Range = Range {
    lo: 0.0,
    hi: 10.0,
    unit: "deg",
    reason: "the paper's example steps the carry angle by about 15 degrees per move; \
             a wider tolerance passes the neighbouring answer",
    zero_off: false,
};

/// `dragline replay --tension-rel` (fraction of the recorded tension).
pub const REPLAY_TENSION_REL: Range = Range {
    lo: 0.0,
    hi: 0.5,
    unit: "(of the recorded tension)",
    reason: "half the tension is no longer the same answer",
    zero_off: false,
};

/// `dragline replay --tension-abs` (N): tension differences below this always pass.
pub const REPLAY_TENSION_ABS: Range = Range {
    lo: 0.0,
    hi: 1e4,
    unit: "N",
    reason: "above 10 kN (a tonne-force) every tension of a 1/16-scale rig passes whatever it is",
    zero_off: false,
};

/// `gravity` (m/s²), along -z.
pub const GRAVITY: Range = Range {
    lo: 1.0,
    hi: 25.0,
    unit: "m/s^2",
    reason:
        "from the Moon's 1.6 to Jupiter's 24.8; Earth's 32.2 is in ft/s^2: convert the file to SI",
    zero_off: false,
};

/// `bodies.<name>.mass` (kg).
pub const BODY_MASS: Range = Range {
    lo: 1e-3,
    hi: 1e6,
    unit: "kg",
    reason: "a rigging part under 1 g is below any model's scale; the largest dragline bucket \
             with its load weighs under 1000 t",
    zero_off: false,
};

/// Each principal moment of `bodies.<name>.inertia` (kg·m²), about the CG.
pub const INERTIA: Range = Range {
    lo: 1e-9,
    hi: 1e9,
    unit: "kg*m^2",
    reason: "1e-9 is a 1 g part 1 mm across; 1e9 is 1000 t at 30 m",
    zero_off: false,
};

/// Every point coordinate (machine points, body CGs and points, the payload's CG) and
/// `limits.ground_z` (m).
pub const COORDINATE: Range = Range {
    lo: -1e4,
    hi: 1e4,
    unit: "m",
    reason: "the longest dragline boom is about 130 m; a coordinate beyond 10 km is a slip \
             (a unit, or a digit)",
    zero_off: false,
};

/// `machine.hoist_reel_offset` and `machine.drag_reel_offset` (m): rope held off the free span.
pub const REEL_OFFSET: Range = Range {
    lo: 0.0,
    hi: 1e4,
    unit: "m",
    reason: "no dragline carries 10 km of rope",
    zero_off: false,
};

/// A fixed `ropes.<name>.length` and each end of `limits.hoist_length`/`drag_length` (m).
pub const ROPE_LENGTH: Range = Range {
    lo: 1e-3,
    hi: 1e4,
    unit: "m",
    reason: "a segment under 1 mm is not rigging; no dragline carries 10 km of rope",
    zero_off: false,
};

/// Each end of `limits.boom_azimuth` (rad).
pub const AZIMUTH_LIMIT: Range = Range {
    lo: -2.0 * std::f64::consts::PI,
    hi: 2.0 * std::f64::consts::PI,
    unit: "rad",
    reason: "a boom swings at most a full turn either way from its zero; degrees are not radians",
    zero_off: false,
};

/// `limits.min_hoist_tension_fraction` (of the rig weight): below it the hoist is slack.
pub const FRACTION: Range = Range {
    lo: 0.0,
    hi: 1.0,
    unit: "(of the rig weight)",
    reason: "a fraction of the rig weight",
    zero_off: false,
};

/// `limits.max_payload` and `payload.mass` (kg).
pub const PAYLOAD_MASS: Range = Range {
    lo: 0.0,
    hi: 1e6,
    unit: "kg",
    reason: "the largest dragline bucket carries about 250 t; 1000 t is past any",
    zero_off: false,
};

/// `ropes.<name>.mass_per_length` (kg/m).
pub const MASS_PER_LENGTH: Range = Range {
    lo: 1e-5,
    hi: 1e4,
    unit: "kg/m",
    reason: "1e-5 kg/m is a steel wire 0.04 mm thick; the heaviest dragline chain weighs under \
             1 t/m",
    zero_off: false,
};

/// `ropes.<name>.ea_static` (N): axial stiffness.
pub const EA_STATIC: Range = Range {
    lo: 1.0,
    hi: 1e11,
    unit: "N",
    reason: "below 1 N a rope doubles its length under 100 g; 1e11 N is a solid steel bar \
             0.7 m across, a dragline's 130 mm rope is about 1e9 N",
    zero_off: false,
};

/// `ropes.<name>.ea_dynamic_arm` (N): the Maxwell arm's stiffness, 0 for none.
pub const EA_DYNAMIC_ARM: Range = Range {
    lo: 0.0,
    hi: 1e11,
    unit: "N",
    reason: "0 is a purely elastic rope; as ea_static above",
    zero_off: false,
};

/// `ropes.<name>.rated_load` (N): the largest tension a segment is rated to carry.
pub const RATED_LOAD: Range = Range {
    lo: 1e-3,
    hi: 1e9,
    unit: "N",
    reason: "1 mN is a sewing thread's working load; a dragline's hoist rope is rated near \
             1e7 N, 1e9 N is past any rope",
    zero_off: false,
};

/// `tight_line_warn_margin` (m): the margin to a rated load below which the node warns.
pub const TIGHT_LINE_WARN_MARGIN: Range = Range {
    lo: 1e-3,
    hi: 100.0,
    unit: "m",
    reason: "0 switches the warning off; below 1 mm the warning comes only at the rating \
             itself; 100 m is longer than any dragline's rope travel",
    zero_off: true,
};

/// `limits.tight_line_load_factor`: largest segment load over the rig weight past which the
/// rig counts as tight-lined.
pub const TIGHT_LINE_FACTOR: Range = Range {
    lo: 1.0,
    hi: 1e4,
    unit: "(times the rig weight)",
    reason: "below 1 a hanging rig would always be tight-lined; 1e4 never is",
    zero_off: false,
};

/// `measurements.<name>.sigma` and `--sigma` (N): 1σ of a measured rope tension.
pub const TENSION_SIGMA: Range = Range {
    lo: 1e-9,
    hi: 1e9,
    unit: "N",
    reason: "a tension's standard deviation must be positive; 1e9 N is past any rope",
    zero_off: false,
};

/// `ropes.<name>.relaxation_time` (s): the Maxwell arm's time constant.
pub const RELAXATION_TIME: Range = Range {
    lo: 1e-6,
    hi: 1e3,
    unit: "s",
    reason: "under 1 µs is below the smallest RK4 step; a rope relaxing over more than \
             a quarter of an hour is not visco-elastic on a settle's scale",
    zero_off: false,
};

/// The artificial loads' `damping_rate`, `crossing_damping_rate` and their angular twins (1/s).
pub const DAMPING_RATE: Range = Range {
    lo: 0.0,
    hi: 1e4,
    unit: "1/s",
    reason: "the paper's are under 100/s; past 1e4/s the damping alone would need a step \
             under 0.3 ms",
    zero_off: false,
};

/// The artificial loads' `force_factor` (kg/m) and `moment_factor` (kg*m^2).
pub const DAMPING_FACTOR: Range = Range {
    lo: 0.0,
    hi: 1e6,
    unit: "(kg/m or kg*m^2)",
    reason: "the paper's are under 20; a million times that is past any rig",
    zero_off: false,
};

/// The artificial loads' `min_`/`max_force` (N) and `min_`/`max_moment` (N*m); a missing
/// maximum means no cap.
pub const DAMPING_CAP: Range = Range {
    lo: 0.0,
    hi: 1e9,
    unit: "(N or N*m)",
    reason: "1e9 N is a hundred times the weight of the largest dragline",
    zero_off: false,
};

/// The artificial loads' `crossing_time` and `time_factor.ramp_up`/`ramp_down` (s).
pub const DAMPING_TIME: Range = Range {
    lo: 0.0,
    hi: 60.0,
    unit: "s",
    reason: "a settle rests within a minute of simulated time",
    zero_off: false,
};

/// Smallest RK4 step a rig may force (s): a rig whose stiffest element needs a smaller step
/// is refused, naming the element, rather than stepping for hours. The reference rig steps
/// at about 30 µs.
pub const MIN_TIME_STEP_S: f64 = 1e-6;

/// Every range with the key it is known by (rig file key, node parameter, flag).
pub const ALL: &[(&str, Range)] = &[
    ("settle.rest_speed", REST_SPEED),
    ("settle.rest_angular_rate", REST_ANGULAR_RATE),
    ("settle.rest_force_residual", REST_FORCE_RESIDUAL),
    ("settle.rest_hold", REST_HOLD),
    ("settle.max_time", MAX_TIME),
    ("settle.max_wall (node), settle --max-wall", MAX_WALL),
    ("settle.reel_speed", REEL_SPEED),
    ("settle.swing_speed", SWING_SPEED),
    ("settle.time_step_safety", TIME_STEP_SAFETY),
    ("transient_rate, tf_rate", RATE),
    ("replay --rate", PLAY_RATE),
    ("replay --delay, --linger", PLAY_WAIT),
    ("replay --position-tol", REPLAY_POSITION_TOL),
    ("replay --carry-tol", REPLAY_CARRY_TOL),
    ("replay --tension-rel", REPLAY_TENSION_REL),
    ("replay --tension-abs", REPLAY_TENSION_ABS),
    ("maneuver --sample", MANEUVER_SAMPLE),
    ("calibrate --sigma-position", SIGMA_POSITION),
    ("calibrate --sigma-angle", SIGMA_ANGLE),
    ("gravity", GRAVITY),
    ("bodies.*.mass", BODY_MASS),
    ("bodies.*.inertia (each principal moment)", INERTIA),
    (
        "machine.*, bodies.*.cg, bodies.*.points.*, payload.cg, limits.ground_z",
        COORDINATE,
    ),
    (
        "machine.hoist_reel_offset, machine.drag_reel_offset",
        REEL_OFFSET,
    ),
    (
        "ropes.*.length, limits.hoist_length, limits.drag_length",
        ROPE_LENGTH,
    ),
    ("limits.boom_azimuth", AZIMUTH_LIMIT),
    ("limits.min_hoist_tension_fraction", FRACTION),
    ("limits.max_payload, payload.mass", PAYLOAD_MASS),
    ("limits.tight_line_load_factor", TIGHT_LINE_FACTOR),
    ("measurements.*.sigma, --sigma", TENSION_SIGMA),
    ("ropes.*.mass_per_length", MASS_PER_LENGTH),
    ("ropes.*.ea_static", EA_STATIC),
    ("ropes.*.rated_load", RATED_LOAD),
    ("ropes.*.ea_dynamic_arm", EA_DYNAMIC_ARM),
    ("ropes.*.relaxation_time", RELAXATION_TIME),
    ("artificial_loads_*.*.*damping_rate", DAMPING_RATE),
    (
        "artificial_loads_*.*.force_factor, moment_factor",
        DAMPING_FACTOR,
    ),
    ("artificial_loads_*.*.min_*, max_*", DAMPING_CAP),
    (
        "artificial_loads_*.*.*crossing_time, time_factor.ramp_*",
        DAMPING_TIME,
    ),
];

/// The ranges as a Markdown table (docs/rig.md carries it; a test keeps the two equal).
pub fn markdown_table() -> String {
    let mut t = String::from("| value | range | unit | why |\n|---|---|---|---|\n");
    for (key, r) in ALL {
        t += &format!("| `{key}` | {} | {} | {} |\n", r.bounds(), r.unit, r.reason);
    }
    t
}

/// Most RK4 steps one settle may take (26 times the reference rig's cold settle from slack,
/// about four minutes of wall time): past it the settle stops, reported over budget, however
/// much simulated time `max_time` leaves.
pub const MAX_STEPS: u64 = 5_000_000;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::reference_rig;

    #[test]
    fn the_manual_lists_every_range_as_the_code_has_it() {
        let doc = include_str!("../docs/rig.md");
        assert!(
            doc.contains(&markdown_table()),
            "docs/rig.md lacks the table; put this in it:\n{}",
            markdown_table()
        );
    }

    #[test]
    fn the_reference_rig_keeps_every_range() {
        assert_eq!(reference_rig().settle.check(), Ok(()));
    }

    #[test]
    fn extreme_and_non_numbers_are_refused_and_printed_short() {
        for v in [5e-324, 1e308, f64::NAN, f64::INFINITY, -1.0, 0.0] {
            let e = REEL_SPEED.check(v).expect_err("out of range").to_string();
            assert!(e.len() < 260, "{e}");
            assert!(e.contains("m/s") && e.contains("[0.001, 10]"), "{e}");
        }
        assert!(REEL_SPEED
            .check(1e308)
            .expect_err("above the range")
            .to_string()
            .starts_with("1e308 m/s"));
        assert_eq!(REEL_SPEED.check(0.1524), Ok(0.1524));
    }

    #[test]
    fn a_rate_is_zero_or_in_its_range() {
        assert!(RATE.contains(0.0) && RATE.contains(20.0) && RATE.contains(0.01));
        assert!(!RATE.contains(5e-324) && !RATE.contains(-0.0 - 1.0) && !RATE.contains(2000.0));
        let e = RATE.check(5e-324).expect_err("below the range").to_string();
        assert!(
            e.starts_with("5e-324 Hz is outside 0 or [0.01, 1000] Hz"),
            "{e}"
        );
    }

    #[test]
    fn numbers_show_plain_in_the_middle_and_as_exponents_at_the_ends() {
        assert_eq!(show(0.1524), "0.1524");
        assert_eq!(show(5e-324), "5e-324");
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(1e-6), "1e-6");
        assert_eq!(show(0.0), "0");
    }
}
