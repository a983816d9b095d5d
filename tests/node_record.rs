//! The node's own bag, read back with an independent reader: the real binary records while an
//! Eclipse Cyclone DDS peer (tests/python/node_record_peer.py) drives the paper's manoeuvre,
//! calls `~/settle` and listens to every output, and another sets a parameter as `ros2 param
//! set` does; SIGINT ends the run. The bag is then decoded by the Python `mcap` and
//! `mcap-ros2-support` packages from the schemas in the file alone
//! (tests/python/node_record_check.py) and compared with what the peer sent and received.
//!
//! What "counts equal" means here: every topic is reliable. For each output, the messages the
//! peer took form one unbroken run of the bag's messages of that topic (same values, same
//! order, nothing missing in between); what the bag holds before that run was logged before the
//! peer's first sample arrived (it had not joined yet, or it got only the latest latched one),
//! and what it holds after was logged less than 0.3 s before the peer stopped taking. Commands
//! and the service call: the bag holds exactly what the peer sent, the call as the two service
//! events Jazzy's introspection records (request received, response sent) on
//! `~/settle/_service_event`.
//!
//! Also: SIGKILL mid-run (the bag reads up to the last second), roll-over by duration, an
//! unwritable bag directory (the node keeps publishing and says so once on `/rosout`), and
//! `record:=false` (no file). Run inside `.ci/netns-run`.
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use common::node::*;
use common::paper::{ft, PAPER_DRAG_FT, PAPER_HOIST_FT};
use common::peer::{tf_rate_set_args, PyPeer};
use common::prereq;
use serde_json::Value;

const SEGMENTS: [&str; 9] = [
    "hoist_rope",
    "drag_rope",
    "dump_rope",
    "left_drag_chain",
    "right_drag_chain",
    "left_upper_hoist_chain",
    "right_upper_hoist_chain",
    "left_lower_hoist_chain",
    "right_lower_hoist_chain",
];

/// Every output topic of the node (default names) and its type.
fn outputs() -> Vec<(String, &'static str)> {
    let mut v: Vec<(String, &str)> = vec![
        (
            "/dragline/state".into(),
            "dragline_msgs/msg/EquilibriumState",
        ),
        (
            "/dragline/bucket_pose".into(),
            "geometry_msgs/msg/PoseStamped",
        ),
        ("/dragline/carry_angle".into(), "std_msgs/msg/Float64"),
        (
            "/dragline/dragline_equilibrium/markers".into(),
            "visualization_msgs/msg/MarkerArray",
        ),
        (
            "/dragline/dragline_equilibrium/transient".into(),
            "dragline_msgs/msg/EquilibriumState",
        ),
        ("/tf".into(), "tf2_msgs/msg/TFMessage"),
        ("/diagnostics".into(), "diagnostic_msgs/msg/DiagnosticArray"),
        (
            "/dragline/dragline_equilibrium/tight_line".into(),
            "dragline_msgs/msg/TightLine",
        ),
        ("/rosout".into(), "rcl_interfaces/msg/Log"),
    ];
    for s in SEGMENTS {
        v.push((format!("/dragline/tension/{s}"), "std_msgs/msg/Float64"));
    }
    v
}

const HOIST_CMD: &str = "/dragline/hoist_length_cmd";
const DRAG_CMD: &str = "/dragline/drag_length_cmd";
const SETTLE_EVENTS: &str = "/dragline/dragline_equilibrium/settle/_service_event";
const PARAMETER_EVENTS: &str = "/parameter_events";

fn unix_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

/// The `.mcap` files of the run directory in `dir`, by roll-over index (names checked).
fn bag_files(dir: &Path) -> Vec<PathBuf> {
    let mut v = common::run_files(dir);
    v.sort_by_key(|p| file_index(p));
    v
}

/// `n` of `dragline_<YYYYMMDDTHHMMSSZ>_<n>.mcap`, checking the rest of the name.
fn file_index(p: &Path) -> u32 {
    let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
    let parts: Vec<&str> = name.trim_end_matches(".mcap").split('_').collect();
    assert_eq!(parts.len(), 3, "bag file name {name}");
    assert_eq!(parts[0], "dragline", "{name}");
    let t = parts[1].as_bytes();
    assert!(
        t.len() == 16 && t[8] == b'T' && t[15] == b'Z',
        "start time in {name}"
    );
    parts[2].parse().expect("file index")
}

/// node_record_check.py's JSON for `files`.
fn read_bag(files: &[PathBuf], recover: bool) -> Value {
    let script = format!(
        "{}/tests/python/node_record_check.py",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut cmd = Command::new("python3");
    cmd.arg(script);
    if recover {
        cmd.arg("--recover");
    }
    let out = cmd.args(files).output().expect("run python3");
    assert!(
        out.status.success(),
        "node_record_check.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("checker JSON")
}

/// Every message of every file, per topic, in file then sequence order.
fn by_topic(bag: &Value) -> BTreeMap<String, Vec<Value>> {
    let mut out: BTreeMap<String, Vec<Value>> = BTreeMap::new();
    for f in bag["files"].as_array().expect("files") {
        let mut msgs: Vec<Value> = f["messages"].as_array().expect("messages").clone();
        msgs.sort_by_key(|m| m["sequence"].as_u64());
        for m in msgs {
            out.entry(m["topic"].as_str().unwrap_or_default().to_owned())
                .or_default()
                .push(m);
        }
    }
    out
}

/// The peer's `rx` (or `tx`) lines per topic: (unix time s, value).
fn peer_lines(peer: &PyPeer, key: &str) -> BTreeMap<String, Vec<(f64, Value)>> {
    let mut out: BTreeMap<String, Vec<(f64, Value)>> = BTreeMap::new();
    for line in &peer.seen {
        let Ok(v) = serde_json::from_str::<Value>(line) else {
            continue;
        };
        if let Some(topic) = v.get(key).and_then(Value::as_str) {
            out.entry(topic.to_owned())
                .or_default()
                .push((v["t"].as_f64().unwrap_or(f64::NAN), v["value"].clone()));
        }
    }
    out
}

/// The `/rosout` lines the peer received that say the node is not recording.
fn not_recording_lines(rx: &BTreeMap<String, Vec<(f64, Value)>>) -> Vec<&Value> {
    rx["/rosout"]
        .iter()
        .map(|(_, v)| v)
        .filter(|v| {
            v["msg"]
                .as_str()
                .is_some_and(|m| m.contains("NOT recording"))
        })
        .collect()
}

/// The `<node>: recorder` entry of the last `/diagnostics` message the peer received.
fn last_recorder_status(rx: &BTreeMap<String, Vec<(f64, Value)>>) -> Value {
    let (_, last) = rx["/diagnostics"].last().expect("diagnostics");
    last["status"]
        .as_array()
        .and_then(|s| {
            s.iter()
                .find(|st| st["name"] == "dragline_equilibrium: recorder")
        })
        .expect("recorder status")
        .clone()
}

fn ns_of(t: f64) -> u64 {
    (t * 1e9) as u64
}

/// The peer's samples of `topic` are one unbroken run of the bag's; returns its start index.
fn assert_run(topic: &str, bag: &[Value], seen: &[(f64, Value)]) -> usize {
    let first = &seen[0].1;
    let start = bag
        .iter()
        .position(|m| &m["value"] == first)
        .unwrap_or_else(|| panic!("{topic}: the peer's first sample is not in the bag"));
    assert!(
        bag.len() >= start + seen.len(),
        "{topic}: the peer got {} samples, the bag has {} from the first of them",
        seen.len(),
        bag.len() - start
    );
    for (k, (_, v)) in seen.iter().enumerate() {
        assert_eq!(
            &bag[start + k]["value"],
            v,
            "{topic}: sample {k} of the peer differs from bag message {}",
            start + k
        );
    }
    start
}

/// The whole comparison of an output topic (see the module doc); `stop_ns` when the peer
/// stopped taking.
fn assert_output_matches(topic: &str, bag: &[Value], seen: &[(f64, Value)], stop_ns: u64) {
    let start = assert_run(topic, bag, seen);
    let first_rx_ns = ns_of(seen[0].0);
    for m in &bag[..start] {
        let log = m["log_time"].as_u64().unwrap_or(u64::MAX);
        assert!(
            log < first_rx_ns,
            "{topic}: bag message logged at {log} ns, after the peer's first sample \
             ({first_rx_ns} ns), is missing from what the peer got"
        );
    }
    for m in &bag[start + seen.len()..] {
        let log = m["log_time"].as_u64().unwrap_or(0);
        assert!(
            log + 300_000_000 >= stop_ns,
            "{topic}: bag message logged at {log} ns, 0.3 s or more before the peer stopped \
             taking ({stop_ns} ns), never reached the peer"
        );
    }
}

/// `dragline ARGS` (the binary under test), which must succeed; its stdout.
fn dragline_cli(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_dragline"))
        .args(args)
        .output()
        .expect("run dragline");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "dragline {args:?}: {text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn tmpdir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("node_record")
        .tempdir()
        .expect("temporary directory")
}

/// The node with the paper's engine: these bags hold its settles and their `~/transient`
/// stream (the default static engine jumps to each answer and sends none).
fn start_node(domain: u16, extra: &[&str]) -> NodeProcess {
    let mut args = vec!["node", "--ros-args", "-p", "engine:=dynamic"];
    args.extend_from_slice(extra);
    NodeProcess::start_settled(domain, &args)
}

fn manoeuvre_args(drags_ft: &[f64], settle_ft: Option<f64>) -> Vec<String> {
    let drags: Vec<String> = drags_ft.iter().map(|d| format!("{}", ft(*d))).collect();
    let mut v = vec![
        "manoeuvre".to_string(),
        "60".to_string(),
        "/dragline".to_string(),
        format!("{}", ft(PAPER_HOIST_FT)),
        drags.join(","),
    ];
    if let Some(s) = settle_ft {
        v.push(format!("{}", ft(s)));
    }
    v
}

fn run_peer(domain: u16, args: &[String]) -> PyPeer {
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    PyPeer::start("node_record_peer.py", domain, &refs)
}

fn stop_with_sigterm(node: &mut NodeProcess) {
    stop_with(node, "TERM");
}

/// Sends `SIG<signal>` and waits for a clean exit with the bag finished.
fn stop_with(node: &mut NodeProcess, signal: &str) {
    node.signal(signal);
    let status = node
        .wait_exit(Duration::from_secs(10))
        .unwrap_or_else(|| panic!("no exit after SIG{signal}"));
    assert!(
        status.success(),
        "exit status {status:?}:\n{}",
        node.stderr_text()
    );
    assert!(
        node.wait_stderr("bag finished", Duration::from_secs(1)) || !node.running(),
        "{}",
        node.stderr_text()
    );
}

fn f64_of(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn stamp_ns(v: &Value) -> u64 {
    v["sec"].as_u64().unwrap_or(0) * 1_000_000_000 + v["nanosec"].as_u64().unwrap_or(0)
}

#[test]
fn a_runs_bag_holds_the_paper_manoeuvre_as_the_peer_saw_it() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 61;
    let dir = tmpdir();
    let bags = dir.path().join("bags");
    let bag_param = format!("bag_directory:={}", bags.display());
    let t_start = unix_ns();
    let mut node = start_node(domain, &["-p", &bag_param]);
    let mut peer = run_peer(domain, &manoeuvre_args(&PAPER_DRAG_FT, Some(14.1)));
    let code = peer.finish(Duration::from_secs(300));
    let seen = peer
        .seen
        .iter()
        .filter(|l| !l.contains("\"rx\""))
        .cloned()
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(code, Some(0), "peer failed:\n{seen}");
    // `ros2 param set` as a Cyclone install sends it: an accepted change, then one refused.
    let set_args = tf_rate_set_args("/dragline/dragline_equilibrium", "60");
    let mut set = PyPeer::start_ready("cyclone_peer.py", domain, &set_args);
    assert_eq!(
        set.finish(Duration::from_secs(90)),
        Some(0),
        "{:?}",
        set.seen
    );
    std::thread::sleep(Duration::from_millis(300));
    stop_with(&mut node, "INT");
    let t_end = unix_ns();
    let stop_ns = ns_of(f64_of(&peer.values("done")[0]));

    // One finished file, named by the start time, in the run's bag directory with its
    // metadata.yaml, which `dragline bag-info` and `rosbags` read.
    let files = bag_files(&bags);
    assert_eq!(files.len(), 1, "{files:?}");
    assert_eq!(file_index(&files[0]), 0);
    let run_dir = files[0].parent().expect("run directory").to_path_buf();
    assert!(
        run_dir.join("metadata.yaml").is_file(),
        "no metadata.yaml after SIGTERM"
    );
    let info = dragline_cli(&["bag-info", run_dir.to_str().expect("utf-8")]);
    assert!(info.contains("messages, as the files hold"), "{info}");
    let rosbags = rosbags_check(&run_dir);
    if !rosbags.is_null() {
        // The ~/settle call: its two service events, decoded as the Python reader did.
        let t = SETTLE_EVENTS;
        assert_eq!(rosbags["metadata"]["topics"][t]["count"], 2, "{rosbags}");
        assert_eq!(rosbags["decoded"]["counts"][t], 2, "{rosbags}");
    }
    let bag = read_bag(&files, false);
    let file = &bag["files"][0];
    assert_eq!(file["summary"], true);
    assert_eq!(file["profile"], "ros2");
    assert_eq!(file["compression"], serde_json::json!(["zstd"]));
    let messages = file["messages"].as_array().expect("messages");
    assert_eq!(
        file["statistics"]["message_count"].as_u64(),
        Some(messages.len() as u64)
    );

    // Every topic, with its type's schema, and nothing else.
    let mut expected: BTreeMap<String, &str> = outputs().into_iter().collect();
    expected.insert(HOIST_CMD.into(), "std_msgs/msg/Float64");
    expected.insert(DRAG_CMD.into(), "std_msgs/msg/Float64");
    expected.insert(SETTLE_EVENTS.into(), "dragline_msgs/srv/Settle_Event");
    expected.insert(PARAMETER_EVENTS.into(), "rcl_interfaces/msg/ParameterEvent");
    let channels: BTreeMap<String, &str> = file["channels"]
        .as_array()
        .expect("channels")
        .iter()
        .map(|c| {
            assert_eq!(c["message_encoding"], "cdr");
            // As rosbag2 would for a type it has as IDL: the service event, whose `srv` halves
            // only IDL names in a way every reader resolves.
            let encoding = if c["topic"] == SETTLE_EVENTS {
                "ros2idl"
            } else {
                "ros2msg"
            };
            assert_eq!(c["schema_encoding"], encoding, "{c}");
            assert_eq!(c["has_qos"], true);
            (
                c["topic"].as_str().unwrap_or_default().to_owned(),
                c["schema_name"].as_str().unwrap_or_default(),
            )
        })
        .collect();
    assert_eq!(channels, expected);

    // Metadata: the rig as loaded and the parameters, at startup and after the change.
    let meta = file["metadata"].as_array().expect("metadata");
    assert_eq!(meta.len(), 2, "{meta:?}");
    let changed = meta[1]["metadata"]["parameters"]
        .as_str()
        .unwrap_or_default();
    assert!(changed.contains("    tf_rate: 5.0\n"), "{changed}");
    let m = &meta[0]["metadata"];
    assert_eq!(meta[0]["name"], "dragline");
    assert_eq!(m["node_name"], "dragline_equilibrium");
    assert_eq!(m["namespace"], "/dragline");
    assert_eq!(m["version"], env!("CARGO_PKG_VERSION"));
    let rig_yaml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/config/reference-rig.yaml"
    ))
    .expect("reference rig");
    assert_eq!(m["rig_yaml"].as_str(), Some(rig_yaml.as_str()));
    let params = m["parameters"].as_str().unwrap_or_default();
    assert!(params.starts_with("/dragline/dragline_equilibrium:\n  ros__parameters:\n"));
    assert!(
        params.contains(&format!("    bag_directory: \"{}\"\n", bags.display())),
        "{params}"
    );
    assert!(params.contains("    record: true\n"), "{params}");
    assert!(params.contains("    reel_speed: 0.1524\n"), "{params}");

    let topics = by_topic(&bag);
    // Log times inside the run; publish time = the stamp where the message has one.
    for (topic, msgs) in &topics {
        let mut last = 0;
        for (k, msg) in msgs.iter().enumerate() {
            assert_eq!(msg["sequence"].as_u64(), Some(k as u64), "{topic}");
            let log = msg["log_time"].as_u64().unwrap_or(0);
            assert!((t_start..=t_end).contains(&log), "{topic}: log time {log}");
            assert!(log >= last, "{topic}: log times go back");
            last = log;
            let publish = msg["publish_time"].as_u64().unwrap_or(0);
            let v = &msg["value"];
            let stamp = if v.get("header").is_some() {
                Some(stamp_ns(&v["header"]["stamp"]))
            } else if topic == "/rosout" {
                Some(stamp_ns(&v["stamp"]))
            } else if topic == "/tf" {
                Some(stamp_ns(&v["transforms"][0]["header"]["stamp"]))
            } else if topic.ends_with("/markers") {
                Some(stamp_ns(&v["markers"][0]["header"]["stamp"]))
            } else if topic == SETTLE_EVENTS {
                Some(stamp_ns(&v["info"]["stamp"]))
            } else if topic == PARAMETER_EVENTS {
                Some(stamp_ns(&v["stamp"]))
            } else {
                None
            };
            match stamp {
                Some(s) => assert_eq!(publish, s, "{topic}: publish time is the stamp"),
                None if topic.ends_with("_cmd") => {
                    // The sender's source timestamp: before the node took it, within 0.5 s.
                    assert!(publish <= log && log - publish < 500_000_000, "{topic}")
                }
                None => assert_eq!(publish, log, "{topic}: no stamp: the send time"),
            }
        }
    }

    // Commands and the service call: exactly what the peer sent.
    let tx = peer_lines(&peer, "tx");
    for topic in [HOIST_CMD, DRAG_CMD] {
        let sent: Vec<&Value> = tx[topic].iter().map(|(_, v)| v).collect();
        let recorded: Vec<&Value> = topics[topic].iter().map(|m| &m["value"]).collect();
        assert_eq!(recorded, sent, "{topic}");
    }
    assert_eq!(tx[DRAG_CMD].len(), PAPER_DRAG_FT.len());
    assert_settle_events(&topics[SETTLE_EVENTS], &peer);
    assert_parameter_events(&topics[PARAMETER_EVENTS]);

    // Every output: what the peer received is an unbroken run of the bag.
    let rx = peer_lines(&peer, "rx");
    for (topic, _) in outputs() {
        let got = rx
            .get(&topic)
            .unwrap_or_else(|| panic!("the peer got nothing on {topic}"));
        assert_output_matches(&topic, &topics[&topic], got, stop_ns);
    }

    // The converged states of the manoeuvre: carry angle, pose and tensions in the bag equal
    // what the peer received, on `state` and on the single-value topics published with it.
    let steps = peer.values("step");
    assert_eq!(steps.len(), PAPER_DRAG_FT.len());
    for step in &steps {
        let state = &step["state"];
        let recorded = topics["/dragline/state"]
            .iter()
            .find(|m| m["value"] == *state)
            .unwrap_or_else(|| panic!("converged state for drag {} not in the bag", step["drag"]));
        assert_eq!(recorded["value"]["report"]["converged"], true);
        let at = recorded["log_time"].as_u64().unwrap_or(0);
        // The last of each topic published just before this state (the node publishes the
        // single-value topics first, `state` last).
        let latest = |topic: &str| -> Value {
            topics[topic]
                .iter()
                .rev()
                .find(|m| m["log_time"].as_u64().unwrap_or(u64::MAX) <= at)
                .map(|m| m["value"].clone())
                .unwrap_or(Value::Null)
        };
        assert_eq!(
            latest("/dragline/carry_angle")["data"],
            state["carry_angle"]
        );
        assert_eq!(f64_of(&step["carry_angle"]), f64_of(&state["carry_angle"]));
        assert_eq!(
            latest("/dragline/bucket_pose")["pose"],
            state["bucket_pose"]
        );
        for seg in state["segments"].as_array().expect("segments") {
            let name = seg["name"].as_str().unwrap_or_default();
            assert_eq!(
                latest(&format!("/dragline/tension/{name}"))["data"],
                seg["tension_max"],
                "{name}"
            );
        }
    }
    // The paper's carry angles, as the node computes them (tests/node_cyclone.rs).
    let carry_deg: Vec<f64> = steps
        .iter()
        .map(|s| f64_of(&s["carry_angle"]).to_degrees())
        .collect();
    for (got, want) in carry_deg.iter().zip([-66.3, -50.3, -33.5, -20.1, -9.2]) {
        assert!((got - want).abs() < 0.15, "carry angles {carry_deg:?}");
    }

    // Foxglove's own libraries decode every message of the same file, with the same values.
    if prereq::foxglove_js("node_record") {
        let fox = foxglove_decode(&files[0], &["/dragline/state", "/dragline/carry_angle"]);
        assert_eq!(fox["profile"], "ros2");
        assert_eq!(fox["complete"], true, "Foxglove's reader stopped early");
        let topics = fox["topics"].as_object().expect("topics");
        let ours = by_topic(&bag);
        assert_eq!(
            topics.keys().collect::<BTreeSet<_>>(),
            ours.keys().collect::<BTreeSet<_>>()
        );
        for (topic, t) in topics {
            assert_eq!(t["failed"], 0, "{topic}: {}", t["error"]);
            assert_eq!(
                t["decoded"].as_u64(),
                Some(ours[topic].len() as u64),
                "{topic}"
            );
        }
        // The last state and carry angle, field for field, as the Python reader decoded them.
        for topic in ["/dragline/state", "/dragline/carry_angle"] {
            let theirs = &fox["last"][topic];
            let ours = &ours[topic].last().expect("a message")["value"];
            assert!(same_json(theirs, ours), "{topic}:\n{theirs}\nvs\n{ours}");
        }
    }
}

/// The `~/settle` call as its two service events: REQUEST_RECEIVED (1) with the request the
/// peer sent, then RESPONSE_SENT (2) with the reply it got, both naming the call as
/// rmw_cyclonedds' header did (client id, sequence number 1) and stamped in order.
/// `/parameter_events` as rclcpp publishes it: at startup every parameter as new, then the one
/// accepted change (the refused one publishes nothing).
fn assert_parameter_events(events: &[Value]) {
    assert_eq!(events.len(), 2, "{events:?}");
    let (startup, change) = (&events[0]["value"], &events[1]["value"]);
    for e in [startup, change] {
        assert_eq!(e["node"], "/dragline/dragline_equilibrium");
        assert_eq!(e["deleted_parameters"], serde_json::json!([]));
    }
    let new = startup["new_parameters"]
        .as_array()
        .expect("new parameters");
    let names: Vec<&str> = new.iter().filter_map(|p| p["name"].as_str()).collect();
    for n in [
        "tf_rate",
        "transient_rate",
        "service_mapping",
        "use_sim_time",
        "record",
    ] {
        assert!(names.contains(&n), "{n} not announced: {names:?}");
    }
    let tf = new
        .iter()
        .find(|p| p["name"] == "tf_rate")
        .expect("tf_rate");
    assert_eq!(tf["value"]["type"], 3);
    assert_eq!(f64_of(&tf["value"]["double_value"]), 10.0);
    let changed = change["changed_parameters"].as_array().expect("changed");
    assert_eq!(changed.len(), 1, "{change}");
    assert_eq!(changed[0]["name"], "tf_rate");
    assert_eq!(f64_of(&changed[0]["value"]["double_value"]), 5.0);
    assert_eq!(change["new_parameters"], serde_json::json!([]));
}

fn assert_settle_events(events: &[Value], peer: &PyPeer) {
    let call = &peer.values("settle_call")[0];
    assert_eq!(events.len(), 2, "{events:?}");
    let (req, resp) = (&events[0]["value"], &events[1]["value"]);
    assert_eq!(req["info"]["event_type"], 1);
    assert_eq!(resp["info"]["event_type"], 2);
    let id = call["client_id"].as_u64().unwrap_or_default();
    let mut gid: Vec<Value> = id.to_le_bytes().iter().map(|b| Value::from(*b)).collect();
    gid.resize(16, Value::from(0));
    for e in [req, resp] {
        assert_eq!(e["info"]["client_gid"], Value::from(gid.clone()), "{e}");
        assert_eq!(e["info"]["sequence_number"], call["seq"]);
    }
    assert_eq!(req["request"], Value::from(vec![call["request"].clone()]));
    assert_eq!(req["response"], serde_json::json!([]));
    assert_eq!(resp["request"], serde_json::json!([]));
    assert_eq!(
        resp["response"],
        Value::from(vec![peer.values("reply")[0].clone()])
    );
    assert!(stamp_ns(&req["info"]["stamp"]) <= stamp_ns(&resp["info"]["stamp"]));
}

/// tests/python/rosbag2_check.py on a run directory: the `rosbags` library opens it as a
/// rosbag2 bag (its `Reader` parses metadata.yaml, `AnyReader` decodes from the bag's own
/// schemas). Checks that metadata.yaml says what the files hold (per topic, per file and in
/// all, counted by the independent `mcap` reader) and that every message of every topic,
/// service events included, decodes. Returns the report.
fn rosbags_check(run_dir: &Path) -> Value {
    let script = format!(
        "{}/tests/python/rosbag2_check.py",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = Command::new("python3")
        .arg(script)
        .arg(run_dir)
        .output()
        .expect("run python3");
    let err = String::from_utf8_lossy(&out.stderr);
    if out.status.code() == Some(2) && !prereq::python_missing(&err, "rosbags") {
        return Value::Null;
    }
    assert!(out.status.success(), "rosbag2_check.py failed: {err}");
    let r: Value = serde_json::from_slice(&out.stdout).expect("rosbag2_check.py JSON");
    let m = &r["metadata"];
    assert_eq!(m["version"], 9);
    assert_eq!(m["storage"], "mcap");
    assert_eq!(m["ros_distro"], "jazzy");
    let files = r["files"].as_object().expect("files");
    let names: Vec<&String> = files.keys().collect();
    assert_eq!(m["files"].as_array().map(Vec::len), Some(names.len()));
    assert_eq!(m["relative_file_paths"], m["files"]);
    let in_files: u64 = files.values().filter_map(|f| f["count"].as_u64()).sum();
    assert!(in_files > 0);
    assert_eq!(
        m["message_count"].as_u64(),
        Some(in_files),
        "metadata.yaml vs the files"
    );
    let topics = m["topics"].as_object().expect("topics");
    for (topic, t) in topics {
        let counted: u64 = files
            .values()
            .filter_map(|f| f["topics"][topic.as_str()].as_u64())
            .sum();
        assert_eq!(
            t["count"].as_u64(),
            Some(counted),
            "{topic}: metadata.yaml vs the files"
        );
        assert_eq!(t["qos_profiles"], 1, "{topic}");
        assert_eq!(t["serialization_format"], "cdr", "{topic}");
        assert_eq!(
            r["decoded"]["counts"][topic.as_str()].as_u64().unwrap_or(0),
            counted,
            "{topic}: rosbags decoded {} of {counted} ({})",
            r["decoded"]["counts"][topic.as_str()],
            r["decoded"]["errors"][topic.as_str()]
        );
    }
    let errors = r["decoded"]["errors"].as_object().expect("errors");
    assert!(errors.is_empty(), "rosbags failed on {errors:?}");
    // Type hashes (RIHS01): ours, in metadata.yaml and the channels, equal the one rosbags
    // computes from the bag's definitions (AnyReader also checks them when it opens the bag)
    // and, for the standard types, the one of rosbags' own ROS 2 Jazzy type store.
    let mut standard = 0;
    for (topic, h) in r["type_hashes"].as_object().expect("type hashes") {
        let ours = h["metadata"].as_str().unwrap_or_default();
        assert!(
            ours.starts_with("RIHS01_") && ours.len() == 71,
            "{topic}: {ours:?}"
        );
        assert_eq!(h["rosbags"], h["metadata"], "{topic}");
        if !h["jazzy"].is_null() {
            assert_eq!(
                h["jazzy"], h["metadata"],
                "{topic}: against ROS 2 Jazzy's type"
            );
            standard += 1;
        }
    }
    assert!(standard >= 10, "only {standard} topics of standard types");
    r
}

/// Equal JSON, numbers compared as f64 (JavaScript writes 1.0 as `1`).
fn same_json(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_json(p, q))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

/// tests/js/foxglove_decode.mjs's JSON for `file`: per topic the messages Foxglove's libraries
/// decoded and failed, and the last decoded message of each of `show`.
fn foxglove_decode(file: &Path, show: &[&str]) -> Value {
    let script = format!(
        "{}/tests/js/foxglove_decode.mjs",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = Command::new("node")
        .arg(&script)
        .arg(file)
        .args(show)
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "foxglove_decode.mjs failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("decoder JSON")
}

#[test]
fn sigkill_leaves_a_bag_readable_up_to_the_last_second() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 62;
    let dir = tmpdir();
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = start_node(domain, &["-p", &bag_param]);
    let mut peer = run_peer(domain, &manoeuvre_args(&[14.6, 14.1, 13.6, 13.1], None));
    assert!(
        peer.wait_for(Duration::from_secs(120), |v| v
            .get("step")
            .is_some_and(|s| (f64_of(&s["drag"]) - ft(14.1)).abs() < 1e-9))
            .is_some(),
        "second step not reached"
    );
    // Into the next settle: the transient stream is flowing.
    std::thread::sleep(Duration::from_millis(1500));
    let kill_ns = unix_ns();
    node.signal("KILL");
    let status = node.wait_exit(Duration::from_secs(5)).expect("killed");
    assert!(!status.success());
    std::thread::sleep(Duration::from_millis(300));
    let _ = peer.child.kill();
    let _ = peer.finish(Duration::from_secs(2));

    let files = bag_files(dir.path());
    assert_eq!(files.len(), 1, "{files:?}");
    // No summary: a reader that needs it refuses; the recovering one reads up to the cut.
    let plain = Command::new("python3")
        .arg(format!(
            "{}/tests/python/node_record_check.py",
            env!("CARGO_MANIFEST_DIR")
        ))
        .arg(&files[0])
        .output()
        .expect("run python3");
    assert!(!plain.status.success(), "a killed bag has no summary");
    let bag = read_bag(&files, true);
    let topics = by_topic(&bag);
    let last_log = topics
        .values()
        .flatten()
        .filter_map(|m| m["log_time"].as_u64())
        .max()
        .unwrap_or(0);
    assert!(
        last_log + 1_100_000_000 >= kill_ns,
        "the bag ends {} ms before the kill",
        (kill_ns - last_log) / 1_000_000
    );
    assert_eq!(bag["files"][0]["metadata"][0]["name"], "dragline");
    // Killed: no metadata.yaml. `bag-info --reindex` rewrites the file with a summary (the
    // original kept) and writes metadata.yaml; then `rosbags` reads every recovered message.
    let run_dir = files[0].parent().expect("run directory").to_path_buf();
    assert!(!run_dir.join("metadata.yaml").exists());
    let run = run_dir.to_str().expect("utf-8");
    assert!(dragline_cli(&["bag-info", run]).contains("none readable"));
    let reindexed = dragline_cli(&["bag-info", "--reindex", run]);
    assert!(
        reindexed.contains("had no summary: rewritten"),
        "{reindexed}"
    );
    let recovered: usize = by_topic(&bag).values().map(Vec::len).sum();
    let rosbags = rosbags_check(&run_dir);
    if !rosbags.is_null() {
        assert_eq!(
            rosbags["metadata"]["message_count"].as_u64(),
            Some(recovered as u64)
        );
    }
    let orig = run_dir.join(format!(
        "{}.orig",
        files[0].file_name().and_then(|n| n.to_str()).expect("name")
    ));
    assert!(orig.is_file(), "the original is kept");
    assert!(dragline_cli(&["bag-info", run]).contains("as the files hold"));
    // Everything the peer received more than 1.1 s before the kill is in the bag, in order.
    let rx = peer_lines(&peer, "rx");
    let mut compared = 0;
    for (topic, seen) in &rx {
        let early: Vec<(f64, Value)> = seen
            .iter()
            .filter(|(t, _)| ns_of(*t) + 1_100_000_000 < kill_ns)
            .cloned()
            .collect();
        if early.is_empty() {
            continue;
        }
        let bag_msgs = topics
            .get(topic)
            .unwrap_or_else(|| panic!("{topic} missing from the recovered bag"));
        assert_run(topic, bag_msgs, &early);
        compared += early.len();
    }
    let tx = peer_lines(&peer, "tx");
    for (topic, sent) in &tx {
        let early: Vec<&Value> = sent
            .iter()
            .filter(|(t, _)| ns_of(*t) + 1_100_000_000 < kill_ns)
            .map(|(_, v)| v)
            .collect();
        let recorded: Vec<&Value> = topics[topic].iter().map(|m| &m["value"]).collect();
        assert_eq!(&recorded[..early.len()], &early[..], "{topic}");
    }
    assert!(compared > 50, "only {compared} samples compared");
    eprintln!(
        "kill -9: the recovered bag ends {} ms before the kill; {compared} samples the peer got \
         over 1.1 s before it all in the bag ({})",
        (kill_ns - last_log) / 1_000_000,
        bag["files"][0]["stopped_by"]
    );
}

/// A run of the node with roll-over `limit` (`max_bag_...:=...`) while the peer drives two
/// steps: at least 4 files `_0`, `_1`, ... of one stem, each finished with its summary and
/// metadata, not overlapping in time, sequences continuous across them, and nothing the peer
/// sent or got missing. Returns the directory (deleted when dropped), the files and the
/// checker's JSON.
fn roll_over_run(domain: u16, limit: &str) -> (tempfile::TempDir, Vec<PathBuf>, Value) {
    let dir = tmpdir();
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = start_node(domain, &["-p", &bag_param, "-p", limit]);
    let mut peer = run_peer(domain, &manoeuvre_args(&[15.1, 14.6], None));
    let code = peer.finish(Duration::from_secs(120));
    assert_eq!(code, Some(0), "peer failed");
    stop_with_sigterm(&mut node);
    let stop_ns = ns_of(f64_of(&peer.values("done")[0]));

    let files = bag_files(dir.path());
    assert!(files.len() >= 4, "{files:?}");
    eprintln!("{limit}: {} files of one run", files.len());
    let indices: Vec<u32> = files.iter().map(|f| file_index(f)).collect();
    assert_eq!(indices, (0..files.len() as u32).collect::<Vec<_>>());
    let stems: BTreeSet<String> = files
        .iter()
        .map(|f| {
            let n = f.file_name().and_then(|n| n.to_str()).unwrap_or_default();
            n[..n.rfind('_').unwrap_or(0)].to_owned()
        })
        .collect();
    assert_eq!(stems.len(), 1, "one run, one stem: {stems:?}");
    // Every file finished with its summary and its metadata, spanning less than the duration
    // limit (1.5 s under a size limit, to catch a run that never rolls over by time).
    let span_ns = limit
        .strip_prefix("max_bag_duration:=")
        .and_then(|v| v.parse::<f64>().ok())
        .map_or(1_500_000_000, |s| (s * 1e9) as u64);
    let bag = read_bag(&files, false);
    let mut previous_end = 0;
    for f in bag["files"].as_array().expect("files") {
        assert_eq!(f["summary"], true);
        assert_eq!(f["metadata"][0]["name"], "dragline");
        let s = &f["statistics"];
        let (a, b) = (
            s["message_start_time"].as_u64().unwrap_or(0),
            s["message_end_time"].as_u64().unwrap_or(0),
        );
        assert!(
            b - a < span_ns,
            "{} spans {} ms",
            f["path"],
            (b - a) / 1_000_000
        );
        // Log times are taken on the node's threads just before queueing, so neighbours can
        // swap by microseconds; files must not overlap by more than that.
        assert!(a + 5_000_000 >= previous_end, "files overlap in log time");
        previous_end = b;
        assert_eq!(
            s["message_count"].as_u64(),
            f["messages"].as_array().map(|m| m.len() as u64)
        );
    }
    // Sequences continue across files with no gap, and the peer's samples are all there.
    let topics = by_topic(&bag);
    for (topic, msgs) in &topics {
        let seqs: Vec<u64> = msgs.iter().filter_map(|m| m["sequence"].as_u64()).collect();
        assert_eq!(seqs, (0..msgs.len() as u64).collect::<Vec<_>>(), "{topic}");
    }
    let rx = peer_lines(&peer, "rx");
    for (topic, _) in outputs() {
        assert_output_matches(&topic, &topics[&topic], &rx[&topic], stop_ns);
    }
    let tx = peer_lines(&peer, "tx");
    for (topic, sent) in &tx {
        let sent: Vec<&Value> = sent.iter().map(|(_, v)| v).collect();
        let recorded: Vec<&Value> = topics[topic].iter().map(|m| &m["value"]).collect();
        assert_eq!(recorded, sent, "{topic}");
    }
    (dir, files, bag)
}

#[test]
fn files_roll_over_by_duration_without_losing_a_message() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let (_dir, files, bag) = roll_over_run(63, "max_bag_duration:=0.75");
    // One run directory: metadata.yaml lists every file in roll-over order, `rosbags` reads
    // them all, and `dragline replay` replays the directory as one recording.
    let run_dir = files[0].parent().expect("run directory").to_path_buf();
    let rosbags = rosbags_check(&run_dir);
    if !rosbags.is_null() {
        let names: Vec<String> = files
            .iter()
            .filter_map(|f| f.file_name().and_then(|n| n.to_str()).map(String::from))
            .collect();
        assert_eq!(rosbags["metadata"]["files"], serde_json::json!(names));
    }
    let out = Command::new(env!("CARGO_BIN_EXE_dragline"))
        .args(["replay", "--json"])
        .arg(&run_dir)
        .output()
        .expect("run dragline replay");
    let j: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "replay JSON ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    assert_eq!(out.status.code(), Some(0), "{j:#}");
    assert_eq!(j["status"], "match", "{j:#}");
    // Every command message of every file (the peer's hoist and drag commands).
    let topics = by_topic(&bag);
    let sent = topics.get(HOIST_CMD).map_or(0, Vec::len) + topics.get(DRAG_CMD).map_or(0, Vec::len);
    assert!(sent >= 2);
    assert_eq!(j["commands"]["messages"], sent, "{:#}", j["commands"]);
    assert!(j["run"]["matched"].as_u64() >= Some(2), "{:#}", j["run"]);
    for f in bag["files"].as_array().expect("files") {
        let s = &f["statistics"];
        let span = s["message_end_time"].as_u64().unwrap_or(0)
            - s["message_start_time"].as_u64().unwrap_or(0);
        assert!(
            span < 1_500_000_000,
            "{} spans {} ms",
            f["path"],
            span / 1_000_000
        );
    }
}

#[test]
fn files_roll_over_by_size_without_losing_a_message() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let limit: u64 = 16 * 1024;
    let (_dir, files, _) = roll_over_run(67, &format!("max_bag_size:={limit}"));
    // A file ends at the first chunk boundary past the limit: every one but the last is at
    // least that big.
    for f in &files[..files.len() - 1] {
        let size = std::fs::metadata(f).map(|m| m.len()).unwrap_or(0);
        assert!(size >= limit, "{} is {size} bytes", f.display());
    }
}

#[test]
fn unwritable_bag_directory_is_reported_once_and_the_node_keeps_publishing() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 64;
    let dir = tmpdir();
    // A regular file where a directory should be: no one, not even root, can create under it.
    let blocker = dir.path().join("not_a_directory");
    std::fs::write(&blocker, b"x").expect("write");
    let bags = blocker.join("bags");
    let bag_param = format!("bag_directory:={}", bags.display());
    let mut node = start_node(domain, &["-p", &bag_param]);
    // Long enough for the recorder's retries (every 5 s) to fail again.
    let mut peer = run_peer(domain, &manoeuvre_args(&[15.1, 14.6, 15.1], None));
    let code = peer.finish(Duration::from_secs(120));
    assert_eq!(code, Some(0), "the node stopped answering");
    assert_eq!(peer.values("step").len(), 3);
    let rx = peer_lines(&peer, "rx");
    let not_recording = not_recording_lines(&rx);
    assert_eq!(not_recording.len(), 1, "{not_recording:?}");
    let line = &not_recording[0];
    assert_eq!(line["level"], 40, "ERROR");
    let text = line["msg"].as_str().unwrap_or_default();
    assert!(text.contains(&bags.display().to_string()), "{text}");
    assert!(text.contains("keeps computing and publishing"), "{text}");
    assert!(text.contains("bag_directory"), "recovery hint: {text}");
    // /diagnostics: the recorder entry is an ERROR counting the lost messages.
    let rec = last_recorder_status(&rx);
    assert_eq!(rec["level"], 2);
    let lost: u64 = rec["values"]
        .as_array()
        .and_then(|v| v.iter().find(|kv| kv["key"] == "dropped_write_failure"))
        .and_then(|kv| kv["value"].as_str())
        .and_then(|v| v.parse().ok())
        .expect("dropped_write_failure");
    assert!(lost > 100, "{lost} messages counted as lost");
    stop_with_sigterm(&mut node);
    assert!(!bags.exists());
}

/// A tmpfs of `size_bytes` mounted for the test (needs root), unmounted on drop.
struct TinyTmpfs(PathBuf);

impl TinyTmpfs {
    fn mount(path: &Path, size_bytes: u64) -> Result<TinyTmpfs, String> {
        std::fs::create_dir_all(path).map_err(|e| e.to_string())?;
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size_bytes}"), "tmpfs"])
            .arg(path)
            .output()
            .map_err(|e| format!("cannot run mount: {e}"))?;
        if out.status.success() {
            Ok(TinyTmpfs(path.to_path_buf()))
        } else {
            Err(String::from_utf8_lossy(&out.stderr).into_owned())
        }
    }
}

impl Drop for TinyTmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_is_reported_once_and_the_node_keeps_publishing() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 68;
    let dir = tmpdir();
    let tiny = match TinyTmpfs::mount(&dir.path().join("tiny"), 96 * 1024) {
        Ok(t) => t,
        Err(reason) => {
            prereq::cannot_run(
                &format!("node_record: cannot mount a 96 KiB tmpfs (needs root): {reason}"),
                "Run the test as root",
            );
            return;
        }
    };
    let bags = tiny.0.join("bags");
    let bag_param = format!("bag_directory:={}", bags.display());
    let mut node = start_node(domain, &["-p", &bag_param]);
    let mut peer = run_peer(domain, &manoeuvre_args(&[14.6, 14.1, 13.6, 14.1], None));
    let code = peer.finish(Duration::from_secs(120));
    assert_eq!(code, Some(0), "the node stopped answering");
    assert_eq!(peer.values("step").len(), 4);
    let rx = peer_lines(&peer, "rx");
    let full = not_recording_lines(&rx);
    assert_eq!(full.len(), 1, "{full:?}");
    let text = full[0]["msg"].as_str().unwrap_or_default();
    assert!(text.contains("disk full"), "{text}");
    assert!(text.contains("free disk space"), "{text}");
    let rec = last_recorder_status(&rx);
    assert_eq!(rec["level"], 2, "{rec}");
    stop_with_sigterm(&mut node);
    // What was flushed before the disk filled is readable.
    let files = bag_files(&bags);
    assert!(!files.is_empty());
    let bag = read_bag(&files[..1], true);
    let n = bag["files"][0]["messages"].as_array().map_or(0, Vec::len);
    let sizes: Vec<u64> = files
        .iter()
        .map(|f| std::fs::metadata(f).map(|m| m.len()).unwrap_or(0))
        .collect();
    eprintln!("full disk: files {sizes:?} bytes");
    assert!(n > 10, "{n} messages readable");
    eprintln!(
        "full disk: {} file(s), {n} messages readable in the first",
        files.len()
    );
}

/// SIGINT (Ctrl-C, what `ros2 launch` sends first) finishes the bag as SIGTERM does: exit 0 and
/// a file that the reader which needs the summary section reads, with the startup settle's state.
#[test]
fn sigint_finishes_the_bag_with_its_summary() {
    if !preflight("node_record", true) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 67;
    let dir = tmpdir();
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = start_node(domain, &["-p", &bag_param]);
    std::thread::sleep(Duration::from_millis(1500));
    node.signal("INT");
    let status = node
        .wait_exit(Duration::from_secs(10))
        .expect("exit after SIGINT");
    assert!(status.success(), "{status:?}:\n{}", node.stderr_text());
    assert_eq!(
        node.count_stderr("bag finished"),
        1,
        "{}",
        node.stderr_text()
    );
    let files = bag_files(dir.path());
    assert_eq!(files.len(), 1, "{files:?}");
    // Not the recovering reader: this one fails on a file without its summary.
    let bag = read_bag(&files, false);
    let topics = by_topic(&bag);
    let states = topics.get("/dragline/state").map_or(0, Vec::len);
    assert!(states >= 1, "no state in {:?}", topics.keys());
    assert!(topics.contains_key("/rosout"), "{:?}", topics.keys());
    assert_eq!(bag["files"][0]["metadata"][0]["name"], "dragline");
}

#[test]
fn record_false_writes_no_file() {
    if !preflight("node_record", true) {
        return;
    }
    let _serial = serial();
    let domain = 65;
    let dir = tmpdir();
    let bags = dir.path().join("bags");
    let bag_param = format!("bag_directory:={}", bags.display());
    let mut node = start_node(domain, &["-p", &bag_param, "-p", "record:=false"]);
    std::thread::sleep(Duration::from_millis(1500));
    stop_with_sigterm(&mut node);
    assert!(!bags.exists(), "{:?}", bag_files(&bags));
    assert_eq!(node.count_stderr("recording to"), 0);
    assert_eq!(node.count_stderr("bag finished"), 0);
}

/// The two command topics the Cyclone peer does not use (`boom_azimuth_cmd`, `command`), from a
/// ros2-client peer: both reach the bag, `command`'s publish time is its header stamp. Then a
/// `set_parameters` call: the metadata record is written again with the new value.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn azimuth_and_full_commands_are_recorded_as_sent() {
    use dragline::node::msgs::{Command as CommandMsg, EquilibriumState, Float64, Header, Time};
    if !preflight("node_record", false) || !prereq::mcap_python("node_record") {
        return;
    }
    let _serial = serial();
    let domain = 66;
    let dir = tmpdir();
    let bag_param = format!("bag_directory:={}", dir.path().display());
    let mut node = tokio::task::block_in_place(|| start_node(domain, &["-p", &bag_param]));
    let mut peer = Peer::new(domain, "record_commands");
    let state = peer.latched::<EquilibriumState>("/dragline/state");
    let azimuth = peer.publisher::<Float64>("/dragline/boom_azimuth_cmd");
    let full = peer.publisher::<CommandMsg>("/dragline/command");
    let t = Duration::from_secs(60);
    peer.publish_matched(&azimuth, Float64 { data: 0.0 }, t)
        .await;
    let stamp = Time::from_nanos(unix_ns() as i64);
    let cmd = CommandMsg {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        hoist_length: ft(PAPER_HOIST_FT),
        drag_length: ft(14.6),
        boom_azimuth: 0.0,
    };
    peer.publish_matched(&full, cmd.clone(), t).await;
    let answer = wait_for(&state, t, |s| {
        s.report.converged && (s.command.drag_length - ft(14.6)).abs() < 1e-12
    })
    .await;
    assert!(answer.is_some(), "no converged answer to the full command");

    use ros2_client::parameters::raw;
    use ros2_client::rcl_interfaces::{SetParametersRequest, SetParametersResponse};
    let set = peer
        .node
        .create_client::<SetParametersRequest, SetParametersResponse>(
            ros2_client::ServiceMapping::Enhanced,
            &ros2_client::Name::parse("/dragline/dragline_equilibrium/set_parameters")
                .expect("name"),
            &ros2_client::ServiceTypeName::new("rcl_interfaces", "SetParameters"),
            dragline::node::interface::SERVICE_QOS.ros2_client(),
            dragline::node::interface::SERVICE_QOS.ros2_client(),
        )
        .expect("set_parameters client");
    service_ready(&set, &peer, t).await;
    let reply = tokio::time::timeout(
        t,
        set.async_call_service(SetParametersRequest {
            parameter: vec![raw::Parameter {
                name: "reel_speed".into(),
                value: ros2_client::ParameterValue::Double(0.2).into(),
            }],
        }),
    )
    .await
    .expect("set_parameters answer")
    .expect("set_parameters call");
    assert!(reply.results[0].successful, "{:?}", reply.results[0]);
    // The node looks at its parameters on its 100 ms timer.
    tokio::time::sleep(Duration::from_millis(500)).await;
    tokio::task::block_in_place(|| stop_with_sigterm(&mut node));

    let bag = read_bag(&bag_files(dir.path()), false);
    let topics = by_topic(&bag);
    let az = &topics["/dragline/boom_azimuth_cmd"];
    assert_eq!(az.len(), 1, "publish_matched sends once after matching");
    assert_eq!(az[0]["value"], serde_json::json!({"data": 0.0}));
    let recorded = &topics["/dragline/command"];
    assert_eq!(recorded.len(), 1);
    let v = &recorded[0]["value"];
    assert_eq!(f64_of(&v["hoist_length"]), cmd.hoist_length);
    assert_eq!(f64_of(&v["drag_length"]), cmd.drag_length);
    assert_eq!(f64_of(&v["boom_azimuth"]), 0.0);
    assert_eq!(stamp_ns(&v["header"]["stamp"]), stamp.to_nanos() as u64);
    assert_eq!(
        recorded[0]["publish_time"].as_u64(),
        Some(stamp.to_nanos() as u64),
        "publish time = the command's header stamp"
    );
    let meta = bag["files"][0]["metadata"].as_array().expect("metadata");
    let params: Vec<&str> = meta
        .iter()
        .filter(|m| m["name"] == "dragline")
        .filter_map(|m| m["metadata"]["parameters"].as_str())
        .collect();
    assert_eq!(
        params.len(),
        2,
        "startup and after set_parameters: {meta:?}"
    );
    assert!(
        params[0].contains("    reel_speed: 0.1524\n"),
        "{}",
        params[0]
    );
    assert!(params[1].contains("    reel_speed: 0.2\n"), "{}", params[1]);
}
