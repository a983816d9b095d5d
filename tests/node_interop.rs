//! One node, started with no flags, serving a Fast DDS client and Cyclone DDS clients in turn,
//! each laid out as its own ROS 2 middleware lays out requests:
//!
//! - the Fast DDS 2.x C++ peer (tests/fastdds/peer.cpp, types from fastddsgen, linked against
//!   Debian's libfastrtps) as rmw_fastrtps does: plain request structs, the reply matched by
//!   the sample's `related_sample_identity`. It reads the latched outputs as a late joiner,
//!   publishes std_msgs Float64 length commands and waits for each answer, calls `~/settle`,
//!   then `list_parameters`, `get_parameters` and `set_parameters` (a valid value, one out of
//!   range, one of the wrong type);
//! - Eclipse Cyclone DDS peers (tests/python/cyclone_peer.py) as rmw_cyclonedds does: the
//!   16-byte {client id, sequence number} header inside the payload. They call `~/settle` before
//!   and after the Fast DDS client used it (the node is not locked into one layout), and the
//!   same parameter services; another reads `/parameter_events` as rclcpp does (reliable,
//!   volatile) and must see the change it made.
//!
//! First, a Cyclone peer reads `ros_discovery_info` and the DDS built-in endpoint topics: the
//! node's entry lists its endpoints (see [`assert_discovery_lists_the_node`]).
//!
//! The clients take turns rather than overlapping: every client of a service reads every reply
//! on its reply topic, and a peer that decodes another layout's reply with its own type (as
//! these typed test peers do) could fail on it; rmw_fastrtps and rmw_cyclonedds filter before
//! decoding.
//!
//! Run inside `.ci/netns-run` (the test refuses to open DDS elsewhere).
#![cfg(all(feature = "cli", feature = "node"))]

mod common;

use std::process::Command;
use std::time::Duration;

use common::node::*;
use common::paper::{ft, PAPER_HOIST_FT};
use common::peer::{tf_rate_set_args, PyPeer};
use common::prereq;
use serde_json::Value;

const DOMAIN: u16 = 91;
const NODE: &str = "/dragline/dragline_equilibrium";
/// Each wait of a peer (s): a dynamic settle on a busy 2-core machine takes a few seconds.
const TIMEOUT: &str = "60";

/// The Fast DDS peer `ARGS...` on `DOMAIN`.
fn fastdds(args: &[&str]) -> PyPeer {
    let mut command = Command::new(prereq::fastdds_peer_path());
    command.args(args);
    PyPeer::spawn(command, DOMAIN)
}

/// cyclone_peer.py `ARGS...` on `DOMAIN`, run to its end; its output.
fn cyclone(args: &[&str]) -> PyPeer {
    let mut peer = PyPeer::start_ready("cyclone_peer.py", DOMAIN, args);
    let code = peer.finish(Duration::from_secs(120));
    assert_eq!(
        code,
        Some(0),
        "cyclone peer {args:?} failed: {:#?}",
        peer.seen
    );
    peer
}

/// The JSON lines of `peer` whose `event` is `event`.
fn events(peer: &PyPeer, event: &str) -> Vec<Value> {
    peer.seen
        .iter()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v["event"] == event)
        .collect()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// A Cyclone `~/settle` call at (hoist, drag) answered as asked.
fn cyclone_settle(hoist: f64, drag: f64) -> Value {
    let (h, d) = (hoist.to_string(), drag.to_string());
    let service = format!("{NODE}/settle");
    let peer = cyclone(&["settle", &service, TIMEOUT, &h, &d, "0"]);
    let reply = peer
        .values("reply")
        .into_iter()
        .find(|r| r["mine"] == true)
        .unwrap_or_default();
    assert_eq!(reply["success"], true, "{:#?}", peer.seen);
    assert_eq!(reply["converged"], true);
    assert!((f(&reply["hoist_length"]) - hoist).abs() < 1e-12);
    assert!((f(&reply["drag_length"]) - drag).abs() < 1e-12);
    assert_eq!(reply["bodies"].as_array().map(Vec::len), Some(4));
    reply
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|n| n.as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default()
}

/// Every rmw learns which node owns which endpoint from `ros_discovery_info`: the node's entry
/// must list every reader and writer of its participant that belongs to the node (all but
/// ros2-client's own `ros_discovery_info` and `rt/clock` readers, which rclcpp would not have
/// at `use_sim_time:=false`), and `/parameter_events` must have a volatile writer, as rclcpp's
/// (ros2-client's own transient-local one stays idle beside it).
fn assert_discovery_lists_the_node() {
    let peer = cyclone(&["discovery", NODE, TIMEOUT]);
    let d = &peer.values("discovery")[0];
    let listed_readers = names(&d["listed_readers"]);
    let unlisted_readers = names(&d["unlisted_readers"]);
    let infrastructure = ["ros_discovery_info", "rt/clock"];
    assert!(
        unlisted_readers
            .iter()
            .all(|r| infrastructure.contains(&r.as_str())),
        "readers missing from ros_discovery_info: {unlisted_readers:?}"
    );
    assert_eq!(names(&d["unlisted_writers"]), Vec::<String>::new(), "{d}");
    let service = |s: &str| format!("rq{NODE}/{s}Request");
    let mut wanted: Vec<String> = [
        "rt/dragline/hoist_length_cmd",
        "rt/dragline/drag_length_cmd",
        "rt/dragline/boom_azimuth_cmd",
        "rt/dragline/command",
    ]
    .map(str::to_owned)
    .to_vec();
    for s in [
        "settle",
        "list_parameters",
        "get_parameters",
        "get_parameter_types",
        "set_parameters",
        "set_parameters_atomically",
        "describe_parameters",
    ] {
        wanted.push(service(s));
    }
    for w in &wanted {
        assert!(listed_readers.contains(w), "{w} not listed: {d}");
    }
    let durability = names(&d["writer_durability"]["rt/parameter_events"]);
    assert!(durability.iter().any(|x| x == "volatile"), "{d}");
    for (topic, kinds) in d["writer_durability"].as_object().into_iter().flatten() {
        if topic.starts_with("rt/dragline/tension/") || topic == "rt/dragline/state" {
            assert_eq!(names(kinds), ["transient_local"], "{topic} is latched");
        }
    }
}

#[test]
fn fastdds_and_cyclone_clients_share_one_node_with_no_flags() {
    if !preflight("node_interop", true) || !prereq::fastdds_peer("node_interop") {
        return;
    }
    let _serial = serial();
    let node = NodeProcess::start_settled(DOMAIN, &[]);
    let hoist = ft(PAPER_HOIST_FT);
    let (d1, d2, d_settle) = (ft(14.6), ft(14.1), ft(14.4));

    // 0. Discovery as rmw presents a node: ros_discovery_info lists the node's endpoints.
    assert_discovery_lists_the_node();

    // 1. Cyclone first.
    let before = cyclone_settle(hoist, d_settle);

    // 2. Fast DDS: latched outputs, commands, ~/settle, parameters.
    let drags = format!("{d1},{d2}");
    let (h, ds) = (hoist.to_string(), d_settle.to_string());
    let mut peer = fastdds(&["scenario", TIMEOUT, &h, &drags, &h, &ds, "0"]);
    let code = peer.finish(Duration::from_secs(600));
    let seen = peer.seen.join("\n");
    assert_eq!(
        code,
        Some(0),
        "fastdds peer failed:\n{seen}\nnode:\n{}",
        node.stderr_text()
    );
    assert!(events(&peer, "error").is_empty(), "{seen}");

    let latched = &events(&peer, "latched_state")[0];
    assert_eq!(latched["converged"], true, "{seen}");
    assert_eq!(latched["frame_id"], "world");
    assert_eq!(latched["bodies"], 4);
    assert_eq!(latched["segments"], 9);
    assert!(f(&latched["hoist_tension_max"]) > 0.0, "{seen}");
    let carry = &events(&peer, "latched_carry")[0];
    assert!((f(&carry["value"]) - f(&latched["carry_angle"])).abs() < 1e-12);
    let tension = &events(&peer, "latched_tension")[0];
    assert!(f(&tension["value"]) > 0.0, "{seen}");
    let pose = &events(&peer, "latched_pose")[0];
    assert_eq!(pose["frame_id"], "world");
    let q = ["qx", "qy", "qz", "qw"].map(|k| f(&pose[k]));
    assert!(
        (q.iter().map(|c| c * c).sum::<f64>() - 1.0).abs() < 1e-9,
        "{pose}"
    );
    assert!((f(&pose["x"]) - f(&latched["x"])).abs() < 1e-12);
    assert!((f(&pose["z"]) - f(&latched["z"])).abs() < 1e-12);

    let steps = events(&peer, "step");
    assert_eq!(steps.len(), 2, "{seen}");
    for (s, d) in steps.iter().zip([d1, d2]) {
        assert_eq!(s["converged"], true, "{s}");
        assert!((f(&s["state_drag"]) - d).abs() < 1e-12);
        assert!((f(&s["state_hoist"]) - hoist).abs() < 1e-12);
        assert!((f(&s["carry_angle"]) - f(&s["state_carry_angle"])).abs() < 1e-12);
    }
    // The paper: the lip rises as the drag rope shortens.
    assert!(
        f(&steps[1]["carry_angle"]) > f(&steps[0]["carry_angle"]),
        "{seen}"
    );

    let settle = &events(&peer, "settle")[0];
    assert_eq!(settle["success"], true, "{seen}");
    assert_eq!(settle["converged"], true);
    assert_eq!(settle["frame_id"], "world");
    assert!((f(&settle["drag_length"]) - d_settle).abs() < 1e-12);
    assert!((f(&settle["hoist_length"]) - hoist).abs() < 1e-12);
    assert_eq!(settle["bodies"], 4);
    assert_eq!(settle["segments"], 9);
    assert_eq!(
        events(&peer, "states_after_settle")[0]["count"],
        0,
        "{seen}"
    );
    // Both layouts asked the same question of one node: the same equilibrium, to within what
    // the rest check allows between two settles started from different states (1e-5 rad).
    assert!(
        (f(&settle["carry_angle"]) - f(&before["carry_angle"])).abs() < 1e-5,
        "Fast DDS {settle} vs Cyclone {before}"
    );

    let listed = names(&events(&peer, "list_parameters")[0]["names"]);
    for n in [
        "transient_rate",
        "tf_rate",
        "service_mapping",
        "use_sim_time",
        "engine",
    ] {
        assert!(listed.iter().any(|l| l == n), "{n} not in {listed:?}");
    }
    let gets = events(&peer, "get_parameters");
    assert_eq!(gets.len(), 2, "{seen}");
    assert_eq!(gets[0]["type"], 3);
    assert_eq!(f(&gets[0]["double_value"]), 20.0);
    let sets = events(&peer, "set_parameters");
    let by_case = |c: &str| {
        sets.iter()
            .find(|s| s["case"] == c)
            .cloned()
            .unwrap_or_default()
    };
    assert_eq!(by_case("valid")["successful"], true, "{seen}");
    for bad in ["out_of_range", "wrong_type"] {
        let s = by_case(bad);
        assert_eq!(s["successful"], false, "{s}");
        assert!(
            s["reason"]
                .as_str()
                .is_some_and(|r| r.contains("transient_rate")),
            "the reason must name the parameter: {s}"
        );
    }
    assert_eq!(f(&gets[1]["double_value"]), 10.0, "{seen}");

    // 3. Cyclone again, after Fast DDS: settle and the parameter services.
    let after = cyclone_settle(hoist, d_settle);
    assert!((f(&after["carry_angle"]) - f(&before["carry_angle"])).abs() < 1e-5);
    let list = cyclone(&["list_parameters", NODE, TIMEOUT]);
    assert_eq!(
        names(&list.values("list_parameters")[0]["names"]),
        listed,
        "Cyclone and Fast DDS clients must be told the same parameters"
    );
    let mut events_peer = PyPeer::start_ready(
        "cyclone_peer.py",
        DOMAIN,
        &["parameter_events", NODE, TIMEOUT, "tf_rate"],
    );
    let set = cyclone(&tf_rate_set_args(NODE, TIMEOUT));
    let results: Vec<Value> = set.values("set_parameters");
    assert_eq!(results.len(), 2, "{:#?}", set.seen);
    assert_eq!(results[0]["results"][0]["successful"], true, "{results:?}");
    assert_eq!(results[1]["results"][0]["successful"], false, "{results:?}");
    // rclcpp's /parameter_events (reliable, volatile): the accepted change, and only it.
    let code = events_peer.finish(Duration::from_secs(120));
    assert_eq!(code, Some(0), "{:#?}", events_peer.seen);
    let event = events_peer
        .values("parameter_event")
        .pop()
        .unwrap_or_default();
    assert_eq!(event["node"], NODE);
    assert_eq!(
        event["changed"].as_array().map(Vec::len),
        Some(1),
        "{event}"
    );
    assert_eq!(event["changed"][0]["name"], "tf_rate");
    assert_eq!(f(&event["changed"][0]["double_value"]), 5.0, "{event}");
    assert!(
        event["stamp"]["sec"].as_i64().is_some_and(|s| s > 0),
        "{event}"
    );
    let get = cyclone(&["get_parameters", NODE, TIMEOUT, "tf_rate"]);
    let got = &get.values("get_parameters")[0]["values"][0];
    assert_eq!(got["type"], 3);
    assert_eq!(f(&got["double_value"]), 5.0, "{got}");
    // The Fast DDS client's value is still there.
    let get = cyclone(&["get_parameters", NODE, TIMEOUT, "transient_rate"]);
    assert_eq!(
        f(&get.values("get_parameters")[0]["values"][0]["double_value"]),
        10.0
    );

    let log = node.stderr_text();
    assert!(!log.contains("bad request"), "{log}");
    assert!(!log.contains("ERROR"), "{log}");
    // Trying each layout in turn is no news to the operator.
    assert!(!log.contains("deserialize"), "{log}");
    eprintln!(
        "Fast DDS: carry {:.4} rad, settle {:.6} rad; Cyclone settle {:.6} rad",
        f(&steps[1]["carry_angle"]),
        f(&settle["carry_angle"]),
        f(&before["carry_angle"])
    );
}
