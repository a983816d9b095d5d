//! Fit parameters: dotted paths into the rig file (the paths the rig loader's errors use), read
//! from and written to a `RigSpec`, with plausibility bounds.
//!
//! Kinds (`<...>` a name from the rig, `c` one of `x`, `y`, `z`):
//! - `machine.<point>.c`: a machine point (`boom_point`, `fairlead`), m
//! - `machine.hoist_reel_offset`, `machine.drag_reel_offset`: reel offsets, m
//! - `bodies.<body>.points.<point>.c`: an attachment point in the body frame, m. A `*` in the
//!   point name ties every matching point to one value (`bodies.bucket.points.trunnion_*.x`);
//!   for `y` the tied points keep their own signs, so a left/right pair stays mirrored.
//! - `bodies.<body>.cg.c`: a body's mass centre in its frame, m
//! - `bodies.<body>.mass`: a body's mass, kg
//! - `ropes.<rope>.length`: the unstretched length of a fixed-length rope or chain, m

use crate::rig::{RigSpec, RopeLength};

/// The kinds of name `--fit` accepts, for error messages.
pub const KINDS: &str = "machine.<point>.{x,y,z} (boom_point, fairlead), \
machine.hoist_reel_offset, machine.drag_reel_offset, \
bodies.<body>.points.<point>.{x,y,z} (`*` in <point> ties matching points, e.g. trunnion_*), \
bodies.<body>.cg.{x,y,z}, bodies.<body>.mass, ropes.<fixed-length rope>.length";

/// How far a coordinate may move from its starting value (m): about half the bucket's size at
/// 1/16 scale, so a fit cannot carry a point off its body.
pub const COORDINATE_RANGE_M: f64 = 0.15;
/// How far a reel offset may move from its starting value (m).
pub const REEL_OFFSET_RANGE_M: f64 = 0.5;
/// A mass or rope length may change by this factor either way.
pub const SCALE_RANGE: f64 = 1.5;

/// What a parameter is in the rig.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    Machine {
        point: usize,
        axis: usize,
    },
    HoistReelOffset,
    DragReelOffset,
    /// Tied body points `(point, sign)`: each point's coordinate is `sign * value`.
    BodyPoints {
        body: usize,
        points: Vec<(usize, f64)>,
        axis: usize,
    },
    BodyCg {
        body: usize,
        axis: usize,
    },
    BodyMass {
        body: usize,
    },
    RopeLength {
        rope: usize,
    },
}

/// One fitted parameter: its name, where it sits, its unit and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub target: Target,
    /// `m` or `kg`.
    pub unit: &'static str,
    /// Bounds of the fit `[lo, hi]` in `unit`: the plausible range below, or the user's own.
    pub bounds: [f64; 2],
    /// Plausible range of this kind of parameter around its starting value (`unit`), the
    /// scale of the identifiability checks whatever the bounds.
    pub plausible: [f64; 2],
    /// Finite-difference step in `unit`.
    pub step: f64,
}

/// Why a parameter name cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--fit `{name}`: {problem}; the names are dotted paths into the rig file: {KINDS}")]
pub struct ParamError {
    pub name: String,
    pub problem: String,
}

fn axis(s: &str) -> Option<usize> {
    ["x", "y", "z"].iter().position(|a| *a == s)
}

fn known<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
}

/// Does `name` match `pattern` (one optional `*` standing for any text)?
fn matches(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == name,
        Some((a, b)) => name.len() >= a.len() + b.len() && name.starts_with(a) && name.ends_with(b),
    }
}

/// Resolve one `--fit` name against the rig.
pub fn resolve(rig: &RigSpec, name: &str) -> Result<Parameter, ParamError> {
    let bad = |problem: String| ParamError {
        name: name.to_string(),
        problem,
    };
    let parts: Vec<&str> = name.split('.').collect();
    let bad_axis = |a: &str| bad(format!("`{a}` is not a coordinate: use x, y or z"));
    let target = match parts.as_slice() {
        ["machine", "hoist_reel_offset"] => Target::HoistReelOffset,
        ["machine", "drag_reel_offset"] => Target::DragReelOffset,
        ["machine", p, a] => {
            let point = rig.machine.points.iter().position(|m| m.name == *p);
            let point = point.ok_or_else(|| {
                bad(format!(
                    "the rig has no machine point `{p}` (known: {})",
                    known(rig.machine.points.iter().map(|m| m.name.as_str()))
                ))
            })?;
            Target::Machine {
                point,
                axis: axis(a).ok_or_else(|| bad_axis(a))?,
            }
        }
        ["bodies", b, rest @ ..] => {
            let body = rig.body_index(b).ok_or_else(|| {
                bad(format!(
                    "the rig has no body `{b}` (known: {})",
                    known(rig.bodies.iter().map(|x| x.name.as_str()))
                ))
            })?;
            body_target(rig, body, rest).map_err(|e| bad(e.to_string()))?
        }
        ["ropes", r, "length"] => {
            let rope = rig.rope_index(r).ok_or_else(|| {
                bad(format!(
                    "the rig has no rope `{r}` (known: {})",
                    known(rig.ropes.iter().map(|x| x.name.as_str()))
                ))
            })?;
            if !matches!(rig.ropes[rope].length, RopeLength::Fixed { .. }) {
                return Err(bad(format!(
                    "`{r}` is reeled: fit machine.hoist_reel_offset or machine.drag_reel_offset instead"
                )));
            }
            Target::RopeLength { rope }
        }
        _ => return Err(bad("not a parameter this command can fit".into())),
    };
    Ok(with_bounds(rig, name, target))
}

/// Why a `bodies.<body>.…` name does not name a parameter of that body.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BodyTargetError {
    /// The last part is not `x`, `y` or `z`.
    #[error("`{axis}` is not a coordinate: use x, y or z")]
    NotCoordinate {
        /// The part as given.
        axis: String,
    },
    /// No point of the body matches the name or pattern.
    #[error("body `{body}` has no point matching `{pattern}` (known: {known})")]
    NoPoint {
        /// The body's name.
        body: String,
        /// The point name or `*` pattern as given.
        pattern: String,
        /// The body's point names, quoted and comma-separated.
        known: String,
    },
    /// A pattern ties points whose coordinate differs (or is not mirrored, for `y`).
    #[error(
        "`{pattern}` ties points whose {axis} differ ({first} = {first_m} m, {other} = {other_m} m): tie only points that start {start}"
    )]
    Untied {
        /// The pattern as given.
        pattern: String,
        /// The coordinate, `x`, `y` or `z`.
        axis: char,
        /// The first matching point and its coordinate (m).
        first: String,
        first_m: f64,
        /// A matching point whose coordinate differs, and that coordinate (m).
        other: String,
        other_m: f64,
        /// `mirrored` (for `y`) or `equal`.
        start: &'static str,
    },
    /// Not `mass`, `cg.<axis>` or `points.<point>.<axis>`.
    #[error("not a parameter of a body: use points.<point>.{{x,y,z}}, cg.{{x,y,z}} or mass")]
    Unknown,
}

fn body_target(rig: &RigSpec, body: usize, rest: &[&str]) -> Result<Target, BodyTargetError> {
    let b = &rig.bodies[body];
    let coord = |a: &str| {
        axis(a).ok_or_else(|| BodyTargetError::NotCoordinate {
            axis: a.to_string(),
        })
    };
    match rest {
        ["mass"] => Ok(Target::BodyMass { body }),
        ["cg", a] => Ok(Target::BodyCg {
            body,
            axis: coord(a)?,
        }),
        ["points", p, a] => {
            let axis = coord(a)?;
            let hits: Vec<usize> = (0..b.points.len())
                .filter(|&i| matches(p, &b.points[i].name))
                .collect();
            let Some(&first) = hits.first() else {
                return Err(BodyTargetError::NoPoint {
                    body: b.name.clone(),
                    pattern: p.to_string(),
                    known: known(b.points.iter().map(|x| x.name.as_str())),
                });
            };
            let v0 = b.points[first].position_m[axis];
            let mut points = Vec::new();
            for i in hits {
                let v = b.points[i].position_m[axis];
                let sign = if axis == 1 && v * v0 < 0.0 { -1.0 } else { 1.0 };
                if (sign * v - v0).abs() > 1e-9 {
                    return Err(BodyTargetError::Untied {
                        pattern: p.to_string(),
                        axis: ['x', 'y', 'z'][axis],
                        first: b.points[first].name.clone(),
                        first_m: v0,
                        other: b.points[i].name.clone(),
                        other_m: v,
                        start: if axis == 1 { "mirrored" } else { "equal" },
                    });
                }
                points.push((i, sign));
            }
            Ok(Target::BodyPoints { body, points, axis })
        }
        _ => Err(BodyTargetError::Unknown),
    }
}

fn with_bounds(rig: &RigSpec, name: &str, target: Target) -> Parameter {
    let v = get(rig, &target);
    let (unit, bounds, step) = match &target {
        Target::HoistReelOffset | Target::DragReelOffset => {
            let lo = (v - REEL_OFFSET_RANGE_M).max(0.0);
            ("m", [lo, v + REEL_OFFSET_RANGE_M], 1e-4)
        }
        Target::BodyMass { .. } | Target::RopeLength { .. } => {
            ("kg", [v / SCALE_RANGE, v * SCALE_RANGE], 1e-4 * v)
        }
        _ => ("m", [v - COORDINATE_RANGE_M, v + COORDINATE_RANGE_M], 1e-4),
    };
    let unit = if matches!(target, Target::RopeLength { .. }) {
        "m"
    } else {
        unit
    };
    Parameter {
        name: name.to_string(),
        target,
        unit,
        bounds,
        plausible: bounds,
        step,
    }
}

/// Resolve a `--fit` entry: a name, optionally with its own bounds, `NAME=LO:HI` (in the
/// parameter's unit; lengths may carry `ft`/`m`), which must hold the starting value.
pub fn resolve_spec(rig: &RigSpec, spec: &str) -> Result<Parameter, ParamError> {
    let Some((name, range)) = spec.split_once('=') else {
        return resolve(rig, spec.trim());
    };
    let mut p = resolve(rig, name.trim())?;
    let bad = |problem: String| ParamError {
        name: spec.to_string(),
        problem,
    };
    let parse = |t: &str| -> Result<f64, ParamError> {
        let v = if p.unit == "m" {
            crate::units::parse_length(t).map_err(|e| e.to_string())
        } else {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("`{t}` is not a number of {}", p.unit))
        }
        .map_err(bad)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad(format!("bound `{t}` is not finite")))
        }
    };
    let (lo, hi) = range.split_once(':').ok_or_else(|| {
        bad(format!(
            "bounds `{range}`: write LO:HI, e.g. `{}=0.1:0.3`",
            p.name
        ))
    })?;
    let (lo, hi) = (parse(lo)?, parse(hi)?);
    let v = get(rig, &p.target);
    if !(lo < hi && lo <= v && v <= hi) {
        return Err(bad(format!(
            "bounds [{lo}, {hi}] {} must be increasing and hold the starting value {v}",
            p.unit
        )));
    }
    p.bounds = [lo, hi];
    Ok(p)
}

/// The parameter's value in `rig`.
pub fn get(rig: &RigSpec, t: &Target) -> f64 {
    match t {
        Target::Machine { point, axis } => rig.machine.points[*point].position_m[*axis],
        Target::HoistReelOffset => rig.machine.hoist_reel_offset_m,
        Target::DragReelOffset => rig.machine.drag_reel_offset_m,
        Target::BodyPoints { body, points, axis } => {
            let (p, s) = points[0];
            s * rig.bodies[*body].points[p].position_m[*axis]
        }
        Target::BodyCg { body, axis } => rig.bodies[*body].cg_m[*axis],
        Target::BodyMass { body } => rig.bodies[*body].mass_kg,
        Target::RopeLength { rope } => match rig.ropes[*rope].length {
            RopeLength::Fixed { length_m } => length_m,
            RopeLength::Reeled { .. } => f64::NAN,
        },
    }
}

/// Set the parameter's value in `rig`.
pub fn set(rig: &mut RigSpec, t: &Target, v: f64) {
    match t {
        Target::Machine { point, axis } => rig.machine.points[*point].position_m[*axis] = v,
        Target::HoistReelOffset => rig.machine.hoist_reel_offset_m = v,
        Target::DragReelOffset => rig.machine.drag_reel_offset_m = v,
        Target::BodyPoints { body, points, axis } => {
            for (p, s) in points {
                rig.bodies[*body].points[*p].position_m[*axis] = s * v;
            }
        }
        Target::BodyCg { body, axis } => rig.bodies[*body].cg_m[*axis] = v,
        Target::BodyMass { body } => rig.bodies[*body].mass_kg = v,
        Target::RopeLength { rope } => {
            rig.ropes[*rope].length = RopeLength::Fixed { length_m: v };
        }
    }
}

/// The rig-file locations a parameter writes: `(yaml key path, component)` where the component
/// is the index in a `[x, y, z]` sequence (`None` for a scalar), and the value to write there.
pub fn file_entries(
    rig: &RigSpec,
    p: &Parameter,
    v: f64,
) -> Vec<(Vec<String>, Option<usize>, f64)> {
    let s = |x: &str| x.to_string();
    match &p.target {
        Target::Machine { point, axis } => vec![(
            vec![s("machine"), rig.machine.points[*point].name.clone()],
            Some(*axis),
            v,
        )],
        Target::HoistReelOffset => vec![(vec![s("machine"), s("hoist_reel_offset")], None, v)],
        Target::DragReelOffset => vec![(vec![s("machine"), s("drag_reel_offset")], None, v)],
        Target::BodyPoints { body, points, axis } => points
            .iter()
            .map(|(i, sign)| {
                let b = &rig.bodies[*body];
                (
                    vec![
                        s("bodies"),
                        b.name.clone(),
                        s("points"),
                        b.points[*i].name.clone(),
                    ],
                    Some(*axis),
                    sign * v,
                )
            })
            .collect(),
        Target::BodyCg { body, axis } => vec![(
            vec![s("bodies"), rig.bodies[*body].name.clone(), s("cg")],
            Some(*axis),
            v,
        )],
        Target::BodyMass { body } => vec![(
            vec![s("bodies"), rig.bodies[*body].name.clone(), s("mass")],
            None,
            v,
        )],
        Target::RopeLength { rope } => vec![(
            vec![s("ropes"), rig.ropes[*rope].name.clone(), s("length")],
            None,
            v,
        )],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rig::reference_rig;

    #[test]
    fn resolve_get_set() {
        let mut rig = reference_rig();
        let p = resolve(&rig, "bodies.bucket.points.trunnion_*.y").expect("tie");
        assert!((get(&rig, &p.target) - 0.128016).abs() < 1e-12);
        set(&mut rig, &p.target, 0.13);
        let b = &rig.bodies[rig.bucket.expect("the reference rig has a bucket")];
        let y: Vec<f64> = b.points.iter().take(2).map(|q| q.position_m.y).collect();
        assert_eq!(y, vec![0.13, -0.13]);
        let p = resolve(&rig, "machine.hoist_reel_offset").expect("reel");
        assert_eq!(p.unit, "m");
        assert!(p.bounds[0] < 6.858 && p.bounds[1] > 6.858);
        let p = resolve(&rig, "machine.boom_point.z").expect("boom");
        assert!((get(&rig, &p.target) - 3.38328).abs() < 1e-12);
        assert_eq!(
            resolve(&rig, "ropes.dump_rope.length").map(|p| p.unit),
            Ok("m")
        );
    }

    #[test]
    fn bad_names() {
        let rig = reference_rig();
        for (name, says) in [
            ("bodies.bucket.points.nose.x", "no point matching `nose`"),
            ("bodies.bucket.points.arch.w", "not a coordinate"),
            ("bodies.boom.mass", "no body `boom`"),
            ("machine.mast.x", "no machine point `mast`"),
            ("ropes.hoist_rope.length", "is reeled"),
            ("gravity", "not a parameter"),
            ("bodies.bucket.points.*.x", "differ"),
        ] {
            match resolve(&rig, name) {
                Ok(_) => panic!("{name} resolved"),
                Err(e) => {
                    let text = e.to_string();
                    assert!(e.problem.contains(says), "{name}: {text}");
                    assert!(text.contains(name) && text.contains("machine.hoist_reel_offset"));
                }
            }
        }
        assert!(resolve(&rig, "bodies.bucket.points.drag_hitch_*.x").is_ok());
    }

    #[test]
    fn body_problems_read_as_before() {
        let rig = reference_rig();
        let problem = |name: &str| resolve(&rig, name).map(|_| ()).map_err(|e| e.problem);
        assert_eq!(
            problem("bodies.bucket.points.arch.w"),
            Err("`w` is not a coordinate: use x, y or z".to_string())
        );
        assert_eq!(
            problem("bodies.bucket.weight"),
            Err(
                "not a parameter of a body: use points.<point>.{x,y,z}, cg.{x,y,z} or mass"
                    .to_string()
            )
        );
        let untied = problem("bodies.bucket.points.*.x").expect_err("differ");
        assert!(
            untied.starts_with("`*` ties points whose x differ (")
                && untied.ends_with(" m): tie only points that start equal"),
            "{untied}"
        );
    }

    #[test]
    fn own_bounds() {
        let rig = reference_rig();
        let p = resolve_spec(&rig, "machine.hoist_reel_offset=22ft:23ft").expect("bounds");
        assert!(
            (p.bounds[0] - 22.0 * 0.3048).abs() < 1e-12 && (p.bounds[1] - 7.0104).abs() < 1e-12
        );
        let p = resolve_spec(&rig, "bodies.bucket.mass=5:6").expect("mass");
        assert_eq!(p.bounds, [5.0, 6.0]);
        for (spec, says) in [
            ("machine.hoist_reel_offset=7:8", "hold the starting value"),
            ("machine.hoist_reel_offset=7:6", "increasing"),
            ("machine.hoist_reel_offset=6.8", "write LO:HI"),
            ("machine.hoist_reel_offset=a:b", "is not a length"),
            ("bodies.bucket.mass=5:six", "not a number of kg"),
        ] {
            let e = resolve_spec(&rig, spec).map(|_| ()).expect_err(spec);
            assert!(e.problem.contains(says), "{spec}: {e}");
        }
    }
}
