//! The physically sensible range of every tunable number of a settle (and of the command line's
//! other number flags), each with its unit and the reason for its bounds, in one place. The rig
//! loader (and so `dragline replay`, whose stored rig is untrusted input), the command line's
//! flags and the node's parameters all check against these, so that a value that passes one passes all, and none makes a settle
//! run for hours or report rest where there is none ("finite and > 0" let `reel_speed` =
//! 5e-324 wedge the node, and `--rest-speed 1e308` report a moving rig at rest).

use crate::rig::SettleSpec;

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

/// `settle.max_wall` (s, a node parameter): wall time after which a settle is stopped.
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

/// Smallest RK4 step a rig may force (s): a rig whose stiffest element needs a smaller step
/// is refused, naming the element, rather than stepping for hours. The reference rig steps
/// at about 30 µs.
pub const MIN_TIME_STEP_S: f64 = 1e-6;

/// Every range with the key it is known by (rig file `settle.<key>`, node parameter, flag).
pub const ALL: [(&str, Range); 15] = [
    ("settle.rest_speed", REST_SPEED),
    ("settle.rest_angular_rate", REST_ANGULAR_RATE),
    ("settle.rest_force_residual", REST_FORCE_RESIDUAL),
    ("settle.rest_hold", REST_HOLD),
    ("settle.max_time", MAX_TIME),
    ("settle.max_wall (node)", MAX_WALL),
    ("settle.reel_speed", REEL_SPEED),
    ("settle.swing_speed", SWING_SPEED),
    ("settle.time_step_safety", TIME_STEP_SAFETY),
    ("transient_rate, tf_rate", RATE),
    ("replay --rate", PLAY_RATE),
    ("replay --delay, --linger", PLAY_WAIT),
    ("maneuver --sample", MANEUVER_SAMPLE),
    ("calibrate --sigma-position", SIGMA_POSITION),
    ("calibrate --sigma-angle", SIGMA_ANGLE),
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

impl SettleSpec {
    /// Each field checked against its range; the error names the field (its rig-file key).
    pub fn check(&self) -> Result<(), (&'static str, OutOfRange)> {
        let fields: [(&'static str, f64, Range); 8] = [
            ("rest_speed", self.rest_speed_m_s, REST_SPEED),
            (
                "rest_angular_rate",
                self.rest_angular_rate_rad_s,
                REST_ANGULAR_RATE,
            ),
            (
                "rest_force_residual",
                self.rest_force_residual,
                REST_FORCE_RESIDUAL,
            ),
            ("rest_hold", self.rest_hold_s, REST_HOLD),
            ("max_time", self.max_time_s, MAX_TIME),
            ("reel_speed", self.reel_speed_m_s, REEL_SPEED),
            ("swing_speed", self.swing_speed_rad_s, SWING_SPEED),
            ("time_step_safety", self.time_step_safety, TIME_STEP_SAFETY),
        ];
        for (key, v, range) in fields {
            range.check(v).map_err(|e| (key, e))?;
        }
        Ok(())
    }
}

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
