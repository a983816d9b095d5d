//! Rust serde types for every ROS 2 message the node publishes, subscribes to or records, field
//! for field in `.msg` order, plus what a recorder needs to describe them.
//!
//! Every type implements [`ros2_client::Message`] (so ros2-client can (de)serialize it) and
//! [`RosType`], which gives
//! - [`RosType::TYPE_NAME`]: `pkg/msg/Type`, as rosbag2 and MCAP schemas name it;
//! - [`RosType::fields`]: the field list as ROS 2's parser prints it (checked against
//!   `rosidl_adapter` by `tests/msg_definitions.rs`);
//! - [`RosType::definition`]: the rosbag2 `ros2msg` text: the type's `.msg` text, then for each
//!   nested type (depth first, sorted by name, each once) a newline, a line of exactly 80 `=`, a
//!   line `MSG: pkg/Dep` (the name as the fields spell it, as rosbag2 writes it), and that
//!   type's text.
//!
//! The standard types' `.msg` texts are embedded from `defs/` (copied from ros2/common_interfaces,
//! ros2/rcl_interfaces and ros2/geometry2); the `dragline_msgs` texts come straight from the
//! interface package in `msg/`, so the schema a recording carries is the one a ROS 2 user builds.
//!
//! [`to_cdr`] and [`from_cdr`] produce and read the exact payload bytes that go on the wire,
//! including the 4-byte encapsulation header `00 01 00 00` (little-endian CDR).
//!
//! Humble and Jazzy define these types with the same fields (Marker's texture, UV and mesh-file
//! fields date from Humble); the only difference in their texts is Jazzy's added
//! `Marker.ARROW_STRIP` constant, which changes no byte on the wire. So there is one set of types
//! for both distributions.

mod dragline;
pub mod idl;
mod stamp;
mod standard;

pub use dragline::*;
pub use stamp::MessageStamp;
pub use standard::*;

use std::collections::BTreeSet;

use serde::{de::DeserializeOwned, Serialize};

/// One field of a message as ROS 2's parser prints it: name and type (`float64`, `string`,
/// `std_msgs/Header`, `geometry_msgs/Point[]`, `uint8[]`, `float64[36]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Field {
    /// Field name.
    pub name: &'static str,
    /// Field type, fully qualified for message types (`pkg/Type`, no `/msg/`).
    pub ty: &'static str,
}

/// A ROS 2 message type: its names, fields and full definition text.
pub trait RosType: ros2_client::Message + 'static {
    /// `pkg/msg/Type` (or `pkg/srv/Type_Request`, `pkg/srv/Type_Response`).
    const TYPE_NAME: &'static str;

    /// The type's own `.msg` text (for a service half: its part of the `.srv`).
    fn msg_text() -> &'static str;

    /// The fields, in `.msg` order.
    fn fields() -> Vec<Field>;

    /// Appends the message types of this type's fields (direct children only) to `out`, each
    /// once.
    fn nested(out: &mut Vec<TypeInfo>);

    /// The rosbag2 `ros2msg` full definition (see the module doc).
    fn definition() -> String {
        full_definition(&TypeInfo::of::<Self>())
    }

    /// The rosbag2 `ros2idl` definition ([`idl::idl_definition`]).
    fn idl() -> String {
        idl::idl_definition(&TypeInfo::of::<Self>())
    }

    /// The ros2-client type name (`MessageTypeName::new("pkg", "Type")`), which gives the DDS
    /// type name `pkg::msg::dds_::Type_`. Only meaningful for `msg` types.
    fn message_type_name() -> ros2_client::MessageTypeName {
        let pkg = Self::TYPE_NAME.split('/').next().unwrap_or_default();
        let name = Self::TYPE_NAME.rsplit('/').next().unwrap_or_default();
        ros2_client::MessageTypeName::new(pkg, name)
    }
}

/// Everything about a message type, as plain data and function pointers, so that a list of types
/// can be walked without generics (the recorder's schema table, the interface tests).
#[derive(Clone, Copy)]
pub struct TypeInfo {
    /// `pkg/msg/Type`.
    pub type_name: &'static str,
    /// The type's own `.msg` text.
    pub msg_text: &'static str,
    /// [`RosType::fields`].
    pub fields: fn() -> Vec<Field>,
    /// Direct nested message types.
    pub nested: fn() -> Vec<TypeInfo>,
    /// [`RosType::definition`].
    pub definition: fn() -> String,
    /// Decodes a CDR payload (with encapsulation header) into JSON, field names as keys.
    pub cdr_to_json: fn(&[u8]) -> Result<serde_json::Value, CdrError>,
    /// Encodes JSON (as `cdr_to_json` produces) into a CDR payload with encapsulation header.
    pub json_to_cdr: fn(&serde_json::Value) -> Result<Vec<u8>, CdrError>,
}

impl std::fmt::Debug for TypeInfo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TypeInfo")
            .field("type_name", &self.type_name)
            .finish_non_exhaustive()
    }
}

impl TypeInfo {
    /// The info of `T`.
    pub fn of<T: RosType>() -> TypeInfo {
        fn nested_of<T: RosType>() -> Vec<TypeInfo> {
            let mut v = Vec::new();
            T::nested(&mut v);
            v
        }
        fn cdr_to_json<T: RosType>(bytes: &[u8]) -> Result<serde_json::Value, CdrError> {
            let msg: T = from_cdr(bytes)?;
            serde_json::to_value(&msg).map_err(|e| CdrError::Json(e.to_string()))
        }
        fn json_to_cdr<T: RosType>(v: &serde_json::Value) -> Result<Vec<u8>, CdrError> {
            let msg: T =
                serde_json::from_value(v.clone()).map_err(|e| CdrError::Json(e.to_string()))?;
            to_cdr(&msg)
        }
        TypeInfo {
            type_name: T::TYPE_NAME,
            msg_text: T::msg_text(),
            fields: T::fields,
            nested: nested_of::<T>,
            definition: T::definition,
            cdr_to_json: cdr_to_json::<T>,
            json_to_cdr: json_to_cdr::<T>,
        }
    }
}

/// A dependency's name as rosbag2 writes it after `MSG: `: as a `.msg` field spells the type,
/// `pkg/Type` (`std_msgs/msg/Header` → `std_msgs/Header`). rosbag2 takes the names from the
/// fields' text, and Foxglove's `@foxglove/rosmsg` looks a field's type up by exactly that name.
pub fn field_spelling(type_name: &str) -> String {
    type_name.replacen("/msg/", "/", 1)
}

/// rosbag2's `LocalMessageDefinitionSource::get_full_text` for `ros2msg`: the root text, then
/// depth first over each type's dependencies in name order, every type once, each after the
/// separator and `MSG: pkg/Type` ([`crate::record::definition_text`]).
pub fn full_definition(root: &TypeInfo) -> String {
    let nested: Vec<(String, &'static str)> = dependencies(root)
        .iter()
        .map(|d| (field_spelling(d.type_name), d.msg_text))
        .collect();
    let pairs: Vec<(&str, &str)> = nested.iter().map(|(n, t)| (n.as_str(), *t)).collect();
    crate::record::definition_text(root.msg_text, &pairs)
}

/// Every type `root` depends on, each once, in rosbag2's order: depth first, each level sorted
/// by name.
pub fn dependencies(root: &TypeInfo) -> Vec<TypeInfo> {
    fn append(t: &TypeInfo, seen: &mut BTreeSet<&'static str>, out: &mut Vec<TypeInfo>) {
        let mut deps = (t.nested)();
        deps.sort_by_key(|d| field_spelling(d.type_name));
        for d in deps {
            if seen.insert(d.type_name) {
                out.push(d);
                append(&d, seen, out);
            }
        }
    }
    let mut out = Vec::new();
    append(root, &mut BTreeSet::new(), &mut out);
    out
}

/// Field types that may contain message types: implemented for primitives (nothing), for
/// sequences and arrays (their element), and by every message (itself).
pub trait RosField {
    /// Appends the message types this field type consists of to `out`, each once.
    fn collect(out: &mut Vec<TypeInfo>);
}

macro_rules! primitive_fields {
    ($($t:ty),*) => { $(impl RosField for $t { fn collect(_: &mut Vec<TypeInfo>) {} })* };
}
primitive_fields!(bool, i8, u8, i16, u16, i32, u32, i64, u64, f32, f64, String);

impl<T: RosField> RosField for Vec<T> {
    fn collect(out: &mut Vec<TypeInfo>) {
        T::collect(out)
    }
}

impl<T: RosField, const N: usize> RosField for [T; N] {
    fn collect(out: &mut Vec<TypeInfo>) {
        T::collect(out)
    }
}

/// Pushes `t` unless a type of that name is already in `out`.
pub fn push_unique(out: &mut Vec<TypeInfo>, t: TypeInfo) {
    if !out.iter().any(|x| x.type_name == t.type_name) {
        out.push(t);
    }
}

/// `r#type` → `type`.
#[doc(hidden)]
pub fn strip_raw(ident: &'static str) -> &'static str {
    ident.strip_prefix("r#").unwrap_or(ident)
}

/// Declares a message struct (serde, field order = `.msg` order) with its [`RosType`] impl.
macro_rules! ros_message {
    (
        $(#[$meta:meta])*
        pub struct $name:ident = $type_name:literal, text = $text:expr;
        { $( $(#[$fmeta:meta])* $field:ident : $fty:ty => $rosty:literal ),* $(,)? }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $name {
            $( $(#[$fmeta])* pub $field: $fty, )*
        }

        impl ros2_client::Message for $name {}

        impl $crate::node::msgs::RosType for $name {
            const TYPE_NAME: &'static str = $type_name;
            fn msg_text() -> &'static str {
                $text
            }
            fn fields() -> Vec<$crate::node::msgs::Field> {
                vec![ $( $crate::node::msgs::Field {
                    name: $crate::node::msgs::strip_raw(stringify!($field)),
                    ty: $rosty,
                } ),* ]
            }
            #[allow(unused_variables)]
            fn nested(out: &mut Vec<$crate::node::msgs::TypeInfo>) {
                $( <$fty as $crate::node::msgs::RosField>::collect(out); )*
            }
        }

        impl $crate::node::msgs::RosField for $name {
            fn collect(out: &mut Vec<$crate::node::msgs::TypeInfo>) {
                $crate::node::msgs::push_unique(out, $crate::node::msgs::TypeInfo::of::<$name>());
            }
        }
    };
}
pub(crate) use ros_message;

/// Every message type of this module, for schema tables and interface tests.
pub fn all_types() -> Vec<TypeInfo> {
    let mut v = standard::standard_types();
    v.extend(dragline::dragline_types());
    v
}

/// A CDR payload that could not be produced or read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    /// Shorter than the 4-byte encapsulation header.
    #[error("CDR payload of {0} bytes is shorter than its 4-byte encapsulation header")]
    TooShort(usize),
    /// An encapsulation other than plain CDR (`00 00` big-endian, `00 01` little-endian).
    #[error("unsupported CDR encapsulation {0:02x} {1:02x} (only plain CDR, 00 00 or 00 01)")]
    Encapsulation(u8, u8),
    /// The serializer or deserializer failed.
    #[error("CDR (de)serialization failed: {0}")]
    Serde(String),
    /// JSON conversion failed (only [`TypeInfo::cdr_to_json`] / `json_to_cdr`).
    #[error("JSON conversion failed: {0}")]
    Json(String),
}

/// The encapsulation header of a little-endian plain CDR payload.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Serializes `msg` as the wire payload: `00 01 00 00` then little-endian CDR (alignment counted
/// from the end of the header, as RTPS does). These are the bytes RustDDS puts in a DATA
/// submessage and the bytes a rosbag2 MCAP file stores.
pub fn to_cdr<T: Serialize>(msg: &T) -> Result<Vec<u8>, CdrError> {
    let mut out = CDR_LE_HEADER.to_vec();
    rustdds::serialization::to_writer_with_rep_id(
        &mut out,
        msg,
        rustdds::RepresentationIdentifier::CDR_LE,
    )
    .map_err(|e| CdrError::Serde(e.to_string()))?;
    Ok(out)
}

/// Reads a wire payload (encapsulation header, then CDR in the byte order the header says).
/// Trailing padding is ignored.
pub fn from_cdr<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CdrError> {
    if bytes.len() < 4 {
        return Err(CdrError::TooShort(bytes.len()));
    }
    let rep = match (bytes[0], bytes[1]) {
        (0x00, 0x00) => rustdds::RepresentationIdentifier::CDR_BE,
        (0x00, 0x01) => rustdds::RepresentationIdentifier::CDR_LE,
        (a, b) => return Err(CdrError::Encapsulation(a, b)),
    };
    rustdds::serialization::deserialize_from_cdr_with_rep_id::<T>(&bytes[4..], rep)
        .map(|(v, _)| v)
        .map_err(|e| CdrError::Serde(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn float64_wire_bytes() {
        let b = to_cdr(&Float64 { data: 4.3 }).expect("serializes");
        let mut expect = CDR_LE_HEADER.to_vec();
        expect.extend_from_slice(&4.3f64.to_le_bytes());
        assert_eq!(b, expect);
        assert_eq!(from_cdr::<Float64>(&b), Ok(Float64 { data: 4.3 }));
    }

    #[test]
    fn service_event_info_has_jazzys_type_hash() {
        // The hash rosidl generates for service_msgs/msg/ServiceEventInfo (Jazzy).
        assert_eq!(
            crate::record::type_hash::rihs01(
                ServiceEventInfo::TYPE_NAME,
                &ServiceEventInfo::definition()
            ),
            Ok("RIHS01_41bcbbe07a75c9b52bc96bfd5c24d7f0fc0a08c0cb7921b3373c5732345a6f45".into())
        );
    }

    #[test]
    fn definition_lists_each_dependency_once() {
        let d = PoseStamped::definition();
        assert!(d.starts_with(PoseStamped::msg_text()));
        for dep in [
            "std_msgs/msg/Header",
            "builtin_interfaces/msg/Time",
            "geometry_msgs/msg/Pose",
            "geometry_msgs/msg/Point",
            "geometry_msgs/msg/Quaternion",
        ] {
            assert_eq!(
                d.matches(&format!("\nMSG: {}\n", field_spelling(dep)))
                    .count(),
                1,
                "{dep} in\n{d}"
            );
        }
        let separator = crate::record::DEFINITION_SEPARATOR;
        assert_eq!(d.lines().filter(|l| *l == separator).count(), 5);
    }

    #[test]
    fn type_names() {
        assert_eq!(
            Float64::message_type_name().dds_msg_type(),
            "std_msgs::msg::dds_::Float64_"
        );
        assert_eq!(
            EquilibriumState::message_type_name().dds_msg_type(),
            "dragline_msgs::msg::dds_::EquilibriumState_"
        );
        assert_eq!(
            Marker::fields()[3],
            Field {
                name: "type",
                ty: "int32"
            }
        );
    }
}
