//! ROS 2 type hashes (REP 2011, `RIHS01_<sha256>`), computed from a type's `.msg` definition
//! text as a bag's schema records it (the type, then each nested type after a line of `=` and
//! `MSG: pkg/Type`). rosbag2 stores it as each channel's `topic_type_hash` and in
//! `metadata.yaml`; Jazzy's rmw puts it in each endpoint's USER_DATA.
//!
//! The hashed text is the JSON of the type description: `type_description` (the type's name
//! and fields) and `referenced_type_descriptions` (every nested type reached, sorted by name),
//! each field as `name` and `type` (`type_id`, `capacity`, `string_capacity`,
//! `nested_type_name`), written with Python's `json.dumps` separators; constants, defaults and
//! comments take no part. A type without fields gets rosidl's placeholder
//! `structure_needs_at_least_one_member` (uint8).

use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// A definition that cannot be hashed, naming the type and line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("type hash of {type_name}: {problem}")]
pub struct TypeHashError {
    pub type_name: String,
    pub problem: String,
}

/// One field's type in the description.
#[derive(Debug, Clone, PartialEq, Eq)]
struct FieldType {
    type_id: u32,
    capacity: u64,
    string_capacity: u64,
    /// `pkg/msg/Type` of a nested type, else empty.
    nested: String,
}

/// `pkg/Type` or `pkg/msg/Type` as `pkg/msg/Type`; a bare `Type` is in `package`.
fn full_name(name: &str, package: &str) -> String {
    let parts: Vec<&str> = name.split('/').collect();
    match parts.as_slice() {
        [t] => format!("{package}/msg/{t}"),
        [p, t] => format!("{p}/msg/{t}"),
        _ => name.to_string(),
    }
}

/// The type id of a primitive (`FieldType.msg`), with bounded strings.
fn primitive(base: &str) -> Option<(u32, u64)> {
    let id = match base {
        "int8" => 2,
        "uint8" => 3,
        "int16" => 4,
        "uint16" => 5,
        "int32" => 6,
        "uint32" => 7,
        "int64" => 8,
        "uint64" => 9,
        "float32" => 10,
        "float64" => 11,
        // rosidl maps the `.msg` `char` to uint8 (`char[16] client_gid` of ServiceEventInfo
        // hashes as uint8[16]).
        "char" => 3,
        "bool" => 15,
        "byte" => 16,
        "string" => 17,
        "wstring" => 18,
        _ => {
            let (kind, bound) = base.split_once("<=")?;
            let n = bound.parse().ok()?;
            return match kind {
                "string" => Some((21, n)),
                "wstring" => Some((22, n)),
                _ => None,
            };
        }
    };
    Some((id, 0))
}

fn field_type(spec: &str, package: &str) -> Result<FieldType, String> {
    let (base, array) = match spec.find('[') {
        Some(i) if spec.ends_with(']') => (&spec[..i], Some(&spec[i + 1..spec.len() - 1])),
        Some(_) => return Err(format!("bad array type `{spec}`")),
        None => (spec, None),
    };
    let (increment, capacity) = match array {
        None => (0, 0),
        Some("") => (144, 0),
        Some(b) if b.starts_with("<=") => (
            96,
            b[2..]
                .parse()
                .map_err(|_| format!("bad bound in `{spec}`"))?,
        ),
        Some(n) => (48, n.parse().map_err(|_| format!("bad size in `{spec}`"))?),
    };
    Ok(match primitive(base) {
        Some((id, string_capacity)) => FieldType {
            type_id: increment + id,
            capacity,
            string_capacity,
            nested: String::new(),
        },
        None => FieldType {
            type_id: increment + 1,
            capacity,
            string_capacity: 0,
            nested: full_name(base, package),
        },
    })
}

/// The fields (name, type) of one `.msg` section.
fn fields(text: &str, package: &str) -> Result<Vec<(String, FieldType)>, String> {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let mut words = line.split_whitespace();
        let (Some(ty), Some(name)) = (words.next(), words.next()) else {
            return Err(format!("cannot read the line `{line}`"));
        };
        // A constant: `TYPE NAME=VALUE` (or with spaces around `=`).
        if name.contains('=') || words.next().is_some_and(|w| w.starts_with('=')) {
            continue;
        }
        out.push((name.to_string(), field_type(ty, package)?));
    }
    Ok(out)
}

/// The sections of a definition text: the root type's, then `MSG: pkg/Type` ones, by full name.
fn sections(root: &str, definition: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut name = root.to_string();
    let mut body = String::new();
    let mut lines = definition.lines().peekable();
    while let Some(line) = lines.next() {
        let separator = line.len() >= 10 && line.chars().all(|c| c == '=');
        if separator && lines.peek().is_some_and(|l| l.starts_with("MSG: ")) {
            out.insert(std::mem::take(&mut name), std::mem::take(&mut body));
            let next = lines.next().unwrap_or_default();
            let nested = next.trim_start_matches("MSG: ").trim();
            name = full_name(nested, nested.split('/').next().unwrap_or(""));
        } else {
            body.push_str(line);
            body.push('\n');
        }
    }
    out.insert(name, body);
    out
}

/// A JSON string as Python's `json.dumps` writes it (ASCII, `\uXXXX` escapes).
fn json_str(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_ascii() && !c.is_ascii_control() => out.push(c),
            c => {
                let mut buf = [0u16; 2];
                for u in c.encode_utf16(&mut buf) {
                    let _ = write!(out, "\\u{u:04x}");
                }
            }
        }
    }
    out.push('"');
    out
}

fn struct_json(name: &str, fields: &[(String, FieldType)]) -> String {
    let placeholder = [(
        "structure_needs_at_least_one_member".to_string(),
        FieldType {
            type_id: 3,
            capacity: 0,
            string_capacity: 0,
            nested: String::new(),
        },
    )];
    let fields = if fields.is_empty() {
        &placeholder[..]
    } else {
        fields
    };
    let items: Vec<String> = fields
        .iter()
        .map(|(n, t)| {
            format!(
                "{{\"name\": {}, \"type\": {{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": {}, \"nested_type_name\": {}}}}}",
                json_str(n),
                t.type_id,
                t.capacity,
                t.string_capacity,
                json_str(&t.nested)
            )
        })
        .collect();
    format!(
        "{{\"type_name\": {}, \"fields\": [{}]}}",
        json_str(name),
        items.join(", ")
    )
}

/// The `RIHS01_...` hash of `type_name` (`pkg/msg/Type`) from its definition text.
pub fn rihs01(type_name: &str, definition: &str) -> Result<String, TypeHashError> {
    let err = |problem: String| TypeHashError {
        type_name: type_name.to_string(),
        problem,
    };
    let texts = sections(type_name, definition);
    let package_of = |n: &str| n.split('/').next().unwrap_or("").to_string();
    let mut parsed: BTreeMap<String, Vec<(String, FieldType)>> = BTreeMap::new();
    let mut todo = vec![type_name.to_string()];
    while let Some(name) = todo.pop() {
        if parsed.contains_key(&name) {
            continue;
        }
        let text = texts
            .get(&name)
            .ok_or_else(|| err(format!("the definition lacks nested type {name}")))?;
        let f = fields(text, &package_of(&name)).map_err(|p| err(format!("{name}: {p}")))?;
        todo.extend(
            f.iter()
                .filter(|(_, t)| !t.nested.is_empty())
                .map(|(_, t)| t.nested.clone()),
        );
        parsed.insert(name, f);
    }
    let root = struct_json(type_name, &parsed[type_name]);
    let referenced: Vec<String> = parsed
        .iter()
        .filter(|(n, _)| n.as_str() != type_name)
        .map(|(n, f)| struct_json(n, f))
        .collect();
    let json = format!(
        "{{\"type_description\": {root}, \"referenced_type_descriptions\": [{}]}}",
        referenced.join(", ")
    );
    let digest = Sha256::digest(json.as_bytes());
    let mut hex = String::with_capacity(64);
    for b in digest {
        let _ = write!(hex, "{b:02x}");
    }
    Ok(format!("RIHS01_{hex}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn std_msgs_float64_has_its_published_hash() {
        // std_msgs/msg/Float64 in ROS 2 Jazzy (std_msgs/msg/Float64.json's type hash).
        assert_eq!(
            rihs01("std_msgs/msg/Float64", "float64 data\n").expect("hash"),
            "RIHS01_705ba9c3d1a09df43737eb67095534de36fd426c0587779bda2bc51fe790182a"
        );
    }

    #[test]
    fn constants_comments_and_defaults_do_not_count_and_nested_types_do() {
        let a = rihs01(
            "p/msg/A",
            "byte OK=0\nint32 x  # a comment\nB b\n====================\nMSG: p/B\nfloat64 y\n",
        );
        let b = rihs01(
            "p/msg/A",
            "int32 x 5\np/B b\n====================\nMSG: p/B\nfloat64 y\n",
        );
        assert_eq!(a, b);
        let c = rihs01(
            "p/msg/A",
            "int32 x\np/B b\n====================\nMSG: p/B\nfloat32 y\n",
        );
        assert_ne!(a, c);
        let missing = rihs01("p/msg/A", "q/C c\n").expect_err("no definition of q/C");
        assert!(
            missing.to_string().contains("lacks nested type q/msg/C"),
            "{missing}"
        );
    }
}
