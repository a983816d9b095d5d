//! `dragline replay` on bags built here with the recorder's writer from real engine results,
//! laid out as the node records them (its topic descriptions, QoS, metadata record and message
//! order), through the real binary: a faithful bag matches exactly, one altered value is a
//! mismatch with exit code 5, a command superseded mid-settle is coalesced and still matches
//! within the default tolerances, an unknown topic is a warning, a truncated bag replays what is
//! readable, and a file that is not MCAP, a bag without commands and an ambiguous namespace are
//! refused with exit code 2.
#![cfg(all(feature = "cli", feature = "node"))]

use std::path::{Path, PathBuf};
use std::process::{Command as Process, Output};
use std::sync::{Arc, OnceLock};

use dragline::node::interface::{self, Qos, COMMAND_QOS, LATCHED_QOS};
use dragline::node::msgs::{to_cdr, Float64, RosType, Time};
use dragline::node::publish;
use dragline::node::recording::{metadata, NodeIdentity, METADATA_NAME};
use dragline::node::settings::Settings;
use dragline::node::tap::{Direction, TapTopic};
use dragline::record::{
    offered_qos_profiles_yaml, BagWriteOptions, BagWriter, QosProfile, QosYamlStyle, TopicInfo,
};
use dragline::rig::REFERENCE_RIG_YAML;
use dragline::settle::maneuver::paper_start;
use dragline::settle::{
    dynamic_relaxation, find_preset, merged_spec, Command, Equilibrium, Method, SettleEngine,
};
use serde_json::Value;

const FT: f64 = 0.3048;
const T0_NS: u64 = 1_765_550_000_000_000_000;
const S: u64 = 1_000_000_000;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_dragline")
}

/// The equilibria the bags are made of, settled once per test binary by the node's engine,
/// handled as the node's worker handles it.
struct Fixture {
    settings: Settings,
    initial: Equilibrium,
    /// 14.6 ft, warm-started from the initial equilibrium.
    step: Equilibrium,
    /// 14.6 ft, after 0.6 s (simulated) of heading for 14.1 ft: the node's path when a
    /// 14.1 ft command is superseded mid-settle by a 14.6 ft one.
    superseded_step: Equilibrium,
}

fn settle(e: &mut Box<dyn SettleEngine>) -> Equilibrium {
    while !e.advance(u32::MAX) {}
    let eq = e.equilibrium();
    assert!(eq.report.converged, "{:?}", eq.report);
    eq
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        // A node run with the paper's engine (`engine:=dynamic`), which this fixture runs.
        let mut settings = Settings::defaults("").expect("defaults");
        settings.engine = Method::Dynamic;
        let rig = Arc::clone(&settings.rig);
        let preset = find_preset(&rig, settings.preset_name()).expect("preset");
        let mut e = dynamic_relaxation(rig, preset, &settings.initial).expect("engine");
        e.set_settle_spec(merged_spec(e.rig(), &settings.settle));
        let initial = settle(&mut e);
        let mut branch = e.boxed_clone();
        let to = Command {
            drag_length_m: 14.6 * FT,
            ..paper_start()
        };
        e.command(&to).expect("14.6 ft");
        let step = settle(&mut e);
        branch
            .command(&Command {
                drag_length_m: 14.1 * FT,
                ..paper_start()
            })
            .expect("14.1 ft");
        let t = branch.report().time_step.dt_s;
        let n = (0.6 / t) as u32;
        assert!(!branch.advance(n), "0.6 s into a settle is not at rest");
        branch.command(&to).expect("14.6 ft");
        let superseded_step = settle(&mut branch);
        Fixture {
            settings,
            initial,
            step,
            superseded_step,
        }
    })
}

/// A bag as the node writes it.
struct Bag {
    w: BagWriter,
    seq: u32,
}

impl Bag {
    fn new(path: &Path, settings: &Settings, namespace: &str) -> Bag {
        let mut w = BagWriter::create(path, &BagWriteOptions::default()).expect("create bag");
        let who = NodeIdentity {
            name: interface::NODE_NAME.into(),
            namespace: namespace.into(),
            fully_qualified_name: format!("{namespace}/{}", interface::NODE_NAME),
        };
        w.write_metadata(METADATA_NAME, &metadata(settings, &who, REFERENCE_RIG_YAML))
            .expect("metadata");
        Bag { w, seq: 0 }
    }

    fn put<M: RosType + serde::Serialize>(
        &mut self,
        topic: &str,
        qos: Qos,
        t_ns: u64,
        pub_ns: u64,
        msg: &M,
    ) {
        let info = TapTopic::new::<M>(topic, qos, Direction::Published).info;
        self.raw(&info, t_ns, pub_ns, &to_cdr(msg).expect("cdr"));
    }

    fn raw(&mut self, info: &TopicInfo, t_ns: u64, pub_ns: u64, cdr: &[u8]) {
        let ch = self.w.add_topic(info).expect("topic");
        self.seq += 1;
        self.w
            .write(ch, self.seq, t_ns, pub_ns, cdr)
            .expect("write");
    }

    /// What the node publishes for a converged settle, in its order, starting at `t_ns`;
    /// `carry_offset_rad` alters the `carry_angle` topic's value. Closes the chunk.
    fn answer(
        &mut self,
        ns: &str,
        settings: &Settings,
        eq: &Equilibrium,
        command_stamp_ns: u64,
        t_ns: u64,
        carry_offset_rad: f64,
    ) {
        let stamp = Time::from_nanos(t_ns as i64);
        let pose = &eq.pose;
        let mut t = t_ns;
        let mut next = || {
            t += 10_000;
            t
        };
        self.put(
            &format!("{ns}/bucket_pose"),
            LATCHED_QOS,
            next(),
            t_ns,
            &publish::bucket_pose(pose, settings, stamp),
        );
        let carry = Float64 {
            data: pose.carry_or_nan_rad() + carry_offset_rad,
        };
        let tc = next();
        self.put(&format!("{ns}/carry_angle"), LATCHED_QOS, tc, tc, &carry);
        for (name, value) in publish::tensions(pose) {
            let tt = next();
            self.put(
                &format!("{ns}/tension/{name}"),
                LATCHED_QOS,
                tt,
                tt,
                &Float64 { data: value },
            );
        }
        let tf = next();
        self.put(
            "/tf",
            LATCHED_QOS,
            tf,
            tf,
            &publish::tf(pose, settings, stamp),
        );
        let state = publish::state(
            &eq.command,
            Time::from_nanos(command_stamp_ns as i64),
            pose,
            &eq.report,
            settings,
            stamp,
        );
        let ts = next();
        self.put(&format!("{ns}/state"), LATCHED_QOS, ts, ts, &state);
        self.w.flush().expect("flush");
    }

    fn drag(&mut self, ns: &str, t_ns: u64, sent_ns: u64, d: f64) {
        self.put(
            &format!("{ns}/drag_length_cmd"),
            COMMAND_QOS,
            t_ns,
            sent_ns,
            &Float64 { data: d },
        );
        self.w.flush().expect("flush");
    }

    fn size(&self) -> u64 {
        self.w.size_bytes()
    }

    fn finish(self) {
        self.w.finish().expect("finish");
    }
}

/// The node's run: initial equilibrium, a 14.6 ft drag command, its answer; plus a topic the
/// node does not have. Returns the file size after the command's chunk.
fn node_bag(path: &Path, ns: &str, carry_offset_rad: f64) -> u64 {
    let f = fixture();
    let mut b = Bag::new(path, &f.settings, ns);
    b.answer(ns, &f.settings, &f.initial, T0_NS - S, T0_NS, 0.0);
    let unknown = TopicInfo::new(
        "/camera/temperature",
        "sensor_msgs/msg/Temperature",
        "std_msgs/Header header\nfloat64 temperature\nfloat64 variance\n",
        offered_qos_profiles_yaml(&[QosProfile::reliable(10)], QosYamlStyle::Names),
    );
    b.raw(
        &unknown,
        T0_NS + S / 2,
        T0_NS + S / 2,
        &[0, 1, 0, 0, 1, 2, 3, 4],
    );
    let sent = T0_NS + 2 * S - 1_000_000;
    b.drag(ns, T0_NS + 2 * S, sent, f.step.command.drag_length_m);
    let cut = b.size();
    b.answer(
        ns,
        &f.settings,
        &f.step,
        sent,
        T0_NS + 8 * S,
        carry_offset_rad,
    );
    b.finish();
    cut
}

fn replay(args: &[&str]) -> (Output, Option<Value>) {
    let out = Process::new(bin())
        .arg("replay")
        .args(args)
        .output()
        .expect("run dragline replay");
    eprintln!(
        "dragline replay {args:?}: exit {:?}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    let json = serde_json::from_slice(&out.stdout).ok();
    (out, json)
}

fn settles(j: &Value) -> &Vec<Value> {
    j["run"]["settles"].as_array().expect("settles")
}

fn tmp(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

#[test]
fn a_faithful_bag_replays_exactly_and_an_unknown_topic_is_a_warning() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = tmp(&dir, "run.mcap");
    node_bag(&bag, "/dragline", 0.0);
    let (out, j) = replay(&[bag.to_str().expect("utf-8"), "--json"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let j = j.expect("JSON on stdout");
    assert_eq!(j["schema"], "dragline-replay/1");
    assert_eq!(j["status"], "match");
    assert_eq!(j["namespace"], "/dragline");
    assert_eq!(j["run"]["compared"], 2);
    assert_eq!(j["run"]["matched"], 2);
    for s in settles(&j) {
        assert_eq!(s["verdict"], "match", "{s}");
        let c = &s["comparison"];
        // The replay runs the node's own path: the same numbers, bit for bit.
        assert_eq!(c["max_position_m"], 0.0, "{c}");
        assert_eq!(c["max_carry_angle_deg"], 0.0, "{c}");
        assert_eq!(c["max_tension_rel"], 0.0, "{c}");
        // Position twice, carry angle twice, 9 segments × (start, end, max) and 9 topics.
        assert_eq!(c["checks"].as_array().map(Vec::len), Some(2 + 2 + 27 + 9));
    }
    assert_eq!(
        settles(&j)[1]["step"]["command"]["drag_length_m"],
        14.6 * FT
    );
    assert_eq!(
        j["unknown_topics"],
        serde_json::json!(["/camera/temperature (sensor_msgs/msg/Temperature)"])
    );
    let warned = j["warnings"].as_array().expect("warnings");
    assert!(
        warned.iter().any(|w| w
            .as_str()
            .is_some_and(|w| w.contains("/camera/temperature"))),
        "{warned:?}"
    );

    // The text summary says the same.
    let (out, _) = replay(&[bag.to_str().expect("utf-8")]);
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert_eq!(out.status.code(), Some(0));
    assert!(text.contains("2 of 2 compared equilibria match"), "{text}");
    assert!(text.contains("/camera/temperature"), "{text}");
}

#[test]
fn one_altered_value_is_a_mismatch_with_exit_code_5() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = tmp(&dir, "altered.mcap");
    // 0.02 deg on the second equilibrium's carry_angle topic (the state keeps the true value).
    node_bag(&bag, "/dragline", 0.02f64.to_radians());
    let (out, j) = replay(&[bag.to_str().expect("utf-8"), "--json"]);
    assert_eq!(out.status.code(), Some(5));
    let j = j.expect("JSON on stdout");
    assert_eq!(j["status"], "mismatch");
    assert_eq!(j["run"]["mismatched"], 1);
    let s = settles(&j);
    assert_eq!(s[0]["verdict"], "match");
    assert_eq!(s[1]["verdict"], "mismatch");
    let failed: Vec<&Value> = s[1]["comparison"]["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|c| c["ok"] == false)
        .collect();
    assert_eq!(failed.len(), 1, "{failed:?}");
    assert_eq!(failed[0]["quantity"], "carry_angle");
    let d = failed[0]["deviation"].as_f64().expect("deviation");
    assert!((d - 0.02).abs() < 1e-9, "{d}");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("1 of 2 recorded equilibria not reproduced")
    );

    // The text summary names the quantity; a looser tolerance accepts it.
    let (out, _) = replay(&[bag.to_str().expect("utf-8")]);
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert_eq!(out.status.code(), Some(5));
    assert!(text.contains("MISMATCH"), "{text}");
    assert!(text.contains("carry_angle: recorded"), "{text}");
    assert!(text.contains("1 of 2 compared equilibria match"), "{text}");
    let (out, _) = replay(&[bag.to_str().expect("utf-8"), "--carry-tol", "0.03"]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn a_command_superseded_mid_settle_is_coalesced_and_matches_within_tolerance() {
    let f = fixture();
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = tmp(&dir, "superseded.mcap");
    let ns = "/site/crane";
    let mut b = Bag::new(&bag, &f.settings, ns);
    b.answer(ns, &f.settings, &f.initial, T0_NS - S, T0_NS, 0.0);
    b.drag(ns, T0_NS + 2 * S, T0_NS + 2 * S, 14.1 * FT);
    let sent = T0_NS + 2 * S + 300_000_000;
    b.drag(ns, sent, sent, 14.6 * FT);
    b.answer(
        ns,
        &f.settings,
        &f.superseded_step,
        sent,
        T0_NS + 8 * S,
        0.0,
    );
    b.finish();
    let (out, j) = replay(&[bag.to_str().expect("utf-8"), "--json"]);
    let j = j.expect("JSON on stdout");
    assert_eq!(out.status.code(), Some(0), "{j}");
    assert_eq!(j["namespace"], ns);
    assert_eq!(j["commands"]["superseded"], 1);
    let s = settles(&j);
    assert_eq!(s.len(), 2, "the superseded 14.1 ft target is not settled");
    let c = &s[1]["comparison"];
    let (dp, da, dt) = (
        c["max_position_m"].as_f64().expect("p"),
        c["max_carry_angle_deg"].as_f64().expect("a"),
        c["max_tension_rel"].as_f64().expect("t"),
    );
    println!(
        "superseded path vs direct: position {dp:.3e} m, carry {da:.3e} deg, tension {dt:.3e} rel"
    );
    assert!(dp > 0.0 || da > 0.0, "another path is not bit-identical");
    assert!(dp < 1e-4 && da < 0.01 && dt < 1e-4);
}

#[test]
fn a_truncated_bag_replays_what_is_readable() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = tmp(&dir, "cut.mcap");
    let cut = node_bag(&bag, "/dragline", 0.0);
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(&bag)
        .expect("open");
    // Into the chunk of the second answer.
    file.set_len(cut + 200).expect("truncate");
    drop(file);
    let (out, j) = replay(&[bag.to_str().expect("utf-8"), "--json"]);
    let j = j.expect("JSON on stdout");
    assert_eq!(out.status.code(), Some(0), "{j}");
    assert_eq!(j["run"]["compared"], 1);
    assert_eq!(
        j["commands"]["unanswered"], 1,
        "the command's answer was cut off"
    );
    let w = j["warnings"].to_string();
    assert!(w.contains("no summary section"), "{w}");
    assert!(
        w.contains("last complete chunk") || w.contains("damaged"),
        "{w}"
    );
}

#[test]
fn files_that_are_not_replayable_bags_are_refused_with_exit_code_2() {
    let f = fixture();
    let dir = tempfile::tempdir().expect("tempdir");
    let text = tmp(&dir, "notes.mcap");
    std::fs::write(&text, "hoist 26.25 ft\n").expect("write");
    let empty = tmp(&dir, "empty.mcap");
    std::fs::write(&empty, "").expect("write");
    let missing = tmp(&dir, "missing.mcap");
    let nothing = tmp(&dir, "metadata-only.mcap");
    Bag::new(&nothing, &f.settings, "/dragline").finish();
    let two = tmp(&dir, "two-nodes.mcap");
    let mut b = Bag::new(&two, &f.settings, "/a");
    b.drag("/a", T0_NS, T0_NS, 4.4);
    b.drag("/b", T0_NS + 1, T0_NS + 1, 4.4);
    b.finish();
    // A directory is a bag directory; one without .mcap files is refused.
    let no_bag = tmp(&dir, "no-bag");
    std::fs::create_dir(&no_bag).expect("mkdir");
    for (path, needle) in [
        (&text, "not an MCAP file"),
        (&empty, "empty file"),
        (&missing, "missing.mcap"),
        (&no_bag, "a directory without any .mcap file"),
        (&nothing, "no command and no state messages"),
        (&two, "--namespace"),
    ] {
        let (out, _) = replay(&[path.to_str().expect("utf-8")]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{path:?}: {err}");
        assert!(err.contains(needle), "{path:?}: `{needle}` not in {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // The namespace can be named.
    let (out, _) = replay(&[two.to_str().expect("utf-8"), "--namespace", "/b"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no recorded equilibrium"), "{err}");
    // Tolerances in their ranges: negative, and so wide that any answer would pass.
    for (flag, v, says) in [
        (
            "--position-tol=-1",
            "",
            "--position-tol -1 m is outside [0, 0.1] m",
        ),
        (
            "--position-tol",
            "1e308",
            "--position-tol 1e308 m is outside",
        ),
        (
            "--carry-tol",
            "90",
            "--carry-tol 90 deg is outside [0, 10] deg",
        ),
        ("--tension-rel", "NaN", "--tension-rel NaN"),
        (
            "--tension-abs",
            "1e9",
            "--tension-abs 1e9 N is outside [0, 10000] N",
        ),
    ] {
        let args = [two.to_str().expect("utf-8"), flag, v];
        let (out, _) = replay(if v.is_empty() { &args[..2] } else { &args });
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {v}: {err}");
        assert!(err.contains(says), "{flag} {v}: `{says}` not in {err}");
    }
}

#[test]
fn a_bag_without_commands_replays_its_initial_equilibrium() {
    // A node started and stopped with no command records only its startup settle: the replay
    // checks that one, in the namespace the node's metadata names (no command topic says it).
    let f = fixture();
    let dir = tempfile::tempdir().expect("tempdir");
    let path = tmp(&dir, "answers-only.mcap");
    let mut b = Bag::new(&path, &f.settings, "/dragline");
    b.answer("/dragline", &f.settings, &f.initial, T0_NS - S, T0_NS, 0.0);
    b.finish();
    let (out, j) = replay(&[path.to_str().expect("utf-8"), "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let j = j.expect("json");
    assert_eq!(j["status"], "match");
    assert_eq!(j["namespace"], "/dragline");
    assert_eq!(j["commands"]["messages"], 0);
    assert_eq!(j["commands"]["answers"], 1);
    assert_eq!(j["run"]["compared"], 1);
    assert_eq!(j["run"]["matched"], 1);

    // The same bag with the startup answer off by 0.1 deg of carry is caught.
    let off = tmp(&dir, "answers-only-off.mcap");
    let mut b = Bag::new(&off, &f.settings, "/dragline");
    b.answer(
        "/dragline",
        &f.settings,
        &f.initial,
        T0_NS - S,
        T0_NS,
        0.1_f64.to_radians(),
    );
    b.finish();
    let (out, j) = replay(&[off.to_str().expect("utf-8"), "--json"]);
    assert_eq!(out.status.code(), Some(5));
    assert_eq!(j.expect("json")["run"]["mismatched"], 1);
}

/// A topic as a Humble `ros2 bag record` describes it: QoS policies as integers.
fn humble_topic<M: RosType>(topic: &str, qos: Qos) -> Arc<TopicInfo> {
    TopicInfo::new(
        topic,
        M::TYPE_NAME,
        M::definition(),
        offered_qos_profiles_yaml(&[qos.recorded()], QosYamlStyle::Integers),
    )
}

#[test]
fn a_rosbag2_recording_without_the_nodes_metadata_replays_from_its_first_state() {
    // As `ros2 bag record` of a node started at drag 14.6 ft under /crane, which was then sent
    // 15.1 ft: no `dragline` metadata, Humble QoS spelling, only state and commands recorded.
    let f = fixture();
    let dir = tempfile::tempdir().expect("tempdir");
    let bag = tmp(&dir, "rosbag2.mcap");
    let mut w = BagWriter::create(&bag, &BagWriteOptions::default()).expect("create bag");
    let state_topic =
        humble_topic::<dragline::node::msgs::EquilibriumState>("/crane/state", LATCHED_QOS);
    let cmd_topic = humble_topic::<Float64>("/crane/drag_length_cmd", COMMAND_QOS);
    let (st, cmd) = (
        w.add_topic(&state_topic).expect("t"),
        w.add_topic(&cmd_topic).expect("t"),
    );
    let state = |eq: &Equilibrium, stamp: u64| {
        publish::state(
            &eq.command,
            Time::from_nanos(stamp as i64),
            &eq.pose,
            &eq.report,
            &f.settings,
            Time::from_nanos(stamp as i64),
        )
    };
    // The node's startup answer at 14.6 ft (from a warm start here; the replay starts cold).
    w.write(
        st,
        1,
        T0_NS,
        T0_NS,
        &to_cdr(&state(&f.step, T0_NS - S)).expect("cdr"),
    )
    .expect("write");
    let sent = T0_NS + S;
    w.write(
        cmd,
        1,
        sent + 200_000,
        sent,
        &to_cdr(&Float64 { data: 15.1 * FT }).expect("cdr"),
    )
    .expect("write");
    w.write(
        st,
        2,
        T0_NS + 7 * S,
        T0_NS + 7 * S,
        &to_cdr(&state(&f.initial, sent)).expect("cdr"),
    )
    .expect("write");
    w.finish().expect("finish");

    let (out, j) = replay(&[bag.to_str().expect("utf-8"), "--json"]);
    let j = j.expect("JSON on stdout");
    assert_eq!(out.status.code(), Some(0), "{j:#}");
    assert_eq!(j["namespace"], "/crane");
    assert_eq!(j["rig"], "embedded reference rig");
    assert_eq!(j["initial"]["drag_length_m"], 14.6 * FT);
    assert_eq!(
        j["initial_source"],
        "the bag's first state, before any command"
    );
    assert!(
        j["warnings"]
            .to_string()
            .contains("no `dragline` metadata record"),
        "{}",
        j["warnings"]
    );
    assert_eq!(j["run"]["compared"], 2);
    assert_eq!(j["run"]["matched"], 2);
    for s in settles(&j) {
        let c = &s["comparison"];
        println!(
            "other path: position {} m, carry {} deg, tension {} rel",
            c["max_position_m"], c["max_carry_angle_deg"], c["max_tension_rel"]
        );
    }
}

#[test]
fn publish_refuses_bad_input_before_opening_dds() {
    // Each of these fails before a DDS participant exists, so it runs outside the namespace too.
    let dir = tempfile::tempdir().expect("tempdir");
    let text = tmp(&dir, "notes.mcap");
    std::fs::write(&text, "not a bag\n").expect("write");
    let inputs_only = tmp(&dir, "commands.mcap");
    let mut w = BagWriter::create(&inputs_only, &BagWriteOptions::default()).expect("bag");
    let t = humble_topic::<Float64>("/dragline/drag_length_cmd", COMMAND_QOS);
    let ch = w.add_topic(&t).expect("topic");
    w.write(
        ch,
        1,
        T0_NS,
        T0_NS,
        &to_cdr(&Float64 { data: 4.4 }).expect("cdr"),
    )
    .expect("write");
    w.finish().expect("finish");
    for (args, needle) in [
        (
            vec![text.to_str().expect("utf-8"), "--publish"],
            "not an MCAP file",
        ),
        (
            vec![inputs_only.to_str().expect("utf-8"), "--publish"],
            "no output topics to play",
        ),
        (
            vec![
                inputs_only.to_str().expect("utf-8"),
                "--publish",
                "--rate",
                "0",
            ],
            "--rate 0",
        ),
    ] {
        let (out, _) = replay(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: `{needle}` not in {err}");
    }
}

/// The replay stops a settle where the node would have: after the recorded `settle.max_wall`
/// of wall time. The node recorded here had a 0.1 s budget; the bag's answers converged
/// (settled without it), so the replay's over-budget settles are mismatches, said so.
#[test]
fn a_replayed_settle_keeps_the_recorded_wall_budget() {
    let f = fixture();
    let mut tight = f.settings.clone();
    tight.max_wall_s = 0.1;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = tmp(&dir, "tight.mcap");
    let mut b = Bag::new(&path, &tight, "/dragline");
    b.answer("/dragline", &tight, &f.initial, T0_NS - S, T0_NS, 0.0);
    b.finish();
    let started = std::time::Instant::now();
    let (out, j) = replay(&[path.to_str().expect("utf-8"), "--json"]);
    let wall = started.elapsed();
    assert_eq!(
        out.status.code(),
        Some(5),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let j = j.expect("JSON on stdout");
    let s = &settles(&j)[0];
    assert_eq!(s["replayed_outcome"], "over_budget", "{s}");
    assert_eq!(s["replayed_converged"], false, "{s}");
    let replayed_wall = s["wall_time_s"].as_f64().expect("wall time");
    assert!((0.1..0.5).contains(&replayed_wall), "{s}");
    // The cold settle takes seconds without the budget (the faithful-bag test replays it).
    assert!(wall.as_secs_f64() < 5.0, "the replay took {wall:?}");
}
