//! `dragline cmd`, `dragline watch`, `dragline call-settle`: ROS-free clients of a running node,
//! over the same DDS (thin over `dragline::node::client`). Names come from the client's own
//! `--ros-args` (`-r __ns:=`, `-r __node:=`, `-r name:=`) as the node resolves its own; the
//! DDS domain and discovery from `ROS_DOMAIN_ID`, `ROS_AUTOMATIC_DISCOVERY_RANGE`,
//! `ROS_LOCALHOST_ONLY`.

use std::time::Duration;

use super::progress::Progress;
use super::units::{parse_angle, parse_length};
use super::Failure;
use clap::Args;
use dragline::node::client::answer::service_verdict;
use dragline::node::client::{Answer, ClientError, Session, Verdict};
use dragline::node::msgs::{EquilibriumState, SettleRequest};
use dragline::node::rcl::RosArgs;
use dragline::node::settings::ServiceMappingChoice;
use serde::Serialize;

/// Exit code when no node answered within `--timeout` (the others are `dragline settle`'s).
pub const NO_NODE: u8 = 5;

/// The exit codes and name options, for `--help` of `cmd` and `call-settle`.
pub const COMMAND_HELP: &str = "\
Exit status: 0 at rest; 2 bad input (also a command the node refused as outside the rig's \
limits); 3 refused as unreachable; 4 the settle did not converge; 5 no node found within \
--timeout; 1 anything else.

The node is found by its names and the DDS domain: pass the node's own ROS arguments after \
--ros-args (`-r __ns:=/NS`, `-r __node:=NAME`, `-r command:=...`), and run with the node's \
ROS_DOMAIN_ID (ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_LOCALHOST_ONLY are honoured as the node \
honours them). The node's startup banner prints a `dragline cmd` line that reaches it.";

/// The exit codes and name options, for `--help` of `watch`.
pub const WATCH_HELP: &str = "\
Exit status: 0 after --count states, or at --timeout once a state was printed; 5 no state \
within --timeout; 1 fewer than --count states within --timeout, or anything else. Without \
--timeout and --count it runs until Ctrl-C.

The node is found by its names and the DDS domain: pass the node's own ROS arguments after \
--ros-args (`-r __ns:=/NS`, `-r __node:=NAME`, `-r state:=...`), and run with the node's \
ROS_DOMAIN_ID.";

/// `--timeout`: a positive number of seconds.
fn parse_seconds(s: &str) -> Result<Duration, String> {
    let x: f64 = s
        .trim()
        .trim_end_matches('s')
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds (e.g. 30 or 2.5)"))?;
    if !(x.is_finite() && x > 0.0) {
        return Err(format!("`{s}`: give a positive number of seconds"));
    }
    Duration::try_from_secs_f64(x).map_err(|e| format!("`{s}`: {e}"))
}

/// The lengths and azimuth to send.
#[derive(Debug, Args)]
pub struct TargetArgs {
    /// Hoist rope length from the drum (m, or `ft` suffix).
    #[arg(long, value_parser = parse_length, allow_hyphen_values = true)]
    pub hoist: f64,
    /// Drag rope length from the drum (m, or `ft` suffix).
    #[arg(long, value_parser = parse_length, allow_hyphen_values = true)]
    pub drag: f64,
    /// Boom azimuth (rad, or `deg` suffix).
    #[arg(long, default_value = "0", value_parser = parse_angle, allow_hyphen_values = true)]
    pub azimuth: f64,
    /// How long to wait for the node and its answer (s).
    #[arg(long, value_name = "S", default_value = "30", value_parser = parse_seconds)]
    pub timeout: Duration,
    /// Print one JSON object (schema `dragline-client/1`: status, message, the node's
    /// `EquilibriumState` with its message field names, SI units) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `dragline cmd`.
#[derive(Debug, Args)]
pub struct CmdArgs {
    #[command(flatten)]
    pub target: TargetArgs,
}

/// `dragline call-settle`.
#[derive(Debug, Args)]
pub struct CallSettleArgs {
    #[command(flatten)]
    pub target: TargetArgs,
    /// The node's `service_mapping` parameter: `cyclone` (its default) or `enhanced`.
    #[arg(long, value_name = "NAME", default_value = "cyclone", value_parser = ServiceMappingChoice::parse)]
    pub service_mapping: ServiceMappingChoice,
}

/// `dragline watch`.
#[derive(Debug, Args)]
pub struct WatchArgs {
    /// Exit after this many states (the latched one counts).
    #[arg(long, value_name = "N")]
    pub count: Option<u64>,
    /// Stop after this long (s); without it, run until Ctrl-C or --count.
    #[arg(long, value_name = "S", value_parser = parse_seconds)]
    pub timeout: Option<Duration>,
    /// One JSON object per line (schema `dragline-client/1`) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What the clients print with `--json`.
#[derive(Debug, Serialize)]
struct Output<'a> {
    schema: &'static str,
    /// The node's fully qualified name.
    node: &'a str,
    /// `converged`, `not_converged`, `invalid`, `unreachable` or `failed`.
    status: &'static str,
    /// The node's words for a refusal or a failure.
    message: Option<&'a str>,
    /// The equilibrium (or, not converged, the state reached).
    state: Option<&'a EquilibriumState>,
}

fn status_word(v: Verdict) -> &'static str {
    match v {
        Verdict::Converged => "converged",
        Verdict::NotConverged => "not_converged",
        Verdict::Invalid => "invalid",
        Verdict::Unreachable => "unreachable",
        Verdict::Failed => "failed",
    }
}

/// The exit code of a verdict (as `dragline settle`'s), with its message.
fn verdict_result(v: Verdict, node: &str, message: &str) -> Result<(), Failure> {
    let m = |what: &str| format!("{node} {what}: {message}");
    match v {
        Verdict::Converged => Ok(()),
        Verdict::NotConverged => Err(Failure::not_converged(m(
            "did not converge (the state printed is NOT an equilibrium)",
        ))),
        Verdict::Invalid => Err(Failure::input(m("refused the command"))),
        Verdict::Unreachable => Err(Failure::refused(m("refused the command as unreachable"))),
        Verdict::Failed => Err(Failure::other(m("gave no equilibrium"))),
    }
}

fn client_failure(e: ClientError) -> Failure {
    let code = match &e {
        ClientError::NoNode { .. } => NO_NODE,
        ClientError::Name(_) | ClientError::Context(_) => 2,
        _ => 1,
    };
    Failure {
        code,
        message: e.to_string(),
    }
}

/// Runs `f` with a session on a runtime of its own.
fn with_session<T>(
    ros: &RosArgs,
    f: impl AsyncFnOnce(&mut Session) -> Result<T, Failure>,
) -> Result<T, Failure> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .thread_name("dragline-client")
        .build()
        .map_err(|e| Failure::other(format!("cannot start the async runtime: {e}")))?;
    let result = runtime.block_on(async {
        let mut session = Session::open(ros).map_err(client_failure)?;
        for w in session.warnings() {
            eprintln!("warning: {w}");
        }
        f(&mut session).await
    });
    runtime.shutdown_timeout(Duration::from_millis(200));
    result
}

/// How often the waiting spinner is redrawn.
const TICK: Duration = Duration::from_millis(100);

/// Awaits `work` with a spinner on stderr saying what it waits for (`what`), drawn only on a
/// terminal and only once the wait has taken [`super::progress::SHOW_AFTER`]; cleared when the
/// answer is in, so the printed answer stays as it is.
async fn waiting<T>(what: String, work: impl std::future::Future<Output = T>) -> T {
    let progress = std::sync::Arc::new(Progress::spinner("{spinner} {msg}  {elapsed}"));
    let ticker = tokio::spawn({
        let progress = std::sync::Arc::clone(&progress);
        async move {
            loop {
                progress.message(what.clone());
                tokio::time::sleep(TICK).await;
            }
        }
    });
    let out = work.await;
    ticker.abort();
    progress.clear();
    out
}

fn print_json(out: &Output) -> Result<(), Failure> {
    let text = serde_json::to_string(out).map_err(|e| Failure::other(e.to_string()))?;
    println!("{text}");
    Ok(())
}

/// The answer as text: the command, bucket pose, carry angle, tensions, the settle.
fn print_state(node: &str, s: &EquilibriumState) {
    let c = &s.command;
    let r = &s.report;
    let state = if r.converged {
        "at rest"
    } else {
        "NOT CONVERGED"
    };
    println!(
        "{node}: {state}: hoist {:.4} m, drag {:.4} m, azimuth {:.4} rad",
        c.hoist_length, c.drag_length, c.boom_azimuth
    );
    let p = &s.bucket_pose.position;
    let q = &s.bucket_pose.orientation;
    println!(
        "bucket:  reference point ({:9.5}, {:9.5}, {:9.5}) m, frame {}",
        p.x, p.y, p.z, s.header.frame_id
    );
    println!(
        "         quaternion (w, x, y, z) ({:.6}, {:.6}, {:.6}, {:.6})",
        q.w, q.x, q.y, q.z
    );
    println!(
        "         pitch {:.3} deg, roll {:.3} deg, yaw {:.3} deg; carry angle {:.3} deg (lip up positive)",
        s.pitch.to_degrees(),
        s.roll.to_degrees(),
        s.yaw.to_degrees(),
        s.carry_angle.to_degrees()
    );
    println!(
        "ropes:   {:<24} {:>10} {:>10} {:>10}  state",
        "segment", "T from (N)", "T to (N)", "T max (N)"
    );
    for g in &s.segments {
        println!(
            "         {:<24} {:10.4} {:10.4} {:10.4}  {}",
            g.name,
            g.tension_start,
            g.tension_end,
            g.tension_max,
            if g.slack { "SLACK element" } else { "taut" }
        );
    }
    println!(
        "settle:  {:.3} s simulated, {} steps, wall {:.3} s; {}",
        r.simulated_time, r.steps, r.wall_time, r.message
    );
}

/// Prints an answer (JSON or text) and turns its verdict into the exit code.
fn report(
    json: bool,
    node: &str,
    verdict: Verdict,
    message: &str,
    state: Option<&EquilibriumState>,
) -> Result<(), Failure> {
    if json {
        print_json(&Output {
            schema: "dragline-client/1",
            node,
            status: status_word(verdict),
            message: (!message.is_empty()).then_some(message),
            state,
        })?;
    } else if let Some(s) = state {
        print_state(node, s);
    }
    verdict_result(verdict, node, message)
}

/// `dragline cmd`: publishes the command and prints the node's answer to it.
pub fn cmd(a: &CmdArgs, ros: &RosArgs) -> Result<(), Failure> {
    let t = &a.target;
    with_session(ros, async |session| {
        let node = session.endpoints().node.clone();
        let what = format!("waiting for {node} to settle the command");
        let answer = waiting(what, session.command(t.hoist, t.drag, t.azimuth, t.timeout))
            .await
            .map_err(client_failure)?;
        match &answer {
            Answer::State(s) => report(t.json, &node, answer.verdict(), &s.report.message, Some(s)),
            Answer::Refused(r) => report(t.json, &node, r.verdict, &r.message, None),
        }
    })
}

/// `dragline call-settle`: calls `~/settle` and prints the response.
pub fn call_settle(a: &CallSettleArgs, ros: &RosArgs) -> Result<(), Failure> {
    let t = &a.target;
    with_session(ros, async |session| {
        let request = SettleRequest {
            hoist_length: t.hoist,
            drag_length: t.drag,
            boom_azimuth: t.azimuth,
        };
        let node = session.endpoints().node.clone();
        let what = format!("waiting for {node}'s ~/settle reply");
        let r = waiting(
            what,
            session.call_settle(request, a.service_mapping, t.timeout),
        )
        .await
        .map_err(client_failure)?;
        let verdict = service_verdict(&r);
        // A refused request carries an empty state; print the state only when there is one.
        let state =
            matches!(verdict, Verdict::Converged | Verdict::NotConverged).then_some(&r.state);
        report(t.json, &node, verdict, &r.message, state)
    })
}

/// `dragline watch`: the latched state, then each new one.
pub fn watch(a: &WatchArgs, ros: &RosArgs) -> Result<(), Failure> {
    with_session(ros, async |session| {
        let node = session.endpoints().node.clone();
        let mut printed = Ok(());
        let mut shown = 0u64;
        let seen = session
            .watch(a.timeout, |s| {
                shown += 1;
                let verdict = if s.report.converged {
                    Verdict::Converged
                } else {
                    Verdict::NotConverged
                };
                if a.json {
                    printed = print_json(&Output {
                        schema: "dragline-client/1",
                        node: &node,
                        status: status_word(verdict),
                        message: Some(&s.report.message),
                        state: Some(s),
                    });
                } else {
                    println!("---");
                    print_state(&node, s);
                }
                printed.is_ok() && a.count.is_none_or(|n| shown < n)
            })
            .await
            .map_err(client_failure)?;
        printed?;
        match a.count {
            Some(n) if seen < n => Err(Failure::other(format!(
                "{seen} of {n} states from {node} within {:.1} s",
                a.timeout.map(|t| t.as_secs_f64()).unwrap_or_default()
            ))),
            _ => Ok(()),
        }
    })
}
