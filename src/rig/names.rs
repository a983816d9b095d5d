//! Segment names: one name per rope or chain, everywhere (CLI, JSON, CSV, topics, bag).
//!
//! The name is side first, as ROS topics read (`left_drag_chain`, `right_upper_hoist_chain`).
//! Rig files written before that (and the paper's tables) put the side last
//! (`drag_chain_left`); the loader and every lookup by name accept that spelling as an alias
//! and turn it into the one name here.

use std::borrow::Cow;

/// The segment name for `name`: a trailing `_left` / `_right` moves to the front
/// (`drag_chain_left` → `left_drag_chain`); any other name is kept as it is.
pub fn segment_name(name: &str) -> Cow<'_, str> {
    for side in ["left", "right"] {
        if let Some(stem) = name.strip_suffix(side).and_then(|s| s.strip_suffix('_')) {
            if !stem.is_empty() {
                return Cow::Owned(format!("{side}_{stem}"));
            }
        }
    }
    Cow::Borrowed(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_side_goes_first_and_other_names_stay() {
        assert_eq!(segment_name("drag_chain_left"), "left_drag_chain");
        assert_eq!(
            segment_name("upper_hoist_chain_right"),
            "right_upper_hoist_chain"
        );
        assert_eq!(segment_name("left_drag_chain"), "left_drag_chain");
        assert_eq!(segment_name("hoist_rope"), "hoist_rope");
        assert_eq!(segment_name("_left"), "_left");
        assert_eq!(segment_name("bereft"), "bereft");
    }

    #[test]
    fn the_reference_rig_names_every_segment_side_first() {
        let rig = crate::rig::reference_rig();
        let names: Vec<&str> = rig.ropes.iter().map(|r| r.name.as_str()).collect();
        let mut want = vec![
            "hoist_rope",
            "drag_rope",
            "dump_rope",
            "left_drag_chain",
            "right_drag_chain",
            "left_upper_hoist_chain",
            "right_upper_hoist_chain",
            "left_lower_hoist_chain",
            "right_lower_hoist_chain",
        ];
        let mut got = names.clone();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want);
        for n in names {
            assert_eq!(segment_name(n), n, "{n} is not in its one form");
        }
    }

    #[test]
    fn a_rig_file_with_side_last_names_loads_as_the_same_rig() {
        let yaml = crate::rig::REFERENCE_RIG_YAML;
        let mut old = yaml.to_string();
        for side in ["left", "right"] {
            for stem in ["drag_chain", "upper_hoist_chain", "lower_hoist_chain"] {
                old = old.replace(&format!("{side}_{stem}:"), &format!("{stem}_{side}:"));
            }
        }
        assert_ne!(old, yaml, "the rename found nothing to rename");
        let a = crate::rig::parse_rig(yaml).expect("reference rig");
        let b = crate::rig::parse_rig(&old).expect("side-last names");
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
        assert_eq!(
            b.rope_index("drag_chain_left"),
            b.rope_index("left_drag_chain")
        );
        assert!(b.rope_index("drag_chain_left").is_some());
    }

    #[test]
    fn two_spellings_of_one_segment_are_refused() {
        let yaml = crate::rig::REFERENCE_RIG_YAML;
        let at = yaml.find("\n  left_drag_chain:\n").expect("rope key");
        let end = yaml[at + 1..]
            .find("\n  right_drag_chain:")
            .expect("next rope")
            + at
            + 1;
        let block = &yaml[at..end];
        let twin = block.replacen("left_drag_chain:", "drag_chain_left:", 1);
        let doubled = format!("{}{twin}{}", &yaml[..end], &yaml[end..]);
        let e = crate::rig::parse_rig(&doubled).expect_err("two names for one segment");
        let m = e.to_string();
        assert!(
            m.contains("ropes.drag_chain_left") && m.contains("left_drag_chain"),
            "{m}"
        );
    }
}
