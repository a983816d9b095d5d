//! A DDS peer process: a Python script (Eclipse Cyclone DDS through its Python binding, scripts
//! in `tests/python/`) or the Fast DDS C++ peer (`tests/fastdds/`), started with
//! `ROS_DOMAIN_ID`, its stdout lines (JSON) collected, killed on drop.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

use serde_json::Value;

use super::paper::{ft, PAPER_DRAG_FT, PAPER_HOIST_FT};

/// A running peer process; its stdout lines arrive on a channel. Killed on drop.
pub struct PyPeer {
    pub child: Child,
    lines: Receiver<String>,
    pub seen: Vec<String>,
}

impl PyPeer {
    /// `python3 tests/python/SCRIPT ARGS...` on `domain`.
    pub fn start(script: &str, domain: u16, args: &[&str]) -> PyPeer {
        let path = format!("{}/tests/python/{script}", env!("CARGO_MANIFEST_DIR"));
        let mut command = Command::new("python3");
        command.arg("-u").arg(&path).args(args);
        PyPeer::spawn(command, domain)
    }

    /// `command` on `domain`, its stdout collected.
    pub fn spawn(mut command: Command, domain: u16) -> PyPeer {
        let what = format!("{:?}", command.get_program());
        let mut child = command
            .env("ROS_DOMAIN_ID", domain.to_string())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap_or_else(|e| panic!("start {what}: {e}"));
        let stdout = child.stdout.take().expect("piped stdout");
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        PyPeer {
            child,
            lines: rx,
            seen: Vec::new(),
        }
    }

    /// `script ARGS...`, once it has printed `"READY"` (its DDS entities exist; 20 s).
    pub fn start_ready(script: &str, domain: u16, args: &[&str]) -> PyPeer {
        let mut peer = PyPeer::start(script, domain, args);
        peer.expect_line(|l| l == "\"READY\"", Duration::from_secs(20), "READY");
        peer
    }

    /// Waits for a line (as printed) satisfying `pred`; panics with what it printed if none
    /// comes within `timeout`.
    pub fn expect_line(&mut self, pred: impl Fn(&str) -> bool, timeout: Duration, what: &str) {
        let end = Instant::now() + timeout;
        while let Ok(line) = self
            .lines
            .recv_timeout(end.saturating_duration_since(Instant::now()))
        {
            self.seen.push(line.clone());
            if pred(&line) {
                return;
            }
        }
        panic!("the peer never printed {what}; it printed {:?}", self.seen);
    }

    /// Waits for a JSON line satisfying `pred`.
    pub fn wait_for(&mut self, timeout: Duration, pred: impl Fn(&Value) -> bool) -> Option<Value> {
        let end = Instant::now() + timeout;
        loop {
            let left = end.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) => {
                    self.seen.push(line.clone());
                    if let Ok(v) = serde_json::from_str::<Value>(&line) {
                        if pred(&v) {
                            return Some(v);
                        }
                    }
                }
                Err(_) => return None,
            }
        }
    }

    /// Waits for the script to exit, collecting its remaining output.
    pub fn finish(&mut self, timeout: Duration) -> Option<i32> {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            while let Ok(l) = self.lines.try_recv() {
                self.seen.push(l);
            }
            if let Ok(Some(s)) = self.child.try_wait() {
                while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
                    self.seen.push(l);
                }
                return s.code();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }

    /// Every JSON line seen with key `key`, its value.
    pub fn values(&self, key: &str) -> Vec<Value> {
        self.seen
            .iter()
            .filter_map(|l| serde_json::from_str::<Value>(l).ok())
            .filter_map(|v| v.get(key).cloned())
            .collect()
    }
}

impl PyPeer {
    /// Every JSON line seen with a number under `key`, that number.
    pub fn numbers(&self, key: &str) -> Vec<f64> {
        self.values(key).iter().filter_map(Value::as_f64).collect()
    }
}

impl Drop for PyPeer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The Cyclone peer (`node_cyclone_peer.py manoeuvre`) driving the node under `/dragline` on
/// `domain` through the paper's five drag steps (hoist 26.25 ft held, 60 s per answer), then
/// calling `~/settle` at 14.1 ft.
pub fn paper_manoeuvre_peer(domain: u16) -> PyPeer {
    let drags: Vec<String> = PAPER_DRAG_FT
        .iter()
        .map(|d| format!("{}", ft(*d)))
        .collect();
    PyPeer::start(
        "node_cyclone_peer.py",
        domain,
        &[
            "manoeuvre",
            "60",
            "/dragline",
            &format!("{}", ft(PAPER_HOIST_FT)),
            &drags.join(","),
            &format!("{}", ft(14.1)),
        ],
    )
}

/// `cyclone_peer.py set_parameters` triples for one accepted change (`tf_rate` to 5.0 Hz) and
/// one the node refuses (`tf_rate` as a string), in that order.
pub const TF_RATE_SET_THEN_REFUSED: [&str; 6] =
    ["tf_rate", "double", "5.0", "tf_rate", "string", "fast"];

/// `cyclone_peer.py set_parameters NODE TIMEOUT` with [`TF_RATE_SET_THEN_REFUSED`].
pub fn tf_rate_set_args<'a>(node: &'a str, timeout: &'a str) -> Vec<&'a str> {
    let mut args = vec!["set_parameters", node, timeout];
    args.extend(TF_RATE_SET_THEN_REFUSED);
    args
}
