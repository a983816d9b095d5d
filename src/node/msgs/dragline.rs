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
        /// The rig file's rated load, N (NaN: unrated).
        rated_load: f64 => "float64",
        /// tension_max / rated_load (NaN: unrated).
        load_ratio: f64 => "float64",
        /// d tension_max / d commanded hoist length, N/m (NaN: not assessed).
        rate_hoist: f64 => "float64",
        /// d tension_max / d commanded drag length, N/m (NaN: not assessed).
        rate_drag: f64 => "float64",
    }
}

ros_message! {
    /// `dragline_msgs/msg/RigLoad`: an equilibrium's loads against the ratings and the weight.
    pub struct RigLoad = "dragline_msgs/msg/RigLoad", text = include_str!("../../../msg/msg/RigLoad.msg");
    {
        /// Converged and assessed (else NaN and empty below).
        assessed: bool => "bool",
        /// Weight carried, N.
        weight: f64 => "float64",
        /// The most loaded segment.
        largest_segment: String => "string",
        /// Its load, N.
        largest_load: f64 => "float64",
        /// largest_load / weight.
        load_factor: f64 => "float64",
        /// The rig's tight-line threshold.
        tight_line_load_factor: f64 => "float64",
        /// load_factor at or past the threshold.
        tight_line: bool => "bool",
        /// d largest_load / d hoist length, N/m.
        largest_rate_hoist: f64 => "float64",
        /// d largest_load / d drag length, N/m.
        largest_rate_drag: f64 => "float64",
        /// The rated segment nearest its rating (empty: none rated).
        highest_ratio_segment: String => "string",
        /// Its load, N.
        highest_ratio_load: f64 => "float64",
        /// Its rated load, N.
        highest_ratio_rated_load: f64 => "float64",
        /// load / rating (NaN: none rated).
        highest_ratio: f64 => "float64",
    }
}

impl Default for RigLoad {
    /// Not assessed: NaN and empty.
    fn default() -> Self {
        RigLoad {
            assessed: false,
            weight: f64::NAN,
            largest_segment: String::new(),
            largest_load: f64::NAN,
            load_factor: f64::NAN,
            tight_line_load_factor: f64::NAN,
            tight_line: false,
            largest_rate_hoist: f64::NAN,
            largest_rate_drag: f64::NAN,
            highest_ratio_segment: String::new(),
            highest_ratio_load: f64::NAN,
            highest_ratio_rated_load: f64::NAN,
            highest_ratio: f64::NAN,
        }
    }
}

ros_message! {
    /// `dragline_msgs/msg/RatingMargin`: how far one rope can be reeled in before a rating.
    #[derive(Default)]
    pub struct RatingMargin = "dragline_msgs/msg/RatingMargin", text = include_str!("../../../msg/msg/RatingMargin.msg");
    {
        /// `hoist` or `drag`.
        reel: String => "string",
        /// `rating`, `over_now`, `limit`, `unreachable`, `not_solved`, `unrated`.
        end: String => "string",
        /// Commanded length the search started from, m.
        from_length: f64 => "float64",
        /// Where it ended, m.
        to_length: f64 => "float64",
        /// from_length − to_length, m.
        margin: f64 => "float64",
        /// The segment reaching its rating.
        segment: String => "string",
        /// Why it stopped short.
        reason: String => "string",
        /// Static solves taken.
        solves: u32 => "uint32",
    }
}

ros_message! {
    /// `dragline_msgs/msg/TightLine`: loads and margins at the equilibrium (`~/tight_line`).
    #[derive(Default)]
    pub struct TightLine = "dragline_msgs/msg/TightLine", text = include_str!("../../../msg/msg/TightLine.msg");
    {
        /// Stamp and frame (world).
        header: Header => "std_msgs/Header",
        /// The command of the equilibrium.
        command: Command => "dragline_msgs/Command",
        /// The loads.
        load: RigLoad => "dragline_msgs/RigLoad",
        /// Reeling the drag in.
        drag_margin: RatingMargin => "dragline_msgs/RatingMargin",
        /// Reeling the hoist in.
        hoist_margin: RatingMargin => "dragline_msgs/RatingMargin",
    }
}

ros_message! {
    /// `dragline_msgs/msg/PayloadEstimate`: the payload from measured tensions.
    #[derive(Default)]
    pub struct PayloadEstimate = "dragline_msgs/msg/PayloadEstimate", text = include_str!("../../../msg/msg/PayloadEstimate.msg");
    {
        /// Stamp: the later measurement's.
        header: Header => "std_msgs/Header",
        /// The command it was estimated at.
        command: Command => "dragline_msgs/Command",
        /// Measured hoist tension, N.
        hoist_tension_measured: f64 => "float64",
        /// Measured drag tension, N.
        drag_tension_measured: f64 => "float64",
        /// 1σ of the hoist tension, N.
        hoist_sigma: f64 => "float64",
        /// 1σ of the drag tension, N.
        drag_sigma: f64 => "float64",
        /// Model hoist tension at the estimate, N.
        hoist_tension_predicted: f64 => "float64",
        /// Model drag tension at the estimate, N.
        drag_tension_predicted: f64 => "float64",
        /// Mass, kg.
        mass: f64 => "float64",
        /// Its 1σ, kg.
        mass_sigma: f64 => "float64",
        /// The CG along the bucket's x was estimated.
        cg_estimated: bool => "bool",
        /// CG along the bucket's x, m (NaN: not estimated).
        cg_x: f64 => "float64",
        /// Its 1σ, m (NaN: not estimated).
        cg_x_sigma: f64 => "float64",
        /// Residual, N.
        residual: f64 => "float64",
        /// The fit settled.
        converged: bool => "bool",
        /// The mass was held at 0.
        at_zero: bool => "bool",
        /// Gauss–Newton iterations.
        iterations: u32 => "uint32",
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
        /// The loads against ratings and weight.
        load: RigLoad => "dragline_msgs/RigLoad",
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
        TypeInfo::of::<RigLoad>(),
        TypeInfo::of::<EquilibriumState>(),
        TypeInfo::of::<RatingMargin>(),
        TypeInfo::of::<TightLine>(),
        TypeInfo::of::<PayloadEstimate>(),
        TypeInfo::of::<SettleRequest>(),
        TypeInfo::of::<SettleResponse>(),
        TypeInfo::of::<SettleEvent>(),
    ]
}
