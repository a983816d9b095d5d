//! The `dragline_msgs` interface package (`msg/` at the repository root): the node's own
//! messages and the `Settle` service. Their definition texts are the package's files.

use super::{ros_message, Header, Point, Pose, ServiceEventInfo, TypeInfo};

/// The package name.
pub const DRAGLINE_MSGS: &str = "dragline_msgs";

const SETTLE_SRV: &str = include_str!("../../../msg/srv/Settle.srv");

/// The request or response half of a `.srv` text (split at its `---` line).
fn srv_half(text: &'static str, response: bool) -> &'static str {
    let sep = text.find("\n---\n").map(|i| (i + 1, i + 5));
    match (sep, response) {
        (Some((end, _)), false) => &text[..end],
        (Some((_, start)), true) => &text[start..],
        (None, false) => text,
        (None, true) => "",
    }
}

ros_message! {
    /// `dragline_msgs/msg/Command`: hoist and drag payout and boom azimuth at once.
    #[derive(Default)]
    pub struct Command = "dragline_msgs/msg/Command", text = include_str!("../../../msg/msg/Command.msg");
    {
        /// Stamp: when issued.
        header: Header => "std_msgs/Header",
        /// Hoist rope payout from the drum, m.
        hoist_length: f64 => "float64",
        /// Drag rope payout from the drum, m.
        drag_length: f64 => "float64",
        /// Boom azimuth about world z, rad.
        boom_azimuth: f64 => "float64",
    }
}

ros_message! {
    /// `dragline_msgs/msg/SegmentTension`: one rope segment's tensions, N.
    #[derive(Default)]
    pub struct SegmentTension = "dragline_msgs/msg/SegmentTension", text = include_str!("../../../msg/msg/SegmentTension.msg");
    {
        /// Segment name (`hoist_rope`, `left_drag_chain`, …).
        name: String => "string",
        /// First element's tension, N.
        tension_start: f64 => "float64",
        /// Last element's tension, N.
        tension_end: f64 => "float64",
        /// Largest element tension, N.
        tension_max: f64 => "float64",
        /// The segment carries no load.
        slack: bool => "bool",
    }
}

ros_message! {
    /// `dragline_msgs/msg/BodyPose`: one rigid body's pose in frame world.
    #[derive(Default)]
    pub struct BodyPose = "dragline_msgs/msg/BodyPose", text = include_str!("../../../msg/msg/BodyPose.msg");
    {
        /// Body name (`bucket`, `spreader_bar`, `hoist_cluster`, `drag_cluster`).
        name: String => "string",
        /// Reference point (m) and body-frame orientation.
        pose: Pose => "geometry_msgs/Pose",
    }
}

ros_message! {
    /// `dragline_msgs/msg/SettleReport`: how the settle went.
    #[derive(Default)]
    pub struct SettleReport = "dragline_msgs/msg/SettleReport", text = include_str!("../../../msg/msg/SettleReport.msg");
    {
        /// At rest within tolerances with no artificial load.
        converged: bool => "bool",
        /// Simulated time, s.
        simulated_time: f64 => "float64",
        /// Integration steps.
        steps: u64 => "uint64",
        /// Time step, s.
        time_step: f64 => "float64",
        /// Wall-clock time, s.
        wall_time: f64 => "float64",
        /// Largest speed at the end, m/s.
        max_speed: f64 => "float64",
        /// Largest angular rate at the end, rad/s.
        max_angular_rate: f64 => "float64",
        /// Largest net force at the end, relative to the rig's weight.
        force_residual: f64 => "float64",
        /// `static` or `dynamic`.
        method: String => "string",
        /// Iterations of the static solve (0 for the dynamic settle).
        static_iterations: u32 => "uint32",
        /// The rest certificate's Cholesky test passed.
        stiffness_positive_definite: bool => "bool",
        /// Smallest ω² of the certificate, 1/s² (NaN without one).
        smallest_omega_squared: f64 => "float64",
        /// Outcome in words.
        message: String => "string",
    }
}

ros_message! {
    /// `dragline_msgs/msg/EquilibriumState`: the equilibrium for one command (topic `state`).
    #[derive(Default)]
    pub struct EquilibriumState = "dragline_msgs/msg/EquilibriumState", text = include_str!("../../../msg/msg/EquilibriumState.msg");
    {
        /// Stamp and frame (world).
        header: Header => "std_msgs/Header",
        /// The command answered.
        command: Command => "dragline_msgs/Command",
        /// Bucket reference point and orientation, world.
        bucket_pose: Pose => "geometry_msgs/Pose",
        /// Bucket centre of mass, m, world.
        bucket_cg: Point => "geometry_msgs/Point",
        /// Pitch (carry-angle sign), rad.
        pitch: f64 => "float64",
        /// Roll, rad.
        roll: f64 => "float64",
        /// Yaw, rad.
        yaw: f64 => "float64",
        /// Carry angle, rad, lip up positive.
        carry_angle: f64 => "float64",
        /// Every body's pose.
        bodies: Vec<BodyPose> => "dragline_msgs/BodyPose[]",
        /// Every segment's tensions.
        segments: Vec<SegmentTension> => "dragline_msgs/SegmentTension[]",
        /// The settle report.
        report: SettleReport => "dragline_msgs/SettleReport",
    }
}

ros_message! {
    /// `dragline_msgs/srv/Settle` request: the lengths and azimuth to settle at.
    #[derive(Default)]
    pub struct SettleRequest = "dragline_msgs/srv/Settle_Request", text = srv_half(SETTLE_SRV, false);
    {
        /// Hoist rope payout, m.
        hoist_length: f64 => "float64",
        /// Drag rope payout, m.
        drag_length: f64 => "float64",
        /// Boom azimuth, rad.
        boom_azimuth: f64 => "float64",
    }
}

ros_message! {
    /// `dragline_msgs/srv/Settle` response.
    #[derive(Default)]
    pub struct SettleResponse = "dragline_msgs/srv/Settle_Response", text = srv_half(SETTLE_SRV, true);
    {
        /// An equilibrium was found.
        success: bool => "bool",
        /// Why not, or a summary.
        message: String => "string",
        /// The equilibrium (or the best state reached).
        state: EquilibriumState => "dragline_msgs/EquilibriumState",
    }
}

/// rosidl's text of a service event type (not a file of the package: rosidl generates it from
/// the `.srv`), fields spelled in full so that a reader finds the `srv` halves by name.
const SETTLE_EVENT_TEXT: &str = "service_msgs/ServiceEventInfo info
dragline_msgs/srv/Settle_Request[<=1] request
dragline_msgs/srv/Settle_Response[<=1] response
";

ros_message! {
    /// `dragline_msgs/srv/Settle_Event`: one `~/settle` request or response as Jazzy's service
    /// introspection publishes it on `~/settle/_service_event` (and rosbag2 records it): the
    /// request alone on REQUEST_RECEIVED, the response alone on RESPONSE_SENT.
    #[derive(Default)]
    pub struct SettleEvent = "dragline_msgs/srv/Settle_Event", text = SETTLE_EVENT_TEXT;
    {
        /// Which event, when, and which call.
        info: ServiceEventInfo => "service_msgs/ServiceEventInfo",
        /// The request (at most one).
        request: Vec<SettleRequest> => "dragline_msgs/srv/Settle_Request[<=1]",
        /// The response (at most one).
        response: Vec<SettleResponse> => "dragline_msgs/srv/Settle_Response[<=1]",
    }
}

/// The ros2-client service type of `~/settle`: DDS types
/// `dragline_msgs::srv::dds_::Settle_Request_` and `…Settle_Response_`.
pub fn settle_service_type_name() -> ros2_client::ServiceTypeName {
    ros2_client::ServiceTypeName::new(DRAGLINE_MSGS, "Settle")
}

/// Every `dragline_msgs` type.
pub(super) fn dragline_types() -> Vec<TypeInfo> {
    vec![
        TypeInfo::of::<Command>(),
        TypeInfo::of::<SegmentTension>(),
        TypeInfo::of::<BodyPose>(),
        TypeInfo::of::<SettleReport>(),
        TypeInfo::of::<EquilibriumState>(),
        TypeInfo::of::<SettleRequest>(),
        TypeInfo::of::<SettleResponse>(),
        TypeInfo::of::<SettleEvent>(),
    ]
}
