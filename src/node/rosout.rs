//! Log lines to `/rosout` (through the tap, like every other message) and to stderr (tracing),
//! under the node's logger name as rcl forms it: the namespace and node name joined by dots
//! (`/dragline/dragline_equilibrium` → `dragline.dragline_equilibrium`).

use std::panic::Location;

use crate::node::msgs::{Log, Time};
use crate::node::tap::TappedPublisher;

/// rcl's logger name of a node: its fully qualified name without the leading `/`, with `.`
/// for `/`.
pub fn logger_name(fully_qualified_node_name: &str) -> String {
    fully_qualified_node_name
        .trim_start_matches('/')
        .replace('/', ".")
}

/// The node's logger.
pub struct Rosout {
    publisher: Option<TappedPublisher<Log>>,
    name: String,
}

impl Rosout {
    /// A logger publishing to `publisher` (`None`: stderr only, as `--disable-rosout-logs`).
    pub fn new(publisher: Option<TappedPublisher<Log>>, name: String) -> Rosout {
        Rosout { publisher, name }
    }

    /// The logger name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Logs `msg` at `level` ([`Log::INFO`], [`Log::WARN`], ...): stderr and `/rosout`.
    #[track_caller]
    pub fn log(&self, level: u8, msg: &str) -> impl std::future::Future<Output = ()> + '_ {
        match level {
            l if l >= Log::ERROR => tracing::error!(logger = %self.name, "{msg}"),
            l if l >= Log::WARN => tracing::warn!(logger = %self.name, "{msg}"),
            l if l >= Log::INFO => tracing::info!(logger = %self.name, "{msg}"),
            _ => tracing::debug!(logger = %self.name, "{msg}"),
        }
        self.publish(level, msg, Location::caller())
    }

    /// Publishes `msg` on `/rosout` only, for text the caller already shows on the terminal
    /// (the startup banner, printed on stdout).
    #[track_caller]
    pub fn publish_only(&self, level: u8, msg: &str) -> impl std::future::Future<Output = ()> + '_ {
        self.publish(level, msg, Location::caller())
    }

    /// The `/rosout` line, sent when awaited.
    fn publish(
        &self,
        level: u8,
        msg: &str,
        at: &'static Location<'static>,
    ) -> impl std::future::Future<Output = ()> + '_ {
        let line = Log {
            stamp: Time::now(),
            level,
            name: self.name.clone(),
            msg: msg.to_owned(),
            file: at.file().to_owned(),
            function: String::new(),
            line: at.line(),
        };
        async move {
            if let Some(p) = &self.publisher {
                p.publish(line).await;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logger_names_follow_rcl() {
        assert_eq!(
            logger_name("/dragline/dragline_equilibrium"),
            "dragline.dragline_equilibrium"
        );
        assert_eq!(logger_name("/eq"), "eq");
        assert_eq!(logger_name("/a/b/eq"), "a.b.eq");
    }
}
