//! The artificial-load time factor f_T (docs/model.md §6, paper Figure 5) and the rest check (§7).
//!
//! f_T sits at the preset's `while_moving` value while the ropes reel, rises smoothly to 1 once
//! they hold, stays at 1 until the state has been quiet for a moment (or, with a dry-friction
//! floor, until nothing has moved for a moment: the state is stuck), falls to 0 along the
//! preset's ramp shape, and only then is the state checked for rest. If it is not at rest
//! within a short while, f_T is raised again. The `tracking` shape skips the wait at 1: f_T
//! follows the force residual down (see [`TRACKING_GAIN`]).

use crate::model::Motion;
use crate::rig::{ArtificialPreset, RampShape, SettleSpec};
use serde::Serialize;

/// Where the settle is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "phase")]
pub enum Phase {
    /// The ropes are reeling.
    Moving,
    RampUp {
        t0_s: f64,
        from: f64,
    },
    Damping {
        t0_s: f64,
    },
    RampDown {
        t0_s: f64,
    },
    /// f_T = 0, checking rest since `t0_s`.
    Check {
        t0_s: f64,
    },
    /// At rest: accepted at `t_s`.
    Rest {
        t_s: f64,
    },
}

/// Longest time f_T stays at 1 waiting for quiet before it is lowered anyway (s).
pub const MAX_DAMPING_S: f64 = 4.0;
/// Longest time the check may run with f_T = 0 before f_T is raised again (s). Short: with no
/// artificial load nothing decays but the ropes' own damping, so waiting rarely helps.
pub const MAX_CHECK_S: f64 = 0.1;
/// How long the state must stay quiet (at half the tolerances) with f_T = 1 before f_T is
/// lowered (s): one quiet instant can be a dip of a faster oscillation.
pub const CALM_S: f64 = 0.05;
/// Where the exponential ramp down ends before f_T is set to 0: a floor of 2e-3 of the weight
/// (Table 3 on the bucket) is then 2e-7 of it, under the rest criterion's 1e-6.
pub const EXPONENTIAL_RAMP_END: f64 = 1e-4;
/// With a dry-friction floor, how long nothing may move before f_T is lowered (s).
pub const STUCK_S: f64 = 0.2;
/// Tracking shape: the largest floor (f_T·min over every member) is held at this fraction of
/// the recent peak residual. Under 1, so no floor can hold the state where the residual peaks
/// (dry friction that sticks leaves the mass off its equilibrium by up to the floor, 2e-3 of
/// the weight with Table 3, and lets it go later as an undamped swing); near 1, so each swing
/// is braked hard as it passes. 0.6-0.8 all work on the paper's moves (0.7 chosen).
pub const TRACKING_GAIN: f64 = 0.7;
/// Tracking shape: decay time of the residual's peak hold (s). The residual of a swing passes
/// through zero twice a period; the hold keeps f_T from following it down there. 0.6 s on the
/// reference rig's slowest swing (about 1.6 s period): 0.3 s lets f_T drop at each zero,
/// 1 s keeps it up long after the swing has decayed.
pub const TRACKING_PEAK_S: f64 = 0.6;
/// Tracking shape: f_T is set to 0 once the largest floor is under this fraction of the rest
/// residual tolerance, too weak to hold anything the rest check would see.
pub const TRACKING_END: f64 = 0.5;

/// The f_T controller.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeFactor {
    pub phase: Phase,
    pub f_t: f64,
    quiet_since_s: Option<f64>,
    ramp_up_s: f64,
    ramp_down_s: f64,
    while_moving: f64,
    /// Whether the preset applies any artificial load at all.
    active: bool,
    /// Whether any load has a dry-friction floor (`min` > 0), so the state can stick.
    floored: bool,
    still_since_s: Option<f64>,
    calm_since_s: Option<f64>,
    ramp_down_shape: RampShape,
    /// Largest dry-friction floor on any force of the preset (N).
    floor_n: f64,
    /// Tracking shape: peak hold of the force residual and the time it was last updated (s).
    peak_residual: f64,
    peak_t_s: f64,
}

/// C¹ smooth step from 0 to 1 over x ∈ [0, 1].
fn smooth(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Whether `cond` has held since `*since` for at least `hold_s` at time `t` (s); restarts the
/// clock when it does not hold.
fn held(since: &mut Option<f64>, cond: bool, t: f64, hold_s: f64) -> bool {
    if cond {
        t - *since.get_or_insert(t) >= hold_s
    } else {
        *since = None;
        false
    }
}

impl TimeFactor {
    pub fn new(preset: &ArtificialPreset) -> TimeFactor {
        let active =
            preset.ropes.iter().chain(&preset.bodies).any(|m| {
                m.force != crate::rig::LoadLaw::NONE || m.moment != crate::rig::LoadLaw::NONE
            });
        TimeFactor {
            phase: Phase::Moving,
            f_t: if active { preset.while_moving } else { 0.0 },
            quiet_since_s: None,
            ramp_up_s: preset.ramp_up_s,
            ramp_down_s: preset.ramp_down_s,
            while_moving: preset.while_moving,
            active,
            floored: preset
                .ropes
                .iter()
                .chain(&preset.bodies)
                .any(|m| m.force.min > 0.0 || m.moment.min > 0.0),
            still_since_s: None,
            calm_since_s: None,
            ramp_down_shape: preset.ramp_down_shape,
            floor_n: preset.largest_force_floor_n(),
            peak_residual: 0.0,
            peak_t_s: 0.0,
        }
    }

    /// Restart for a new command.
    pub fn restart(&mut self) {
        self.phase = Phase::Moving;
        self.quiet_since_s = None;
    }

    /// Whether every speed and angular rate is below the rest tolerances scaled by `k`.
    fn still(m: &Motion, spec: &SettleSpec, k: f64) -> bool {
        m.max_speed_m_s < k * spec.rest_speed_m_s
            && m.max_angular_rate_rad_s < k * spec.rest_angular_rate_rad_s
    }

    /// Whether `m` meets the rest tolerances, scaled by `k`. The residual bound holds for every
    /// mass and for their sum, so an accepted state also balances globally to the same bound.
    pub(crate) fn quiet(m: &Motion, spec: &SettleSpec, k: f64) -> bool {
        Self::still(m, spec, k)
            && m.force_residual < k * spec.rest_force_residual
            && m.net_force_residual < k * spec.rest_force_residual
    }

    /// Tracking f_T at time `t` (s) for motion `m` of a rig weighing `weight_n` (N): the
    /// largest floor at [`TRACKING_GAIN`] of the residual's peak hold, at most 1. `None` once
    /// that floor is under [`TRACKING_END`] of the rest tolerance.
    fn tracking(&mut self, t: f64, m: &Motion, spec: &SettleSpec, weight_n: f64) -> Option<f64> {
        let decay = (-(t - self.peak_t_s) / TRACKING_PEAK_S).exp();
        self.peak_residual = m.force_residual.max(self.peak_residual * decay);
        self.peak_t_s = t;
        // The floor that follows, relative to the weight like the residual.
        let floor = TRACKING_GAIN * self.peak_residual;
        let f_t = (floor * weight_n / self.floor_n).min(1.0);
        (f_t * self.floor_n / weight_n >= TRACKING_END * spec.rest_force_residual).then_some(f_t)
    }

    /// Update with the state at time `t` (its motion; the rig weighs `weight_n`, N) and return
    /// f_T for the next step.
    pub fn update(
        &mut self,
        t: f64,
        moving: bool,
        m: &Motion,
        spec: &SettleSpec,
        weight_n: f64,
    ) -> f64 {
        if moving {
            self.phase = Phase::Moving;
            self.quiet_since_s = None;
            self.f_t = if self.active { self.while_moving } else { 0.0 };
            return self.f_t;
        }
        loop {
            let next = match self.phase {
                Phase::Moving if self.active => Phase::RampUp {
                    t0_s: t,
                    from: self.while_moving,
                },
                Phase::Moving => Phase::Check { t0_s: t },
                Phase::RampUp { t0_s, from } => {
                    let x = if self.ramp_up_s > 0.0 {
                        (t - t0_s) / self.ramp_up_s
                    } else {
                        1.0
                    };
                    self.f_t = from + (1.0 - from) * smooth(x);
                    if x < 1.0 {
                        return self.f_t;
                    }
                    // Fresh clocks: a damping phase cut short by a new command must not leave
                    // its calm or still time to the next one.
                    self.calm_since_s = None;
                    self.still_since_s = None;
                    if self.ramp_down_shape == RampShape::Tracking {
                        self.peak_residual = 0.0;
                        self.peak_t_s = t;
                        Phase::RampDown { t0_s: t }
                    } else {
                        Phase::Damping { t0_s: t }
                    }
                }
                Phase::Damping { t0_s } => {
                    self.f_t = 1.0;
                    // Calm: quiet for CALM_S. Stuck: with a dry-friction floor, nothing has
                    // moved for STUCK_S, so more damping cannot help; lowering f_T lets go.
                    let calm = held(&mut self.calm_since_s, Self::quiet(m, spec, 0.5), t, CALM_S);
                    let stuck = held(
                        &mut self.still_since_s,
                        self.floored && Self::still(m, spec, 0.5),
                        t,
                        STUCK_S,
                    );
                    if !calm && !stuck && t - t0_s < MAX_DAMPING_S {
                        return self.f_t;
                    }
                    Phase::RampDown { t0_s: t }
                }
                Phase::RampDown { t0_s } => {
                    let x = if self.ramp_down_s > 0.0 {
                        (t - t0_s) / self.ramp_down_s
                    } else {
                        1.0
                    };
                    let next = match self.ramp_down_shape {
                        RampShape::Smooth => (x < 1.0).then(|| 1.0 - smooth(x)),
                        RampShape::Exponential => {
                            (x < 1.0).then(|| EXPONENTIAL_RAMP_END.powf(x.max(0.0)))
                        }
                        RampShape::Tracking => {
                            self.tracking(t, m, spec, weight_n).filter(|_| x < 1.0)
                        }
                    };
                    if let Some(f_t) = next {
                        self.f_t = f_t;
                        return f_t;
                    }
                    self.f_t = 0.0;
                    self.quiet_since_s = None;
                    Phase::Check { t0_s: t }
                }
                Phase::Check { t0_s } => {
                    self.f_t = 0.0;
                    let quiet = Self::quiet(m, spec, 1.0);
                    if held(&mut self.quiet_since_s, quiet, t, spec.rest_hold_s) {
                        Phase::Rest { t_s: t }
                    } else if !quiet && self.active && t - t0_s > MAX_CHECK_S {
                        Phase::RampUp { t0_s: t, from: 0.0 }
                    } else {
                        return 0.0;
                    }
                }
                Phase::Rest { .. } => {
                    self.f_t = 0.0;
                    if !Self::quiet(m, spec, 1.0) {
                        self.quiet_since_s = None;
                        Phase::Check { t0_s: t }
                    } else {
                        return 0.0;
                    }
                }
            };
            self.phase = next;
            if let Phase::Rest { .. } = next {
                return 0.0;
            }
        }
    }

    /// Go straight to the rest check with f_T = 0 (a state from a static solve).
    pub fn check_now(&mut self, t: f64) {
        self.phase = Phase::Check { t0_s: t };
        self.quiet_since_s = None;
        self.f_t = 0.0;
    }

    /// Accept the state as at rest now, with f_T = 0 (a static solution that passed the rest
    /// certificate, docs/model.md §11).
    pub fn accept(&mut self, t: f64) {
        self.phase = Phase::Rest { t_s: t };
        self.quiet_since_s = Some(t);
        self.f_t = 0.0;
    }

    /// Whether the state has been accepted as at rest.
    pub fn at_rest(&self) -> bool {
        matches!(self.phase, Phase::Rest { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::reference_rig;

    fn motion(speed: f64) -> Motion {
        Motion {
            max_speed_m_s: speed,
            ..Motion::default()
        }
    }

    /// A damping phase cut short by a new command while the state was quiet must not hand its
    /// quiet time to the next damping phase: one quiet instant there is not CALM_S of calm.
    #[test]
    fn a_new_command_restarts_the_calm_clock() {
        let rig = reference_rig();
        let preset = rig.preset("project").expect("project preset").clone();
        let spec = rig.settle;
        let mut tf = TimeFactor::new(&preset);
        let (quiet, busy) = (motion(0.0), motion(1.0));
        let step = 0.01;
        let mut t = 0.0;
        // Through the ramp up into damping, then quiet for 0.03 s (< CALM_S).
        while !matches!(tf.phase, Phase::Damping { .. }) {
            tf.update(t, false, &busy, &spec, 1.0);
            t += step;
        }
        for _ in 0..3 {
            tf.update(t, false, &quiet, &spec, 1.0);
            t += step;
        }
        assert!(matches!(tf.phase, Phase::Damping { .. }), "{:?}", tf.phase);
        // A new command (a small one: quiet again as soon as the ropes hold): reeling, then
        // the next ramp up; the update that enters damping is its first quiet instant, which
        // does not end it.
        tf.restart();
        tf.update(t, true, &busy, &spec, 1.0);
        t += 1.0;
        while matches!(tf.phase, Phase::Moving | Phase::RampUp { .. }) {
            tf.update(t, false, &quiet, &spec, 1.0);
            t += step;
        }
        assert!(matches!(tf.phase, Phase::Damping { .. }), "{:?}", tf.phase);
        // CALM_S of quiet does.
        let t_end = t + CALM_S + 1e-9;
        while t < t_end {
            t += step;
            tf.update(t, false, &quiet, &spec, 1.0);
        }
        assert!(!matches!(tf.phase, Phase::Damping { .. }), "{:?}", tf.phase);
    }

    /// The tracking release: straight from the ramp up to following the residual, the largest
    /// floor at TRACKING_GAIN of the peak-held residual (f_T at most 1), the peak decaying over
    /// TRACKING_PEAK_S (so a residual passing through zero does not drop f_T), and f_T cut to 0
    /// once the floor is under TRACKING_END of the rest tolerance, then the rest check.
    #[test]
    fn tracking_follows_the_peak_residual_down_to_zero() {
        let rig = reference_rig();
        let preset = rig.preset("paper").expect("paper preset").clone();
        assert_eq!(preset.ramp_down_shape, RampShape::Tracking);
        let spec = rig.settle;
        let weight = 200.0; // N
        let step = 0.01;
        let residual = |r: f64| Motion {
            max_speed_m_s: 1.0,
            force_residual: r,
            ..Motion::default()
        };
        // Through the ramp up at a steady residual `r`: the time and f_T on entering the
        // release.
        let enter = |tf: &mut TimeFactor, r: f64| {
            let mut t = 0.0;
            let mut f = tf.update(t, true, &residual(r), &spec, weight);
            while matches!(tf.phase, Phase::Moving | Phase::RampUp { .. }) {
                t += step;
                f = tf.update(t, false, &residual(r), &spec, weight);
            }
            assert!(matches!(tf.phase, Phase::RampDown { .. }), "{:?}", tf.phase);
            (t, f)
        };
        // A residual whose floor needs more than f_T = 1: f_T stays at 1.
        let mut tf = TimeFactor::new(&preset);
        let floor = tf.floor_n;
        assert!(floor > 0.0);
        assert_eq!(enter(&mut tf, 1.0).1, 1.0);
        // A small residual r0: f_T = GAIN·r0·W / floor at once.
        let mut tf = TimeFactor::new(&preset);
        let r0 = 0.2 * floor / weight;
        let (mut t, f0) = enter(&mut tf, r0);
        assert!(
            (f0 - TRACKING_GAIN * r0 * weight / floor).abs() < 1e-12,
            "{f0}"
        );
        // The residual through zero: f_T follows the decaying peak, not the residual.
        t += 0.1;
        let f1 = tf.update(t, false, &residual(0.0), &spec, weight);
        let expected = f0 * (-0.1 / TRACKING_PEAK_S).exp();
        assert!((f1 - expected).abs() < 1e-12, "{f1} vs {expected}");
        // Quiet from here: f_T never rises, and is 0 (the rest check) once the floor is
        // under TRACKING_END of the rest tolerance.
        let t1 = t;
        let mut last = f1;
        while matches!(tf.phase, Phase::RampDown { .. }) {
            t += step;
            let f = tf.update(t, false, &motion(0.0), &spec, weight);
            assert!(f <= last, "f_T rose while quiet: {last} then {f}");
            last = f;
        }
        assert_eq!(last, 0.0);
        assert!(matches!(tf.phase, Phase::Check { .. }), "{:?}", tf.phase);
        let f_end = TRACKING_END * spec.rest_force_residual * weight / floor;
        let t_end = t1 + TRACKING_PEAK_S * (f1 / f_end).ln();
        assert!(
            t >= t_end - 1e-9 && t < t_end + step + 1e-9,
            "ended at {t} s, expected {t_end} s"
        );
    }
}
