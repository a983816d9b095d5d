//! The rope tensions a machine would measure, made from the real force model.

use dragline::model::System;
use dragline::rig::{MeasuringPoint, Payload, RigSpec, SegmentEnd};
use dragline::statics::{solve_cold, StaticOptions};

/// The tensions at the rig's hoist and drag measuring points (N) with `payload` in the bucket
/// at hoist and drag `(hoist_m, drag_m)`, boom azimuth `azimuth_rad`: from `System::pose` (the
/// force model) at the static equilibrium, not from the static equations the estimator uses.
pub fn measured_tensions(
    rig: &RigSpec,
    (hoist_m, drag_m, azimuth_rad): (f64, f64, f64),
    payload: &Payload,
) -> [f64; 2] {
    let mut sys = System::new(rig, None);
    sys.set_payload(payload, rig);
    let d = sys.held(hoist_m, drag_m, azimuth_rad);
    let y = solve_cold(&sys, &d, &StaticOptions::default())
        .expect("settle")
        .state;
    let pose = sys.pose(&d, &y, &mut sys.scratch());
    let read = |p: &Option<MeasuringPoint>| {
        let p = p.as_ref().expect("measuring point");
        let seg = &pose.segments[p.rope];
        match p.end {
            SegmentEnd::From => seg.tension_start_n,
            SegmentEnd::To => seg.tension_end_n,
        }
    };
    [
        read(&rig.measurements.hoist_tension),
        read(&rig.measurements.drag_tension),
    ]
}
