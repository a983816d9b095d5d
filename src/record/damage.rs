//! [`BagDamage`]: what the reader's warnings say was lost, in one line for an error message.

use std::fmt;

use crate::record::warning::BagWarning;

/// Offsets shown in full before the rest are counted only.
const OFFSETS_SHOWN: usize = 5;

/// The damage a bag's warnings report: where, and how many messages it cost.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct BagDamage {
    /// Starts of the damaged chunks and records, bytes from the start of the file, ascending.
    pub offsets_bytes: Vec<u64>,
    /// Messages lost, when known (the summary's count less those read, or the message indexes
    /// of the damaged chunks).
    pub lost_messages: Option<u64>,
    /// The file ends inside a record (or has no summary): what followed is missing.
    pub truncated: bool,
}

impl BagDamage {
    /// Gathers the damage in `warnings` (other warnings are ignored).
    pub fn from_warnings<'a>(warnings: impl IntoIterator<Item = &'a BagWarning>) -> Self {
        let mut damage = BagDamage::default();
        let mut summary_lost = None;
        let mut chunk_lost = Some(0u64);
        // A chunk reported twice (by the info pass and the message pass) is counted once.
        let mut chunks_counted = std::collections::BTreeSet::new();
        for w in warnings {
            if let Some(offset) = w.damage_offset_bytes() {
                damage.offsets_bytes.push(offset);
            }
            match w {
                BagWarning::MessagesLost { lost, .. } => summary_lost = Some(*lost),
                BagWarning::CorruptChunk {
                    offset_bytes,
                    lost_messages,
                    ..
                } if chunks_counted.insert(*offset_bytes) => {
                    chunk_lost = chunk_lost.zip(*lost_messages).map(|(a, b)| a + b);
                }
                BagWarning::Skipped { .. } | BagWarning::Damaged { .. } => chunk_lost = None,
                BagWarning::Truncated { .. } | BagWarning::ReadFailed { .. } => {
                    damage.truncated = true;
                }
                _ => {}
            }
        }
        damage.offsets_bytes.sort_unstable();
        damage.offsets_bytes.dedup();
        damage.lost_messages = summary_lost.or(if damage.offsets_bytes.is_empty() {
            None
        } else {
            chunk_lost
        });
        damage
    }

    /// Adds the damage of another file of the same recording (a bag directory's). The lost
    /// count stays known only while every damaged file's is; offsets are per file, for
    /// showing only.
    pub fn absorb(&mut self, other: BagDamage) {
        let known = |d: &BagDamage| match d.lost_messages {
            None if d.offsets_bytes.is_empty() => Some(0),
            n => n,
        };
        let lost = known(self).zip(known(&other)).map(|(a, b)| a + b);
        self.offsets_bytes.extend(other.offsets_bytes);
        self.truncated |= other.truncated;
        self.lost_messages = if self.offsets_bytes.is_empty() {
            None
        } else {
            lost
        };
    }

    /// True when nothing is damaged or missing.
    pub fn is_empty(&self) -> bool {
        self.offsets_bytes.is_empty() && !self.truncated && self.lost_messages.is_none()
    }
}

impl fmt::Display for BagDamage {
    /// `2 damaged chunks or records (at bytes 4096, 81920), 1500 messages lost`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if !self.offsets_bytes.is_empty() {
            let n = self.offsets_bytes.len();
            let mut at: Vec<String> = self
                .offsets_bytes
                .iter()
                .take(OFFSETS_SHOWN)
                .map(u64::to_string)
                .collect();
            if n > OFFSETS_SHOWN {
                at.push(format!("and {} more", n - OFFSETS_SHOWN));
            }
            parts.push(if n == 1 {
                format!("1 damaged chunk or record (at byte {})", at.join(", "))
            } else {
                format!("{n} damaged chunks or records (at bytes {})", at.join(", "))
            });
        }
        if let Some(n) = self.lost_messages {
            parts.push(format!("{n} messages lost"));
        }
        if self.truncated {
            parts.push("the file cut short".to_string());
        }
        if parts.is_empty() {
            return write!(f, "no damage");
        }
        write!(f, "{}", parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_damage_of_a_directorys_files_adds_up() {
        let hurt = |lost| BagDamage {
            offsets_bytes: vec![100],
            lost_messages: lost,
            truncated: false,
        };
        let mut d = BagDamage::default();
        d.absorb(BagDamage::default());
        assert_eq!(d, BagDamage::default());
        d.absorb(hurt(Some(4)));
        d.absorb(BagDamage {
            truncated: true,
            ..BagDamage::default()
        });
        d.absorb(hurt(Some(3)));
        assert_eq!(d.lost_messages, Some(7));
        assert!(d.truncated);
        assert_eq!(d.offsets_bytes.len(), 2);
        // One file whose loss is unknown makes the whole unknown.
        d.absorb(hurt(None));
        assert_eq!(d.lost_messages, None);
    }

    #[test]
    fn counts_chunks_and_losses() {
        let w = [
            BagWarning::CorruptChunk {
                offset_bytes: 900,
                reason: "crc".into(),
                lost_messages: Some(10),
            },
            BagWarning::CorruptChunk {
                offset_bytes: 100,
                reason: "crc".into(),
                lost_messages: Some(5),
            },
        ];
        let d = BagDamage::from_warnings(&w);
        assert_eq!(d.offsets_bytes, vec![100, 900]);
        assert_eq!(d.lost_messages, Some(15));
        assert_eq!(
            d.to_string(),
            "2 damaged chunks or records (at bytes 100, 900), 15 messages lost"
        );
        assert!(BagDamage::from_warnings(&[BagWarning::NoSummary]).is_empty());
    }

    #[test]
    fn a_chunk_reported_by_two_passes_is_counted_once() {
        let one = BagWarning::CorruptChunk {
            offset_bytes: 4617,
            reason: "crc".into(),
            lost_messages: Some(40),
        };
        let d = BagDamage::from_warnings(&[one.clone(), one]);
        assert_eq!(d.offsets_bytes, vec![4617]);
        assert_eq!(d.lost_messages, Some(40));
    }
}
