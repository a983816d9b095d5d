//! `dragline`: the equilibrium engine's command line (and, with no subcommand, the ROS 2 node).

mod cli;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Static equilibrium of a dragline excavator's bucket and rigging.
#[derive(Debug, Parser)]
#[command(name = "dragline", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Debug, Subcommand)]
enum Cmd {
    /// Settle one command and print the equilibrium: bucket pose, carry angle, rope tensions.
    Settle(cli::settle::SettleArgs),
    /// The payload in the bucket from measured hoist and drag rope tensions, with 1 sigma.
    EstimatePayload(cli::estimate_payload::EstimatePayloadArgs),
    /// Run a manoeuvre and write its time history (CSV).
    Maneuver(cli::maneuver::ManeuverArgs),
    /// Static pose chart over hoist and drag lengths: CSV, JSON and pictures (SVG, PNG).
    Chart(cli::chart::ChartArgs),
    /// Join the shard files of `dragline chart --shard K/N` into the chart's CSV, JSON and
    /// pictures, the same bytes as one unsharded run.
    ChartMerge(cli::chart::ChartMergeArgs),
    /// Draw the time histories `dragline maneuver --csv` writes (bucket x, z, carry angle).
    PlotManeuver(cli::plot_maneuver::PlotManeuverArgs),
    /// Run the ROS 2 node (what `dragline` with no subcommand does).
    ///
    /// ROS arguments go after `--ros-args`: `-r __ns:=/NS`, `-r __node:=NAME`, `-r from:=to`,
    /// `-p name:=value`, `--params-file FILE`, `--log-level LEVEL`.
    Node(dragline::node::NodeArgs),
    /// Topics, types, message counts and time span of an MCAP bag (like `ros2 bag info`).
    BagInfo(cli::bag_info::BagInfoArgs),
    /// Run a bag's commands through the engine again and check every recorded equilibrium
    /// (or, with --publish, play the bag's outputs back onto DDS).
    Replay(cli::replay::ReplayArgs),
    /// Fit named rig parameters to measured poses and write the calibrated rig file.
    Calibrate(cli::calibrate::CalibrateArgs),
    /// Send a command to a running node and print its answer (bucket pose, carry angle,
    /// tensions). No ROS installation needed.
    #[command(name = "cmd", after_help = cli::client::COMMAND_HELP)]
    Command(cli::client::CmdArgs),
    /// Print the node's latched state, then each new equilibrium (like `ros2 topic echo`).
    #[command(after_help = cli::client::WATCH_HELP)]
    Watch(cli::client::WatchArgs),
    /// Ask a running node's `~/settle` service where the bucket would be, without moving it.
    #[command(after_help = cli::client::COMMAND_HELP)]
    CallSettle(cli::client::CallSettleArgs),
}

/// A tool's output piped into one that stops reading (`dragline chart | head`) ends the tool
/// quietly with 141, as SIGPIPE ends `cat`, instead of `println!`'s panic (exit 101 and a
/// backtrace hint). Not for the node, which keeps running whatever happens to its output.
fn quiet_on_closed_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.starts_with("failed printing to stdout") && text.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info)
    }));
}

fn main() -> ExitCode {
    // `--ros-args ... [--]` blocks (a launch file always appends one) never reach clap.
    let (argv, ros) = match dragline::node::rcl::RosArgs::from_argv(std::env::args()) {
        Ok(split) => split,
        Err(e) => {
            eprintln!("dragline: {e}");
            return ExitCode::from(2);
        }
    };
    let args = Cli::parse_from(argv);
    if !matches!(args.command, None | Some(Cmd::Node(_))) {
        quiet_on_closed_pipe();
    }
    match args.command {
        Some(Cmd::Settle(a)) => cli::exit(cli::settle::run(&a)),
        Some(Cmd::EstimatePayload(a)) => cli::exit(cli::estimate_payload::run(&a)),
        Some(Cmd::Maneuver(a)) => cli::exit(cli::maneuver::run(&a)),
        Some(Cmd::Chart(a)) => cli::exit(cli::chart::run(&a)),
        Some(Cmd::ChartMerge(a)) => cli::exit(cli::chart::run_merge(&a)),
        Some(Cmd::PlotManeuver(a)) => cli::exit(cli::plot_maneuver::run(&a)),
        Some(Cmd::Node(a)) => dragline::node::run::main(&a, ros),
        Some(Cmd::BagInfo(a)) => cli::exit(cli::bag_info::run(&a)),
        Some(Cmd::Replay(a)) => cli::exit(cli::replay::run(&a)),
        Some(Cmd::Calibrate(a)) => cli::exit(cli::calibrate::run(&a)),
        Some(Cmd::Command(a)) => cli::exit(cli::client::cmd(&a, &ros)),
        Some(Cmd::Watch(a)) => cli::exit(cli::client::watch(&a, &ros)),
        Some(Cmd::CallSettle(a)) => cli::exit(cli::client::call_settle(&a, &ros)),
        None => dragline::node::run::main(&dragline::node::NodeArgs::default(), ros),
    }
}
