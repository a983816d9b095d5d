//! Read and validate a rig file (`dragline-rig/1` YAML, SI units) into a `RigSpec`.

use super::error::RigError;
use super::names::segment_name;
use super::spec::*;
use super::yaml::{join, Child, Node};
use crate::bounded::{read_capped, too_deep, ReadError, MAX_DEPTH};
use crate::ranges;
use nalgebra::Matrix3;
use serde_yaml_ng::Value;

/// The schema tag every rig file must carry.
pub const SCHEMA: &str = "dragline-rig/1";

/// Most particles one rope segment may have. Each particle is 6 states, and the stable RK4
/// step shrinks as 1/(n+1) (element stiffness grows and bead mass falls with n), so the work of a
/// settle grows as n²: 1000 is far beyond any useful discretisation, and it keeps a typo such as
/// `particles: 4000000000` from reaching the model as a request for ~190 GB of state.
const MAX_PARTICLES: usize = 1000;

/// The reference 1/16-scale rig, embedded in the binary.
pub const REFERENCE_RIG_YAML: &str = include_str!("../../config/reference-rig.yaml");

/// The embedded reference rig, parsed once per process and cloned after: the command line's
/// help text asks for it once per subcommand (its presets' names), and a parse took a fifth of
/// a `dragline settle` process.
pub fn reference_rig() -> RigSpec {
    static PARSED: std::sync::OnceLock<RigSpec> = std::sync::OnceLock::new();
    PARSED
        .get_or_init(|| {
            // The embedded file is part of the program and covered by tests; failing here is a
            // build defect.
            match parse_rig(REFERENCE_RIG_YAML) {
                Ok(rig) => rig,
                Err(e) => panic!("embedded reference rig is invalid: {e}"),
            }
        })
        .clone()
}

/// Read a rig file from disk.
pub fn load_rig_file(path: &std::path::Path) -> Result<RigSpec, RigError> {
    let bytes = read_capped(path).map_err(|e| match e {
        ReadError::Io(e) => RigError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        },
        too_large => RigError::Refused {
            reason: too_large.to_string(),
        },
    })?;
    // A file that was read but is not text is a content error, not an I/O one: say where.
    let text = String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&good[line_start..]).chars().count() + 1;
        RigError::Yaml {
            at: format!(" at line {line}, column {column}"),
            reason: "the file is not UTF-8 text (a rig file is UTF-8 YAML; is it a binary file?)"
                .into(),
        }
    })?;
    parse_rig(&text)
}

fn yaml_error(e: serde_yaml_ng::Error) -> RigError {
    let mut reason = e.to_string();
    let at = match e.location() {
        Some(l) => {
            // The parser's message repeats the position; `at` already says it.
            let own = format!(" at line {} column {}", l.line(), l.column());
            reason = reason.replacen(&own, "", 1);
            format!(" at line {}, column {}", l.line(), l.column())
        }
        None => String::new(),
    };
    RigError::Yaml { at, reason }
}

/// The single YAML document of a rig file. `serde_yaml_ng::from_str` reports any text after
/// the first complete node as "more than one document", without a location, which hides the
/// real syntax error (an INI file's `[rig]` line is a complete node); reading the documents one
/// by one gives the parser's own message and position for it.
fn single_document(text: &str) -> Result<Value, RigError> {
    use serde::Deserialize;
    let mut docs = serde_yaml_ng::Deserializer::from_str(text);
    let value = match docs.next() {
        Some(doc) => Value::deserialize(doc).map_err(yaml_error)?,
        None => Value::Null,
    };
    match docs.next().map(Value::deserialize) {
        None => Ok(value),
        Some(Err(e)) => Err(yaml_error(e)),
        Some(Ok(_)) => Err(RigError::Yaml {
            at: String::new(),
            reason: "the file holds more than one YAML document (a `---` line after the \
                     first); a rig file is a single document"
                .into(),
        }),
    }
}

/// Parse rig YAML text.
pub fn parse_rig(text: &str) -> Result<RigSpec, RigError> {
    if let Some((line, depth)) = too_deep(text) {
        return Err(RigError::Refused {
            reason: format!(
                "line {line} nests {depth} levels deep; a rig file may nest at most {MAX_DEPTH}"
            ),
        });
    }
    let value = single_document(text)?;
    let root = Node::root(&value);
    if value.is_null() {
        return Err(RigError::WrongType {
            field: "(top level)".into(),
            expected: "a mapping (schema, units, machine, bodies, ropes, ...)".into(),
            found: "nothing: the file is empty or holds only comments".into(),
        });
    }
    if !root.is_mapping() {
        return Err(root.wrong("a mapping (schema, units, machine, bodies, ropes, ...)"));
    }
    let schema = root.req("schema")?;
    let tag = schema.node().str()?;
    if tag != SCHEMA {
        return Err(RigError::Invalid {
            field: "schema".into(),
            problem: format!("is `{tag}`; this program reads `{SCHEMA}`"),
        });
    }
    check_units(&root)?;
    let name = match root.opt("name")? {
        Some(c) => c.node().str()?.to_string(),
        None => "unnamed rig".to_string(),
    };
    let gravity_m_s2 = root.req("gravity")?.node().within(&ranges::GRAVITY)?;
    let machine_child = root.req("machine")?;
    let bodies = match root.opt("bodies")? {
        Some(c) => parse_bodies(&c)?,
        None => Vec::new(),
    };
    // A rig with bodies is a dragline; one without is a line between fixed points (docs/rig.md).
    let dragline = !bodies.is_empty();
    let machine = parse_machine(&machine_child, dragline)?;
    let ropes_child = root.req("ropes")?;
    let ropes = parse_ropes(&ropes_child, &machine, &bodies)?;
    let bucket = find_bucket(&bodies)?;
    if dragline {
        check_reels(&ropes)?;
    } else {
        check_line_rig(&ropes_child.path, &ropes)?;
    }
    check_topology(&bodies, &ropes)?;
    let presets = parse_presets(&root, &bodies, &ropes)?;
    let default_preset = match root.opt("default_artificial_loads")? {
        Some(c) => {
            let want = c.node().str()?;
            presets
                .iter()
                .position(|p| p.name == want)
                .ok_or_else(|| RigError::Invalid {
                    field: c.path.clone(),
                    problem: format!(
                        "names preset `{want}` but the file defines {}",
                        names(presets.iter().map(|p| p.name.as_str()))
                    ),
                })?
        }
        None => 0,
    };
    if presets.is_empty() {
        return Err(RigError::Missing {
            field: "artificial_loads_<name> (at least one preset, e.g. artificial_loads_paper)"
                .into(),
        });
    }
    let limits = if dragline {
        parse_limits(&root.req("limits")?, &machine)?
    } else {
        parse_line_limits(root.opt("limits")?)?
    };
    let settle = parse_settle(root.opt("settle")?)?;
    let payload = match root.opt("payload")? {
        Some(c) => parse_payload(&c.node(), &limits)?,
        None => Payload::default(),
    };
    let measurements = match root.opt("measurements")? {
        Some(c) => parse_measurements(&c, &ropes)?,
        None => Measurements::default(),
    };
    Ok(RigSpec {
        name,
        gravity_m_s2,
        machine,
        bodies,
        ropes,
        presets,
        default_preset,
        limits,
        settle,
        payload,
        bucket,
        measurements,
    })
}

/// `measurements: {hoist_tension: {rope, end, sigma}, drag_tension: ...}`: where the machine
/// measures rope tensions (each optional; `end` is `from` or `to`, `sigma` in N).
fn parse_measurements(m: &Child, ropes: &[RopeSpec]) -> Result<Measurements, RigError> {
    let mut out = Measurements::default();
    for (key, c) in m.node().entries()? {
        let slot = match key.as_str() {
            "hoist_tension" => &mut out.hoist_tension,
            "drag_tension" => &mut out.drag_tension,
            other => {
                return Err(RigError::Invalid {
                    field: c.path.clone(),
                    problem: format!(
                        "`{other}` is not a measurement this program reads: give \
                         `hoist_tension` and/or `drag_tension`"
                    ),
                })
            }
        };
        *slot = Some(parse_measuring_point(&c, ropes)?);
    }
    Ok(out)
}

fn parse_measuring_point(c: &Child, ropes: &[RopeSpec]) -> Result<MeasuringPoint, RigError> {
    let n = c.node();
    let rope_child = n.req("rope")?;
    let want = segment_name(rope_child.node().str()?).into_owned();
    let rope = ropes
        .iter()
        .position(|r| r.name == want)
        .ok_or_else(|| RigError::Invalid {
            field: rope_child.path.clone(),
            problem: format!(
                "names segment `{want}` but the file's ropes are {}",
                names(ropes.iter().map(|r| r.name.as_str()))
            ),
        })?;
    let end_child = n.req("end")?;
    let end = match end_child.node().str()? {
        "from" => SegmentEnd::From,
        "to" => SegmentEnd::To,
        other => {
            return Err(RigError::Invalid {
                field: end_child.path.clone(),
                problem: format!(
                    "is `{other}`; a tension is measured at the segment's `from` or `to` end"
                ),
            })
        }
    };
    let sigma_n = match n.opt("sigma")? {
        Some(s) => Some(s.node().within(&ranges::TENSION_SIGMA)?),
        None => None,
    };
    Ok(MeasuringPoint { rope, end, sigma_n })
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    let v: Vec<String> = it.map(|s| format!("`{s}`")).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

fn check_units(root: &Node) -> Result<(), RigError> {
    let units = root.req("units")?;
    for (key, si) in [
        ("length", "m"),
        ("mass", "kg"),
        ("time", "s"),
        ("force", "N"),
        ("angle", "rad"),
    ] {
        let c = units.node().req(key)?;
        let found = c.node().str()?;
        if found != si {
            return Err(RigError::Unit {
                field: c.path.clone(),
                found: found.into(),
                expected: si.into(),
            });
        }
    }
    Ok(())
}

/// The machine's fixed points (any names) and reel offsets. A dragline (`dragline`: the rig has
/// bodies) needs `boom_point`, `fairlead` and both offsets; a line between fixed points reels
/// nothing, so its offsets default to 0 m.
fn parse_machine(m: &Child, dragline: bool) -> Result<MachineSpec, RigError> {
    let node = m.node();
    let mut points = Vec::new();
    let mut hoist = None;
    let mut drag = None;
    for (key, c) in node.entries()? {
        match key.as_str() {
            "hoist_reel_offset" => hoist = Some(c.node().within(&ranges::REEL_OFFSET)?),
            "drag_reel_offset" => drag = Some(c.node().within(&ranges::REEL_OFFSET)?),
            _ => points.push(MachinePoint {
                name: key,
                position_m: c.node().point()?,
            }),
        }
    }
    let missing = |key: &str| RigError::Missing {
        field: join(&m.path, key),
    };
    if dragline {
        for needed in ["boom_point", "fairlead"] {
            if !points.iter().any(|p| p.name == needed) {
                return Err(missing(needed));
            }
        }
    }
    let offset = |v: Option<f64>, key: &str| match v {
        Some(v) => Ok(v),
        None if !dragline => Ok(0.0),
        None => Err(missing(key)),
    };
    Ok(MachineSpec {
        points,
        hoist_reel_offset_m: offset(hoist, "hoist_reel_offset")?,
        drag_reel_offset_m: offset(drag, "drag_reel_offset")?,
    })
}

fn parse_inertia(c: &Child) -> Result<Matrix3<f64>, RigError> {
    let node = c.node();
    let n = node.value.as_sequence().map(|s| s.len()).unwrap_or(0);
    let m = match n {
        3 => {
            let d = node.numbers(3)?;
            Matrix3::from_diagonal(&nalgebra::Vector3::new(d[0], d[1], d[2]))
        }
        6 => {
            // Ixx, Iyy, Izz, Ixy, Ixz, Iyz (tensor components, not products of inertia).
            let d = node.numbers(6)?;
            Matrix3::new(d[0], d[3], d[4], d[3], d[1], d[5], d[4], d[5], d[2])
        }
        _ => {
            return Err(RigError::WrongType {
                field: c.path.clone(),
                expected: "[Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg*m^2)".into(),
                found: format!("a value with {n} entries"),
            })
        }
    };
    if m.cholesky().is_none() {
        return Err(RigError::Invalid {
            field: c.path.clone(),
            problem: "must be positive definite (every principal moment > 0)".into(),
        });
    }
    for moment in m.symmetric_eigenvalues().iter() {
        ranges::INERTIA
            .check(*moment)
            .map_err(|e| RigError::Invalid {
                field: c.path.clone(),
                problem: format!("has a principal moment of {e}"),
            })?;
    }
    Ok(m)
}

fn parse_bodies(b: &Child) -> Result<Vec<BodySpec>, RigError> {
    let mut out = Vec::new();
    for (name, c) in b.node().entries()? {
        let n = c.node();
        let mass_kg = n.req("mass")?.node().within(&ranges::BODY_MASS)?;
        let cg_m = n.req("cg")?.node().point()?;
        let inertia_kg_m2 = parse_inertia(&n.req("inertia")?)?;
        let mut points = Vec::new();
        for (pname, pc) in n.req("points")?.node().entries()? {
            points.push(BodyPoint {
                name: pname,
                position_m: pc.node().point()?,
            });
        }
        out.push(BodySpec {
            name,
            mass_kg,
            cg_m,
            inertia_kg_m2,
            points,
        });
    }
    Ok(out)
}

/// The bucket's index: every rig with bodies has one; a rig with none has no bucket.
fn find_bucket(bodies: &[BodySpec]) -> Result<Option<usize>, RigError> {
    if bodies.is_empty() {
        return Ok(None);
    }
    match bodies.iter().position(|b| b.name == "bucket") {
        Some(b) => Ok(Some(b)),
        None => Err(RigError::Missing {
            field: "bodies.bucket".into(),
        }),
    }
}

/// Resolve `owner.point` to an anchor.
fn parse_anchor(
    c: &Child,
    machine: &MachineSpec,
    bodies: &[BodySpec],
) -> Result<(Anchor, String), RigError> {
    let text = c.node().str()?;
    let (owner, point) = text.split_once('.').ok_or_else(|| RigError::Invalid {
        field: c.path.clone(),
        problem: format!(
            "is `{text}`; expected `owner.point`, e.g. `bucket.arch` or `machine.boom_point`"
        ),
    })?;
    if owner == "machine" {
        let idx = machine
            .points
            .iter()
            .position(|p| p.name == point)
            .ok_or_else(|| RigError::UnknownPoint {
                field: c.path.clone(),
                owner: "machine".into(),
                point: point.into(),
                known: names(machine.points.iter().map(|p| p.name.as_str())),
            })?;
        return Ok((Anchor::Machine { point: idx }, text.into()));
    }
    let body =
        bodies
            .iter()
            .position(|b| b.name == owner)
            .ok_or_else(|| RigError::UnknownBody {
                field: c.path.clone(),
                body: owner.into(),
                known: names(bodies.iter().map(|b| b.name.as_str())),
            })?;
    let idx = bodies[body]
        .points
        .iter()
        .position(|p| p.name == point)
        .ok_or_else(|| RigError::UnknownPoint {
            field: c.path.clone(),
            owner: owner.into(),
            point: point.into(),
            known: names(bodies[body].points.iter().map(|p| p.name.as_str())),
        })?;
    Ok((Anchor::Body { body, point: idx }, text.into()))
}

fn parse_ropes(
    r: &Child,
    machine: &MachineSpec,
    bodies: &[BodySpec],
) -> Result<Vec<RopeSpec>, RigError> {
    let mut out: Vec<RopeSpec> = Vec::new();
    let mut keys: Vec<String> = Vec::new();
    for (key, c) in r.node().entries()? {
        let n = c.node();
        // One name per segment: `drag_chain_left` is read as `left_drag_chain` (rig::names).
        let name = segment_name(&key).into_owned();
        if let Some(twin) = out.iter().position(|o| o.name == name) {
            return Err(RigError::Invalid {
                field: c.path.clone(),
                problem: format!(
                    "is the segment `{}` again (both read as `{name}`: a side suffix is read \
                     as a side prefix); remove one of the two",
                    keys[twin]
                ),
            });
        }
        keys.push(key.clone());
        let (from, from_text) = parse_anchor(&n.req("from")?, machine, bodies)?;
        let (to, to_text) = parse_anchor(&n.req("to")?, machine, bodies)?;
        if from == to {
            return Err(RigError::Invalid {
                field: join(&c.path, "to"),
                problem: format!("is the same point as `from` ({from_text} = {to_text})"),
            });
        }
        let particles_child = n.req("particles")?;
        let particles = particles_child.node().usize()?;
        if particles == 0 {
            return Err(RigError::Invalid {
                field: particles_child.path.clone(),
                problem: "must be at least 1".into(),
            });
        }
        if particles > MAX_PARTICLES {
            return Err(RigError::Invalid {
                field: particles_child.path.clone(),
                problem: format!(
                    "is {particles}; at most {MAX_PARTICLES} particles per segment are accepted \
                     (the reference rig uses 2 to 10)"
                ),
            });
        }
        let length_child = n.req("length")?;
        let length = if length_child.node().is_mapping() {
            let reel_child = length_child.node().req("reeled")?;
            let reel = match reel_child.node().str()? {
                "hoist" => Reel::Hoist,
                "drag" => Reel::Drag,
                other => {
                    return Err(RigError::Invalid {
                        field: reel_child.path.clone(),
                        problem: format!("is `{other}`; a rope is reeled on `hoist` or `drag`"),
                    })
                }
            };
            RopeLength::Reeled { reel }
        } else {
            RopeLength::Fixed {
                length_m: length_child.node().within(&ranges::ROPE_LENGTH)?,
            }
        };
        let via = match n.opt("via")? {
            Some(v) => {
                let (anchor, text) = parse_anchor(&v, machine, bodies)?;
                let Anchor::Body { body, point } = anchor else {
                    return Err(RigError::Invalid {
                        field: v.path.clone(),
                        problem: format!("is `{text}`; a sheave must sit on a body"),
                    });
                };
                // One side would run from a point to itself, which a whole rope may not either.
                if anchor == from || anchor == to {
                    let end = if anchor == from { "from" } else { "to" };
                    return Err(RigError::Invalid {
                        field: v.path.clone(),
                        problem: format!(
                            "is `{text}`, the rope's own `{end}` point; a sheave must sit \
                             between the two ends"
                        ),
                    });
                }
                let split_child = n.req("particles_split")?;
                let split = split_child.node().numbers(2)?;
                // Checked as floats: a side of 1e300 must be refused, not cast and overflowed.
                let whole = |x: f64| x >= 1.0 && x.fract() == 0.0 && x <= particles as f64;
                if !whole(split[0]) || !whole(split[1]) || split[0] + split[1] != particles as f64 {
                    return Err(RigError::Invalid {
                        field: split_child.path.clone(),
                        problem: format!(
                            "must be two whole numbers ≥ 1 adding up to particles ({particles}), found [{:?}, {:?}]",
                            split[0], split[1]
                        ),
                    });
                }
                if matches!(length, RopeLength::Reeled { .. }) {
                    return Err(RigError::Invalid {
                        field: v.path.clone(),
                        problem: "is a sheave on a reeled rope, which is not supported: a rope over a sheave needs a fixed `length`".into(),
                    });
                }
                Some(SheaveSpec {
                    body,
                    point,
                    particles_split: [split[0] as usize, split[1] as usize],
                })
            }
            None => None,
        };
        out.push(RopeSpec {
            name,
            from,
            to,
            via,
            particles,
            mass_per_length_kg_m: n
                .req("mass_per_length")?
                .node()
                .within(&ranges::MASS_PER_LENGTH)?,
            length,
            ea_static_n: n.req("ea_static")?.node().within(&ranges::EA_STATIC)?,
            ea_dynamic_arm_n: n
                .req("ea_dynamic_arm")?
                .node()
                .within(&ranges::EA_DYNAMIC_ARM)?,
            relaxation_time_s: n
                .req("relaxation_time")?
                .node()
                .within(&ranges::RELAXATION_TIME)?,
            rated_load_n: rated_load(&n, &c.path)?,
        });
    }
    Ok(out)
}

/// A segment's `rated_load` (N), optional; `rated_load_n` is read as the same key (the unit
/// spelled out), and giving both is refused.
fn rated_load(n: &Node, path: &str) -> Result<Option<f64>, RigError> {
    match (n.opt("rated_load")?, n.opt("rated_load_n")?) {
        (Some(_), Some(_)) => Err(RigError::Invalid {
            field: join(path, "rated_load_n"),
            problem: "is `rated_load` again (the same key with its unit spelled out); give one"
                .into(),
        }),
        (Some(c), None) | (None, Some(c)) => Ok(Some(c.node().within(&ranges::RATED_LOAD)?)),
        (None, None) => Ok(None),
    }
}

/// A dragline reels exactly one hoist and one drag rope.
fn check_reels(ropes: &[RopeSpec]) -> Result<(), RigError> {
    for reel in [Reel::Hoist, Reel::Drag] {
        let word = reel.word();
        let count = ropes
            .iter()
            .filter(|r| r.length == RopeLength::Reeled { reel })
            .count();
        if count != 1 {
            return Err(RigError::Invalid {
                field: "ropes".into(),
                problem: format!(
                    "must have exactly one rope with `length: {{reeled: {word}}}`, found {count}"
                ),
            });
        }
    }
    Ok(())
}

/// A rig with no bodies: at least one rope, every one of fixed length (nothing is reeled, so
/// the commanded hoist and drag lengths do not apply to it).
fn check_line_rig(path: &str, ropes: &[RopeSpec]) -> Result<(), RigError> {
    if ropes.is_empty() {
        return Err(RigError::Invalid {
            field: path.into(),
            problem: "defines no rope: a rig with no bodies is one or more lines between \
                      machine points"
                .into(),
        });
    }
    match ropes
        .iter()
        .find(|r| matches!(r.length, RopeLength::Reeled { .. }))
    {
        Some(r) => Err(RigError::Invalid {
            field: join(&join(path, &r.name), "length"),
            problem: "is reeled, but a rig with no bodies reels nothing (a line between fixed \
                      points): give its unstretched length in m"
                .into(),
        }),
        None => Ok(()),
    }
}

/// Every body must hang from the machine through ropes: no body (or group) may be free.
fn check_topology(bodies: &[BodySpec], ropes: &[RopeSpec]) -> Result<(), RigError> {
    let owner = |a: &Anchor| match a {
        Anchor::Machine { .. } => None,
        Anchor::Body { body, .. } => Some(*body),
    };
    let mut grounded = vec![false; bodies.len()];
    let mut attached = vec![false; bodies.len()];
    for r in ropes {
        for a in [&r.from, &r.to] {
            if let Some(b) = owner(a) {
                attached[b] = true;
            }
        }
        if let Some(v) = &r.via {
            attached[v.body] = true;
        }
    }
    if let Some(b) = attached.iter().position(|a| !a) {
        return Err(RigError::FreeBody {
            body: bodies[b].name.clone(),
            why: "no rope is attached to it (add a rope whose `from` or `to` names it)".into(),
        });
    }
    // Flood from the machine through the ropes.
    loop {
        let mut changed = false;
        for r in ropes {
            let mut ends: Vec<Option<usize>> = vec![owner(&r.from), owner(&r.to)];
            if let Some(v) = &r.via {
                ends.push(Some(v.body));
            }
            let touches_ground = ends.iter().any(|e| match e {
                None => true,
                Some(b) => grounded[*b],
            });
            if touches_ground {
                for b in ends.into_iter().flatten() {
                    if !grounded[b] {
                        grounded[b] = true;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    if let Some(b) = grounded.iter().position(|g| !g) {
        return Err(RigError::FreeBody {
            body: bodies[b].name.clone(),
            why: "no chain of ropes connects it to a machine point, so nothing holds it up".into(),
        });
    }
    Ok(())
}

fn parse_law(n: &Node, force: bool) -> Result<LoadLaw, RigError> {
    let (f, mx, mn, rate, cross, cross_t) = if force {
        (
            "force_factor",
            "max_force",
            "min_force",
            "damping_rate",
            "crossing_damping_rate",
            "crossing_time",
        )
    } else {
        (
            "moment_factor",
            "max_moment",
            "min_moment",
            "angular_damping_rate",
            "angular_crossing_damping_rate",
            "angular_crossing_time",
        )
    };
    let law = LoadLaw {
        rate_per_s: n.opt_within(rate, 0.0, &ranges::DAMPING_RATE)?,
        factor: n.opt_within(f, 0.0, &ranges::DAMPING_FACTOR)?,
        min: n.opt_within(mn, 0.0, &ranges::DAMPING_CAP)?,
        max: n.opt_within(mx, f64::INFINITY, &ranges::DAMPING_CAP)?,
        crossing_rate_per_s: n.opt_within(cross, 0.0, &ranges::DAMPING_RATE)?,
        crossing_time_s: n.opt_within(cross_t, 0.0, &ranges::DAMPING_TIME)?,
    };
    if law.crossing_rate_per_s > 0.0 && law.crossing_time_s <= 0.0 {
        return Err(RigError::Invalid {
            field: join(n.path, cross_t),
            problem: format!("must be positive (s) when `{cross}` is set"),
        });
    }
    if law.min > law.max {
        return Err(RigError::Invalid {
            field: join(n.path, mn),
            problem: format!("({}) exceeds `{mx}` ({})", law.min, law.max),
        });
    }
    Ok(law)
}

fn parse_member(n: &Node) -> Result<MemberLoads, RigError> {
    Ok(MemberLoads {
        force: parse_law(n, true)?,
        moment: parse_law(n, false)?,
    })
}

fn parse_presets(
    root: &Node,
    bodies: &[BodySpec],
    ropes: &[RopeSpec],
) -> Result<Vec<ArtificialPreset>, RigError> {
    let mut presets = Vec::new();
    for (key, c) in root.entries()? {
        let Some(name) = key.strip_prefix("artificial_loads_") else {
            continue;
        };
        let n = c.node();
        let default = match n.opt("default")? {
            Some(d) => Some(parse_member(&d.node())?),
            None => None,
        };
        let mut rope_loads: Vec<Option<MemberLoads>> = vec![None; ropes.len()];
        let mut body_loads: Vec<Option<MemberLoads>> = vec![None; bodies.len()];
        let mut time = (0.3, 0.3, 0.0);
        let mut ramp_down_shape = RampShape::Smooth;
        for (member, mc) in n.entries()? {
            match member.as_str() {
                "applies_to" | "default" => continue,
                "time_factor" => {
                    let t = mc.node();
                    time = (
                        t.req("ramp_up")?.node().within(&ranges::DAMPING_TIME)?,
                        t.req("ramp_down")?.node().within(&ranges::DAMPING_TIME)?,
                        t.req("while_moving")?.node().within(&ranges::FRACTION)?,
                    );
                    if let Some(c) = t.opt("ramp_down_shape")? {
                        ramp_down_shape = match c.node().str()? {
                            "smooth" => RampShape::Smooth,
                            "exponential" => RampShape::Exponential,
                            "tracking" => RampShape::Tracking,
                            other => {
                                return Err(RigError::Invalid {
                                    field: c.path.clone(),
                                    problem: format!(
                                        "`{other}` is not a ramp shape (smooth, exponential or \
                                         tracking)"
                                    ),
                                })
                            }
                        };
                    }
                    continue;
                }
                _ => {}
            }
            let loads = parse_member(&mc.node())?;
            if let Some(i) = ropes.iter().position(|r| r.name == segment_name(&member)) {
                rope_loads[i] = Some(loads);
            } else if let Some(i) = bodies.iter().position(|b| b.name == member) {
                body_loads[i] = Some(loads);
            } else {
                return Err(RigError::Invalid {
                    field: mc.path.clone(),
                    problem: "is neither a rope nor a body of this rig".into(),
                });
            }
        }
        let fill = |v: Vec<Option<MemberLoads>>, what: &str, names_of: &dyn Fn(usize) -> String| {
            v.into_iter()
                .enumerate()
                .map(|(i, l)| {
                    l.or(default).ok_or_else(|| RigError::Missing {
                        field: format!("{}.{} (or a `default` entry; {what})", c.path, names_of(i)),
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        };
        let ropes_l = fill(rope_loads, "rope", &|i| ropes[i].name.clone())?;
        let bodies_l = fill(body_loads, "body", &|i| bodies[i].name.clone())?;
        let preset = ArtificialPreset {
            name: name.to_string(),
            ropes: ropes_l,
            bodies: bodies_l,
            ramp_up_s: time.0,
            ramp_down_s: time.1,
            ramp_down_shape,
            while_moving: time.2,
        };
        if ramp_down_shape == RampShape::Tracking && preset.largest_force_floor_n() <= 0.0 {
            return Err(RigError::Invalid {
                field: join(&c.path, "time_factor.ramp_down_shape"),
                problem: "`tracking` follows the dry-friction floors, but no rope or body of \
                          this preset has one (a min_force above 0): use smooth or exponential"
                    .into(),
            });
        }
        presets.push(preset);
    }
    Ok(presets)
}

fn parse_limits(l: &Child, machine: &MachineSpec) -> Result<Limits, RigError> {
    let n = l.node();
    let hoist_child = n.req("hoist_length")?;
    let hoist = hoist_child.node().range(&ranges::ROPE_LENGTH)?;
    if hoist[0] <= machine.hoist_reel_offset_m {
        return Err(RigError::Invalid {
            field: hoist_child.path.clone(),
            problem: format!(
                "minimum {} m leaves no free rope: it must exceed machine.hoist_reel_offset ({} m)",
                hoist[0], machine.hoist_reel_offset_m
            ),
        });
    }
    let drag_child = n.req("drag_length")?;
    let drag = drag_child.node().range(&ranges::ROPE_LENGTH)?;
    if drag[0] <= machine.drag_reel_offset_m {
        return Err(RigError::Invalid {
            field: drag_child.path.clone(),
            problem: format!(
                "minimum {} m leaves no free rope: it must exceed machine.drag_reel_offset ({} m)",
                drag[0], machine.drag_reel_offset_m
            ),
        });
    }
    Ok(Limits {
        hoist_length_m: Some(hoist),
        drag_length_m: Some(drag),
        boom_azimuth_rad: azimuth_limit(&n)?,
        ground_z_m: n.opt_within("ground_z", 0.0, &ranges::COORDINATE)?,
        min_hoist_tension_fraction: n.opt_within(
            "min_hoist_tension_fraction",
            0.01,
            &ranges::FRACTION,
        )?,
        max_payload_kg: n.opt_within("max_payload", 0.0, &ranges::PAYLOAD_MASS)?,
        tight_line_load_factor: n.opt_within(
            "tight_line_load_factor",
            DEFAULT_TIGHT_LINE_FACTOR,
            &ranges::TIGHT_LINE_FACTOR,
        )?,
    })
}

/// `limits.tight_line_load_factor` when the file gives none: a hanging rig's largest load is
/// about its weight; three times it is well into the tight line.
pub const DEFAULT_TIGHT_LINE_FACTOR: f64 = 3.0;

/// The boom azimuth range when the file gives none (rad).
const FULL_TURN_RAD: [f64; 2] = [-std::f64::consts::PI, std::f64::consts::PI];

/// `limits.boom_azimuth` (rad), a full turn either way of zero if absent.
fn azimuth_limit(n: &Node) -> Result<[f64; 2], RigError> {
    match n.opt("boom_azimuth")? {
        Some(c) => c.node().range(&ranges::AZIMUTH_LIMIT),
        None => Ok(FULL_TURN_RAD),
    }
}

/// The limits of a line between fixed points (optional): only the boom azimuth applies, since
/// nothing is reeled and there is no bucket to keep above the ground or to carry a payload.
fn parse_line_limits(l: Option<Child>) -> Result<Limits, RigError> {
    let boom_azimuth_rad = match &l {
        Some(c) => {
            let n = c.node();
            for (key, _) in n.entries()? {
                if key != "boom_azimuth" {
                    return Err(RigError::Invalid {
                        field: join(&c.path, &key),
                        problem: "does not apply to a rig with no bodies (nothing is reeled, \
                                  there is no bucket): only `boom_azimuth` may be given"
                            .into(),
                    });
                }
            }
            azimuth_limit(&n)?
        }
        None => FULL_TURN_RAD,
    };
    Ok(Limits {
        hoist_length_m: None,
        drag_length_m: None,
        boom_azimuth_rad,
        ground_z_m: ranges::COORDINATE.lo,
        min_hoist_tension_fraction: 0.0,
        max_payload_kg: 0.0,
        tight_line_load_factor: DEFAULT_TIGHT_LINE_FACTOR,
    })
}

fn parse_settle(s: Option<Child>) -> Result<SettleSpec, RigError> {
    let mut spec = SettleSpec {
        rest_speed_m_s: 1e-4,
        rest_angular_rate_rad_s: 1e-3,
        rest_force_residual: 1e-6,
        rest_hold_s: 0.1,
        max_time_s: 60.0,
        reel_speed_m_s: 0.1524,
        swing_speed_rad_s: 0.2,
        time_step_safety: 0.8,
    };
    let Some(s) = s else { return Ok(spec) };
    let n = s.node();
    let fields: [(&str, &mut f64); 8] = [
        ("rest_speed", &mut spec.rest_speed_m_s),
        ("rest_angular_rate", &mut spec.rest_angular_rate_rad_s),
        ("rest_force_residual", &mut spec.rest_force_residual),
        ("rest_hold", &mut spec.rest_hold_s),
        ("max_time", &mut spec.max_time_s),
        ("reel_speed", &mut spec.reel_speed_m_s),
        ("swing_speed", &mut spec.swing_speed_rad_s),
        ("time_step_safety", &mut spec.time_step_safety),
    ];
    for (key, slot) in fields {
        if let Some(c) = n.opt(key)? {
            *slot = c.node().f64()?;
        }
    }
    spec.check().map_err(|(key, e)| RigError::Invalid {
        field: join(&s.path, key),
        problem: format!("= {e}"),
    })?;
    Ok(spec)
}

/// Parse a payload mapping `{mass: kg, cg: [x, y, z]}` (bucket frame, m).
pub fn parse_payload(n: &Node, limits: &Limits) -> Result<Payload, RigError> {
    let mass_child = n.req("mass")?;
    let mass_kg = mass_child.node().within(&ranges::PAYLOAD_MASS)?;
    if mass_kg > limits.max_payload_kg {
        return Err(RigError::Invalid {
            field: mass_child.path.clone(),
            problem: format!(
                "is {mass_kg} kg, above limits.max_payload ({} kg)",
                limits.max_payload_kg
            ),
        });
    }
    Ok(Payload {
        mass_kg,
        cg_m: n.req("cg")?.node().point()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINE: &str = include_str!("../../config/hanging-line.yaml");

    fn refused(text: &str) -> RigError {
        match parse_rig(text) {
            Ok(rig) => panic!("accepted: {}", rig.name),
            Err(e) => e,
        }
    }

    #[test]
    fn a_rig_with_no_bodies_is_a_line_between_fixed_points() {
        let rig = parse_rig(LINE).expect("the shipped hanging line loads");
        assert!(rig.bodies.is_empty());
        assert_eq!(rig.bucket, None);
        assert_eq!(
            (rig.limits.hoist_length_m, rig.limits.drag_length_m),
            (None, None)
        );
        assert!(!rig.reels(Reel::Hoist) && !rig.reels(Reel::Drag));
        let names: Vec<&str> = rig.machine.points.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["end_a", "end_b"]);
        let line = &rig.ropes[0];
        assert_eq!(line.length, RopeLength::Fixed { length_m: 3.5 });
        assert_eq!(
            (line.from.clone(), line.to.clone()),
            (Anchor::Machine { point: 0 }, Anchor::Machine { point: 1 })
        );
        assert_eq!((line.particles, line.ea_static_n), (20, 89000.0));
        // An empty `bodies` mapping says the same as none.
        let empty = LINE.replace("\nropes:", "\nbodies: {}\nropes:");
        assert_eq!(parse_rig(&empty).expect("bodies: {}").bucket, None);
    }

    #[test]
    fn a_rig_with_bodies_still_needs_a_bucket() {
        let text = include_str!("../../tests/data/bad-rigs/bucket-missing.yaml");
        assert_eq!(
            refused(text),
            RigError::Missing {
                field: "bodies.bucket".into()
            }
        );
        // And a dragline still needs its machine points and reels.
        let no_fairlead = REFERENCE_RIG_YAML.replace("  fairlead:", "  fair_lead:");
        let e = refused(&no_fairlead).to_string();
        assert!(e.contains("missing key `machine.fairlead`"), "{e}");
    }

    #[test]
    fn a_line_rig_reels_nothing_and_has_no_bucket_limits() {
        let reeled = LINE.replace("length: 3.5 ", "length: {reeled: hoist} ");
        let e = refused(&reeled).to_string();
        assert!(
            e.contains("`ropes.line.length` is reeled") && e.contains("unstretched length"),
            "{e}"
        );
        let limits = format!("{LINE}limits:\n  hoist_length: [1.0, 2.0]\n");
        let e = refused(&limits).to_string();
        assert!(
            e.contains("`limits.hoist_length` does not apply") && e.contains("boom_azimuth"),
            "{e}"
        );
        let azimuth = format!("{LINE}limits:\n  boom_azimuth: [-1.0, 1.0]\n");
        let rig = parse_rig(&azimuth).expect("an azimuth range applies");
        assert_eq!(rig.limits.boom_azimuth_rad, [-1.0, 1.0]);
        let ropeless = LINE.replace("\nropes:\n  line:", "\nropes: {}\nunused:\n  line:");
        let e = refused(&ropeless).to_string();
        assert!(e.contains("`ropes` defines no rope"), "{e}");
    }

    #[test]
    fn ratings_and_measuring_points_are_read_and_checked() {
        let rig = reference_rig();
        let hoist = &rig.ropes[rig.rope_index("hoist_rope").expect("hoist rope")];
        assert_eq!(hoist.rated_load_n, Some(1500.0));
        assert_eq!(rig.limits.tight_line_load_factor, 3.0);
        let spelled = REFERENCE_RIG_YAML.replacen("rated_load: 1500.0", "rated_load_n: 1200.0", 1);
        let r = parse_rig(&spelled).expect("rated_load_n");
        assert_eq!(
            r.ropes[r.rope_index("hoist_rope").expect("hoist")].rated_load_n,
            Some(1200.0)
        );
        let m = rig
            .measurements
            .drag_tension
            .as_ref()
            .expect("drag measuring point");
        assert_eq!(
            (rig.ropes[m.rope].name.as_str(), m.end),
            ("drag_rope", SegmentEnd::To)
        );
        assert_eq!(m.sigma_n, Some(0.5));
        // Optional: a rig without them still loads, with no rating and no measuring point.
        let bare = REFERENCE_RIG_YAML
            .lines()
            .filter(|l| !l.contains("rated_load:") && !l.contains("_tension: {rope"))
            .collect::<Vec<_>>()
            .join("\n")
            .replace("measurements:\n", "");
        let rig = parse_rig(&bare).expect("a rig without ratings");
        assert!(rig.ropes.iter().all(|r| r.rated_load_n.is_none()));
        assert_eq!(rig.measurements, Measurements::default());
        for (from, to, needle) in [
            (
                "rated_load: 1500.0",
                "rated_load: -5",
                "`ropes.hoist_rope.rated_load`",
            ),
            (
                "rope: hoist_rope, end: from",
                "rope: hoist_ropes, end: from",
                "names segment `hoist_ropes`",
            ),
            (
                "rope: drag_rope, end: to",
                "rope: drag_rope, end: middle",
                "is `middle`",
            ),
            (
                "sigma: 0.5}   # at the boom",
                "sigma: 0}   # at the boom",
                "`measurements.hoist_tension.sigma`",
            ),
            (
                "  hoist_tension: {",
                "  hoist_pull: {",
                "`hoist_pull` is not a measurement",
            ),
        ] {
            let text = REFERENCE_RIG_YAML.replacen(from, to, 1);
            assert_ne!(text, REFERENCE_RIG_YAML, "{from}");
            let e = refused(&text).to_string();
            assert!(e.contains(needle), "{from} -> {to}: {e}");
        }
    }
}
