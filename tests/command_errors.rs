//! Commands the rig cannot take: `Command::validate` refuses NaN, infinite, negative and
//! out-of-range hoist and drag lengths, boom azimuths and payload masses with a `CommandError`
//! naming the field, the value and (for a finite value) the limit; and a simulator handed such a
//! command keeps its current command and state, so a node can go on from its last good state.

use dragline::rig::{reference_rig, Limits, Payload, RigSpec, Vec3};
use dragline::settle::{Command, CommandError, Knot, SimError, Simulator};

fn rig() -> RigSpec {
    reference_rig()
}

/// The paper's example command: hoist 26.25 ft, drag 15.1 ft, boom azimuth 0.
fn good() -> Command {
    Command {
        hoist_length_m: 8.001,
        drag_length_m: 4.60248,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

fn with(field: &str, value: f64) -> Command {
    let mut c = good();
    match field {
        "hoist_length" => c.hoist_length_m = value,
        "drag_length" => c.drag_length_m = value,
        "boom_azimuth" => c.boom_azimuth_rad = value,
        "payload_mass" => {
            c.payload = Some(Payload {
                mass_kg: value,
                cg_m: Vec3::new(0.12, 0.0, 0.0),
            })
        }
        _ => unreachable!("{field}"),
    }
    c
}

/// Each field with its accepted range as the rig file states it.
fn ranges(l: &Limits) -> [(&'static str, [f64; 2]); 4] {
    [
        (
            "hoist_length",
            l.hoist_length_m.expect("a dragline's hoist range"),
        ),
        (
            "drag_length",
            l.drag_length_m.expect("a dragline's drag range"),
        ),
        ("boom_azimuth", l.boom_azimuth_rad),
        ("payload_mass", [0.0, l.max_payload_kg]),
    ]
}

/// `value`'s text in a message (`NaN`, `inf`, `-inf`, `10.5`, `1e300`).
fn refused(limits: &Limits, field: &str, value: f64) -> CommandError {
    let e = with(field, value)
        .validate(limits)
        .expect_err(&format!("{field} = {value} must be refused"));
    let msg = e.to_string();
    assert_eq!(e.field, field, "{msg}");
    assert!(
        e.value.to_bits() == value.to_bits() || (e.value.is_nan() && value.is_nan()),
        "{field}: error carries {} for {value}",
        e.value
    );
    assert!(msg.contains(field), "names the field: {msg}");
    // Shown as a person reads it (`1e300`, not 301 digits: `dragline::ranges::show`).
    assert!(
        msg.contains(&format!("= {}", dragline::ranges::show(value))),
        "names the value: {msg}"
    );
    assert!(!msg.contains('\n'), "one line: {msg:?}");
    e
}

fn range_text(r: [f64; 2]) -> String {
    format!("[{}, {}]", r[0], r[1])
}

#[test]
fn the_reference_command_and_the_limits_themselves_pass() {
    let l = rig().limits;
    assert_eq!(good().validate(&l), Ok(()));
    for (field, r) in ranges(&l) {
        for v in [r[0], r[1], 0.5 * (r[0] + r[1])] {
            assert_eq!(with(field, v).validate(&l), Ok(()), "{field} = {v}");
        }
    }
    // A negative azimuth is a direction, not an error.
    assert_eq!(with("boom_azimuth", -1.0).validate(&l), Ok(()));
    let mut c = good();
    c.payload = Some(Payload {
        mass_kg: 8.0,
        cg_m: Vec3::new(0.12, 0.0, -0.02),
    });
    assert_eq!(c.validate(&l), Ok(()));
}

#[test]
fn nan_is_refused_for_every_field() {
    let l = rig().limits;
    for (field, _) in ranges(&l) {
        let e = refused(&l, field, f64::NAN);
        assert!(e.problem.contains("not a number"), "{e}");
        assert!(e.problem.contains("finite"), "says what to send: {e}");
    }
}

#[test]
fn infinities_are_refused_for_every_field() {
    let l = rig().limits;
    for (field, _) in ranges(&l) {
        for v in [f64::INFINITY, f64::NEG_INFINITY] {
            let e = refused(&l, field, v);
            assert!(e.problem.contains("infinite"), "{e}");
            assert!(e.problem.contains("finite value"), "says what to send: {e}");
        }
    }
}

#[test]
fn negative_lengths_and_payloads_are_refused_naming_the_limit() {
    let l = rig().limits;
    for (field, r) in ranges(&l) {
        if field == "boom_azimuth" {
            continue; // negative azimuths are valid; below-range ones are tested below
        }
        for v in [-1.0, -1e-9, -1e300] {
            let e = refused(&l, field, v);
            assert!(
                e.to_string().contains(&range_text(r)),
                "names the limit: {e}"
            );
        }
        let e = refused(&l, field, -1.0);
        if field != "payload_mass" {
            assert!(e.problem.contains("cannot be negative"), "{e}");
        }
    }
}

#[test]
fn values_below_the_minimum_are_refused_naming_the_limit() {
    let l = rig().limits;
    for (field, r) in ranges(&l) {
        let below = if r[0] == 0.0 {
            -0.001
        } else {
            r[0] - 0.001 * r[0].abs()
        };
        let e = refused(&l, field, below);
        assert!(
            e.to_string().contains(&range_text(r)),
            "names the limit: {e}"
        );
    }
    // The hoist rope's minimum is what leaves free rope outside the drum: 7.2 m here.
    let e = refused(&l, "hoist_length", 7.0);
    assert!(e.to_string().contains("[7.2, 10.4] m"), "{e}");
}

#[test]
fn values_above_the_maximum_are_refused_naming_the_limit() {
    let l = rig().limits;
    for (field, r) in ranges(&l) {
        for above in [r[1] + 0.001 * r[1].abs().max(1.0), 1e300] {
            let e = refused(&l, field, above);
            let msg = e.to_string();
            assert!(msg.contains(&range_text(r)), "names the limit: {msg}");
            assert!(e.problem.contains("outside"), "{msg}");
        }
    }
    // The maxima are the drum capacities.
    let e = refused(&l, "drag_length", 6.2);
    assert!(e.to_string().contains("[1.2, 6.1] m"), "{e}");
    let e = refused(&l, "payload_mass", 25.0);
    assert!(e.to_string().contains("[0, 20] kg"), "{e}");
}

#[test]
fn a_payload_cg_that_is_not_finite_or_far_away_is_refused() {
    let l = rig().limits;
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        for v in [f64::NAN, f64::INFINITY, 11.0, -11.0] {
            let mut cg = Vec3::new(0.12, 0.0, 0.0);
            cg[i] = v;
            let mut c = good();
            c.payload = Some(Payload {
                mass_kg: 1.0,
                cg_m: cg,
            });
            let e = c.validate(&l).expect_err("a bad payload cg");
            assert_eq!(e.field, format!("payload_cg.{axis}"), "{e}");
            assert!(e.to_string().contains(&format!("= {v}")), "{e}");
            assert!(e.problem.contains("10 m"), "names the limit: {e}");
        }
    }
}

#[test]
fn the_first_bad_field_is_the_one_reported() {
    let l = rig().limits;
    let c = Command {
        hoist_length_m: f64::NAN,
        drag_length_m: -1.0,
        boom_azimuth_rad: 9.0,
        payload: None,
    };
    assert_eq!(c.validate(&l).map_err(|e| e.field), Err("hoist_length"));
}

// --- a simulator keeps its last good command and state ---------------------------------------

fn bad_commands(l: &Limits) -> Vec<Command> {
    let mut out = Vec::new();
    for (field, r) in ranges(l) {
        for v in [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            r[0] - 1.0,
            r[1] + 1.0,
        ] {
            out.push(with(field, v));
        }
    }
    // A bad length together with a good payload: the payload must not be taken either.
    let mut c = with("hoist_length", f64::NAN);
    c.payload = Some(Payload {
        mass_kg: 5.0,
        cg_m: Vec3::new(0.12, 0.0, 0.0),
    });
    out.push(c);
    out
}

#[test]
fn a_bad_initial_command_is_refused_by_the_constructor() {
    for cmd in bad_commands(&rig().limits) {
        match Simulator::with_preset_name(rig(), None, &cmd) {
            Err(SimError::Command(e)) => assert!(e.to_string().contains(e.field), "{e}"),
            Err(other) => panic!("{cmd:?}: {other}"),
            Ok(_) => panic!("{cmd:?}: accepted"),
        }
    }
}

#[test]
fn a_bad_command_leaves_the_simulator_as_it_was() {
    let rig = rig();
    let limits = rig.limits;
    let mut sim = Simulator::with_preset_name(rig, None, &good()).expect("simulator");
    // Somewhere mid-settle, so the state is not the cold start.
    for _ in 0..300 {
        assert!(sim.step());
    }
    let state = sim.state().to_vec();
    let command = sim.current_command();
    let time = sim.time_s();
    let drive = sim.current_drive();
    let payload = sim.sys.payload;
    for bad in bad_commands(&limits) {
        let e = sim.command(&bad).expect_err("a bad command");
        assert!(e.to_string().contains(e.field), "{e}");
        assert_eq!(sim.current_command(), command, "after {bad:?}");
        assert_eq!(sim.state(), &state[..], "after {bad:?}");
        assert_eq!(sim.time_s(), time);
        assert_eq!(
            sim.current_drive(),
            drive,
            "the prescribed motion is unchanged"
        );
        assert_eq!(sim.sys.payload, payload, "the payload is unchanged");
    }
    // A bad manoeuvre table is refused whole, even when its first rows are good.
    let row = |t_s: f64, drag_m: f64| Knot {
        t_s,
        hoist_m: 8.001,
        drag_m,
        azimuth_rad: 0.0,
    };
    let e = sim
        .follow(&[row(0.0, 4.6), row(1.0, 4.45), row(2.0, f64::NAN)])
        .expect_err("a table with a NaN row");
    assert_eq!(e.field, "drag_length");
    assert_eq!(sim.current_command(), command);
    assert_eq!(sim.state(), &state[..]);
    assert_eq!(sim.current_drive(), drive);

    // And it goes on from there: a good command is taken and stepping continues.
    let next = Command {
        drag_length_m: 4.45,
        ..good()
    };
    sim.command(&next)
        .expect("a good command after the bad ones");
    assert_eq!(sim.current_command(), next);
    for _ in 0..300 {
        assert!(sim.step());
    }
    assert!(sim.state().iter().all(|x| x.is_finite()));
}
