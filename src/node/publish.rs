//! From the engine's answer to ROS messages: `state`, `bucket_pose`, `carry_angle`,
//! `tension/<segment>`, `/tf`, `~/markers`, `~/tight_line`, `payload_estimate` and `/diagnostics`
//! entries. Pure functions: SI units (m, rad, N, s), REP 103 frames (x forward along the boom at
//! azimuth 0, y left, z up), poses and points in the `world_frame` parameter's frame (`world` by default).

use nalgebra::{Quaternion as NQuaternion, UnitQuaternion, Vector3 as NVector3};

use crate::model::{BodyPose as ModelBodyPose, Pose as ModelPose};
use crate::node::msgs::{
    BodyPose, ColorRGBA, Command as CommandMsg, DiagnosticStatus, EquilibriumState, Header,
    KeyValue, Marker, MarkerArray, PayloadEstimate as PayloadEstimateMsg, Point, Pose, PoseStamped,
    Quaternion, RatingMargin, RigLoad, SegmentTension, SettleReport as ReportMsg, TFMessage,
    TightLine as TightLineMsg, Time, Transform, TransformStamped, Vector3,
};
use crate::node::settings::Settings;
use crate::payload::PayloadEstimate as Estimate;
use crate::rig::RigSpec;
use crate::settle::{Command, Outcome, SettleReport};
use crate::tight_line::{Margin, MarginEnd, Margins, TightLine as Assessment};

/// A `[w, x, y, z]` unit quaternion as a message.
pub fn quaternion(wxyz: &[f64; 4]) -> Quaternion {
    Quaternion {
        x: wxyz[1],
        y: wxyz[2],
        z: wxyz[3],
        w: wxyz[0],
    }
}

/// A point as a message.
pub fn point(p: &[f64; 3]) -> Point {
    Point {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// A body's reference-point pose.
pub fn body_pose(b: &ModelBodyPose) -> Pose {
    Pose {
        position: point(&b.reference_point_m),
        orientation: quaternion(&b.quaternion_wxyz),
    }
}

fn header(frame: &str, stamp: Time) -> Header {
    Header {
        stamp,
        frame_id: frame.to_owned(),
    }
}

/// The outcome in words, for `report.message`.
pub fn report_text(r: &SettleReport) -> String {
    let m = &r.motion;
    let certified = r.certificate.as_ref().filter(|c| c.at_rest());
    match (r.outcome, certified) {
        (Outcome::Rest, Some(c)) if r.steps == 0 => {
            format!(
                "at rest: solved statically in {} iterations, certified: residual {:.2e} of weight, stiffness positive definite, smallest omega^2 {:.3e} 1/s^2",
                r.static_iterations.unwrap_or(0),
                c.residual,
                c.smallest_eigenvalue_s2.unwrap_or(f64::NAN)
            )
        }
        (Outcome::Rest, _) => format!(
            "at rest: {:.3} s simulated, {} steps, preset {}; final speed {:.2e} m/s, residual {:.2e} of weight",
            r.simulated_time_s, r.steps, r.preset, m.max_speed_m_s, m.force_residual
        ),
        (Outcome::InProgress, _) => format!(
            "settling: {:.3} s simulated, {} steps, preset {}; speed {:.2e} m/s, residual {:.2e} of weight",
            r.simulated_time_s, r.steps, r.preset, m.max_speed_m_s, m.force_residual
        ),
        (Outcome::Timeout, _) => format!(
            "NOT CONVERGED: not at rest after {:.3} s simulated (settle.max_time), preset {}; final speed {:.2e} m/s, angular rate {:.2e} rad/s, residual {:.2e} of weight",
            r.simulated_time_s, r.preset, m.max_speed_m_s, m.max_angular_rate_rad_s, m.force_residual
        ),
        (Outcome::OverBudget, _) => format!(
            "NOT CONVERGED: not at rest within the work budget ({} steps, {:.1} s wall), {:.3} s simulated, preset {}; final speed {:.2e} m/s, residual {:.2e} of weight",
            r.steps, r.wall_time_s, r.simulated_time_s, r.preset, m.max_speed_m_s, m.force_residual
        ),
        (Outcome::Diverged, _) => format!(
            "NOT CONVERGED: the state diverged after {:.3} s simulated, preset {}; back to the last good state",
            r.simulated_time_s, r.preset
        ),
    }
}

/// The settle report as a message (`converged` is the engine's own verdict).
pub fn report(r: &SettleReport) -> ReportMsg {
    ReportMsg {
        converged: r.converged,
        simulated_time: r.simulated_time_s,
        steps: r.steps,
        time_step: r.time_step.dt_s,
        wall_time: r.wall_time_s,
        max_speed: r.motion.max_speed_m_s,
        max_angular_rate: r.motion.max_angular_rate_rad_s,
        force_residual: r.motion.force_residual,
        method: r.method.to_string(),
        static_iterations: r
            .static_iterations
            .map_or(0, |n| u32::try_from(n).unwrap_or(u32::MAX)),
        stiffness_positive_definite: r.certificate.as_ref().is_some_and(|c| c.positive_definite),
        smallest_omega_squared: r
            .certificate
            .as_ref()
            .and_then(|c| c.smallest_eigenvalue_s2)
            .unwrap_or(f64::NAN),
        message: report_text(r),
    }
}

/// `state` (and `~/transient`): the command, the bucket, every body and segment, the report.
pub fn state(
    command: &Command,
    command_stamp: Time,
    pose: &ModelPose,
    r: &SettleReport,
    settings: &Settings,
    stamp: Time,
) -> EquilibriumState {
    let bucket = pose.bucket_or_nan();
    let a = &bucket.attitude;
    EquilibriumState {
        header: header(&settings.world_frame, stamp),
        command: command_msg(command, command_stamp),
        bucket_pose: body_pose(&bucket),
        bucket_cg: point(&bucket.cg_m),
        pitch: a.pitch_rad,
        roll: a.roll_rad,
        yaw: a.yaw_rad,
        carry_angle: pose.carry_or_nan_rad(),
        bodies: pose
            .bodies
            .iter()
            .map(|b| BodyPose {
                name: b.name.clone(),
                pose: body_pose(b),
            })
            .collect(),
        segments: pose
            .segments
            .iter()
            .map(|s| {
                let rated = rated_load(&settings.rig, &s.name);
                SegmentTension {
                    name: s.name.clone(),
                    tension_start: s.tension_start_n,
                    tension_end: s.tension_end_n,
                    tension_max: s.tension_max_n,
                    slack: s.slack,
                    rated_load: rated.unwrap_or(f64::NAN),
                    load_ratio: rated.map_or(f64::NAN, |r| s.tension_max_n / r),
                    rate_hoist: f64::NAN,
                    rate_drag: f64::NAN,
                }
            })
            .collect(),
        load: RigLoad::default(),
        report: report(r),
    }
}

/// The rating of the segment `name` in `rig`, N.
fn rated_load(rig: &RigSpec, name: &str) -> Option<f64> {
    rig.ropes
        .iter()
        .find(|r| r.name == name)
        .and_then(|r| r.rated_load_n)
}

/// The loads of an assessed equilibrium as `RigLoad` (`None`: not assessed, NaN and empty).
pub fn rig_load(t: Option<&Assessment>) -> RigLoad {
    let Some(t) = t else {
        return RigLoad::default();
    };
    let h = t.highest_ratio.as_ref();
    RigLoad {
        assessed: true,
        weight: t.weight_n,
        largest_segment: t.largest_segment.clone(),
        largest_load: t.largest_load_n,
        load_factor: t.load_factor,
        tight_line_load_factor: t.tight_line_load_factor,
        tight_line: t.tight,
        largest_rate_hoist: t.largest_rate_hoist_n_per_m,
        largest_rate_drag: t.largest_rate_drag_n_per_m,
        highest_ratio_segment: h.map(|r| r.segment.clone()).unwrap_or_default(),
        highest_ratio_load: h.map_or(f64::NAN, |r| r.load_n),
        highest_ratio_rated_load: h.map_or(f64::NAN, |r| r.rated_load_n),
        highest_ratio: h.map_or(f64::NAN, |r| r.ratio),
    }
}

/// `state` with the equilibrium's assessment (`state.load`, each segment's rates); unchanged
/// (not assessed) for `None`.
pub fn with_loads(mut state: EquilibriumState, t: Option<&Assessment>) -> EquilibriumState {
    state.load = rig_load(t);
    if let Some(t) = t {
        for seg in &mut state.segments {
            if let Some(l) = t.segments.iter().find(|l| l.name == seg.name) {
                seg.rate_hoist = l.rate_hoist_n_per_m;
                seg.rate_drag = l.rate_drag_n_per_m;
            }
        }
    }
    state
}

/// One margin as a message.
pub fn rating_margin(m: &Margin) -> RatingMargin {
    RatingMargin {
        reel: m.reel.word().to_owned(),
        end: margin_end_word(&m.end).to_owned(),
        from_length: m.from_length_m,
        to_length: m.to_length_m,
        margin: m.margin_m,
        segment: m.segment.clone().unwrap_or_default(),
        reason: m.reason.clone().unwrap_or_default(),
        solves: u32::try_from(m.solves).unwrap_or(u32::MAX),
    }
}

/// How a margin search ended, as `RatingMargin.end` spells it.
pub fn margin_end_word(e: &MarginEnd) -> &'static str {
    match e {
        MarginEnd::Rating => "rating",
        MarginEnd::OverNow => "over_now",
        MarginEnd::Limit => "limit",
        MarginEnd::Unreachable => "unreachable",
        MarginEnd::NotSolved => "not_solved",
        MarginEnd::Unrated => "unrated",
    }
}

/// `~/tight_line`: the command, the loads and both margins.
pub fn tight_line(
    command: &Command,
    command_stamp: Time,
    t: &Assessment,
    m: &Margins,
    settings: &Settings,
    stamp: Time,
) -> TightLineMsg {
    TightLineMsg {
        header: header(&settings.world_frame, stamp),
        command: command_msg(command, command_stamp),
        load: rig_load(Some(t)),
        drag_margin: rating_margin(&m.drag),
        hoist_margin: rating_margin(&m.hoist),
    }
}

/// A command as a message, stamped `stamp`.
pub fn command_msg(command: &Command, stamp: Time) -> CommandMsg {
    CommandMsg {
        header: header("", stamp),
        hoist_length: command.hoist_length_m,
        drag_length: command.drag_length_m,
        boom_azimuth: command.boom_azimuth_rad,
    }
}

/// `payload_estimate`: the estimate at `command` (stamped `command_stamp`), stamped `stamp`
/// (the later measurement's).
pub fn payload_estimate(
    command: &Command,
    command_stamp: Time,
    e: &Estimate,
    stamp: Time,
) -> PayloadEstimateMsg {
    PayloadEstimateMsg {
        header: header("", stamp),
        command: command_msg(command, command_stamp),
        hoist_tension_measured: e.measured_n[0],
        drag_tension_measured: e.measured_n[1],
        hoist_sigma: e.sigma_n[0],
        drag_sigma: e.sigma_n[1],
        hoist_tension_predicted: e.predicted_n[0],
        drag_tension_predicted: e.predicted_n[1],
        mass: e.mass_kg,
        mass_sigma: e.mass_sigma_kg,
        cg_estimated: e.cg_x_m.is_some(),
        cg_x: e.cg_x_m.unwrap_or(f64::NAN),
        cg_x_sigma: e.cg_x_sigma_m.unwrap_or(f64::NAN),
        residual: e.residual_n,
        converged: e.converged,
        at_zero: e.at_zero,
        iterations: u32::try_from(e.iterations).unwrap_or(u32::MAX),
    }
}

/// `bucket_pose`.
pub fn bucket_pose(pose: &ModelPose, settings: &Settings, stamp: Time) -> PoseStamped {
    PoseStamped {
        header: header(&settings.world_frame, stamp),
        pose: body_pose(&pose.bucket_or_nan()),
    }
}

/// `tension/<segment>` names and values (largest element tension, N).
pub fn tensions(pose: &ModelPose) -> Vec<(String, f64)> {
    pose.segments
        .iter()
        .map(|s| (s.name.clone(), s.tension_max_n))
        .collect()
}

/// `/tf`: `world_frame` → `<frame_prefix><body>` for every body, at its reference point.
pub fn tf(pose: &ModelPose, settings: &Settings, stamp: Time) -> TFMessage {
    TFMessage {
        transforms: pose
            .bodies
            .iter()
            .map(|b| TransformStamped {
                header: header(&settings.world_frame, stamp),
                child_frame_id: settings.body_frame(&b.name),
                transform: Transform {
                    translation: Vector3 {
                        x: b.reference_point_m[0],
                        y: b.reference_point_m[1],
                        z: b.reference_point_m[2],
                    },
                    rotation: quaternion(&b.quaternion_wxyz),
                },
            })
            .collect(),
    }
}

fn rgba(r: f32, g: f32, b: f32, a: f32) -> ColorRGBA {
    ColorRGBA { r, g, b, a }
}

fn marker(ns: &str, id: i32, kind: i32, settings: &Settings, stamp: Time) -> Marker {
    Marker {
        header: header(&settings.world_frame, stamp),
        ns: ns.to_owned(),
        id,
        r#type: kind,
        action: Marker::ADD,
        ..Default::default()
    }
}

/// Smallest edge of a body's box, m (a cluster whose points nearly coincide stays visible).
const MIN_BOX_M: f64 = 0.03;

/// `~/markers`: first a DELETEALL (so a rig change leaves nothing stale), then every rope
/// segment as a LINE_STRIP through its ends and beads (red when slack), every body as a box
/// spanning its attachment points, and the machine points as spheres. All in `world_frame`.
pub fn markers(pose: &ModelPose, rig: &RigSpec, settings: &Settings, stamp: Time) -> MarkerArray {
    let mut out = vec![Marker {
        action: Marker::DELETEALL,
        ..marker("", 0, Marker::CUBE, settings, stamp)
    }];
    for (i, s) in pose.segments.iter().enumerate() {
        let chain = s.name.contains("chain");
        let color = if s.slack {
            rgba(0.9, 0.15, 0.1, 1.0)
        } else if chain {
            rgba(0.55, 0.55, 0.6, 1.0)
        } else {
            rgba(0.85, 0.7, 0.25, 1.0)
        };
        out.push(Marker {
            scale: Vector3 {
                x: if chain { 0.012 } else { 0.008 },
                y: 0.0,
                z: 0.0,
            },
            color,
            points: s.polyline_m.iter().map(point).collect(),
            text: s.name.clone(),
            ..marker("ropes", i as i32, Marker::LINE_STRIP, settings, stamp)
        });
    }
    for (i, b) in pose.bodies.iter().enumerate() {
        let Some(spec) = rig.bodies.iter().find(|x| x.name == b.name) else {
            continue;
        };
        let mut lo = NVector3::new(0.0, 0.0, 0.0).inf(&spec.cg_m);
        let mut hi = NVector3::new(0.0, 0.0, 0.0).sup(&spec.cg_m);
        for p in &spec.points {
            lo = lo.inf(&p.position_m);
            hi = hi.sup(&p.position_m);
        }
        let size = (hi - lo).map(|v| v.max(MIN_BOX_M));
        let centre = (hi + lo) * 0.5;
        let q = &b.quaternion_wxyz;
        let world_from_body =
            UnitQuaternion::from_quaternion(NQuaternion::new(q[0], q[1], q[2], q[3]));
        let r = NVector3::new(
            b.reference_point_m[0],
            b.reference_point_m[1],
            b.reference_point_m[2],
        );
        let c = r + world_from_body * centre;
        let color = if b.name == "bucket" {
            rgba(0.45, 0.3, 0.15, 0.9)
        } else {
            rgba(0.2, 0.4, 0.8, 0.9)
        };
        out.push(Marker {
            pose: Pose {
                position: Point {
                    x: c.x,
                    y: c.y,
                    z: c.z,
                },
                orientation: quaternion(q),
            },
            scale: Vector3 {
                x: size.x,
                y: size.y,
                z: size.z,
            },
            color,
            text: b.name.clone(),
            ..marker("bodies", i as i32, Marker::CUBE, settings, stamp)
        });
    }
    for (i, m) in pose.machine.iter().enumerate() {
        out.push(Marker {
            pose: Pose {
                position: point(&m.position_m),
                orientation: Quaternion::default(),
            },
            scale: Vector3 {
                x: 0.05,
                y: 0.05,
                z: 0.05,
            },
            color: rgba(0.3, 0.3, 0.3, 1.0),
            text: m.name.clone(),
            ..marker("machine", i as i32, Marker::SPHERE, settings, stamp)
        });
    }
    MarkerArray { markers: out }
}

/// One `/diagnostics` entry.
pub fn diagnostic(
    level: u8,
    name: &str,
    message: String,
    hardware_id: &str,
    values: Vec<(&str, String)>,
) -> DiagnosticStatus {
    DiagnosticStatus {
        level,
        name: name.to_owned(),
        message,
        hardware_id: hardware_id.to_owned(),
        values: values
            .into_iter()
            .map(|(k, v)| KeyValue {
                key: k.to_owned(),
                value: v,
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settle::Simulator;

    #[test]
    fn messages_carry_si_values_in_the_world_frame() {
        let rig = crate::rig::reference_rig();
        let settings = Settings::defaults("").expect("embedded rig");
        let cmd = crate::settle::maneuver::paper_start();
        let mut sim = Simulator::with_preset_name(rig.clone(), None, &cmd).expect("sim");
        // A few steps are enough to check the conversion (not an equilibrium).
        sim.run_for(0.01);
        let eq = sim.equilibrium();
        let stamp = Time::from_nanos(1_000_000_123);
        let s = state(&eq.command, stamp, &eq.pose, &eq.report, &settings, stamp);
        assert_eq!(s.header.frame_id, "world");
        assert_eq!(s.command.drag_length, cmd.drag_length_m);
        assert_eq!(s.bodies.len(), 4);
        assert_eq!(s.segments.len(), 9);
        assert!(s.segments.iter().any(|x| x.name == "left_drag_chain"));
        assert!(!s.report.converged, "a few steps are not at rest");
        assert!(
            s.report.message.contains("settling"),
            "{}",
            s.report.message
        );
        let q = &s.bucket_pose.orientation;
        assert!(((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) - 1.0).abs() < 1e-9);
        let t = tf(&eq.pose, &settings, stamp);
        assert_eq!(t.transforms.len(), 4);
        assert!(t.transforms.iter().all(|x| x.header.frame_id == "world"));
        assert!(t.transforms.iter().any(|x| x.child_frame_id == "bucket"));
        let m = markers(&eq.pose, &rig, &settings, stamp);
        assert_eq!(m.markers[0].action, Marker::DELETEALL);
        let strips = m
            .markers
            .iter()
            .filter(|x| x.r#type == Marker::LINE_STRIP)
            .count();
        assert_eq!(strips, 9);
        assert!(m
            .markers
            .iter()
            .filter(|x| x.r#type == Marker::LINE_STRIP)
            .all(|x| x.points.len() >= 2));
        assert_eq!(m.markers.iter().filter(|x| x.ns == "bodies").count(), 4);
        assert_eq!(tensions(&eq.pose).len(), 9);
    }
}
