//! Splitting a chart into shards and putting it back together. A chart's cycles (one per hoist
//! length) are independent: each is one warm-started sweep of the drag lengths, so running the
//! cycles in separate processes or on separate machines gives the same points, to the bit, as
//! running them in one. Shard K of N takes a contiguous block of the cycles; [`merge`] checks
//! that a set of shards is whole and consistent and joins them. `dragline chart --shard K/N`,
//! `dragline chart-merge` and the Python package's `dragline.study` all split this way.

use super::sweep::Chart;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Most shards a chart may be split into.
pub const MAX_SHARDS: usize = 100_000;

/// Shard `index` of `count` (1-based: `1/4` is the first of four).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// A shard that cannot be, or a set of shards that is not one whole chart.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardError {
    #[error("'{0}': give the shard as K/N, e.g. 2/8 (shard 2 of 8)")]
    Syntax(String),
    #[error("{index}/{count}: N must be within [1, {MAX_SHARDS}] and K within [1, N]")]
    OutOfRange { index: usize, count: usize },
    #[error("{count} shards for {cycles} cycle(s) (one per hoist length): give at most {cycles}")]
    TooMany { count: usize, cycles: usize },
    #[error("no shard given")]
    None,
    #[error("shard {index}/{count} mixed with shards of {other}")]
    Counts {
        index: usize,
        count: usize,
        other: usize,
    },
    #[error("shard {index}/{count} given twice")]
    Twice { index: usize, count: usize },
    #[error("shard(s) {missing} of {count} missing: run them and merge again")]
    Missing { missing: String, count: usize },
    #[error("shard {index}/{count} holds hoist lengths {found:?} m where {expected:?} m belong")]
    Cycles {
        index: usize,
        count: usize,
        found: Vec<f64>,
        expected: Vec<f64>,
    },
    #[error("shard {index}/{count} was run with another {what} than shard {first}/{count}")]
    Mismatch {
        index: usize,
        count: usize,
        first: usize,
        what: &'static str,
    },
}

impl std::str::FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let syntax = || ShardError::Syntax(s.to_string());
        let (k, n) = s.trim().split_once('/').ok_or_else(syntax)?;
        let index = k.trim().parse::<usize>().map_err(|_| syntax())?;
        let count = n.trim().parse::<usize>().map_err(|_| syntax())?;
        Shard::new(index, count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// Shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || count > MAX_SHARDS || index == 0 || index > count {
            return Err(ShardError::OutOfRange { index, count });
        }
        Ok(Shard { index, count })
    }

    /// The cycles of `total` this shard runs: `[(K−1)·total/N, K·total/N)`, so every shard
    /// holds ⌊total/N⌋ or ⌈total/N⌉ cycles and the shards in order cover all of them once.
    pub fn cycles(&self, total: usize) -> Result<Range<usize>, ShardError> {
        if self.count > total {
            return Err(ShardError::TooMany {
                count: self.count,
                cycles: total,
            });
        }
        let at = |k: usize| k * total / self.count;
        Ok(at(self.index - 1)..at(self.index))
    }
}

/// One shard's result: the chart of its cycles only.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    pub shard: Shard,
    pub chart: Chart,
}

/// Join the shards of a chart over `hoist_m` (every hoist length, in order): each shard 1..N
/// exactly once, each holding its own block of cycles, all run the same way.
pub fn merge(hoist_m: &[f64], mut parts: Vec<Part>) -> Result<Chart, ShardError> {
    let count = parts.first().ok_or(ShardError::None)?.shard.count;
    if let Some(p) = parts.iter().find(|p| p.shard.count != count) {
        return Err(ShardError::Counts {
            index: p.shard.index,
            count: p.shard.count,
            other: count,
        });
    }
    parts.sort_by_key(|p| p.shard.index);
    if let Some(w) = parts.windows(2).find(|w| w[0].shard == w[1].shard) {
        return Err(ShardError::Twice {
            index: w[0].shard.index,
            count,
        });
    }
    let have: Vec<usize> = parts.iter().map(|p| p.shard.index).collect();
    let missing: Vec<String> = (1..=count)
        .filter(|k| !have.contains(k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(ShardError::Missing {
            missing: missing.join(", "),
            count,
        });
    }
    let first = parts[0].chart.clone();
    let mut cycles = Vec::with_capacity(hoist_m.len());
    for p in parts {
        check_part(hoist_m, &first, &p)?;
        cycles.extend(p.chart.cycles);
    }
    Ok(Chart { cycles, ..first })
}

/// One part against the grid and against the first part.
fn check_part(hoist_m: &[f64], first: &Chart, p: &Part) -> Result<(), ShardError> {
    let Shard { index, count } = p.shard;
    let c = &p.chart;
    let mismatch = |what| ShardError::Mismatch {
        index,
        count,
        first: 1,
        what,
    };
    if c.method != first.method {
        return Err(mismatch("method"));
    }
    if c.azimuth_rad.to_bits() != first.azimuth_rad.to_bits() {
        return Err(mismatch("boom azimuth"));
    }
    if c.rest_hold_s.map(f64::to_bits) != first.rest_hold_s.map(f64::to_bits) {
        return Err(mismatch("rest hold"));
    }
    if c.segment_names != first.segment_names || c.machine != first.machine {
        return Err(mismatch("rig"));
    }
    let range = p.shard.cycles(hoist_m.len())?;
    let expected = &hoist_m[range];
    let found: Vec<f64> = c.cycles.iter().map(|y| y.hoist_m).collect();
    let same = found.len() == expected.len()
        && found
            .iter()
            .zip(expected)
            .all(|(a, b)| a.to_bits() == b.to_bits());
    if !same {
        return Err(ShardError::Cycles {
            index,
            count,
            found,
            expected: expected.to_vec(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::sweep::Cycle;
    use crate::settle::Method;

    #[test]
    fn shards_parse_and_bad_ones_are_named() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { index: 2, count: 8 }));
        assert_eq!(Shard::new(2, 8).map(|s| s.to_string()), Ok("2/8".into()));
        for bad in ["2", "a/b", "2/", "-1/3", ""] {
            assert_eq!(bad.parse::<Shard>(), Err(ShardError::Syntax(bad.into())));
        }
        for (k, n) in [(0, 3), (4, 3), (1, 0), (1, MAX_SHARDS + 1)] {
            assert_eq!(
                Shard::new(k, n),
                Err(ShardError::OutOfRange { index: k, count: n })
            );
        }
    }

    #[test]
    fn the_shards_in_order_cover_every_cycle_once_and_evenly() {
        for total in 1..40 {
            for count in 1..=total {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.cycles(total).expect("fits");
                    assert_eq!(r.start, next);
                    assert!(r.len() == total / count || r.len() == total.div_ceil(count));
                    next = r.end;
                }
                assert_eq!(next, total);
            }
        }
        let e = Shard { index: 1, count: 4 }.cycles(3);
        assert_eq!(
            e,
            Err(ShardError::TooMany {
                count: 4,
                cycles: 3
            })
        );
    }

    fn chart(hoist: &[f64]) -> Chart {
        Chart {
            method: Method::Static,
            azimuth_rad: 0.0,
            rest_hold_s: Some(0.1),
            segment_names: vec!["hoist_rope".into()],
            machine: Vec::new(),
            cycles: hoist
                .iter()
                .map(|&h| Cycle {
                    hoist_m: h,
                    points: Vec::new(),
                    rating_crossings: Vec::new(),
                })
                .collect(),
        }
    }

    fn part(index: usize, count: usize, hoist: &[f64]) -> Part {
        Part {
            shard: Shard { index, count },
            chart: chart(hoist),
        }
    }

    #[test]
    fn merge_joins_a_whole_set_in_order_and_names_what_is_wrong() {
        let h = [1.0, 2.0, 3.0, 4.0, 5.0];
        let whole = vec![part(2, 2, &h[2..]), part(1, 2, &h[..2])];
        assert_eq!(merge(&h, whole), Ok(chart(&h)));
        assert_eq!(merge(&h, vec![]), Err(ShardError::None));
        assert_eq!(
            merge(&h, vec![part(1, 2, &h[..2])]),
            Err(ShardError::Missing {
                missing: "2".into(),
                count: 2
            })
        );
        assert_eq!(
            merge(&h, vec![part(1, 2, &h[..2]), part(1, 2, &h[..2])]),
            Err(ShardError::Twice { index: 1, count: 2 })
        );
        assert_eq!(
            merge(&h, vec![part(1, 2, &h[..2]), part(2, 3, &h[2..])]),
            Err(ShardError::Counts {
                index: 2,
                count: 3,
                other: 2
            })
        );
        let e = merge(&h, vec![part(1, 2, &h[..3]), part(2, 2, &h[3..])]);
        assert!(
            matches!(e, Err(ShardError::Cycles { index: 1, .. })),
            "{e:?}"
        );
        let mut dynamic = part(2, 2, &h[2..]);
        dynamic.chart.method = Method::Dynamic;
        let e = merge(&h, vec![part(1, 2, &h[..2]), dynamic]);
        assert_eq!(
            e.map_err(|e| e.to_string()),
            Err("shard 2/2 was run with another method than shard 1/2".into())
        );
    }
}
