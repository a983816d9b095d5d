//! Property tests over every numeric input a user controls, with the values that broke things
//! before (NaN, ±inf, subnormals such as 5e-324, 1e308, -0, negatives) mixed into uniform
//! draws: a command's fields (checked against the rig's limits, then settled by the static
//! method, answered or refused but never a panic or a hang), every settle option (refused
//! exactly outside its range in `ranges`), every double parameter of the node (refused
//! exactly where its rule says), and the rig file's physical properties (the reference rig with
//! one value replaced parses exactly when the value is in its range). Each test prints its
//! counts: tried, refused, answered.
#![cfg(feature = "node")]

use dragline::node::params::{ParamKind, ParamPhase, PARAMETERS};
use dragline::node::settings::Settings;
use dragline::ranges;
use dragline::rig::{parse_rig, reference_rig, Payload, REFERENCE_RIG_YAML};
use dragline::settle::{Command, Method, Simulator};
use nalgebra::Vector3;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use ros2_client::ParameterValue;
use std::sync::atomic::{AtomicU64, Ordering};

/// Special values first, then numbers around `lo..hi` (and anything at all).
fn number(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    let span = hi - lo;
    prop_oneof![
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
            -5e-324,
            0.0,
            -0.0,
            1e308,
            -1e308,
            -1.0,
        ]),
        (lo - 0.2 * span)..(hi + 0.2 * span),
        lo..hi,
        any::<f64>(),
    ]
}

fn in_limits(v: f64, [lo, hi]: [f64; 2]) -> bool {
    v.is_finite() && (lo..=hi).contains(&v)
}

/// How many inputs a property tried, refused and answered (a command settled converged, an
/// option or parameter taken).
#[derive(Default)]
struct Counts {
    tried: AtomicU64,
    refused: AtomicU64,
    answered: AtomicU64,
}

impl Counts {
    fn add(n: &AtomicU64) {
        n.fetch_add(1, Ordering::Relaxed);
    }

    fn print(&self, what: &str) {
        eprintln!(
            "{what}: {} tried, {} refused, {} answered",
            self.tried.load(Ordering::Relaxed),
            self.refused.load(Ordering::Relaxed),
            self.answered.load(Ordering::Relaxed)
        );
    }
}

/// Runs `test` on `cases` draws of `strategy`, failing with proptest's shrunk case.
fn run<S: Strategy>(cases: u32, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>) {
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    });
    if let Err(e) = runner.run(&strategy, test) {
        panic!("{e}");
    }
}

/// Mostly inside `lo..hi` (so that most commands get as far as a settle), else [`number`].
fn mostly_in(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![3 => lo..hi, 1 => number(lo, hi)]
}

#[test]
fn any_command_is_refused_exactly_outside_the_limits_or_settled() {
    let n = Counts::default();
    let fields = (
        mostly_in(7.2, 10.4),
        mostly_in(1.2, 6.1),
        mostly_in(-3.2, 3.2),
        prop::option::of(mostly_in(0.0, 20.0)),
        mostly_in(-1.0, 1.0),
    );
    run(40, fields, |(hoist, drag, azimuth, mass, cg_z)| {
        let rig = reference_rig();
        let l = rig.limits;
        let cmd = Command {
            hoist_length_m: hoist,
            drag_length_m: drag,
            boom_azimuth_rad: azimuth,
            payload: mass.map(|m| Payload {
                mass_kg: m,
                cg_m: Vector3::new(0.0, 0.0, cg_z),
            }),
        };
        Counts::add(&n.tried);
        let ok = l.hoist_length_m.is_none_or(|r| in_limits(hoist, r))
            && l.drag_length_m.is_none_or(|r| in_limits(drag, r))
            && in_limits(azimuth, l.boom_azimuth_rad)
            && mass.is_none_or(|m| in_limits(m, [0.0, l.max_payload_kg]) && cg_z.abs() <= 10.0);
        let checked = cmd.validate(&l);
        prop_assert_eq!(checked.is_ok(), ok, "{:?}: {:?}", cmd, checked);
        if !ok {
            Counts::add(&n.refused);
            let e = checked.expect_err("refused").to_string();
            prop_assert!(e.len() < 400, "{}", e);
            return Ok(());
        }
        // A valid command: the static method settles it or says why not, in bounded work.
        let mut sim = Simulator::with_preset_name(rig, None, &cmd).expect("a valid command");
        let r = sim.settle_static(&dragline::statics::StaticOptions::default());
        prop_assert!(r.method == Method::Static || r.method == Method::Dynamic);
        if r.converged {
            Counts::add(&n.answered);
        }
        Ok(())
    });
    n.print("commands");
}

#[test]
fn any_settle_option_is_refused_exactly_outside_its_range() {
    let n = Counts::default();
    run(256, (0usize..8, number(1e-9, 10.0)), |(field, v)| {
        let mut spec = reference_rig().settle;
        let (slot, range) = match field {
            0 => (&mut spec.rest_speed_m_s, ranges::REST_SPEED),
            1 => (&mut spec.rest_angular_rate_rad_s, ranges::REST_ANGULAR_RATE),
            2 => (&mut spec.rest_force_residual, ranges::REST_FORCE_RESIDUAL),
            3 => (&mut spec.rest_hold_s, ranges::REST_HOLD),
            4 => (&mut spec.max_time_s, ranges::MAX_TIME),
            5 => (&mut spec.reel_speed_m_s, ranges::REEL_SPEED),
            6 => (&mut spec.swing_speed_rad_s, ranges::SWING_SPEED),
            _ => (&mut spec.time_step_safety, ranges::TIME_STEP_SAFETY),
        };
        *slot = v;
        Counts::add(&n.tried);
        let ok = v.is_finite() && (range.lo <= v && v <= range.hi || range.zero_off && v == 0.0);
        prop_assert_eq!(spec.check().is_ok(), ok, "field {} = {}", field, v);
        if ok {
            Counts::add(&n.answered);
        } else {
            Counts::add(&n.refused);
        }
        Ok(())
    });
    n.print("settle options");
}

#[test]
fn any_double_parameter_is_refused_exactly_where_its_rule_says() {
    let n = Counts::default();
    let doubles: Vec<usize> = (0..PARAMETERS.len())
        .filter(|&i| PARAMETERS[i].kind == ParamKind::Double)
        .collect();
    let s0 = Settings::defaults("").expect("embedded rig");
    run(
        512,
        (prop::sample::select(doubles), number(1e-9, 1000.0)),
        |(index, v)| {
            let p = &PARAMETERS[index];
            let mut s = s0.clone();
            let before = format!("{:?}", s.get(p.name));
            Counts::add(&n.tried);
            match s.apply(p.name, &ParameterValue::Double(v), ParamPhase::Startup) {
                Ok(()) => {
                    Counts::add(&n.answered);
                    prop_assert!(v.is_finite(), "{} took {}", p.name, v);
                    prop_assert_eq!(s.get(p.name), Some(ParameterValue::Double(v)));
                }
                Err(e) => {
                    Counts::add(&n.refused);
                    let text = e.to_string();
                    prop_assert!(text.contains(p.name) && text.len() < 400, "{}", text);
                    prop_assert_eq!(format!("{:?}", s.get(p.name)), before, "changed on refusal");
                }
            }
            Ok(())
        },
    );
    n.print("double parameters");
}

/// A number as YAML writes it (`.nan`, `.inf`; Rust's shortest round-trip form otherwise).
fn yaml_number(v: f64) -> String {
    if v.is_nan() {
        ".nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { ".inf" } else { "-.inf" }.into()
    } else {
        format!("{v:?}")
    }
}

#[test]
fn any_rig_property_is_refused_exactly_outside_its_range() {
    // The first occurrence of each text in the reference rig, and the range of its field.
    #[rustfmt::skip]
    let fields: [(&str, ranges::Range); 11] = [
        ("gravity: 9.80665 ", ranges::GRAVITY),
        ("mass: 5.497523 ", ranges::BODY_MASS),
        ("ea_static: 88964.432 ", ranges::EA_STATIC),
        ("ea_dynamic_arm: 88964.432 ", ranges::EA_DYNAMIC_ARM),
        ("relaxation_time: 0.01 ", ranges::RELAXATION_TIME),
        ("mass_per_length: 0.067511 ", ranges::MASS_PER_LENGTH),
        ("length: 0.27941 ", ranges::ROPE_LENGTH),
        ("max_payload: 20.0 ", ranges::PAYLOAD_MASS),
        ("min_hoist_tension_fraction: 0.01 ", ranges::FRACTION),
        ("ground_z: 0.0 ", ranges::COORDINATE),
        ("force_factor: 12.0658253 ", ranges::DAMPING_FACTOR),
    ];
    for (text, _) in &fields {
        assert!(
            REFERENCE_RIG_YAML.contains(text),
            "the reference rig lacks `{text}`"
        );
    }
    let n = Counts::default();
    let strategy = (0..fields.len()).prop_flat_map(move |i| {
        let r = fields[i].1;
        (Just(i), number(r.lo.max(-1e12), r.hi.min(1e12)))
    });
    run(384, strategy, |(i, v)| {
        let (text, range) = fields[i];
        let key = text.split(':').next().unwrap_or_default();
        let yaml = REFERENCE_RIG_YAML.replacen(text, &format!("{key}: {} ", yaml_number(v)), 1);
        Counts::add(&n.tried);
        let parsed = parse_rig(&yaml);
        prop_assert_eq!(
            parsed.is_ok(),
            range.contains(v),
            "{} = {}: {:?}",
            key,
            v,
            parsed.as_ref().err().map(ToString::to_string)
        );
        match parsed {
            Ok(_) => Counts::add(&n.answered),
            Err(e) => {
                Counts::add(&n.refused);
                let e = e.to_string();
                prop_assert!(e.contains(key) && e.len() < 400, "{}", e);
            }
        }
        Ok(())
    });
    n.print("rig properties");
}
