//! rclcpp params files read into assignments, over a YAML tree that keeps scalars' quoting.

use crate::bounded::{read_capped, too_deep, ReadError, MAX_DEPTH};
use std::path::Path;

use yaml_rust2::parser::{Event, Parser};
use yaml_rust2::scanner::TScalarStyle;

use super::assignment::{validate_param_name, ParamAssignment, ParamOrigin, ParamTarget};
use super::error::RosArgsError;
use super::value::ParamValue;
use crate::node::names::{self, NameError};

/// A YAML node that keeps each scalar's quoting (rcl types quoted scalars as strings) and
/// its line.
#[derive(Debug, Clone)]
pub(super) enum YNode {
    Scalar {
        value: String,
        quoted: bool,
        line: usize,
    },
    Seq {
        items: Vec<YNode>,
        line: usize,
    },
    Map {
        entries: Vec<(YNode, YNode)>,
        line: usize,
    },
}

impl YNode {
    fn line(&self) -> usize {
        match self {
            YNode::Scalar { line, .. } | YNode::Seq { line, .. } | YNode::Map { line, .. } => *line,
        }
    }
}

/// A YAML problem: the 1-based line and what is wrong.
pub(super) type YamlError = (usize, String);

/// Loads the first YAML document of `text` into a tree; `None` for an empty stream.
pub(super) fn load_yaml(text: &str) -> Result<Option<YNode>, YamlError> {
    enum Frame {
        Seq(Vec<YNode>, usize),
        Map(Vec<(YNode, YNode)>, Option<YNode>, usize),
    }
    let mut parser = Parser::new_from_str(text);
    let mut stack: Vec<Frame> = Vec::new();
    let mut root: Option<YNode> = None;
    loop {
        let (event, mark) = parser
            .next_token()
            .map_err(|e| (e.marker().line(), e.to_string()))?;
        let line = mark.line();
        let finished: Option<YNode> = match event {
            Event::StreamEnd | Event::DocumentEnd => break,
            Event::Nothing | Event::StreamStart | Event::DocumentStart => None,
            Event::Alias(_) => {
                return Err((line, "YAML aliases are not supported (nor by rcl)".into()))
            }
            Event::Scalar(value, style, _, _) => {
                let quoted = matches!(
                    style,
                    TScalarStyle::SingleQuoted | TScalarStyle::DoubleQuoted
                );
                Some(YNode::Scalar {
                    value,
                    quoted,
                    line,
                })
            }
            Event::SequenceStart(..) => {
                stack.push(Frame::Seq(Vec::new(), line));
                None
            }
            Event::MappingStart(..) => {
                stack.push(Frame::Map(Vec::new(), None, line));
                None
            }
            Event::SequenceEnd => match stack.pop() {
                Some(Frame::Seq(items, l)) => Some(YNode::Seq { items, line: l }),
                _ => return Err((line, "unbalanced sequence".into())),
            },
            Event::MappingEnd => match stack.pop() {
                Some(Frame::Map(entries, None, l)) => Some(YNode::Map { entries, line: l }),
                _ => return Err((line, "unbalanced mapping".into())),
            },
        };
        if let Some(node) = finished {
            match stack.last_mut() {
                None => {
                    root = Some(node);
                }
                Some(Frame::Seq(items, _)) => items.push(node),
                Some(Frame::Map(entries, pending, _)) => match pending.take() {
                    None => *pending = Some(node),
                    Some(key) => entries.push((key, node)),
                },
            }
        }
    }
    Ok(root)
}

/// A parameter value from a YAML node: a scalar, or a sequence of scalars of one type.
pub(super) fn yaml_to_param(node: &YNode) -> Result<ParamValue, YamlError> {
    match node {
        YNode::Scalar {
            value,
            quoted,
            line,
        } => {
            if !quoted && value.is_empty() {
                return Err((*line, "no value".into()));
            }
            Ok(ParamValue::from_yaml_scalar(value, *quoted))
        }
        YNode::Map { line, .. } => Err((*line, "a mapping is not a parameter value".into())),
        YNode::Seq { items, line } => {
            let mut typed = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    YNode::Scalar {
                        value,
                        quoted,
                        line,
                    } => {
                        if !quoted && value.is_empty() {
                            return Err((*line, "empty element in a sequence".into()));
                        }
                        typed.push(ParamValue::from_yaml_scalar(value, *quoted));
                    }
                    other => return Err((other.line(), "sequences may hold only scalars".into())),
                }
            }
            let Some(first) = typed.first() else {
                return Err((
                    *line,
                    "an empty sequence has no type (rcl rejects it too)".into(),
                ));
            };
            let kind = std::mem::discriminant(first);
            if let Some(odd) = typed.iter().find(|v| std::mem::discriminant(*v) != kind) {
                return Err((
                    *line,
                    format!(
                        "sequence mixes {} and {} values; rcl requires one type",
                        first.type_name(),
                        odd.type_name()
                    ),
                ));
            }
            // All one type (checked above): each arm keeps the elements of its own kind.
            Ok(match first {
                ParamValue::Bool(_) => ParamValue::BoolArray(elements(typed, |v| match v {
                    ParamValue::Bool(b) => Some(b),
                    _ => None,
                })),
                ParamValue::Integer(_) => ParamValue::IntegerArray(elements(typed, |v| match v {
                    ParamValue::Integer(i) => Some(i),
                    _ => None,
                })),
                ParamValue::Double(_) => ParamValue::DoubleArray(elements(typed, |v| match v {
                    ParamValue::Double(d) => Some(d),
                    _ => None,
                })),
                _ => ParamValue::StringArray(elements(typed, |v| match v {
                    ParamValue::String(s) => Some(s),
                    _ => None,
                })),
            })
        }
    }
}

const PARAMS_KEY: &str = "ros__parameters";

/// The elements of a one-type sequence, each unwrapped by `pick` (which keeps its own kind).
fn elements<T>(typed: Vec<ParamValue>, pick: fn(ParamValue) -> Option<T>) -> Vec<T> {
    typed.into_iter().filter_map(pick).collect()
}

/// Reads an rclcpp params file: node keys (possibly nested: `ns: node:`), then
/// `ros__parameters:`, then parameters with nested keys joined by `.`.
pub fn parse_params_file(path: &Path) -> Result<Vec<ParamAssignment>, RosArgsError> {
    let bytes = read_capped(path).map_err(|e| match e {
        ReadError::Io(source) => RosArgsError::ParamsFileIo {
            path: path.into(),
            source,
        },
        too_large => RosArgsError::ParamsFile {
            path: path.into(),
            line: 0,
            reason: too_large.to_string(),
        },
    })?;
    let text = String::from_utf8(bytes).map_err(|e| RosArgsError::ParamsFileIo {
        path: path.into(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
    })?;
    parse_params_yaml(&text, path)
}

/// [`parse_params_file`] on text already read; `path` only names the file in errors.
pub fn parse_params_yaml(text: &str, path: &Path) -> Result<Vec<ParamAssignment>, RosArgsError> {
    let err = |(line, reason): YamlError| RosArgsError::ParamsFile {
        path: path.into(),
        line,
        reason,
    };
    if let Some((line, depth)) = too_deep(text) {
        return Err(err((
            line,
            format!("nested {depth} levels deep; a params file may nest at most {MAX_DEPTH}"),
        )));
    }
    let mut out = Vec::new();
    match load_yaml(text).map_err(err)? {
        None => {}
        Some(root @ YNode::Map { .. }) => {
            walk_nodes(&root, &mut Vec::new(), path, &mut out).map_err(err)?
        }
        Some(other) => {
            return Err(err((
                other.line(),
                "the top level must be a mapping of node names".into(),
            )))
        }
    }
    Ok(out)
}

fn key_text(key: &YNode) -> Result<&str, YamlError> {
    match key {
        YNode::Scalar { value, .. } if !value.is_empty() => Ok(value),
        other => Err((other.line(), "keys must be non-empty scalars".into())),
    }
}

fn walk_nodes(
    map: &YNode,
    prefix: &mut Vec<String>,
    path: &Path,
    out: &mut Vec<ParamAssignment>,
) -> Result<(), YamlError> {
    let YNode::Map { entries, .. } = map else {
        unreachable!("walk_nodes takes a mapping")
    };
    for (k, v) in entries {
        let key = key_text(k)?;
        if key.starts_with(PARAMS_KEY) {
            if prefix.is_empty() {
                return Err((k.line(), format!("no node name before {PARAMS_KEY}")));
            }
            let node_key = prefix.join("/");
            validate_node_key(&node_key).map_err(|e| (k.line(), e.to_string()))?;
            let target = ParamTarget::from_key(&node_key);
            match v {
                YNode::Map { .. } => walk_params(v, &mut Vec::new(), &target, path, out)?,
                other => {
                    return Err((
                        other.line(),
                        format!("{PARAMS_KEY} must hold a mapping of parameters"),
                    ))
                }
            }
        } else {
            match v {
                YNode::Map { .. } => {
                    prefix.push(key.to_owned());
                    walk_nodes(v, prefix, path, out)?;
                    prefix.pop();
                }
                other => {
                    return Err((
                        other.line(),
                        format!("cannot have a value before {PARAMS_KEY} (key '{key}')"),
                    ))
                }
            }
        }
    }
    Ok(())
}

/// A params-file node key that breaks rcl's rule.
#[derive(Debug, thiserror::Error)]
pub enum NodeKeyError {
    /// Its namespace part (wildcard tokens aside) is not a valid namespace.
    #[error("node key '{key}': {source}")]
    Namespace {
        /// The key as written.
        key: String,
        /// Why the namespace is invalid.
        source: NameError,
    },
    /// Its last token is neither `*` nor a valid node name.
    #[error("node key '{key}': {source}")]
    Node {
        /// The key as written.
        key: String,
        /// Why the node name is invalid.
        source: NameError,
    },
}

/// rcl's `__validate_name` for node keys: `/**`, or `[ns/]node` with `/**` allowed as the
/// namespace and `*` as the node.
fn validate_node_key(key: &str) -> Result<(), NodeKeyError> {
    if key == "/**" {
        return Ok(());
    }
    let (ns, node) = match key.rfind('/') {
        None => (None, key),
        Some(i) => {
            let ns = &key[..i];
            (
                Some(if ns.starts_with('/') {
                    ns.to_owned()
                } else {
                    format!("/{ns}")
                }),
                &key[i + 1..],
            )
        }
    };
    if let Some(ns) = ns {
        if ns != "/**" && ns != "/" && !ns.is_empty() {
            // Let "/*" and "/**" tokens through inside the namespace; validate the rest.
            let literal: String = ns
                .split('/')
                .filter(|t| *t != "*" && *t != "**")
                .collect::<Vec<_>>()
                .join("/");
            let literal = if literal.is_empty() || literal == "/" {
                "/".to_owned()
            } else {
                literal
            };
            names::validate_namespace(&literal).map_err(|source| NodeKeyError::Namespace {
                key: key.into(),
                source,
            })?;
        }
    }
    if node != "*" {
        names::validate_node_name(node).map_err(|source| NodeKeyError::Node {
            key: key.into(),
            source,
        })?;
    }
    Ok(())
}

fn walk_params(
    map: &YNode,
    prefix: &mut Vec<String>,
    target: &ParamTarget,
    path: &Path,
    out: &mut Vec<ParamAssignment>,
) -> Result<(), YamlError> {
    let YNode::Map { entries, .. } = map else {
        unreachable!("walk_params takes a mapping")
    };
    for (k, v) in entries {
        let key = key_text(k)?;
        prefix.push(key.to_owned());
        match v {
            YNode::Map { .. } => walk_params(v, prefix, target, path, out)?,
            _ => {
                let name = prefix.join(".");
                validate_param_name(&name).map_err(|e| (k.line(), e.to_string()))?;
                let value = yaml_to_param(v)?;
                out.push(ParamAssignment {
                    target: target.clone(),
                    name,
                    value,
                    origin: ParamOrigin::File(path.to_owned()),
                });
            }
        }
        prefix.pop();
    }
    Ok(())
}
