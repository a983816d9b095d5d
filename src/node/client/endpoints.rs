//! The node a client talks to, and the names of what it uses there: `command`, `state`,
//! `/diagnostics` and `~/settle`, resolved with the node's own defaults
//! ([`interface::NODE_NAME`] in [`interface::NAMESPACE`]) and the client's `-r` rules, so the
//! `--ros-args` that rename or remap the node name the same things for the client.

use crate::node::interface;
use crate::node::names::{NameError, NameResolver};
use crate::node::rcl::{Endpoint, RosArgs};

/// The node's resolved names, as a client sees them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Endpoints {
    /// The node's name after `__node` (the `<node>: command` diagnostics entry carries it).
    pub node_name: String,
    /// `/ns/node`.
    pub node: String,
    /// The full command topic (`dragline_msgs/msg/Command`).
    pub command: String,
    /// The latched equilibrium (`dragline_msgs/msg/EquilibriumState`).
    pub state: String,
    /// `/diagnostics`, where a refused command is reported.
    pub diagnostics: String,
    /// `~/settle` (`dragline_msgs/srv/Settle`).
    pub settle: String,
}

/// The names a client uses, as written in [`interface`], and whether each is a service.
const CLIENT_NAMES: [(&str, Endpoint); 4] = [
    (interface::COMMAND, Endpoint::Topic),
    (interface::STATE, Endpoint::Topic),
    (interface::DIAGNOSTICS, Endpoint::Topic),
    (interface::SETTLE_SERVICE, Endpoint::Service),
];

impl Endpoints {
    /// The names `resolver` (the node's, or one built from a client's `--ros-args`) gives.
    pub fn from_resolver(resolver: &NameResolver) -> Result<Endpoints, NameError> {
        let [command, state, diagnostics, settle] =
            CLIENT_NAMES.map(|(name, endpoint)| resolver.resolve(name, endpoint));
        Ok(Endpoints {
            node_name: resolver.node_name().to_owned(),
            node: resolver.fully_qualified_node_name(),
            command: command?,
            state: state?,
            diagnostics: diagnostics?,
            settle: settle?,
        })
    }

    /// The names the client's own `--ros-args` give.
    pub fn from_ros_args(ros: &RosArgs) -> Result<Endpoints, NameError> {
        Endpoints::from_resolver(&ros.name_resolver(interface::NODE_NAME, interface::NAMESPACE)?)
    }
}

/// The `--ros-args` arguments a client needs to reach the node `resolver` names: `-r __ns:=`
/// and `-r __node:=` when they differ from the defaults, and `-r NAME:=RESOLVED` for each name
/// a client uses that a remap moved. Empty for a node with the default names.
pub fn client_ros_args(resolver: &NameResolver) -> Result<Vec<String>, NameError> {
    let mut args = Vec::new();
    if resolver.namespace() != interface::NAMESPACE {
        args.push(format!("__ns:={}", resolver.namespace()));
    }
    if resolver.node_name() != interface::NODE_NAME {
        args.push(format!("__node:={}", resolver.node_name()));
    }
    // The same identity without the topic and service rules.
    let plain = NameResolver::new(resolver.node_name(), resolver.namespace(), &[])?;
    for (name, endpoint) in CLIENT_NAMES {
        let resolved = resolver.resolve(name, endpoint)?;
        if plain.resolve(name, endpoint)? != resolved {
            args.push(format!("{name}:={resolved}"));
        }
    }
    Ok(remaps(&args))
}

/// `-r RULE` for each rule.
fn remaps(rules: &[String]) -> Vec<String> {
    rules
        .iter()
        .flat_map(|r| ["-r".to_owned(), r.clone()])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolver(args: &[&str]) -> NameResolver {
        RosArgs::parse(args)
            .expect("ROS arguments")
            .name_resolver(interface::NODE_NAME, interface::NAMESPACE)
            .expect("names")
    }

    #[test]
    fn default_names() {
        let e = Endpoints::from_resolver(&resolver(&[])).expect("names");
        assert_eq!(e.node, "/dragline/dragline_equilibrium");
        assert_eq!(e.command, "/dragline/command");
        assert_eq!(e.state, "/dragline/state");
        assert_eq!(e.diagnostics, "/diagnostics");
        assert_eq!(e.settle, "/dragline/dragline_equilibrium/settle");
        assert!(client_ros_args(&resolver(&[])).expect("args").is_empty());
    }

    #[test]
    fn renamed_and_remapped_nodes_are_reached_with_the_same_names() {
        for node_args in [
            &["-r", "__ns:=/x"][..],
            &["-r", "__ns:=/x", "-r", "__node:=eq"],
            &["-r", "__ns:=/", "-r", "state:=/elsewhere/state"],
            &["-r", "command:=cmd_all", "-r", "~/settle:=/s"],
            &["-r", "dragline_equilibrium:state:=other"],
        ] {
            let node = resolver(node_args);
            let args = client_ros_args(&node).expect("args");
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let client = Endpoints::from_resolver(&resolver(&refs)).expect("client names");
            assert_eq!(
                client,
                Endpoints::from_resolver(&node).expect("node names"),
                "{node_args:?} -> {args:?}"
            );
        }
        assert_eq!(
            client_ros_args(&resolver(&["-r", "__ns:=/x"])).expect("args"),
            ["-r", "__ns:=/x"]
        );
    }
}
