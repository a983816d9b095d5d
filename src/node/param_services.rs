//! The six `rcl_interfaces` parameter services (`ros2 param list/get/set/describe/dump`) and
//! `/parameter_events`, as rclcpp offers them, served in every client layout by
//! [`crate::node::rpc`]. ros2-client's own parameter services answer rmw_fastrtps clients
//! only, so the node switches them off and serves these instead, from [`PARAMETERS`].
//!
//! Semantics follow rclcpp: `list_parameters` filters by prefixes and depth, unknown names get
//! `NOT_SET`, `set_parameters` gives one result per parameter, `set_parameters_atomically`
//! applies all or none. Every accepted value is published on `/parameter_events` (rclcpp's
//! QoS: reliable, volatile, keep-last 1000) and recorded. `use_sim_time` is declared as rclcpp declares it;
//! the node stamps with the system clock whatever its value.

use std::sync::{Arc, Mutex};

use futures::StreamExt;
use ros2_client::parameters::raw;
use ros2_client::rcl_interfaces::{
    DescribeParametersRequest, DescribeParametersResponse, GetParameterTypesRequest,
    GetParameterTypesResponse, GetParametersRequest, GetParametersResponse, ListParametersRequest,
    ListParametersResponse, ListParametersResult, SetParametersAtomicallyResponse,
    SetParametersRequest, SetParametersResponse,
};
use ros2_client::{Name, ParameterValue, ServiceTypeName};
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::node::error::NodeError;
use crate::node::interface::{PARAMETER_EVENTS_QOS, SERVICE_QOS};
use crate::node::msgs::{self, RosType};
use crate::node::params::{param_doc, ParamDoc, ParamKind, ParamPhase, PARAMETERS};
use crate::node::rpc::{Layout, RpcServer};
use crate::node::settings::SharedSettings;
use crate::node::tap::{Direction, TapPoint, TapTopic};

/// rclcpp's built-in parameter.
pub const USE_SIM_TIME: &str = "use_sim_time";

/// What the services read and change: the node's settings and `use_sim_time`.
pub struct ParamStore {
    settings: SharedSettings,
    use_sim_time: Mutex<bool>,
    events: ros2_client::Publisher<msgs::ParameterEvent>,
    node: String,
    /// Where the events are recorded (`/parameter_events` in the bag).
    tap: TapPoint,
    tap_topic: TapTopic,
}

impl ParamStore {
    /// Every name, in declaration order, `use_sim_time` last.
    fn names() -> impl Iterator<Item = &'static str> {
        PARAMETERS
            .iter()
            .map(|p| p.name)
            .chain(std::iter::once(USE_SIM_TIME))
    }

    /// A parameter's value; `NotSet` for a name the node does not have.
    pub fn get(&self, name: &str) -> ParameterValue {
        if name == USE_SIM_TIME {
            return ParameterValue::Boolean(*lock(&self.use_sim_time));
        }
        crate::node::settings::read(&self.settings)
            .get(name)
            .unwrap_or(ParameterValue::NotSet)
    }

    /// rclcpp's `list_parameters` over the node's parameters.
    pub fn list(&self, prefixes: &[String], depth: u64) -> ListParametersResult {
        list(Self::names(), prefixes, depth)
    }

    /// A parameter's descriptor: type, meaning and unit, constraints, read-only.
    pub fn describe(&self, name: &str) -> raw::ParameterDescriptor {
        let mut d = raw::ParameterDescriptor {
            name: name.to_owned(),
            r#type: 0,
            description: String::new(),
            additional_constraints: String::new(),
            read_only: false,
            dynamic_typing: false,
            floating_point_range: vec![],
            integer_range: vec![],
        };
        if name == USE_SIM_TIME {
            d.r#type = raw::ParameterType::BOOL;
            d.description =
                "declared as rclcpp declares it; stamps come from the system clock".into();
        } else if let Some(doc) = param_doc(name) {
            d.r#type = type_code(doc.kind);
            d.description = describe_doc(doc);
            d.additional_constraints = doc.constraints();
            d.read_only = doc.read_only;
        }
        d
    }

    /// `set_parameters`: one result per parameter, each applied on its own.
    pub fn set(&self, params: &[raw::Parameter]) -> Vec<raw::SetParametersResult> {
        let mut changed = vec![];
        let results = params
            .iter()
            .map(|p| {
                let r = self.try_all(std::slice::from_ref(p));
                if r.is_ok() {
                    changed.push(p.clone());
                }
                result(r)
            })
            .collect();
        self.publish(changed);
        results
    }

    /// `set_parameters_atomically`: all applied, or none.
    pub fn set_atomically(&self, params: &[raw::Parameter]) -> raw::SetParametersResult {
        let r = self.try_all(params);
        if r.is_ok() {
            self.publish(params.to_vec());
        }
        result(r)
    }

    /// Applies `params` to a copy of the settings and keeps it only if all were accepted;
    /// `Err` holds the reason sent back.
    fn try_all(&self, params: &[raw::Parameter]) -> Result<(), String> {
        let mut s = write(&self.settings);
        let mut copy = s.clone();
        let mut sim_time = None;
        for p in params {
            let value = ParameterValue::from(p.value.clone());
            if p.name == USE_SIM_TIME {
                let ParameterValue::Boolean(b) = value else {
                    return Err(format!("parameter '{USE_SIM_TIME}' must be a bool"));
                };
                sim_time = Some(b);
            } else if copy.get(&p.name).as_ref() != Some(&value) {
                copy.apply(&p.name, &value, ParamPhase::Runtime)
                    .map_err(|e| e.to_string())?;
            }
        }
        *s = copy;
        if let Some(b) = sim_time {
            *lock(&self.use_sim_time) = b;
        }
        Ok(())
    }

    /// One `/parameter_events` message: `new` (at startup) or `changed` parameters.
    fn event(&self, new: Vec<raw::Parameter>, changed: Vec<raw::Parameter>) {
        if new.is_empty() && changed.is_empty() {
            return;
        }
        let event = msgs::ParameterEvent {
            stamp: msgs::Time::now(),
            node: self.node.clone(),
            new_parameters: new.into_iter().map(parameter_msg).collect(),
            changed_parameters: changed.into_iter().map(parameter_msg).collect(),
            deleted_parameters: vec![],
        };
        let sent_ns = u64::try_from(event.stamp.to_nanos()).ok();
        self.tap.message(&self.tap_topic, &event, sent_ns);
        if let Err(e) = self.events.publish(event) {
            tracing::warn!("/parameter_events: cannot publish: {e:?}");
        }
    }

    fn publish(&self, changed: Vec<raw::Parameter>) {
        self.event(vec![], changed);
    }

    /// The startup event: every parameter, as new (rclcpp announces each declaration).
    pub fn announce(&self) {
        let all = Self::names()
            .map(|n| raw::Parameter {
                name: n.to_owned(),
                value: self.get(n).into(),
            })
            .collect();
        self.event(all, vec![]);
    }
}

/// ros2-client's wire struct of a parameter as the `rcl_interfaces` message.
fn parameter_msg(p: raw::Parameter) -> msgs::Parameter {
    let v = p.value;
    msgs::Parameter {
        name: p.name,
        value: msgs::ParameterValue {
            r#type: v.ptype,
            bool_value: v.boolean_value,
            integer_value: v.int_value,
            double_value: v.double_value,
            string_value: v.string_value,
            byte_array_value: v.byte_array,
            bool_array_value: v.bool_array,
            integer_array_value: v.int_array,
            double_array_value: v.double_array,
            string_array_value: v.string_array,
        },
    }
}

/// rclcpp's `list_parameters`: with no prefixes, the names with fewer than `depth` dots
/// (0: any); else the names equal to a prefix, or under `prefix.` with fewer than `depth`
/// dots after the prefix (that first dot included, as rclcpp counts).
/// `prefixes` of the result: the distinct namespaces (up to the last dot) of those listed.
pub fn list<'a>(
    names: impl Iterator<Item = &'a str>,
    prefixes: &[String],
    depth: u64,
) -> ListParametersResult {
    // `dots`: the separators counted against `depth`.
    let within = |dots: usize| depth == 0 || (dots as u64) < depth;
    let mut out = ListParametersResult {
        names: vec![],
        prefixes: vec![],
    };
    for name in names {
        let listed = if prefixes.is_empty() {
            within(name.matches('.').count())
        } else {
            prefixes.iter().any(|p| {
                name == p
                    || name
                        .strip_prefix(p.as_str())
                        .and_then(|r| r.strip_prefix('.'))
                        .is_some_and(|r| within(1 + r.matches('.').count()))
            })
        };
        if listed {
            out.names.push(name.to_owned());
            if let Some((ns, _)) = name.rsplit_once('.') {
                if !out.prefixes.iter().any(|p| p == ns) {
                    out.prefixes.push(ns.to_owned());
                }
            }
        }
    }
    out
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn write(s: &SharedSettings) -> std::sync::RwLockWriteGuard<'_, crate::node::settings::Settings> {
    s.write().unwrap_or_else(|p| p.into_inner())
}

fn result(r: Result<(), String>) -> raw::SetParametersResult {
    match r {
        Ok(()) => raw::SetParametersResult {
            successful: true,
            reason: String::new(),
        },
        Err(reason) => raw::SetParametersResult {
            successful: false,
            reason,
        },
    }
}

fn type_code(kind: ParamKind) -> u8 {
    match kind {
        ParamKind::Bool => raw::ParameterType::BOOL,
        ParamKind::Integer => raw::ParameterType::INTEGER,
        ParamKind::Double => raw::ParameterType::DOUBLE,
        ParamKind::String => raw::ParameterType::STRING,
    }
}

fn describe_doc(doc: &ParamDoc) -> String {
    let mut text = doc.meaning.to_owned();
    if !doc.unit.is_empty() {
        text.push_str(&format!(" [{}]", doc.unit));
    }
    if doc.read_only {
        text.push_str(" (read-only after startup)");
    }
    text
}

/// The six servers.
pub struct ParamServices {
    store: Arc<ParamStore>,
    list: RpcServer<ListParametersRequest, ListParametersResponse>,
    get: RpcServer<GetParametersRequest, GetParametersResponse>,
    get_types: RpcServer<GetParameterTypesRequest, GetParameterTypesResponse>,
    set: RpcServer<SetParametersRequest, SetParametersResponse>,
    set_atomically: RpcServer<SetParametersRequest, SetParametersAtomicallyResponse>,
    describe: RpcServer<DescribeParametersRequest, DescribeParametersResponse>,
}

/// Creates one parameter service `/<node fqn>/<service>` of type `rcl_interfaces/srv/<ty>`.
fn server<Req, Resp>(
    node: &mut ros2_client::Node,
    fqn: &str,
    service: &str,
    ty: &str,
    prefer: Layout,
) -> Result<RpcServer<Req, Resp>, NodeError>
where
    Req: DeserializeOwned + 'static,
    Resp: Serialize,
{
    let full = format!("{fqn}/{service}");
    let name = Name::new(fqn, service).map_err(|e| NodeError::create(&full, e))?;
    RpcServer::create(
        node,
        &name,
        &ServiceTypeName::new("rcl_interfaces", ty),
        SERVICE_QOS.ros2_client(),
        prefer,
    )
    .map_err(|e| NodeError::create(&full, e))
}

impl ParamServices {
    /// Creates the services and the `/parameter_events` publisher of node `fqn`.
    pub fn create(
        node: &mut ros2_client::Node,
        fqn: &str,
        settings: SharedSettings,
        use_sim_time: bool,
        prefer: Layout,
        tap: TapPoint,
    ) -> Result<ParamServices, NodeError> {
        let topic = node
            .create_topic(
                &Name::new("/", "parameter_events")
                    .map_err(|e| NodeError::create("/parameter_events", e))?,
                msgs::ParameterEvent::message_type_name(),
                &PARAMETER_EVENTS_QOS.ros2_client(),
            )
            .map_err(|e| NodeError::create("/parameter_events", e))?;
        let events = node
            .create_publisher(&topic, Some(PARAMETER_EVENTS_QOS.ros2_client()))
            .map_err(|e| NodeError::create("/parameter_events", e))?;
        let store = Arc::new(ParamStore {
            settings,
            use_sim_time: Mutex::new(use_sim_time),
            events,
            node: fqn.to_owned(),
            tap,
            tap_topic: TapTopic::new::<msgs::ParameterEvent>(
                "/parameter_events",
                PARAMETER_EVENTS_QOS,
                Direction::Published,
            ),
        });
        Ok(ParamServices {
            store,
            list: server(node, fqn, "list_parameters", "ListParameters", prefer)?,
            get: server(node, fqn, "get_parameters", "GetParameters", prefer)?,
            get_types: server(
                node,
                fqn,
                "get_parameter_types",
                "GetParameterTypes",
                prefer,
            )?,
            set: server(node, fqn, "set_parameters", "SetParameters", prefer)?,
            set_atomically: server(
                node,
                fqn,
                "set_parameters_atomically",
                "SetParametersAtomically",
                prefer,
            )?,
            describe: server(
                node,
                fqn,
                "describe_parameters",
                "DescribeParameters",
                prefer,
            )?,
        })
    }

    /// Announces the parameters, then answers requests until the task is dropped.
    pub async fn serve(self) {
        let s = &self.store;
        s.announce();
        let list = serve_one(&self.list, "list_parameters", |r: ListParametersRequest| {
            ListParametersResponse {
                result: s.list(&r.prefixes, r.depth),
            }
        });
        let get = serve_one(&self.get, "get_parameters", |r: GetParametersRequest| {
            GetParametersResponse {
                values: r.names.iter().map(|n| s.get(n).into()).collect(),
            }
        });
        let get_types = serve_one(
            &self.get_types,
            "get_parameter_types",
            |r: GetParameterTypesRequest| GetParameterTypesResponse {
                values: r
                    .names
                    .iter()
                    .map(|n| ParameterValue::to_parameter_type_raw(&s.get(n)))
                    .collect(),
            },
        );
        let set = serve_one(&self.set, "set_parameters", |r: SetParametersRequest| {
            SetParametersResponse {
                results: s.set(&r.parameter),
            }
        });
        let set_atomically = serve_one(
            &self.set_atomically,
            "set_parameters_atomically",
            |r: SetParametersRequest| SetParametersAtomicallyResponse {
                result: s.set_atomically(&r.parameter),
            },
        );
        let describe = serve_one(
            &self.describe,
            "describe_parameters",
            |r: DescribeParametersRequest| DescribeParametersResponse {
                values: r.names.iter().map(|n| s.describe(n)).collect(),
            },
        );
        futures::join!(list, get, get_types, set, set_atomically, describe);
    }
}

/// Answers `server`'s requests with `answer`, one at a time (each takes microseconds).
async fn serve_one<Req, Resp>(
    server: &RpcServer<Req, Resp>,
    what: &str,
    answer: impl Fn(Req) -> Resp,
) where
    Req: DeserializeOwned + 'static,
    Resp: Serialize,
{
    let requests = server.requests();
    futures::pin_mut!(requests);
    while let Some(r) = requests.next().await {
        match r {
            Ok((call, req)) => {
                let resp = answer(req);
                if let Err(e) = server.reply(&call, &resp).await {
                    tracing::warn!("~/{what}: {e} ({} layout)", call.layout.as_str());
                }
            }
            Err(e) => tracing::warn!("~/{what}: bad request: {e}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(prefixes: &[&str], depth: u64) -> Vec<String> {
        let all = [
            "rig_file",
            "settle.max_wall",
            "settle.a.b",
            "initial.hoist",
            "use_sim_time",
        ];
        let p: Vec<String> = prefixes.iter().map(|s| s.to_string()).collect();
        list(all.into_iter(), &p, depth).names
    }

    #[test]
    fn lists_as_rclcpp_does() {
        assert_eq!(names(&[], 0).len(), 5);
        assert_eq!(names(&[], 1), ["rig_file", "use_sim_time"]);
        assert_eq!(
            names(&[], 2),
            [
                "rig_file",
                "settle.max_wall",
                "initial.hoist",
                "use_sim_time"
            ]
        );
        assert_eq!(names(&["settle"], 0), ["settle.max_wall", "settle.a.b"]);
        // rclcpp counts the separator after the prefix too: depth 1 lists none below it.
        assert!(names(&["settle"], 1).is_empty());
        assert_eq!(names(&["settle"], 2), ["settle.max_wall"]);
        assert_eq!(names(&["rig_file"], 1), ["rig_file"]);
        let p: Vec<String> = vec![];
        let r = list(["settle.max_wall", "settle.x", "a.b.c"].into_iter(), &p, 0);
        assert_eq!(r.prefixes, ["settle", "a.b"]);
    }

    #[test]
    fn every_parameter_is_described() {
        for doc in PARAMETERS {
            assert!(!describe_doc(doc).is_empty(), "{}", doc.name);
        }
        let doubles = PARAMETERS.iter().filter(|d| d.kind == ParamKind::Double);
        assert!(doubles.clone().all(|d| !d.constraints().is_empty()));
    }
}
