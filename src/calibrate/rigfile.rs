//! Write a calibrated rig file: the input rig's text with the fitted values replaced in place
//! (comments and layout kept), a generated header, and a read-back check.

use super::fit::Fitted;
use super::params::{file_entries, Parameter};
use crate::rig::{parse_rig, segment_name, RigError, RigSpec};

/// Indentation and key of a `key:` line, if it is one.
fn key_of(line: &str) -> Option<(usize, &str)> {
    let body = line.trim_start();
    if body.starts_with('#') || body.starts_with('-') {
        return None;
    }
    let indent = line.len() - body.len();
    let (key, _) = body.split_once(':')?;
    let key = key.trim();
    (!key.is_empty() && !key.contains(' ')).then_some((indent, key))
}

/// Index of the line holding the key path `path` (block mappings, as rig files are written).
/// Keys compare as segment names, so `ropes.left_drag_chain` finds a file's `drag_chain_left`.
fn find(lines: &[String], path: &[String]) -> Option<usize> {
    let mut stack: Vec<(usize, String)> = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some((indent, key)) = key_of(line) else {
            continue;
        };
        while stack.last().is_some_and(|(d, _)| *d >= indent) {
            stack.pop();
        }
        stack.push((indent, key.to_string()));
        let same = |k: &str, p: &str| segment_name(k) == segment_name(p);
        if stack.len() == path.len() && stack.iter().zip(path).all(|((_, k), p)| same(k, p)) {
            return Some(i);
        }
    }
    None
}

/// Replace the value on `line` (a scalar, or component `comp` of a `[x, y, z]` flow sequence)
/// by `v` (written to 0.1 µm or 0.1 mg), noting the fit and the value and comment it replaces.
fn rewrite(line: &str, edits: &[(Option<usize>, f64, &str)]) -> Option<String> {
    let (head, rest) = line.split_once(':')?;
    let (value, comment) = match rest.split_once('#') {
        Some((v, c)) => (v.trim(), c.trim()),
        None => (rest.trim(), ""),
    };
    let unit = edits.first()?.2;
    let new_value = match edits {
        [(None, v, _)] => {
            value.parse::<f64>().ok()?;
            format!("{v:.7}")
        }
        _ => {
            let inner = value.strip_prefix('[')?.strip_suffix(']')?;
            let mut parts: Vec<String> = inner.split(',').map(|s| s.trim().to_string()).collect();
            if parts.len() != 3 || parts.iter().any(|p| p.parse::<f64>().is_err()) {
                return None;
            }
            for (c, v, _) in edits {
                parts[(*c)?] = format!("{v:.7}");
            }
            format!("[{}]", parts.join(", "))
        }
    };
    let was = if comment.is_empty() {
        value.to_string()
    } else {
        format!("{value}  {comment}")
    };
    Some(format!(
        "{head}: {new_value}   # fitted by dragline calibrate ({unit}); before: {was}"
    ))
}

/// The rig's `name:` line with ` (calibrated)` appended (a plain scalar only; once).
fn renamed(line: &str) -> String {
    let Some((head, rest)) = line.split_once(':') else {
        return line.to_string();
    };
    let (value, comment) = match rest.split_once(" #") {
        Some((v, c)) => (v.trim(), format!("   #{c}")),
        None => (rest.trim(), String::new()),
    };
    let plain = !value.is_empty() && !value.starts_with(['"', '\'', '{', '[', '|', '>']);
    if !plain || value.ends_with("(calibrated)") {
        return line.to_string();
    }
    format!("{head}: {value} (calibrated){comment}")
}

/// Why the calibrated rig file text could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RigFileError {
    /// A fitted value's key is not in the input's text.
    #[error("cannot find `{path}` in the rig file's text to write it")]
    NotFound {
        /// The dotted path of the key, e.g. `machine.hoist_reel_offset`.
        path: String,
    },
    /// The key's value is not a plain number or `[x, y, z]` list.
    #[error(
        "line {line}: `{text}` is not written as a number or an [x, y, z] list; cannot write the fitted value"
    )]
    NotNumber {
        /// The line of the input's text (from 1).
        line: usize,
        /// The line as written, trimmed.
        text: String,
    },
    /// The rewritten text no longer parses as a rig.
    #[error("the written rig does not load: {source}")]
    Reload {
        /// The rig reader's reason.
        source: RigError,
    },
    /// A fitted value reads back differently from the rewritten text.
    #[error("{name} reads back as {got}, not {value}")]
    ReadBack {
        /// The parameter's name.
        name: String,
        /// The value read back, in the parameter's unit.
        got: f64,
        /// The fitted value, in the parameter's unit.
        value: f64,
    },
}

/// The calibrated rig file text: `source_text` (the input rig's YAML) with every fitted value
/// written in place, `header` lines prepended as comments. Checked by parsing it back and
/// comparing with `fitted_rig`'s fitted values.
pub fn calibrated_text(
    source_text: &str,
    fitted_rig: &RigSpec,
    params: &[Parameter],
    fitted: &[Fitted],
    header: &[String],
) -> Result<String, RigFileError> {
    let mut lines: Vec<String> = source_text.lines().map(str::to_string).collect();
    let mut edited: Vec<Vec<(Option<usize>, f64, &str)>> = vec![Vec::new(); lines.len()];
    for (p, f) in params.iter().zip(fitted) {
        for (path, comp, v) in file_entries(fitted_rig, p, f.value) {
            let i = find(&lines, &path).ok_or_else(|| RigFileError::NotFound {
                path: path.join("."),
            })?;
            edited[i].push((comp, v, p.unit));
        }
    }
    for (i, edits) in edited.iter().enumerate() {
        if edits.is_empty() {
            continue;
        }
        lines[i] = rewrite(&lines[i], edits).ok_or_else(|| RigFileError::NotNumber {
            line: i + 1,
            text: lines[i].trim().to_string(),
        })?;
    }
    if let Some(i) = find(&lines, &["name".to_string()]) {
        lines[i] = renamed(&lines[i]);
    }
    let mut out: Vec<String> = header.iter().map(|h| format!("# {h}")).collect();
    out.extend(lines);
    let text = out.join("\n") + "\n";
    let back = parse_rig(&text).map_err(|source| RigFileError::Reload { source })?;
    for (p, f) in params.iter().zip(fitted) {
        let got = super::params::get(&back, &p.target);
        if (got - f.value).abs() > 1e-7 {
            return Err(RigFileError::ReadBack {
                name: p.name.clone(),
                got,
                value: f.value,
            });
        }
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rewrites_in_place() {
        let text = "machine:\n  boom_point: [1.0, 0.0, 3.0]   # old\n  hoist_reel_offset: 6.858 # x\nbodies:\n  bucket:\n    points:\n      arch: [0.2, 0.0, 0.1]\n";
        let lines: Vec<String> = text.lines().map(str::to_string).collect();
        let p = |s: &[&str]| s.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(
            find(&lines, &p(&["bodies", "bucket", "points", "arch"])),
            Some(6)
        );
        assert_eq!(find(&lines, &p(&["machine", "hoist_reel_offset"])), Some(2));
        assert_eq!(find(&lines, &p(&["bodies", "arch"])), None);
        let old_names: Vec<String> = ["ropes:", "  drag_chain_left:", "    length: 0.59"]
            .iter()
            .map(|x| x.to_string())
            .collect();
        assert_eq!(
            find(&old_names, &p(&["ropes", "left_drag_chain", "length"])),
            Some(2)
        );
        assert_eq!(
            rewrite(&lines[1], &[(Some(2), 3.5, "m"), (Some(0), 1.5, "m")]).as_deref(),
            Some("  boom_point: [1.5000000, 0.0, 3.5000000]   # fitted by dragline calibrate (m); before: [1.0, 0.0, 3.0]  old")
        );
        assert_eq!(
            rewrite(&lines[2], &[(None, 7.0, "m")]).as_deref(),
            Some("  hoist_reel_offset: 7.0000000   # fitted by dragline calibrate (m); before: 6.858  x")
        );
        assert_eq!(rewrite("  a: [1, 2]", &[(Some(0), 1.0, "m")]), None);
        assert_eq!(
            renamed("name: rig A  # c"),
            "name: rig A (calibrated)   # c"
        );
        assert_eq!(
            renamed("name: rig A (calibrated)"),
            "name: rig A (calibrated)"
        );
        assert_eq!(renamed("name: \"quoted\""), "name: \"quoted\"");
    }
}
