//! Other nodes in the ROS graph, as `ros_discovery_info` announces them: a second node with
//! this node's fully qualified name (two launches of the same file, say) answers every command
//! a second time and writes a second bag, so it is warned about on `/rosout` (and stderr),
//! once per such participant.

use std::collections::BTreeSet;

use ros2_client::{Gid, Node, NodeEvent};
use tokio::sync::mpsc;
use tokio::task::JoinHandle;

use crate::node::events::InputEvent;
use crate::node::msgs::Log;

/// The warning for a node named `fqn` in another participant of `domain`.
pub fn duplicate_text(fqn: &str, domain: u16) -> String {
    format!(
        "another node named {fqn} runs on ROS domain {domain}: both answer every command and \
         record their own bag; stop one, or rename it (`--ros-args -r __node:=NAME` or \
         `-r __ns:=/NS`)"
    )
}

/// Watches the node's discovery events for a node named `fqn` in a participant other than
/// `own`, sending the warning as an [`InputEvent::Log`]. `None` if the node has no spinner.
pub fn watch_duplicates(
    node: &Node,
    own: Gid,
    fqn: String,
    domain: u16,
    events: mpsc::Sender<InputEvent>,
) -> Option<JoinHandle<()>> {
    let rx = node.status_receiver()?;
    Some(tokio::spawn(async move {
        let mut warned: BTreeSet<Gid> = BTreeSet::new();
        while let Ok(event) = rx.recv().await {
            let NodeEvent::ParticipantEntities(info) = event else {
                continue;
            };
            let gid = info.gid();
            let same = info.nodes().iter().any(|n| n.fully_qualified_name() == fqn);
            if gid != own && same && warned.insert(gid) {
                let msg = duplicate_text(&fqn, domain);
                let _ = events
                    .send(InputEvent::Log {
                        level: Log::WARN,
                        msg,
                    })
                    .await;
            }
        }
    }))
}
