//! A type's definition as rosbag2's `ros2idl` schema encoding holds it: for the root type and
//! then each type it depends on (in [`super::dependencies`]' order), a line of 80 `=`, a line
//! `IDL: pkg/sub/Type`, and the struct as rosidl's DDS IDL writes it
//! (`module pkg { module msg { struct Type { double x; ... }; }; };`).
//!
//! The recorder uses it for service events (`pkg/srv/Type_Event`): a `ros2msg` schema cannot
//! name `pkg/srv/...` types in a way every reader resolves (`rosbags` turns `pkg/srv/T` into
//! `pkg/srv/msg/T`), while IDL spells every type in full. Constants are left out: they take no
//! part in decoding or in the type hash.

use super::{dependencies, Field, TypeInfo};
use crate::record::DEFINITION_SEPARATOR;

/// The `ros2idl` schema text of `root` (see the module doc).
pub fn idl_definition(root: &TypeInfo) -> String {
    let mut out = String::new();
    for t in std::iter::once(*root).chain(dependencies(root)) {
        out.push_str(DEFINITION_SEPARATOR);
        out.push_str("\nIDL: ");
        out.push_str(t.type_name);
        out.push('\n');
        out.push_str(&idl_struct(t.type_name, &(t.fields)()));
    }
    out
}

/// `module pkg { module sub { struct Type { ... }; }; };` for `pkg/sub/Type`.
fn idl_struct(type_name: &str, fields: &[Field]) -> String {
    let parts: Vec<&str> = type_name.split('/').collect();
    let (name, modules) = parts.split_last().unwrap_or((&type_name, &[]));
    let mut out = String::new();
    for (depth, m) in modules.iter().enumerate() {
        out.push_str(&format!("{}module {m} {{\n", indent(depth)));
    }
    let depth = modules.len();
    out.push_str(&format!("{}struct {name} {{\n", indent(depth)));
    if fields.is_empty() {
        // rosidl's placeholder for an empty message.
        out.push_str(&format!(
            "{}uint8 structure_needs_at_least_one_member;\n",
            indent(depth + 1)
        ));
    }
    for f in fields {
        out.push_str(&format!("{}{};\n", indent(depth + 1), member(f)));
    }
    out.push_str(&format!("{}}};\n", indent(depth)));
    for d in (0..depth).rev() {
        out.push_str(&format!("{}}};\n", indent(d)));
    }
    out
}

fn indent(depth: usize) -> String {
    "  ".repeat(depth)
}

/// One member: `double x`, `sequence<pkg::msg::T> xs`, `sequence<pkg::srv::T, 1> r`,
/// `uint8 gid[16]`, `string<8> s`.
fn member(f: &Field) -> String {
    let (base, array) = match f.ty.find('[') {
        Some(i) => (&f.ty[..i], Some(f.ty[i + 1..].trim_end_matches(']'))),
        None => (f.ty, None),
    };
    let t = element(base);
    match array {
        None => format!("{t} {}", f.name),
        Some("") => format!("sequence<{t}> {}", f.name),
        Some(b) if b.starts_with("<=") => format!("sequence<{t}, {}> {}", &b[2..], f.name),
        Some(n) => format!("{t} {}[{n}]", f.name),
    }
}

/// A `.msg` element type in IDL: primitives as rosidl maps them, `pkg/T` as `pkg::msg::T`,
/// `pkg/sub/T` as `pkg::sub::T`.
fn element(base: &str) -> String {
    let primitive = match base {
        "bool" => "boolean",
        "byte" => "octet",
        // rosidl: `char` is an alias of uint8.
        "char" => "uint8",
        "float32" => "float",
        "float64" => "double",
        "int8" | "uint8" | "int16" | "uint16" | "int32" | "uint32" | "int64" | "uint64"
        | "string" | "wstring" => base,
        _ => "",
    };
    if !primitive.is_empty() {
        return primitive.to_string();
    }
    if let Some((kind, bound)) = base.split_once("<=") {
        return format!("{kind}<{bound}>");
    }
    let parts: Vec<&str> = base.split('/').collect();
    match parts.as_slice() {
        [p, t] => format!("{p}::msg::{t}"),
        _ => parts.join("::"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::node::msgs::{RosType, ServiceEventInfo, SettleEvent};

    #[test]
    fn service_event_info_as_rosidl_writes_it() {
        let idl = idl_definition(&TypeInfo::of::<ServiceEventInfo>());
        let sep = DEFINITION_SEPARATOR;
        assert_eq!(
            idl,
            format!(
                "{sep}\nIDL: service_msgs/msg/ServiceEventInfo\nmodule service_msgs {{\n  \
                 module msg {{\n    struct ServiceEventInfo {{\n      uint8 event_type;\n      \
                 builtin_interfaces::msg::Time stamp;\n      uint8 client_gid[16];\n      \
                 int64 sequence_number;\n    }};\n  }};\n}};\n\
                 {sep}\nIDL: builtin_interfaces/msg/Time\nmodule builtin_interfaces {{\n  \
                 module msg {{\n    struct Time {{\n      int32 sec;\n      uint32 nanosec;\n    \
                 }};\n  }};\n}};\n"
            )
        );
    }

    #[test]
    fn the_settle_event_comes_first_and_names_its_halves_in_full() {
        let idl = SettleEvent::idl();
        assert!(idl.starts_with(&format!(
            "{DEFINITION_SEPARATOR}\nIDL: dragline_msgs/srv/Settle_Event\n"
        )));
        assert!(idl.contains("sequence<dragline_msgs::srv::Settle_Request, 1> request;"));
        assert!(idl.contains("sequence<dragline_msgs::srv::Settle_Response, 1> response;"));
        assert!(idl.contains("sequence<dragline_msgs::msg::BodyPose> bodies;"));
        for t in [
            "dragline_msgs/srv/Settle_Request",
            "dragline_msgs/srv/Settle_Response",
            "dragline_msgs/msg/EquilibriumState",
            "service_msgs/msg/ServiceEventInfo",
            "builtin_interfaces/msg/Time",
            "std_msgs/msg/Header",
        ] {
            assert_eq!(idl.matches(&format!("\nIDL: {t}\n")).count(), 1, "{t}");
        }
    }
}
