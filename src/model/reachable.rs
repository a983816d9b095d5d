//! Whether the rig can really take a settled state (docs/model.md §7): the bucket above the
//! ground and the hoist rope taut. A state that fails is an answer to refuse, not to publish.

use super::Pose;
use crate::rig::{Reel, RigSpec, RopeLength};
use serde::Serialize;

/// A state the rig should not be left in, found after the settle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unreachable {
    pub reason: String,
}

/// Why the rig cannot take the state `pose` describes, if it cannot: the bucket below the
/// ground, or a slack hoist. A rig with no bodies has neither check.
pub fn unreachable(rig: &RigSpec, pose: &Pose) -> Option<Unreachable> {
    below_ground(rig, pose).or_else(|| slack_hoist(rig, pose))
}

/// The bucket's lowest point below `limits.ground_z`, if it is (no bucket: never).
fn below_ground(rig: &RigSpec, pose: &Pose) -> Option<Unreachable> {
    let lim = &rig.limits;
    let bucket = &rig.bodies[rig.bucket?];
    let b = pose.bucket.as_ref()?;
    let q = b.quaternion_wxyz;
    let r = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[0], q[1], q[2], q[3],
    ));
    let low = bucket
        .points
        .iter()
        .map(|p| b.reference_point_m[2] + (r * p.position_m).z)
        .fold(b.cg_m[2], f64::min);
    (low < lim.ground_z_m).then(|| Unreachable {
        reason: format!(
            "the bucket would settle below the ground (lowest point z = {low:.3} m < {} m): shorten the hoist or drag rope",
            lim.ground_z_m
        ),
    })
}

/// The hoist rope carrying less than `limits.min_hoist_tension_fraction` of the weight, if it
/// does (no reeled hoist rope: never).
fn slack_hoist(rig: &RigSpec, pose: &Pose) -> Option<Unreachable> {
    let lim = &rig.limits;
    let hoist = rig
        .ropes
        .iter()
        .position(|r| r.length == RopeLength::Reeled { reel: Reel::Hoist })
        .and_then(|i| pose.segments.get(i))?;
    let min = lim.min_hoist_tension_fraction * pose.balance.total_weight_n;
    (hoist.tension_max_n < min).then(|| Unreachable {
        reason: format!(
            "the hoist rope would be slack (largest tension {:.3} N < {:.3} N): the drag rope carries the bucket; shorten the hoist rope",
            hoist.tension_max_n, min
        ),
    })
}
