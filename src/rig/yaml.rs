//! A small typed walker over a YAML tree that keeps the dotted path of every value it reads,
//! so that each error names the field it is about.

use super::error::RigError;
use super::spec::Vec3;
use crate::ranges::Range;
use serde_yaml_ng::Value;

/// A YAML value with the path it was reached by.
#[derive(Clone, Copy)]
pub struct Node<'a> {
    pub path: &'a str,
    pub value: &'a Value,
}

/// Owned path + borrowed value, for children.
pub struct Child<'a> {
    pub path: String,
    pub value: &'a Value,
}

impl<'a> Child<'a> {
    pub fn node(&self) -> Node<'_> {
        Node {
            path: &self.path,
            value: self.value,
        }
    }
}

/// `s` with its control characters escaped (`\n`, `\u{1b}`), for quoting it in a message.
fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn has_control(s: &str) -> bool {
    s.chars().any(char::is_control)
}

/// What a value is, for an error message: its kind, and for a scalar the value itself.
fn describe(v: &Value) -> String {
    match v {
        Value::Null => "nothing (null)".into(),
        Value::Bool(b) => format!("the boolean `{b}`"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) if s.chars().count() > 40 => {
            let head: String = s.chars().take(40).collect();
            format!("the string `{}...`", one_line(&head))
        }
        Value::String(s) => format!("the string `{}`", one_line(s)),
        Value::Sequence(q) => format!("a list of {} items", q.len()),
        Value::Mapping(_) => "a mapping".into(),
        Value::Tagged(t) => format!("a value tagged `{}`", t.tag),
    }
}

/// Join a parent path and a key.
/// `x` if it is in `range`, else the error naming `field`, the range and its reason.
fn in_range(field: String, x: f64, range: &Range) -> Result<f64, RigError> {
    range.check(x).map_err(|e| RigError::Invalid {
        field,
        problem: format!("= {e}"),
    })
}

pub fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

impl<'a> Node<'a> {
    pub fn root(value: &'a Value) -> Node<'a> {
        Node { path: "", value }
    }

    /// The path for a message: the root has none of its own.
    fn field(&self) -> String {
        if self.path.is_empty() {
            "(top level)".into()
        } else {
            self.path.to_string()
        }
    }

    /// `expected` was wanted here; say what was found instead.
    pub fn wrong(&self, expected: &str) -> RigError {
        RigError::WrongType {
            field: self.field(),
            expected: expected.to_string(),
            found: describe(self.value),
        }
    }

    /// The value, refusing a YAML tag. serde_yaml_ng resolves the standard tags (`!!float`,
    /// `!!str`) itself and keeps any other (`!slug 0.37`) as `Value::Tagged`, which its `as_*`
    /// accessors silently unwrap: a tag that names a unit or a type would then be ignored, and
    /// `mass: !slug 0.3767` read as 0.3767 kg.
    fn plain(&self) -> Result<&'a Value, RigError> {
        match self.value {
            Value::Tagged(t) => Err(RigError::WrongType {
                field: self.field(),
                expected: "a plain value (this program reads no YAML tags; SI units only)".into(),
                found: format!("a value tagged `{}`", t.tag),
            }),
            v => Ok(v),
        }
    }

    /// The child under `key`, or None if absent (or null).
    pub fn opt(&self, key: &str) -> Result<Option<Child<'a>>, RigError> {
        let map = self
            .plain()?
            .as_mapping()
            .ok_or_else(|| self.wrong("a mapping"))?;
        Ok(map
            .get(key)
            .filter(|v| !matches!(v, Value::Null))
            .map(|value| Child {
                path: join(self.path, key),
                value,
            }))
    }

    /// The child under `key`; a missing key is an error naming it.
    pub fn req(&self, key: &str) -> Result<Child<'a>, RigError> {
        self.opt(key)?.ok_or_else(|| RigError::Missing {
            field: join(self.path, key),
        })
    }

    /// The entries of a mapping, in file order, keys as strings.
    pub fn entries(&self) -> Result<Vec<(String, Child<'a>)>, RigError> {
        let map = self
            .plain()?
            .as_mapping()
            .ok_or_else(|| self.wrong("a mapping"))?;
        map.iter()
            .map(|(k, v)| {
                let key = match k {
                    Value::String(s) => Some(s.as_str()),
                    _ => None,
                }
                .ok_or_else(|| RigError::Invalid {
                    field: self.field(),
                    problem: format!("has a key that is not a string: {}", describe(k)),
                })?
                .to_string();
                if has_control(&key) {
                    return Err(RigError::Invalid {
                        field: self.field(),
                        problem: format!(
                            "has a key `{}` with a control character; names are one line of text",
                            one_line(&key)
                        ),
                    });
                }
                let path = join(self.path, &key);
                Ok((key, Child { path, value: v }))
            })
            .collect()
    }

    pub fn is_mapping(&self) -> bool {
        matches!(self.value, Value::Mapping(_))
    }

    pub fn f64(&self) -> Result<f64, RigError> {
        let x = self
            .plain()?
            .as_f64()
            .ok_or_else(|| self.wrong("a number"))?;
        if !x.is_finite() {
            return Err(RigError::Invalid {
                field: self.path.to_string(),
                problem: format!("must be finite, found {x}"),
            });
        }
        Ok(x)
    }

    /// A number in `range` (`crate::ranges`); the error states the range and its reason.
    pub fn within(&self, range: &Range) -> Result<f64, RigError> {
        let x = self.f64()?;
        in_range(self.path.to_string(), x, range)
    }

    /// The number under `key` if present, in `range`; else `default`.
    pub fn opt_within(&self, key: &str, default: f64, range: &Range) -> Result<f64, RigError> {
        match self.opt(key)? {
            Some(c) => c.node().within(range),
            None => Ok(default),
        }
    }

    pub fn usize(&self) -> Result<usize, RigError> {
        let n = self
            .plain()?
            .as_u64()
            .ok_or_else(|| self.wrong("a whole number ≥ 0"))?;
        usize::try_from(n).map_err(|_| self.wrong("a smaller whole number"))
    }

    /// A one-line string. Every string the reader keeps is a name, a tag or a reference that
    /// errors and reports quote: a line break or an escape in one would split or forge a line.
    pub fn str(&self) -> Result<&'a str, RigError> {
        let s = self
            .plain()?
            .as_str()
            .ok_or_else(|| self.wrong("a string"))?;
        if has_control(s) {
            return Err(RigError::Invalid {
                field: self.field(),
                problem: format!(
                    "is `{}`, which holds a control character; it must be one line of text",
                    one_line(s)
                ),
            });
        }
        Ok(s)
    }

    /// A list of exactly `n` finite numbers.
    pub fn numbers(&self, n: usize) -> Result<Vec<f64>, RigError> {
        let expected = format!("a list of {n} numbers");
        let seq = self
            .plain()?
            .as_sequence()
            .ok_or_else(|| self.wrong(&expected))?;
        if seq.len() != n {
            return Err(RigError::Invalid {
                field: self.path.to_string(),
                problem: format!("must have {n} numbers, found {}", seq.len()),
            });
        }
        seq.iter()
            .enumerate()
            .map(|(i, v)| {
                let path = format!("{}[{i}]", self.path);
                Node {
                    path: &path,
                    value: v,
                }
                .f64()
            })
            .collect()
    }

    /// A list of exactly `n` numbers, each in `range`.
    fn numbers_within(&self, n: usize, range: &Range) -> Result<Vec<f64>, RigError> {
        let v = self.numbers(n)?;
        for (i, x) in v.iter().enumerate() {
            in_range(format!("{}[{i}]", self.path), *x, range)?;
        }
        Ok(v)
    }

    /// A point (m), each coordinate in [`crate::ranges::COORDINATE`].
    pub fn point(&self) -> Result<Vec3, RigError> {
        let v = self.numbers_within(3, &crate::ranges::COORDINATE)?;
        Ok(Vec3::new(v[0], v[1], v[2]))
    }

    /// A `[min, max]` pair with min < max, both in `range`.
    pub fn range(&self, range: &Range) -> Result<[f64; 2], RigError> {
        let v = self.numbers_within(2, range)?;
        if v[0] >= v[1] {
            return Err(RigError::Invalid {
                field: self.path.to_string(),
                problem: format!(
                    "must be [min, max] with min < max, found [{}, {}]",
                    v[0], v[1]
                ),
            });
        }
        Ok([v[0], v[1]])
    }
}
