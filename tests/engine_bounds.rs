//! Bounded work in the engine itself: a settle stops at its step budget, reported over budget
//! (not at rest); a move that outlasts `max_time` is reported timed out, not converged; settle
//! options out of their range and a rig that forces a sub-microsecond RK4 step are refused when
//! the simulator is made, naming what is wrong.

use dragline::rig::{parse_rig, reference_rig, REFERENCE_RIG_YAML};
use dragline::settle::{Command, Outcome, SimError, Simulator};

fn cmd(drag_m: f64) -> Command {
    Command {
        hoist_length_m: 8.001,
        drag_length_m: drag_m,
        boom_azimuth_rad: 0.0,
        payload: None,
    }
}

#[test]
fn a_settle_stops_at_its_step_budget_and_the_next_command_settles() {
    let mut sim = Simulator::with_preset_name(reference_rig(), None, &cmd(4.45)).expect("rig");
    sim.set_step_budget(2_000);
    let r = sim.settle();
    assert_eq!(r.outcome, Outcome::OverBudget, "{r:?}");
    assert!(!r.converged);
    assert_eq!(r.steps, 2_000);
    sim.set_step_budget(u64::MAX);
    sim.command(&cmd(4.45)).expect("valid command");
    let r = sim.settle();
    assert!(r.converged, "{r:?}");
}

/// The slowest reel the ranges allow, and a move far longer than `max_time`. (Rest is also
/// reported only once the move has ended, `Simulator::at_commanded_rest`; the time factor
/// keeps its phase at `Moving` while the ropes reel, so no valid input reaches that guard.)
#[test]
fn a_move_longer_than_max_time_is_reported_timed_out() {
    let mut rig = reference_rig();
    // The slowest reel the ranges allow: a 0.15 m drag step takes 150 s, past max_time.
    rig.settle.reel_speed_m_s = 1e-3;
    rig.settle.max_time_s = 0.5;
    let mut sim = Simulator::with_preset_name(rig, None, &cmd(4.45)).expect("rig");
    sim.settle();
    sim.command(&cmd(4.30)).expect("valid command");
    let r = sim.settle();
    assert_eq!(r.outcome, Outcome::Timeout, "{r:?}");
    assert!(!r.converged);
}

#[test]
fn settle_options_out_of_range_are_refused_naming_the_option() {
    let mut spec = reference_rig().settle;
    spec.reel_speed_m_s = 5e-324;
    let rig = reference_rig();
    let preset = rig.presets[rig.default_preset].clone();
    match Simulator::with_settle_spec(rig, preset, &cmd(4.45), spec) {
        Err(e @ SimError::Settle("reel_speed", _)) => {
            let text = e.to_string();
            assert!(
                text.starts_with("settle.reel_speed = 5e-324 m/s is outside"),
                "{text}"
            );
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}

#[test]
fn a_rig_that_forces_a_sub_microsecond_step_is_refused_naming_the_element() {
    let text = REFERENCE_RIG_YAML.replacen("ea_static: 88964.432", "ea_static: 1e11", 1);
    assert_ne!(text, REFERENCE_RIG_YAML);
    let rig = parse_rig(&text).expect("the rig parses: 1e11 N is at the top of EA_STATIC");
    match Simulator::with_preset_name(rig, None, &cmd(4.45)) {
        Err(e @ SimError::TimeStep { .. }) => {
            let text = e.to_string();
            assert!(
                text.starts_with("hoist_rope needs an RK4 step of"),
                "{text}"
            );
            assert!(text.contains("smallest allowed (1e-6 s)"), "{text}");
        }
        other => panic!("{:?}", other.map(|_| ())),
    }
}
