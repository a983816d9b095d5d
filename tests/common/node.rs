//! The harness of the node integration tests (`tests/node_*.rs`).
//!
//! - [`preflight`]: refuses to open DDS outside a loopback-only network namespace
//!   (`.ci/netns-run`), and checks the binary and, when a test needs it, the Cyclone DDS
//!   Python binding ([`super::prereq`] decides what a test that cannot run does).
//! - [`NodeProcess`]: the real binary (`target/release/dragline`, as `cargo build --release`
//!   builds it; `cargo test --release` builds the same file), its stdout (the startup banner)
//!   and stderr (the log) collected, killed on drop; signals, exit time, VmRSS.
//! - [`Peer`]: a ros2-client node in the test process with helpers to publish commands and wait
//!   for the node's latched outputs.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::prereq;
use dragline::node::context::RosEnvironment;
use dragline::node::interface::{Qos, COMMAND_QOS, LATCHED_QOS, ROSOUT_QOS};
use dragline::node::msgs::RosType;
use dragline::node::names::to_ros2_client_name;
use ros2_client::{Context, Node, NodeName, NodeOptions, Publisher, Subscription};

/// `true` when it is safe (and, with `cyclone`, possible) to run: inside a loopback-only
/// network namespace, the binary built, and with `cyclone` the Cyclone DDS Python binding
/// importable. Otherwise [`prereq::cannot_run`] decides: fail, or skip when the run says so.
pub fn preflight(test: &str, cyclone: bool) -> bool {
    if !prereq::loopback_namespace(test) {
        return false;
    }
    if !std::path::Path::new(env!("CARGO_BIN_EXE_dragline")).exists() {
        return prereq::cannot_run(
            &format!("{test}: {} is missing", env!("CARGO_BIN_EXE_dragline")),
            "Build it with cargo build --release",
        );
    }
    !cyclone || prereq::cyclone_python(test)
}

static BUSY: AtomicBool = AtomicBool::new(false);

/// Held by the running test of a file (see [`serial`]).
pub struct Serial;

impl Drop for Serial {
    fn drop(&mut self) {
        BUSY.store(false, Ordering::Release);
    }
}

/// Tests of one file run one at a time: each runs a node that settles on a core, and timings
/// are part of what they check. (Each tokio test has its own runtime on its own thread, so a
/// plain flag is enough; it is released even when the test panics.)
pub fn serial() -> Serial {
    while BUSY
        .compare_exchange(false, true, Ordering::AcqRel, Ordering::Acquire)
        .is_err()
    {
        std::thread::sleep(Duration::from_millis(20));
    }
    Serial
}

/// The node binary running in a child process.
pub struct NodeProcess {
    pub child: Child,
    pub domain: u16,
    stdout: Arc<Mutex<Vec<String>>>,
    stderr: Arc<Mutex<Vec<String>>>,
}

/// The lines `from` gives, collected by a thread of their own until it closes.
fn collect_lines(from: impl std::io::Read + Send + 'static) -> Arc<Mutex<Vec<String>>> {
    let lines = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&lines);
    std::thread::spawn(move || {
        for line in BufReader::new(from).lines().map_while(Result::ok) {
            sink.lock().unwrap_or_else(|p| p.into_inner()).push(line);
        }
    });
    lines
}

/// A snapshot of collected lines.
fn lines_of(lines: &Mutex<Vec<String>>) -> Vec<String> {
    lines.lock().unwrap_or_else(|p| p.into_inner()).clone()
}

impl NodeProcess {
    /// `dragline ARGS...` with `ROS_DOMAIN_ID=domain`.
    pub fn start(domain: u16, args: &[&str]) -> NodeProcess {
        NodeProcess::start_program(env!("CARGO_BIN_EXE_dragline"), domain, args, &[])
    }

    /// `dragline ARGS...`, once it has logged the end of its startup settle ("at rest", 60 s).
    pub fn start_settled(domain: u16, args: &[&str]) -> NodeProcess {
        let node = NodeProcess::start(domain, args);
        assert!(
            node.wait_stderr("at rest", Duration::from_secs(60)),
            "the startup settle did not finish:\n{}",
            node.stderr_text()
        );
        node
    }

    /// `program ARGS...` (a script that runs the node) with `ROS_DOMAIN_ID=domain` and `env`,
    /// in `target/tmp/node-cwd` (so default-path bags land there, not in the checkout).
    pub fn start_program(
        program: &str,
        domain: u16,
        args: &[&str],
        env: &[(&str, &str)],
    ) -> NodeProcess {
        // The node records to `./bags/` by default: run it where those bags stay in target/.
        let cwd = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("node-cwd");
        std::fs::create_dir_all(&cwd).expect("create the node's working directory");
        let mut child = Command::new(program)
            .args(args)
            .current_dir(&cwd)
            .envs(env.iter().copied())
            .env("ROS_DOMAIN_ID", domain.to_string())
            .env_remove("RUST_LOG")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start target/release/dragline");
        let out = child.stdout.take().expect("piped stdout");
        let err = child.stderr.take().expect("piped stderr");
        NodeProcess {
            child,
            domain,
            stdout: collect_lines(out),
            stderr: collect_lines(err),
        }
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Everything the node wrote to stderr so far.
    pub fn stderr(&self) -> Vec<String> {
        lines_of(&self.stderr)
    }

    /// Everything the node wrote to stdout so far (the startup banner).
    pub fn stdout(&self) -> Vec<String> {
        lines_of(&self.stdout)
    }

    pub fn stdout_text(&self) -> String {
        self.stdout().join("\n")
    }

    /// Waits until a stdout line contains `needle`.
    pub fn wait_stdout(&self, needle: &str, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if self.stdout().iter().any(|l| l.contains(needle)) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    pub fn stderr_text(&self) -> String {
        self.stderr().join("\n")
    }

    /// Waits until a stderr line contains `needle`.
    pub fn wait_stderr(&self, needle: &str, timeout: Duration) -> bool {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if self.stderr().iter().any(|l| l.contains(needle)) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    /// Number of stderr lines containing `needle`.
    pub fn count_stderr(&self, needle: &str) -> usize {
        self.stderr().iter().filter(|l| l.contains(needle)).count()
    }

    pub fn running(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    /// Sends `sig` (`INT`, `TERM`, ...).
    pub fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .arg(format!("-{sig}"))
            .arg(self.pid().to_string())
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "kill -{sig} {} failed", self.pid());
    }

    /// Waits for the process to exit.
    pub fn wait_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if let Ok(Some(s)) = self.child.try_wait() {
                return Some(s);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        None
    }

    /// Resident set size, kB (from /proc/PID/status).
    pub fn vm_rss_kb(&self) -> u64 {
        let status =
            std::fs::read_to_string(format!("/proc/{}/status", self.pid())).unwrap_or_default();
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmRSS:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap_or(0)
    }
}

impl Drop for NodeProcess {
    fn drop(&mut self) {
        if self.running() {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
        if std::thread::panicking() {
            eprintln!(
                "---- node stdout (domain {}) ----\n{}\n---- node stderr ----\n{}",
                self.domain,
                self.stdout_text(),
                self.stderr_text()
            );
        }
    }
}

/// A ros2-client context for `domain` (as `ROS_DOMAIN_ID=domain` would give).
pub fn context(domain: u16) -> Context {
    let d = domain.to_string();
    RosEnvironment::from_vars(|k| (k == "ROS_DOMAIN_ID").then(|| d.clone()))
        .expect("environment")
        .create_context()
        .expect("DDS context")
}

/// A ros2-client node in the test process, spinner running.
pub struct Peer {
    pub ctx: Context,
    pub node: Node,
}

impl Peer {
    pub fn new(domain: u16, name: &str) -> Peer {
        let ctx = context(domain);
        let mut node = ctx
            .new_node(
                NodeName::new("/test", name).expect("node name"),
                NodeOptions::new().enable_rosout(false),
            )
            .expect("node");
        let spinner = node.spinner().expect("spinner");
        tokio::spawn(async move {
            if let Err(e) = spinner.spin().await {
                eprintln!("spinner stopped: {e:?}");
            }
        });
        Peer { ctx, node }
    }

    fn topic<M: RosType>(&mut self, name: &str, qos: Qos) -> rustdds::Topic {
        self.node
            .create_topic(
                &to_ros2_client_name(name).expect("name"),
                M::message_type_name(),
                &qos.ros2_client(),
            )
            .expect("topic")
    }

    pub fn publisher<M: RosType + serde::Serialize>(&mut self, name: &str) -> Publisher<M> {
        let t = self.topic::<M>(name, COMMAND_QOS);
        self.node
            .create_publisher::<M>(&t, Some(COMMAND_QOS.ros2_client()))
            .expect("publisher")
    }

    /// A subscription asking for `qos` (latched outputs: [`LATCHED_QOS`]).
    pub fn subscription<M: RosType + serde::de::DeserializeOwned>(
        &mut self,
        name: &str,
        qos: Qos,
    ) -> Subscription<M> {
        let t = self.topic::<M>(name, qos);
        self.node
            .create_subscription::<M>(&t, Some(qos.ros2_client()))
            .expect("subscription")
    }

    pub fn latched<M: RosType + serde::de::DeserializeOwned>(
        &mut self,
        name: &str,
    ) -> Subscription<M> {
        self.subscription(name, LATCHED_QOS)
    }

    pub fn rosout(&mut self) -> Subscription<dragline::node::msgs::Log> {
        self.subscription("/rosout", ROSOUT_QOS)
    }

    /// Publishes until the publisher has matched a reader (volatile samples before discovery
    /// are lost), then once more: the node got at least one copy of `msg`.
    pub async fn publish_matched<M: serde::Serialize + Clone>(
        &self,
        p: &Publisher<M>,
        msg: M,
        timeout: Duration,
    ) {
        let end = Instant::now() + timeout;
        while p.get_subscription_count(&self.node) == 0 {
            assert!(
                Instant::now() < end,
                "no subscriber matched within {timeout:?}"
            );
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        // Matching on our side can precede the remote reader's readiness by a little.
        tokio::time::sleep(Duration::from_millis(100)).await;
        publish(p, msg).await;
    }
}

/// Waits until `client` has discovered the service, then a second more: `wait_for_service`
/// only sees the server from our side, and the server may not yet have matched our reply
/// reader; a (volatile) reply written before that is lost and the call never returns.
pub async fn service_ready<Q, P>(client: &ros2_client::Client<Q, P>, peer: &Peer, timeout: Duration)
where
    Q: ros2_client::Message + 'static,
    P: ros2_client::Message + 'static,
{
    tokio::time::timeout(timeout, client.wait_for_service(&peer.node))
        .await
        .unwrap_or_else(|_| panic!("service not discovered within {timeout:?}"));
    tokio::time::sleep(Duration::from_secs(1)).await;
}

/// Publishes, retrying a would-block.
pub async fn publish<M: serde::Serialize + Clone>(p: &Publisher<M>, msg: M) {
    for _ in 0..50 {
        match p.async_publish(msg.clone()).await {
            Ok(()) => return,
            Err(e) => {
                eprintln!("publish: {e}; retrying");
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
        }
    }
    panic!("could not publish");
}

/// Takes every message available now.
pub fn drain<M: 'static + serde::de::DeserializeOwned>(s: &Subscription<M>) -> Vec<M> {
    let mut out = Vec::new();
    while let Ok(Some((m, _))) = s.take() {
        out.push(m);
    }
    out
}

/// Waits for a message satisfying `pred`, returning it (other messages are dropped).
pub async fn wait_for<M: 'static + serde::de::DeserializeOwned>(
    s: &Subscription<M>,
    timeout: Duration,
    mut pred: impl FnMut(&M) -> bool,
) -> Option<M> {
    let end = Instant::now() + timeout;
    while Instant::now() < end {
        match s.take() {
            Ok(Some((m, _))) => {
                if pred(&m) {
                    return Some(m);
                }
            }
            Ok(None) => tokio::time::sleep(Duration::from_millis(5)).await,
            Err(e) => panic!("take failed: {e:?}"),
        }
    }
    None
}
