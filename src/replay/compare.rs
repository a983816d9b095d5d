//! Does a replayed equilibrium match a recorded one? Plain data in, a verdict out: bucket
//! position, carry angle and segment tensions, each within a stated tolerance.

use serde::Serialize;

use crate::model::Pose;

/// How close a replayed equilibrium must be to the recorded one.
///
/// The defaults follow from the rest criterion the node settles to (docs/model.md §7, the rig's
/// `settle` section: speeds below 1e-4 m/s, angular rates below 1e-3 rad/s, net forces below
/// 1e-6 of the rig weight, held 0.1 s). Two settles that reach that criterion along different
/// paths (a command superseded mid-settle) may still differ by the motion left inside it: a
/// residual swing of the slowest pendulum mode (about 2.6 rad/s) at the speed bound has an
/// amplitude of 1e-4 / 2.6 = 0.04 mm, so 0.1 mm; the same 0.04 mm between the bucket's
/// trunnions and drag hitches (0.29 m apart on the reference rig) tilts it 0.008°, so 0.01°; the
/// force bound (1e-6 of the 77 N rig weight on any mass) is far below 1e-4 of a segment's
/// tension (0.3 mN on the lightest taut chain), so 1e-4 relative, with a floor of 1 mN for nearly
/// slack segments. Measured: a command superseded after 0.6 s lands 1.4e-10 m and 1.7e-8° from
/// the direct settle (`tests/cli_replay.rs`); a replay
/// along the node's own path reproduces the equilibrium exactly (deviation 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerances {
    /// Largest distance between the bucket reference points, m.
    pub position_m: f64,
    /// Largest carry-angle difference, rad.
    pub carry_angle_rad: f64,
    /// Largest tension difference as a fraction of the recorded tension.
    pub tension_rel: f64,
    /// Tension differences up to this are accepted whatever the tension, N.
    pub tension_abs_n: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            position_m: DEFAULT_POSITION_M,
            carry_angle_rad: DEFAULT_CARRY_ANGLE_DEG.to_radians(),
            tension_rel: DEFAULT_TENSION_REL,
            tension_abs_n: DEFAULT_TENSION_ABS_N,
        }
    }
}

/// Default position tolerance, m (0.1 mm).
pub const DEFAULT_POSITION_M: f64 = 1e-4;
/// Default carry-angle tolerance, degrees.
pub const DEFAULT_CARRY_ANGLE_DEG: f64 = 0.01;
/// Default relative tension tolerance.
pub const DEFAULT_TENSION_REL: f64 = 1e-4;
/// Default absolute tension floor, N.
pub const DEFAULT_TENSION_ABS_N: f64 = 1e-3;

impl Tolerances {
    /// The tension tolerance for a recorded tension `t_n`, N.
    pub fn tension_n(&self, t_n: f64) -> f64 {
        (self.tension_rel * t_n.abs()).max(self.tension_abs_n)
    }
}

/// What the bag says about one equilibrium, by source topic (values in SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct RecordedValues {
    /// Bucket reference point from `state`, m.
    pub state_position_m: Option<[f64; 3]>,
    /// Bucket reference point from `bucket_pose`, m.
    pub pose_position_m: Option<[f64; 3]>,
    /// Carry angle from `state`, rad.
    pub state_carry_angle_rad: Option<f64>,
    /// Carry angle from `carry_angle`, rad.
    pub topic_carry_angle_rad: Option<f64>,
    /// `state.segments`: ROS segment name, start, end and largest tension, N.
    pub state_segments: Vec<RecordedSegment>,
    /// `tension/<segment>`: ROS segment name and largest tension, N.
    pub topic_tensions: Vec<(String, f64)>,
}

/// One segment's tensions from `state`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordedSegment {
    /// ROS name (`left_drag_chain`, ...).
    pub name: String,
    /// First element, N.
    pub tension_start_n: f64,
    /// Last element, N.
    pub tension_end_n: f64,
    /// Largest element, N.
    pub tension_max_n: f64,
}

/// One quantity compared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// What (`state.carry_angle`, `tension/hoist_rope`, `state.segments[dump_rope].tension_end`).
    pub quantity: String,
    /// The recorded value (one number; x, y, z for a point).
    pub recorded: Vec<f64>,
    /// The replayed value, likewise.
    pub replayed: Vec<f64>,
    /// |difference| (for a position, the distance), in the quantity's unit.
    pub deviation: f64,
    /// The tolerance applied, same unit.
    pub tolerance: f64,
    /// Unit of the three numbers above (`m`, `deg`, `N`).
    pub unit: &'static str,
    /// Within tolerance.
    pub ok: bool,
}

/// The verdict on one equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Every quantity checked.
    pub checks: Vec<Check>,
    /// Largest bucket position deviation, m.
    pub max_position_m: f64,
    /// Largest carry-angle deviation, degrees.
    pub max_carry_angle_deg: f64,
    /// Largest tension deviation relative to the recorded tension (floor: the absolute
    /// tolerance), dimensionless.
    pub max_tension_rel: f64,
    /// Segments named in the bag that the replayed rig lacks (a mismatch each).
    pub missing_segments: Vec<String>,
}

impl Comparison {
    /// Every check passed and no segment is missing.
    pub fn matches(&self) -> bool {
        self.missing_segments.is_empty() && self.checks.iter().all(|c| c.ok)
    }

    /// The checks that failed.
    pub fn failures(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.ok)
    }
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// `deviation <= tolerance`, false for NaN (a NaN in a bag never matches).
fn within(deviation: f64, tolerance: f64) -> bool {
    deviation <= tolerance
}

/// Compares the recorded values with a replayed pose (segments matched by name: the rig's
/// names are the names the node publishes, see `rig::names`).
pub fn compare(recorded: &RecordedValues, replayed: &Pose, tol: &Tolerances) -> Comparison {
    let mut out = Comparison {
        checks: Vec::new(),
        max_position_m: 0.0,
        max_carry_angle_deg: 0.0,
        max_tension_rel: 0.0,
        missing_segments: Vec::new(),
    };
    let here = replayed.bucket_or_nan().reference_point_m;
    for (quantity, p) in [
        ("state.bucket_pose.position", recorded.state_position_m),
        ("bucket_pose.position", recorded.pose_position_m),
    ] {
        if let Some(p) = p {
            let d = distance(&p, &here);
            out.max_position_m = nan_max(out.max_position_m, d);
            out.checks.push(Check {
                quantity: quantity.into(),
                recorded: p.to_vec(),
                replayed: here.to_vec(),
                deviation: d,
                tolerance: tol.position_m,
                unit: "m",
                ok: within(d, tol.position_m),
            });
        }
    }
    for (quantity, a) in [
        ("state.carry_angle", recorded.state_carry_angle_rad),
        ("carry_angle", recorded.topic_carry_angle_rad),
    ] {
        if let Some(a) = a {
            let d = (a - replayed.carry_or_nan_rad()).abs().to_degrees();
            out.max_carry_angle_deg = nan_max(out.max_carry_angle_deg, d);
            out.checks.push(Check {
                quantity: quantity.into(),
                recorded: vec![a.to_degrees()],
                replayed: vec![replayed.carry_or_nan_deg()],
                deviation: d,
                tolerance: tol.carry_angle_rad.to_degrees(),
                unit: "deg",
                ok: within(d, tol.carry_angle_rad.to_degrees()),
            });
        }
    }
    let find = |name: &str| replayed.segments.iter().find(|s| s.name == name);
    let tension = |out: &mut Comparison, quantity: String, rec: f64, rep: f64| {
        let d = (rec - rep).abs();
        let t = tol.tension_n(rec);
        out.max_tension_rel = nan_max(out.max_tension_rel, d / t * tol.tension_rel);
        out.checks.push(Check {
            quantity,
            recorded: vec![rec],
            replayed: vec![rep],
            deviation: d,
            tolerance: t,
            unit: "N",
            ok: within(d, t),
        });
    };
    for s in &recorded.state_segments {
        let Some(r) = find(&s.name) else {
            out.missing_segments.push(s.name.clone());
            continue;
        };
        for (field, rec, rep) in [
            ("tension_start", s.tension_start_n, r.tension_start_n),
            ("tension_end", s.tension_end_n, r.tension_end_n),
            ("tension_max", s.tension_max_n, r.tension_max_n),
        ] {
            tension(
                &mut out,
                format!("state.segments[{}].{field}", s.name),
                rec,
                rep,
            );
        }
    }
    for (name, rec) in &recorded.topic_tensions {
        match find(name) {
            Some(r) => tension(&mut out, format!("tension/{name}"), *rec, r.tension_max_n),
            None => {
                if !out.missing_segments.contains(name) {
                    out.missing_segments.push(name.clone());
                }
            }
        }
    }
    out
}

/// The larger of two deviations, NaN winning (a NaN deviation must show).
fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settle::Simulator;

    fn pose() -> Pose {
        let rig = crate::rig::reference_rig();
        let cmd = crate::settle::maneuver::paper_start();
        let mut sim = Simulator::with_preset_name(rig, None, &cmd).expect("sim");
        // Not an equilibrium: the comparison only needs numbers.
        sim.run_for(0.002);
        sim.pose()
    }

    fn recorded_from(p: &Pose) -> RecordedValues {
        RecordedValues {
            state_position_m: Some(p.bucket_or_nan().reference_point_m),
            pose_position_m: Some(p.bucket_or_nan().reference_point_m),
            state_carry_angle_rad: p.carry_angle_rad,
            topic_carry_angle_rad: p.carry_angle_rad,
            state_segments: p
                .segments
                .iter()
                .map(|s| RecordedSegment {
                    name: s.name.clone(),
                    tension_start_n: s.tension_start_n,
                    tension_end_n: s.tension_end_n,
                    tension_max_n: s.tension_max_n,
                })
                .collect(),
            topic_tensions: p
                .segments
                .iter()
                .map(|s| (s.name.clone(), s.tension_max_n))
                .collect(),
        }
    }

    #[test]
    fn identical_values_match_with_zero_deviation() {
        let p = pose();
        let c = compare(&recorded_from(&p), &p, &Tolerances::default());
        assert!(c.matches(), "{:?}", c.failures().collect::<Vec<_>>());
        assert_eq!(c.checks.len(), 2 + 2 + 9 * 3 + 9);
        assert_eq!(c.max_position_m, 0.0);
        assert_eq!(c.max_carry_angle_deg, 0.0);
        assert_eq!(c.max_tension_rel, 0.0);
    }

    #[test]
    fn each_quantity_fails_just_past_its_tolerance() {
        let p = pose();
        let tol = Tolerances::default();
        let base = recorded_from(&p);

        let mut r = base.clone();
        let mut q = p.bucket_or_nan().reference_point_m;
        q[0] += 1.01 * tol.position_m;
        r.pose_position_m = Some(q);
        let c = compare(&r, &p, &tol);
        let bad: Vec<&str> = c.failures().map(|x| x.quantity.as_str()).collect();
        assert_eq!(bad, ["bucket_pose.position"]);

        let mut r = base.clone();
        r.topic_carry_angle_rad = Some(p.carry_or_nan_rad() + 0.99 * tol.carry_angle_rad);
        assert!(compare(&r, &p, &tol).matches());
        r.topic_carry_angle_rad = Some(p.carry_or_nan_rad() + 1.01 * tol.carry_angle_rad);
        let c = compare(&r, &p, &tol);
        assert_eq!(
            c.failures()
                .map(|x| x.quantity.as_str())
                .collect::<Vec<_>>(),
            ["carry_angle"]
        );

        let mut r = base.clone();
        let t = r.topic_tensions[0].1;
        r.topic_tensions[0].1 = t + 1.01 * tol.tension_n(t);
        let c = compare(&r, &p, &tol);
        assert_eq!(c.failures().count(), 1);
        assert!(c.max_tension_rel > tol.tension_rel);

        let mut r = base;
        r.state_carry_angle_rad = Some(f64::NAN);
        let c = compare(&r, &p, &tol);
        assert!(!c.matches(), "NaN never matches");
        assert!(c.max_carry_angle_deg.is_nan());
    }

    #[test]
    fn a_segment_the_rig_lacks_is_a_mismatch() {
        let p = pose();
        let mut r = recorded_from(&p);
        r.topic_tensions.push(("tail_rope".into(), 1.0));
        let c = compare(&r, &p, &Tolerances::default());
        assert!(!c.matches());
        assert_eq!(c.missing_segments, ["tail_rope"]);
    }

    #[test]
    fn the_tension_floor_covers_slack_segments() {
        let tol = Tolerances::default();
        assert_eq!(tol.tension_n(0.0), DEFAULT_TENSION_ABS_N);
        assert_eq!(tol.tension_n(-80.0), 80.0 * DEFAULT_TENSION_REL);
    }
}
