//! Standard ROS 2 message types: builtin_interfaces, std_msgs, geometry_msgs, tf2_msgs,
//! sensor_msgs (CompressedImage, inside Marker), visualization_msgs, diagnostic_msgs,
//! rcl_interfaces (Log).

use super::{ros_message, TypeInfo};

// ---- builtin_interfaces ----------------------------------------------------------------------

ros_message! {
    /// `builtin_interfaces/msg/Time`: a time point, seconds and nanoseconds.
    #[derive(Default, Copy, Eq)]
    pub struct Time = "builtin_interfaces/msg/Time", text = include_str!("defs/builtin_interfaces/Time.msg");
    {
        /// Seconds.
        sec: i32 => "int32",
        /// Nanoseconds, `[0, 1e9)`.
        nanosec: u32 => "uint32",
    }
}

impl Time {
    /// From nanoseconds since the epoch (floor division, so `nanosec` stays in `[0, 1e9)`).
    pub fn from_nanos(ns: i64) -> Time {
        Time {
            sec: ns.div_euclid(1_000_000_000) as i32,
            nanosec: ns.rem_euclid(1_000_000_000) as u32,
        }
    }

    /// Nanoseconds since the epoch.
    pub fn to_nanos(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// The system clock now (ROS time without simulation).
    pub fn now() -> Time {
        let d = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        Time {
            sec: d.as_secs() as i32,
            nanosec: d.subsec_nanos(),
        }
    }
}

impl From<ros2_client::ROSTime> for Time {
    fn from(t: ros2_client::ROSTime) -> Time {
        Time::from_nanos(t.to_nanos())
    }
}

ros_message! {
    /// `builtin_interfaces/msg/Duration`.
    #[derive(Default, Copy, Eq)]
    pub struct Duration = "builtin_interfaces/msg/Duration", text = include_str!("defs/builtin_interfaces/Duration.msg");
    {
        /// Seconds.
        sec: i32 => "int32",
        /// Nanoseconds, `[0, 1e9)`.
        nanosec: u32 => "uint32",
    }
}

impl From<std::time::Duration> for Duration {
    fn from(d: std::time::Duration) -> Duration {
        Duration {
            sec: d.as_secs() as i32,
            nanosec: d.subsec_nanos(),
        }
    }
}

// ---- std_msgs --------------------------------------------------------------------------------

ros_message! {
    /// `std_msgs/msg/Header`: time stamp and coordinate frame.
    #[derive(Default, Eq)]
    pub struct Header = "std_msgs/msg/Header", text = include_str!("defs/std_msgs/Header.msg");
    {
        /// When the data is valid.
        stamp: Time => "builtin_interfaces/Time",
        /// Frame the data is expressed in.
        frame_id: String => "string",
    }
}

ros_message! {
    /// `std_msgs/msg/Float64`: the single-length command topics and the tension topics.
    #[derive(Default, Copy)]
    pub struct Float64 = "std_msgs/msg/Float64", text = include_str!("defs/std_msgs/Float64.msg");
    {
        /// The value (m, rad or N depending on the topic).
        data: f64 => "float64",
    }
}

ros_message! {
    /// `std_msgs/msg/ColorRGBA`, components in `[0, 1]`.
    #[derive(Default, Copy)]
    pub struct ColorRGBA = "std_msgs/msg/ColorRGBA", text = include_str!("defs/std_msgs/ColorRGBA.msg");
    {
        /// Red.
        r: f32 => "float32",
        /// Green.
        g: f32 => "float32",
        /// Blue.
        b: f32 => "float32",
        /// Alpha (opacity).
        a: f32 => "float32",
    }
}

// ---- geometry_msgs ---------------------------------------------------------------------------

ros_message! {
    /// `geometry_msgs/msg/Point`, m.
    #[derive(Default, Copy)]
    pub struct Point = "geometry_msgs/msg/Point", text = include_str!("defs/geometry_msgs/Point.msg");
    {
        /// x, m.
        x: f64 => "float64",
        /// y, m.
        y: f64 => "float64",
        /// z, m.
        z: f64 => "float64",
    }
}

ros_message! {
    /// `geometry_msgs/msg/Quaternion`; `Default` is the identity, as the `.msg` defaults say.
    #[derive(Copy)]
    pub struct Quaternion = "geometry_msgs/msg/Quaternion", text = include_str!("defs/geometry_msgs/Quaternion.msg");
    {
        /// x.
        x: f64 => "float64",
        /// y.
        y: f64 => "float64",
        /// z.
        z: f64 => "float64",
        /// w (scalar part).
        w: f64 => "float64",
    }
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

ros_message! {
    /// `geometry_msgs/msg/Pose`.
    #[derive(Default, Copy)]
    pub struct Pose = "geometry_msgs/msg/Pose", text = include_str!("defs/geometry_msgs/Pose.msg");
    {
        /// Position, m.
        position: Point => "geometry_msgs/Point",
        /// Orientation.
        orientation: Quaternion => "geometry_msgs/Quaternion",
    }
}

ros_message! {
    /// `geometry_msgs/msg/PoseStamped`: the `bucket_pose` topic.
    #[derive(Default)]
    pub struct PoseStamped = "geometry_msgs/msg/PoseStamped", text = include_str!("defs/geometry_msgs/PoseStamped.msg");
    {
        /// Stamp and frame.
        header: Header => "std_msgs/Header",
        /// The pose.
        pose: Pose => "geometry_msgs/Pose",
    }
}

ros_message! {
    /// `geometry_msgs/msg/Vector3`.
    #[derive(Default, Copy)]
    pub struct Vector3 = "geometry_msgs/msg/Vector3", text = include_str!("defs/geometry_msgs/Vector3.msg");
    {
        /// x.
        x: f64 => "float64",
        /// y.
        y: f64 => "float64",
        /// z.
        z: f64 => "float64",
    }
}

ros_message! {
    /// `geometry_msgs/msg/Transform`.
    #[derive(Default, Copy)]
    pub struct Transform = "geometry_msgs/msg/Transform", text = include_str!("defs/geometry_msgs/Transform.msg");
    {
        /// Translation, m.
        translation: Vector3 => "geometry_msgs/Vector3",
        /// Rotation.
        rotation: Quaternion => "geometry_msgs/Quaternion",
    }
}

ros_message! {
    /// `geometry_msgs/msg/TransformStamped`: `header.frame_id` → `child_frame_id`.
    #[derive(Default)]
    pub struct TransformStamped = "geometry_msgs/msg/TransformStamped", text = include_str!("defs/geometry_msgs/TransformStamped.msg");
    {
        /// Stamp and parent frame.
        header: Header => "std_msgs/Header",
        /// Child frame.
        child_frame_id: String => "string",
        /// The child frame's pose in the parent frame.
        transform: Transform => "geometry_msgs/Transform",
    }
}

// ---- tf2_msgs --------------------------------------------------------------------------------

ros_message! {
    /// `tf2_msgs/msg/TFMessage`: what `/tf` and `/tf_static` carry.
    #[derive(Default)]
    pub struct TFMessage = "tf2_msgs/msg/TFMessage", text = include_str!("defs/tf2_msgs/TFMessage.msg");
    {
        /// The transforms.
        transforms: Vec<TransformStamped> => "geometry_msgs/TransformStamped[]",
    }
}

// ---- sensor_msgs -----------------------------------------------------------------------------

ros_message! {
    /// `sensor_msgs/msg/CompressedImage` (only as `Marker::texture`).
    #[derive(Default)]
    pub struct CompressedImage = "sensor_msgs/msg/CompressedImage", text = include_str!("defs/sensor_msgs/CompressedImage.msg");
    {
        /// Stamp and frame.
        header: Header => "std_msgs/Header",
        /// Image format.
        format: String => "string",
        /// Compressed bytes.
        data: Vec<u8> => "uint8[]",
    }
}

// ---- visualization_msgs ----------------------------------------------------------------------

ros_message! {
    /// `visualization_msgs/msg/UVCoordinate` (float32 in Humble and Jazzy).
    #[derive(Default, Copy)]
    pub struct UVCoordinate = "visualization_msgs/msg/UVCoordinate", text = include_str!("defs/visualization_msgs/UVCoordinate.msg");
    {
        /// u, `[0, 1]`.
        u: f32 => "float32",
        /// v, `[0, 1]`.
        v: f32 => "float32",
    }
}

ros_message! {
    /// `visualization_msgs/msg/MeshFile`.
    #[derive(Default)]
    pub struct MeshFile = "visualization_msgs/msg/MeshFile", text = include_str!("defs/visualization_msgs/MeshFile.msg");
    {
        /// File name (its extension picks the parser).
        filename: String => "string",
        /// File contents.
        data: Vec<u8> => "uint8[]",
    }
}

ros_message! {
    /// `visualization_msgs/msg/Marker`: one shape for RViz or Foxglove.
    #[derive(Default)]
    pub struct Marker = "visualization_msgs/msg/Marker", text = include_str!("defs/visualization_msgs/Marker.msg");
    {
        /// Stamp and frame.
        header: Header => "std_msgs/Header",
        /// Namespace; with `id` identifies the marker.
        ns: String => "string",
        /// Id within the namespace.
        id: i32 => "int32",
        /// Shape: [`Marker::ARROW`] … [`Marker::ARROW_STRIP`].
        r#type: i32 => "int32",
        /// [`Marker::ADD`], [`Marker::DELETE`], [`Marker::DELETEALL`].
        action: i32 => "int32",
        /// Pose in `header.frame_id`.
        pose: Pose => "geometry_msgs/Pose",
        /// Scale, m (for LINE_STRIP only `scale.x`, the line width).
        scale: Vector3 => "geometry_msgs/Vector3",
        /// Colour.
        color: ColorRGBA => "std_msgs/ColorRGBA",
        /// Lifetime; zero is forever.
        lifetime: Duration => "builtin_interfaces/Duration",
        /// Re-transform every frame.
        frame_locked: bool => "bool",
        /// Points (LINE_STRIP, POINTS, …), m.
        points: Vec<Point> => "geometry_msgs/Point[]",
        /// Per-point colours (empty or one per point).
        colors: Vec<ColorRGBA> => "std_msgs/ColorRGBA[]",
        /// Texture URI.
        texture_resource: String => "string",
        /// Embedded texture.
        texture: CompressedImage => "sensor_msgs/CompressedImage",
        /// Texture coordinates.
        uv_coordinates: Vec<UVCoordinate> => "visualization_msgs/UVCoordinate[]",
        /// Text (TEXT_VIEW_FACING).
        text: String => "string",
        /// Mesh URI (MESH_RESOURCE).
        mesh_resource: String => "string",
        /// Embedded mesh.
        mesh_file: MeshFile => "visualization_msgs/MeshFile",
        /// Use the mesh's own materials.
        mesh_use_embedded_materials: bool => "bool",
    }
}

#[allow(missing_docs)]
impl Marker {
    pub const ARROW: i32 = 0;
    pub const CUBE: i32 = 1;
    pub const SPHERE: i32 = 2;
    pub const CYLINDER: i32 = 3;
    pub const LINE_STRIP: i32 = 4;
    pub const LINE_LIST: i32 = 5;
    pub const CUBE_LIST: i32 = 6;
    pub const SPHERE_LIST: i32 = 7;
    pub const POINTS: i32 = 8;
    pub const TEXT_VIEW_FACING: i32 = 9;
    pub const MESH_RESOURCE: i32 = 10;
    pub const TRIANGLE_LIST: i32 = 11;
    /// Jazzy and later (RViz of Humble ignores it).
    pub const ARROW_STRIP: i32 = 12;
    pub const ADD: i32 = 0;
    pub const MODIFY: i32 = 0;
    pub const DELETE: i32 = 2;
    pub const DELETEALL: i32 = 3;
}

ros_message! {
    /// `visualization_msgs/msg/MarkerArray`: the `~/markers` topic.
    #[derive(Default)]
    pub struct MarkerArray = "visualization_msgs/msg/MarkerArray", text = include_str!("defs/visualization_msgs/MarkerArray.msg");
    {
        /// The markers.
        markers: Vec<Marker> => "visualization_msgs/Marker[]",
    }
}

// ---- diagnostic_msgs -------------------------------------------------------------------------

ros_message! {
    /// `diagnostic_msgs/msg/KeyValue`.
    #[derive(Default, Eq)]
    pub struct KeyValue = "diagnostic_msgs/msg/KeyValue", text = include_str!("defs/diagnostic_msgs/KeyValue.msg");
    {
        /// Label.
        key: String => "string",
        /// Value.
        value: String => "string",
    }
}

ros_message! {
    /// `diagnostic_msgs/msg/DiagnosticStatus`.
    #[derive(Default, Eq)]
    pub struct DiagnosticStatus = "diagnostic_msgs/msg/DiagnosticStatus", text = include_str!("defs/diagnostic_msgs/DiagnosticStatus.msg");
    {
        /// [`DiagnosticStatus::OK`], `WARN`, `ERROR` or `STALE`.
        level: u8 => "byte",
        /// Component name.
        name: String => "string",
        /// Status text.
        message: String => "string",
        /// Hardware id.
        hardware_id: String => "string",
        /// Values.
        values: Vec<KeyValue> => "diagnostic_msgs/KeyValue[]",
    }
}

#[allow(missing_docs)]
impl DiagnosticStatus {
    pub const OK: u8 = 0;
    pub const WARN: u8 = 1;
    pub const ERROR: u8 = 2;
    pub const STALE: u8 = 3;
}

ros_message! {
    /// `diagnostic_msgs/msg/DiagnosticArray`: the `/diagnostics` topic.
    #[derive(Default, Eq)]
    pub struct DiagnosticArray = "diagnostic_msgs/msg/DiagnosticArray", text = include_str!("defs/diagnostic_msgs/DiagnosticArray.msg");
    {
        /// Stamp.
        header: Header => "std_msgs/Header",
        /// One status per component.
        status: Vec<DiagnosticStatus> => "diagnostic_msgs/DiagnosticStatus[]",
    }
}

// ---- rcl_interfaces --------------------------------------------------------------------------

ros_message! {
    /// `rcl_interfaces/msg/Log`: what `/rosout` carries (ros2-client publishes its own copy of
    /// this type; this one is for recording and for subscribers).
    #[derive(Default, Eq)]
    pub struct Log = "rcl_interfaces/msg/Log", text = include_str!("defs/rcl_interfaces/Log.msg");
    {
        /// When the message was generated.
        stamp: Time => "builtin_interfaces/Time",
        /// [`Log::DEBUG`] … [`Log::FATAL`].
        level: u8 => "uint8",
        /// Logger name.
        name: String => "string",
        /// The message.
        msg: String => "string",
        /// Source file.
        file: String => "string",
        /// Function.
        function: String => "string",
        /// Line.
        line: u32 => "uint32",
    }
}

#[allow(missing_docs)]
impl Log {
    pub const DEBUG: u8 = 10;
    pub const INFO: u8 = 20;
    pub const WARN: u8 = 30;
    pub const ERROR: u8 = 40;
    pub const FATAL: u8 = 50;
}

ros_message! {
    /// `rcl_interfaces/msg/ParameterValue`: one parameter value, its `type` saying which field
    /// holds it (`rcl_interfaces/msg/ParameterType`: 1 bool, 2 integer, 3 double, 4 string, ...).
    #[derive(Default)]
    pub struct ParameterValue = "rcl_interfaces/msg/ParameterValue", text = include_str!("defs/rcl_interfaces/ParameterValue.msg");
    {
        /// Which field holds the value (0: not set).
        r#type: u8 => "uint8",
        /// A bool.
        bool_value: bool => "bool",
        /// An integer.
        integer_value: i64 => "int64",
        /// A double.
        double_value: f64 => "float64",
        /// A string.
        string_value: String => "string",
        /// Bytes.
        byte_array_value: Vec<u8> => "byte[]",
        /// Bools.
        bool_array_value: Vec<bool> => "bool[]",
        /// Integers.
        integer_array_value: Vec<i64> => "int64[]",
        /// Doubles.
        double_array_value: Vec<f64> => "float64[]",
        /// Strings.
        string_array_value: Vec<String> => "string[]",
    }
}

ros_message! {
    /// `rcl_interfaces/msg/Parameter`: a parameter's full name and value.
    #[derive(Default)]
    pub struct Parameter = "rcl_interfaces/msg/Parameter", text = include_str!("defs/rcl_interfaces/Parameter.msg");
    {
        /// Full name.
        name: String => "string",
        /// Value.
        value: ParameterValue => "rcl_interfaces/ParameterValue",
    }
}

ros_message! {
    /// `rcl_interfaces/msg/ParameterEvent`: what `/parameter_events` carries, one atomic change
    /// of a node's parameters.
    #[derive(Default)]
    pub struct ParameterEvent = "rcl_interfaces/msg/ParameterEvent", text = include_str!("defs/rcl_interfaces/ParameterEvent.msg");
    {
        /// When it happened.
        stamp: Time => "builtin_interfaces/Time",
        /// The node's fully qualified name.
        node: String => "string",
        /// Parameters declared.
        new_parameters: Vec<Parameter> => "rcl_interfaces/Parameter[]",
        /// Parameters whose value changed.
        changed_parameters: Vec<Parameter> => "rcl_interfaces/Parameter[]",
        /// Parameters removed.
        deleted_parameters: Vec<Parameter> => "rcl_interfaces/Parameter[]",
    }
}

ros_message! {
    /// `service_msgs/msg/ServiceEventInfo`: what a service event records of one request or
    /// response (REP 2012 service introspection, Jazzy).
    #[derive(Default, Copy, Eq)]
    pub struct ServiceEventInfo = "service_msgs/msg/ServiceEventInfo", text = include_str!("defs/service_msgs/ServiceEventInfo.msg");
    {
        /// [`ServiceEventInfo::REQUEST_RECEIVED`] or [`ServiceEventInfo::RESPONSE_SENT`] here.
        event_type: u8 => "uint8",
        /// When the event happened.
        stamp: Time => "builtin_interfaces/Time",
        /// The client's id: the GUID the request names its client by.
        client_gid: [u8; 16] => "char[16]",
        /// The request's sequence number at its client.
        sequence_number: i64 => "int64",
    }
}

impl ServiceEventInfo {
    /// A client sent a request.
    pub const REQUEST_SENT: u8 = 0;
    /// A server took a request.
    pub const REQUEST_RECEIVED: u8 = 1;
    /// A server sent a response.
    pub const RESPONSE_SENT: u8 = 2;
    /// A client took a response.
    pub const RESPONSE_RECEIVED: u8 = 3;
}

/// Every standard type in this module.
pub(super) fn standard_types() -> Vec<TypeInfo> {
    vec![
        TypeInfo::of::<Time>(),
        TypeInfo::of::<Duration>(),
        TypeInfo::of::<Header>(),
        TypeInfo::of::<Float64>(),
        TypeInfo::of::<ColorRGBA>(),
        TypeInfo::of::<Point>(),
        TypeInfo::of::<Quaternion>(),
        TypeInfo::of::<Pose>(),
        TypeInfo::of::<PoseStamped>(),
        TypeInfo::of::<Vector3>(),
        TypeInfo::of::<Transform>(),
        TypeInfo::of::<TransformStamped>(),
        TypeInfo::of::<TFMessage>(),
        TypeInfo::of::<CompressedImage>(),
        TypeInfo::of::<UVCoordinate>(),
        TypeInfo::of::<MeshFile>(),
        TypeInfo::of::<Marker>(),
        TypeInfo::of::<MarkerArray>(),
        TypeInfo::of::<KeyValue>(),
        TypeInfo::of::<DiagnosticStatus>(),
        TypeInfo::of::<DiagnosticArray>(),
        TypeInfo::of::<Log>(),
        TypeInfo::of::<ServiceEventInfo>(),
        TypeInfo::of::<ParameterValue>(),
        TypeInfo::of::<Parameter>(),
        TypeInfo::of::<ParameterEvent>(),
    ]
}
