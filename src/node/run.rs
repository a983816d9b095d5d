//! `dragline node`: startup, the event loop, and a clean shutdown on SIGINT or SIGTERM.
//!
//! Startup order: signal handlers (so an early Ctrl-C is still a clean exit), names from the
//! ROS arguments, parameters, the DDS context from the environment, the node and its spinner
//! (parameter services, discovery), the publishers, the worker (which starts the cold settle at
//! `initial.*`), the subscriptions and the `~/settle` server, then the startup banner (stdout
//! and `/rosout`: topics, service, bag file, two commands to try). The recorder (parameter
//! `record`, on by default) is attached to the tap point before the first publisher exists.
//! Then one loop on the main task turns worker and subscription events into publications and
//! sends the timed ones.
//!
//! Shutdown: the loop ends at the signal, the worker thread stops after its current chunk
//! (about a millisecond), service settles stop at their next check, the tasks are dropped, the
//! recorder writes what is queued and finishes its file (summary section), the node and the
//! participant go. Well under a second; exit status 0.

use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, RwLock};
use std::time::Duration;

use tokio::signal::unix::{signal, SignalKind};
use tokio::sync::mpsc;

use crate::node::banner::{self, BannerInfo};
use crate::node::context::RosEnvironment;
use crate::node::error::NodeError;
use crate::node::interface::{self, SERVICE_QOS};
use crate::node::msgs::{settle_service_type_name, Log};
use crate::node::names::{to_ros2_client_name, NameResolver};
use crate::node::outputs::Outputs;
use crate::node::param_services::{self, ParamServices};
use crate::node::params;
use crate::node::peers;
use crate::node::rcl::argv::{LogSeverity, RosArgs};
use crate::node::recording::{NodeIdentity, NodeRecording};
use crate::node::rpc::RpcServer;
use crate::node::service::SettleService;
use crate::node::settings::Settings;
use crate::node::tap::TapPoint;
use crate::node::worker::{Worker, WorkerError};
use crate::node::{inputs, rosout, settings};
use crate::settle::EngineFactory;

const SETTLE_THREAD_ENDED: &str = "the settle thread ended unexpectedly";

/// The node's own command-line options (the ROS ones come after `--ros-args`).
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct NodeArgs {
    /// Rig file (YAML); default: the embedded reference rig. Sets the `rig_file` parameter's
    /// default (`-p rig_file:=...` wins).
    #[cfg_attr(feature = "cli", arg(long, value_name = "FILE"))]
    pub rig: Option<String>,
    /// Artificial-load preset (`paper`, `project`, `none`); default: the rig's. Sets the
    /// `preset` parameter's default.
    #[cfg_attr(feature = "cli", arg(long, value_name = "NAME"))]
    pub preset: Option<String>,
}

/// Sets up logging to stderr: `RUST_LOG` if set, else `info` for this crate (or what
/// `--ros-args --log-level` says for the node's logger) and `warn` for the DDS libraries.
fn init_tracing(ros: &RosArgs, logger: &str) {
    let level = match ros.log_level(logger) {
        Some(LogSeverity::Debug) => "debug",
        Some(LogSeverity::Warn) => "warn",
        Some(LogSeverity::Error) | Some(LogSeverity::Fatal) => "error",
        _ => "info",
    };
    let filter = std::env::var("RUST_LOG")
        .ok()
        .filter(|v| !v.is_empty())
        // RustDDS warns about every datagram over 1500 bytes, ros2-client about an unset
        // ROS_DISTRO (there is no ROS installation here) and about every rmw_cyclonedds
        // request (no inline identity; `node::rpc` reads its header), cdr-encoding about
        // each string it cannot read (`node::rpc` tries every request layout): none of it is
        // news.
        .unwrap_or_else(|| {
            format!(
                "{level},rustdds=warn,rustdds::network::udp_sender=error,ros2_client=warn,\
                 ros2_client::distributions=error,ros2_client::service::wrappers=error,\
                 cdr_encoding=warn"
            )
        });
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::new(filter))
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_target(false)
        .try_init();
}

/// The startup banner ([`banner`]) on stdout, and once on `/rosout` (one INFO line; not again
/// on stderr, where the terminal already shows stdout).
async fn announce(
    outputs: &Outputs,
    resolver: &NameResolver,
    domain_id: u16,
    settings: &Settings,
    rosout: bool,
) {
    let text = banner::banner(&BannerInfo {
        resolver,
        domain_id,
        settings,
        rosout,
        recording: outputs
            .recording()
            .file()
            .map(|f| f.map(|p| p.display().to_string())),
    });
    // The names were all resolved once already, when their publishers were made.
    let text = match text {
        Ok(t) => t,
        Err(e) => {
            tracing::warn!("no startup banner: {e}");
            return;
        }
    };
    // A closed stdout (a pipe nobody reads) must not stop the node.
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
    drop(out);
    outputs
        .rosout()
        .publish_only(Log::INFO, text.trim_end())
        .await;
}

/// Runs the node until SIGINT or SIGTERM. The exit code: 0 after a clean shutdown, 2 for bad
/// arguments, parameters or environment, 1 for anything else.
pub fn main(args: &NodeArgs, ros: RosArgs) -> ExitCode {
    let fqn = ros
        .name_resolver(interface::NODE_NAME, interface::NAMESPACE)
        .map(|r| r.fully_qualified_node_name())
        .unwrap_or_default();
    init_tracing(&ros, &rosout::logger_name(&fqn));
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .thread_name("dragline-io")
        .build()
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("dragline node: cannot start the async runtime: {e}");
            return ExitCode::from(1);
        }
    };
    let result = runtime.block_on(run(args, &ros, None, TapPoint::default()));
    runtime.shutdown_timeout(Duration::from_millis(200));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("dragline node: {e}");
            let code = match e {
                NodeError::Name(_) | NodeError::Params(_) | NodeError::Context(_) => 2,
                NodeError::Worker(WorkerError::Engine(_)) => 2,
                _ => 1,
            };
            ExitCode::from(code)
        }
    }
}

/// The node, with the settle method `factory` (`None`: the one the `engine` parameter names),
/// until a signal. Every message it receives or
/// publishes goes through `tap`, to which the node attaches its own recorder (parameter
/// `record`) next to whatever the caller attached.
pub async fn run(
    args: &NodeArgs,
    ros: &RosArgs,
    factory: Option<EngineFactory>,
    mut tap: TapPoint,
) -> Result<(), NodeError> {
    let mut sigint = signal(SignalKind::interrupt())?;
    let mut sigterm = signal(SignalKind::terminate())?;

    let resolver = ros.name_resolver(interface::NODE_NAME, interface::NAMESPACE)?;
    let fqn = resolver.fully_qualified_node_name();
    // `/rosout` unless `--disable-rosout-logs`: for its publisher and for the banner.
    let rosout = ros.rosout_logs != Some(false);
    let overrides = ros.parameter_overrides(&fqn);
    let (settings, unknown) =
        params::startup_settings(args.rig.as_deref(), args.preset.as_deref(), &overrides)?;
    let settings = Arc::new(RwLock::new(settings));

    let env = RosEnvironment::from_env()?;
    for w in &env.warnings {
        tracing::warn!("{w}");
    }
    let context = env.create_context()?;
    // The parameter services are the node's own (every client layout: `param_services`).
    let options = ros2_client::NodeOptions::new()
        .enable_rosout(false)
        .start_parameter_services(false);
    let mut node = context
        .new_node(resolver.ros2_client_node_name()?, options)
        .map_err(|e| NodeError::create(&fqn, e))?;
    let spinner = node.spinner().map_err(|e| NodeError::create(&fqn, e))?;
    let spin = tokio::spawn(async move {
        if let Err(e) = spinner.spin().await {
            tracing::error!("the ros2-client spinner stopped: {e:?}");
        }
    });

    let recording = NodeRecording::start(
        &settings::read(&settings),
        NodeIdentity {
            name: resolver.node_name().to_owned(),
            namespace: resolver.namespace().to_owned(),
            fully_qualified_name: fqn.clone(),
        },
    )?;
    if let Some(handle) = recording.handle() {
        tap.attach(Arc::new(handle));
    }
    let mut outputs = Outputs::create(&mut node, &resolver, &settings, &tap, rosout, recording)?;
    let mut side_rx = outputs
        .side_results()
        .ok_or_else(|| NodeError::Io(std::io::Error::other("the analyses' channel is gone")))?;
    for name in unknown {
        outputs
            .rosout()
            .log(
                Log::WARN,
                &format!("parameter override '{name}' ignored: not a parameter of {fqn}"),
            )
            .await;
    }

    let factory = factory.unwrap_or_else(|| settings::read(&settings).engine.factory());
    let (worker_tx, mut worker_rx) = mpsc::channel(256);
    let worker = Worker::spawn(Arc::clone(&settings), factory, worker_tx)?;
    let (input_tx, mut input_rx) = mpsc::channel(256);
    let participant = context.domain_participant();
    let mut tasks = inputs::spawn_all(
        &mut node,
        &participant,
        &resolver,
        &tap,
        &worker.handle(),
        &input_tx,
    )?;

    let service_name = resolver.resolve_service(interface::SETTLE_SERVICE)?;
    let prefer = settings::read(&settings).service_mapping.layout();
    let server = RpcServer::create(
        &mut node,
        &to_ros2_client_name(&service_name)?,
        &settle_service_type_name(),
        SERVICE_QOS.ros2_client(),
        prefer,
    )
    .map_err(|e| NodeError::create(&service_name, e))?;
    let stop = Arc::new(AtomicBool::new(false));
    let service = SettleService::new(
        server,
        &service_name,
        worker.handle(),
        Arc::clone(&settings),
        tap.clone(),
        input_tx.clone(),
        Arc::clone(&stop),
    );
    tasks.push(tokio::spawn(service.serve()));
    let use_sim_time = matches!(
        overrides.get(param_services::USE_SIM_TIME),
        Some(crate::node::rcl::value::ParamValue::Bool(true))
    );
    let param_services = ParamServices::create(
        &mut node,
        &fqn,
        Arc::clone(&settings),
        use_sim_time,
        prefer,
        tap.clone(),
    )?;
    tasks.push(tokio::spawn(param_services.serve()));
    let own = context.participant_entities_info().gid();
    tasks.extend(peers::watch_duplicates(
        &node,
        own,
        fqn.clone(),
        env.domain_id,
        input_tx.clone(),
    ));

    announce(
        &outputs,
        &resolver,
        env.domain_id,
        &settings::read(&settings),
        rosout,
    )
    .await;

    let why = loop {
        let deadline = tokio::time::Instant::from_std(outputs.next_deadline());
        tokio::select! {
            ev = worker_rx.recv() => match ev {
                Some(ev) => outputs.on_worker(ev).await,
                None => break SETTLE_THREAD_ENDED,
            },
            Some(ev) = input_rx.recv() => outputs.on_input(ev).await,
            Some(r) = side_rx.recv() => outputs.on_side(r).await,
            _ = tokio::time::sleep_until(deadline) => outputs.on_timer().await,
            _ = sigint.recv() => break "SIGINT",
            _ = sigterm.recv() => break "SIGTERM",
        }
    };
    tracing::info!("{why}: shutting down");
    stop.store(true, Ordering::Relaxed);
    // Closing the channel first: a worker waiting to hand over an event returns at once.
    drop(worker_rx);
    worker.shutdown();
    for t in &tasks {
        t.abort();
    }
    for t in tasks {
        // An aborted task ends at its next await point; a tap call in progress completes.
        let _ = t.await;
    }
    let mut recording = std::mem::replace(outputs.recording_mut(), NodeRecording::disabled());
    drop(outputs);
    let finished = tokio::task::spawn_blocking(move || recording.finish()).await;
    match finished {
        Ok(Some(Ok(status))) => tracing::info!("bag {}", status.summary_line()),
        Ok(Some(Err(e))) => tracing::error!("the last bag file has no summary: {e}"),
        Ok(None) => {}
        Err(e) => tracing::error!("the recorder did not finish: {e}"),
    }
    // Dropping the node tells the spinner to stop; give it a moment to do so.
    drop(node);
    if tokio::time::timeout(Duration::from_millis(200), spin)
        .await
        .is_err()
    {
        tracing::debug!("the spinner did not stop within 200 ms");
    }
    drop(context);
    if why == SETTLE_THREAD_ENDED {
        return Err(NodeError::Io(std::io::Error::other(SETTLE_THREAD_ENDED)));
    }
    Ok(())
}
