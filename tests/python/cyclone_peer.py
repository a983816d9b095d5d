#!/usr/bin/env python3
"""An Eclipse Cyclone DDS peer that talks to the node the way a ROS 2 system does on the wire.

Types are declared with cyclonedds.idl dataclasses under their DDS names
(`std_msgs::msg::dds_::Float64_`), topics carry the ROS 2 prefixes (`rt/`, `rq/…Request`,
`rr/…Reply`), payloads are XCDR1 little-endian (what rmw_cyclonedds_cpp sends), and the service
client prepends rmw_cyclonedds's request header {uint64 client id, int64 sequence number}.

Modes (one JSON object per line on stdout; "READY" once the entities exist):
  sub TOPIC COUNT TIMEOUT              reliable volatile keep-last 10 reader; print COUNT samples
  pub TOPIC TIMEOUT V1,V2,...          wait for a matched reader, then write the values 0.1 s apart
                                       and keep writing the last until TIMEOUT or stdin closes
  late_sub TOPIC TIMEOUT               reliable transient-local keep-last 1 reader, created after
                                       the writer published; print what it gets
  settle SERVICE TIMEOUT H D A         call dragline_msgs/srv/Settle once, print the reply
  list_parameters NODE TIMEOUT         call NODE/list_parameters (prefixes empty, depth 0)
  get_parameters NODE TIMEOUT NAME     call NODE/get_parameters for NAME
  set_parameters NODE TIMEOUT NAME TYPE VALUE [NAME TYPE VALUE ...]
                                       one NODE/set_parameters request per triple, in order, on
                                       one client (sequence numbers 1, 2, ...); TYPE is double,
                                       integer, bool or string
  parameter_events NODE TIMEOUT NAME   read rt/parameter_events as rclcpp does (reliable, volatile,
                                       keep-last 1000); READY once matched; print each event
                                       of NODE; exit 0 at the first that changes NAME
  discovery NODE TIMEOUT               read ros_discovery_info (rmw_dds_common, as every rmw does)
                                       and the DDS built-in endpoint topics; print which of the
                                       node's participant's readers and writers the node's entry
                                       lists, and each writer's durability
  (NODE is the node's fully qualified name, e.g. /dragline/dragline_equilibrium; replies that
  do not carry our client id and sequence number are printed as {"ignored_reply": ...}.)
Exit 0 on success, 2 on timeout.

Run only inside .ci/netns-run.
"""

import json
import os
import sys
import time
from dataclasses import dataclass

from cyclonedds.builtin import BuiltinDataReader, BuiltinTopicDcpsPublication, BuiltinTopicDcpsSubscription
from cyclonedds.core import Qos, Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Float64_(IdlStruct, typename="std_msgs::msg::dds_::Float64_"):
    data: t.float64


@dataclass
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_
    frame_id: str


@dataclass
class Point_(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Quaternion_(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: t.float64
    y: t.float64
    z: t.float64
    w: t.float64


@dataclass
class Pose_(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point_
    orientation: Quaternion_


@dataclass
class Command_(IdlStruct, typename="dragline_msgs::msg::dds_::Command_"):
    header: Header_
    hoist_length: t.float64
    drag_length: t.float64
    boom_azimuth: t.float64


@dataclass
class BodyPose_(IdlStruct, typename="dragline_msgs::msg::dds_::BodyPose_"):
    name: str
    pose: Pose_


@dataclass
class SegmentTension_(IdlStruct, typename="dragline_msgs::msg::dds_::SegmentTension_"):
    name: str
    tension_start: t.float64
    tension_end: t.float64
    tension_max: t.float64
    slack: bool
    rated_load: t.float64
    load_ratio: t.float64
    rate_hoist: t.float64
    rate_drag: t.float64


@dataclass
class RigLoad_(IdlStruct, typename="dragline_msgs::msg::dds_::RigLoad_"):
    assessed: bool
    weight: t.float64
    largest_segment: str
    largest_load: t.float64
    load_factor: t.float64
    tight_line_load_factor: t.float64
    tight_line: bool
    largest_rate_hoist: t.float64
    largest_rate_drag: t.float64
    highest_ratio_segment: str
    highest_ratio_load: t.float64
    highest_ratio_rated_load: t.float64
    highest_ratio: t.float64


@dataclass
class RatingMargin_(IdlStruct, typename="dragline_msgs::msg::dds_::RatingMargin_"):
    reel: str
    end: str
    from_length: t.float64
    to_length: t.float64
    margin: t.float64
    segment: str
    reason: str
    solves: t.uint32


@dataclass
class SettleReport_(IdlStruct, typename="dragline_msgs::msg::dds_::SettleReport_"):
    converged: bool
    simulated_time: t.float64
    steps: t.uint64
    time_step: t.float64
    wall_time: t.float64
    max_speed: t.float64
    max_angular_rate: t.float64
    force_residual: t.float64
    method: str
    static_iterations: t.uint32
    stiffness_positive_definite: bool
    smallest_omega_squared: t.float64
    message: str


@dataclass
class EquilibriumState_(IdlStruct, typename="dragline_msgs::msg::dds_::EquilibriumState_"):
    header: Header_
    command: Command_
    bucket_pose: Pose_
    bucket_cg: Point_
    pitch: t.float64
    roll: t.float64
    yaw: t.float64
    carry_angle: t.float64
    bodies: t.sequence[BodyPose_]
    segments: t.sequence[SegmentTension_]
    load: RigLoad_
    report: SettleReport_


@dataclass
class TightLine_(IdlStruct, typename="dragline_msgs::msg::dds_::TightLine_"):
    header: Header_
    command: Command_
    load: RigLoad_
    drag_margin: RatingMargin_
    hoist_margin: RatingMargin_


@dataclass
class PayloadEstimate_(IdlStruct, typename="dragline_msgs::msg::dds_::PayloadEstimate_"):
    header: Header_
    command: Command_
    hoist_tension_measured: t.float64
    drag_tension_measured: t.float64
    hoist_sigma: t.float64
    drag_sigma: t.float64
    hoist_tension_predicted: t.float64
    drag_tension_predicted: t.float64
    mass: t.float64
    mass_sigma: t.float64
    cg_estimated: bool
    cg_x: t.float64
    cg_x_sigma: t.float64
    residual: t.float64
    converged: bool
    at_zero: bool
    iterations: t.uint32


# rmw_cyclonedds_cpp prepends `struct cdds_request_header_t { uint64_t guid; int64_t seq; }` to
# every request and reply payload (serdata.hpp); as IDL members that is two leading fields.
@dataclass
class Settle_Request_(IdlStruct, typename="dragline_msgs::srv::dds_::Settle_Request_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    hoist_length: t.float64
    drag_length: t.float64
    boom_azimuth: t.float64


@dataclass
class Settle_Response_(IdlStruct, typename="dragline_msgs::srv::dds_::Settle_Response_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    success: bool
    message: str
    state: EquilibriumState_


@dataclass
class ParameterValue_(IdlStruct, typename="rcl_interfaces::msg::dds_::ParameterValue_"):
    type: t.uint8
    bool_value: bool
    integer_value: t.int64
    double_value: t.float64
    string_value: str
    byte_array_value: t.sequence[t.uint8]
    bool_array_value: t.sequence[bool]
    integer_array_value: t.sequence[t.int64]
    double_array_value: t.sequence[t.float64]
    string_array_value: t.sequence[str]


@dataclass
class Parameter_(IdlStruct, typename="rcl_interfaces::msg::dds_::Parameter_"):
    name: str
    value: ParameterValue_


@dataclass
class SetParametersResult_(IdlStruct, typename="rcl_interfaces::msg::dds_::SetParametersResult_"):
    successful: bool
    reason: str


@dataclass
class ListParametersResult_(IdlStruct, typename="rcl_interfaces::msg::dds_::ListParametersResult_"):
    names: t.sequence[str]
    prefixes: t.sequence[str]


# The parameter services, with rmw_cyclonedds's request header as above.
@dataclass
class ListParameters_Request_(IdlStruct, typename="rcl_interfaces::srv::dds_::ListParameters_Request_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    prefixes: t.sequence[str]
    depth: t.uint64


@dataclass
class ListParameters_Response_(IdlStruct, typename="rcl_interfaces::srv::dds_::ListParameters_Response_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    result: ListParametersResult_


@dataclass
class GetParameters_Request_(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Request_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    names: t.sequence[str]


@dataclass
class GetParameters_Response_(IdlStruct, typename="rcl_interfaces::srv::dds_::GetParameters_Response_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    values: t.sequence[ParameterValue_]


@dataclass
class SetParameters_Request_(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Request_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    parameters: t.sequence[Parameter_]


@dataclass
class SetParameters_Response_(IdlStruct, typename="rcl_interfaces::srv::dds_::SetParameters_Response_"):
    rmw_client_id: t.uint64
    rmw_sequence_number: t.int64
    results: t.sequence[SetParametersResult_]


@dataclass
class ParameterEvent_(IdlStruct, typename="rcl_interfaces::msg::dds_::ParameterEvent_"):
    stamp: Time_
    node: str
    new_parameters: t.sequence[Parameter_]
    changed_parameters: t.sequence[Parameter_]
    deleted_parameters: t.sequence[Parameter_]


@dataclass
class Gid_(IdlStruct, typename="rmw_dds_common::msg::dds_::Gid_"):
    data: t.array[t.uint8, 16]


@dataclass
class NodeEntitiesInfo_(IdlStruct, typename="rmw_dds_common::msg::dds_::NodeEntitiesInfo_"):
    node_namespace: str
    node_name: str
    reader_gid_seq: t.sequence[Gid_]
    writer_gid_seq: t.sequence[Gid_]


@dataclass
class ParticipantEntitiesInfo_(IdlStruct, typename="rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_"):
    gid: Gid_
    node_entities_info_seq: t.sequence[NodeEntitiesInfo_]


# rcl_interfaces/msg/ParameterType.
PARAMETER_TYPES = {"bool": 1, "integer": 2, "double": 3, "string": 4}


def parameter_value(kind, text):
    """A ParameterValue_ of type `kind` holding `text` parsed as that type."""
    v = ParameterValue_(PARAMETER_TYPES[kind], False, 0, 0.0, "", [], [], [], [], [])
    if kind == "bool":
        v.bool_value = text.lower() == "true"
    elif kind == "integer":
        v.integer_value = int(text)
    elif kind == "double":
        v.double_value = float(text)
    else:
        v.string_value = text
    return v


def emit(obj):
    print(json.dumps(obj), flush=True)


def qos(durability_transient_local=False, depth=10):
    policies = [
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.History.KeepLast(depth),
        # What rmw_cyclonedds_cpp uses on the wire for ROS 2 types.
        Policy.DataRepresentation(use_cdrv0_representation=True),
    ]
    policies.append(Policy.Durability.TransientLocal if durability_transient_local else Policy.Durability.Volatile)
    return Qos(*policies)


def wait(pred, timeout, step=0.02):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(step)
    return False


def mode_sub(dp, topic_name, count, timeout):
    reader = DataReader(dp, Topic(dp, topic_name, Float64_), qos=qos())
    emit("READY")
    got = 0
    end = time.monotonic() + timeout
    while got < count and time.monotonic() < end:
        for s in reader.take(N=10):
            emit({"data": s.data})
            got += 1
        time.sleep(0.01)
    return 0 if got >= count else 2


def mode_pub(dp, topic_name, timeout, values):
    writer = DataWriter(dp, Topic(dp, topic_name, Float64_), qos=qos())
    emit("READY")
    if not wait(lambda: writer.get_publication_matched_status().current_count > 0, timeout):
        emit({"error": "no reader matched"})
        return 2
    emit({"matched": writer.get_publication_matched_status().current_count})
    for v in values:
        writer.write(Float64_(data=v))
        emit({"wrote": v})
        time.sleep(0.1)
    # Keep the participant alive until the test is done with us.
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        time.sleep(0.05)
    return 0


def mode_late_sub(dp, topic_name, timeout):
    # Give the writer's announcement time to arrive, as a late joiner would see it.
    reader = DataReader(dp, Topic(dp, topic_name, Float64_), qos=qos(durability_transient_local=True, depth=1))
    emit("READY")
    end = time.monotonic() + timeout
    samples = []
    while time.monotonic() < end:
        for s in reader.take(N=10):
            samples.append(s.data)
            emit({"data": s.data})
        if samples:
            # Wait a little more to see whether anything beyond the latched sample arrives.
            time.sleep(0.5)
            for s in reader.take(N=10):
                samples.append(s.data)
                emit({"data": s.data})
            emit({"samples": samples})
            return 0
        time.sleep(0.01)
    return 2


def mode_settle(dp, service, timeout, h, d, a):
    rq = Topic(dp, f"rq{service}Request", Settle_Request_)
    rr = Topic(dp, f"rr{service}Reply", Settle_Response_)
    writer = DataWriter(dp, rq, qos=qos())
    reader = DataReader(dp, rr, qos=qos())
    emit("READY")
    # A ROS 2 client waits for the service to be available: both directions matched.
    ok = wait(lambda: writer.get_publication_matched_status().current_count > 0
              and reader.get_subscription_matched_status().current_count > 0, timeout)
    if not ok:
        emit({"error": "service not available (request writer or reply reader unmatched)"})
        return 2
    # Matched here does not mean matched there: the server may not have taken in our reply
    # reader's discovery yet, and a volatile reply written before that is lost. Give it a moment.
    time.sleep(0.5)
    # rmw_cyclonedds uses the request writer's instance handle as the client id.
    client_id = writer.instance_handle & 0xFFFFFFFFFFFFFFFF
    seq = 1
    writer.write(Settle_Request_(client_id, seq, h, d, a))
    emit({"sent": {"client_id": client_id, "seq": seq}})
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        for r in reader.take(N=10):
            mine = r.rmw_client_id == client_id and r.rmw_sequence_number == seq
            emit({
                "reply": {
                    "mine": mine,
                    "client_id": r.rmw_client_id,
                    "seq": r.rmw_sequence_number,
                    "success": r.success,
                    "message": r.message,
                    "hoist_length": r.state.command.hoist_length,
                    "drag_length": r.state.command.drag_length,
                    "boom_azimuth": r.state.command.boom_azimuth,
                    "carry_angle": r.state.carry_angle,
                    "bodies": [b.name for b in r.state.bodies],
                    "segments": [s.name for s in r.state.segments],
                    "converged": r.state.report.converged,
                }
            })
            if mine:
                return 0
        time.sleep(0.01)
    return 2


class ServiceClient:
    """A client of SERVICE in rmw_cyclonedds's layout: request writer and reply reader, the
    writer's instance handle as client id, sequence numbers 1, 2, ... per call."""

    def __init__(self, dp, service, request_type, response_type):
        self.service = service
        self.writer = DataWriter(dp, Topic(dp, f"rq{service}Request", request_type), qos=qos())
        self.reader = DataReader(dp, Topic(dp, f"rr{service}Reply", response_type), qos=qos())
        self.client_id = self.writer.instance_handle & 0xFFFFFFFFFFFFFFFF
        self.seq = 0
        self.available = False

    def call(self, make_request, timeout):
        """Sends make_request(client_id, seq) once the service is available; the reply, or None
        (with an {"error": ...} line) on a timeout."""
        if not self.available:
            if not wait(lambda: self.writer.get_publication_matched_status().current_count > 0
                        and self.reader.get_subscription_matched_status().current_count > 0, timeout):
                emit({"error": f"{self.service}: service not available"})
                return None
            # As in mode_settle: give the server time to take in our reply reader.
            time.sleep(0.5)
            self.available = True
        self.seq += 1
        self.writer.write(make_request(self.client_id, self.seq))
        emit({"sent": {"service": self.service, "client_id": self.client_id, "seq": self.seq}})
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for r in self.reader.take(N=10):
                if r.rmw_client_id == self.client_id and r.rmw_sequence_number == self.seq:
                    return r
                emit({"ignored_reply": {"service": self.service, "client_id": r.rmw_client_id,
                                        "seq": r.rmw_sequence_number}})
            time.sleep(0.01)
        emit({"error": f"{self.service}: no reply to seq {self.seq} within {timeout} s"})
        return None


def mode_list_parameters(dp, node, timeout):
    c = ServiceClient(dp, f"{node}/list_parameters", ListParameters_Request_, ListParameters_Response_)
    emit("READY")
    r = c.call(lambda cid, seq: ListParameters_Request_(cid, seq, [], 0), timeout)
    if r is None:
        return 2
    emit({"list_parameters": {"names": list(r.result.names), "prefixes": list(r.result.prefixes)}})
    return 0


def mode_get_parameters(dp, node, timeout, name):
    c = ServiceClient(dp, f"{node}/get_parameters", GetParameters_Request_, GetParameters_Response_)
    emit("READY")
    r = c.call(lambda cid, seq: GetParameters_Request_(cid, seq, [name]), timeout)
    if r is None:
        return 2
    values = [{"type": v.type, "bool_value": v.bool_value, "integer_value": v.integer_value,
               "double_value": v.double_value, "string_value": v.string_value} for v in r.values]
    emit({"get_parameters": {"name": name, "values": values}})
    return 0


def mode_set_parameters(dp, node, timeout, triples):
    c = ServiceClient(dp, f"{node}/set_parameters", SetParameters_Request_, SetParameters_Response_)
    emit("READY")
    for name, kind, text in triples:
        p = Parameter_(name, parameter_value(kind, text))
        r = c.call(lambda cid, seq: SetParameters_Request_(cid, seq, [p]), timeout)
        if r is None:
            return 2
        emit({"set_parameters": {"name": name, "type": kind, "value": text, "seq": c.seq,
                                 "results": [{"successful": x.successful, "reason": x.reason}
                                             for x in r.results]}})
    return 0


def parameter_json(p):
    v = p.value
    return {"name": p.name, "type": v.type, "bool_value": v.bool_value,
            "integer_value": v.integer_value, "double_value": v.double_value,
            "string_value": v.string_value}


def mode_parameter_events(dp, node, timeout, name):
    reader = DataReader(dp, Topic(dp, "rt/parameter_events", ParameterEvent_), qos=qos(depth=1000))
    if not wait(lambda: reader.get_subscription_matched_status().current_count > 0, timeout):
        emit({"error": "rt/parameter_events: no writer matched"})
        return 2
    time.sleep(0.5)  # as in mode_settle: the writer's side may not know of us yet
    emit("READY")
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        for e in reader.take(N=100):
            if e.node != node:
                continue
            changed = [parameter_json(p) for p in e.changed_parameters]
            emit({"parameter_event": {"node": e.node,
                                      "new": [parameter_json(p) for p in e.new_parameters],
                                      "changed": changed,
                                      "deleted": [p.name for p in e.deleted_parameters],
                                      "stamp": {"sec": e.stamp.sec, "nanosec": e.stamp.nanosec}}})
            if any(p["name"] == name for p in changed):
                return 0
        time.sleep(0.01)
    emit({"error": f"no event of {node} changing {name} within {timeout} s"})
    return 2


def mode_discovery(dp, node, timeout):
    ns, name = node.rsplit("/", 1)
    ns = ns or "/"
    info_reader = DataReader(dp, Topic(dp, "ros_discovery_info", ParticipantEntitiesInfo_),
                             qos=qos(durability_transient_local=True, depth=1))
    readers = BuiltinDataReader(dp, BuiltinTopicDcpsSubscription)
    writers = BuiltinDataReader(dp, BuiltinTopicDcpsPublication)
    emit("READY")
    entry, endpoints = None, {"R": {}, "W": {}}
    end = time.monotonic() + timeout
    found_at = None
    while time.monotonic() < end:
        for info in info_reader.take(N=10):
            for n in info.node_entities_info_seq:
                if n.node_namespace == ns and n.node_name == name:
                    entry = (bytes(info.gid.data[:12]), {bytes(g.data) for g in n.reader_gid_seq},
                             {bytes(g.data) for g in n.writer_gid_seq})
                    found_at = found_at or time.monotonic()
        for kind, r in (("R", readers), ("W", writers)):
            for e in r.take(N=100):
                endpoints[kind][e.key.bytes] = e
        # Once the node is found, give the built-in topics 3 s more to name every endpoint.
        if found_at is not None and time.monotonic() - found_at > 3.0:
            break
        time.sleep(0.05)
    if entry is None:
        emit({"error": f"no ros_discovery_info entry for {node} within {timeout} s"})
        return 2
    prefix, listed_r, listed_w = entry
    report = {"listed_readers": [], "unlisted_readers": [], "listed_writers": [],
              "unlisted_writers": [], "writer_durability": {}}
    for kind, listed, key in (("R", listed_r, "readers"), ("W", listed_w, "writers")):
        for guid, e in sorted(endpoints[kind].items(), key=lambda kv: kv[1].topic_name):
            if guid[:12] != prefix:
                continue
            report[("listed_" if guid in listed else "unlisted_") + key].append(e.topic_name)
            if kind == "W":
                durable = Policy.Durability.TransientLocal in e.qos
                report["writer_durability"].setdefault(e.topic_name, []).append(
                    "transient_local" if durable else "volatile")
    report["listed_gids"] = {"readers": len(listed_r), "writers": len(listed_w)}
    emit({"discovery": report})
    return 0


def main(argv):
    mode = argv[1]
    # rmw_cyclonedds maps ROS_DOMAIN_ID onto the DDS domain id; do the same.
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "") or "0"))
    if mode == "sub":
        return mode_sub(dp, argv[2], int(argv[3]), float(argv[4]))
    if mode == "pub":
        return mode_pub(dp, argv[2], float(argv[3]), [float(x) for x in argv[4].split(",")])
    if mode == "late_sub":
        return mode_late_sub(dp, argv[2], float(argv[3]))
    if mode == "settle":
        return mode_settle(dp, argv[2], float(argv[3]), float(argv[4]), float(argv[5]), float(argv[6]))
    if mode == "list_parameters":
        return mode_list_parameters(dp, argv[2], float(argv[3]))
    if mode == "get_parameters":
        return mode_get_parameters(dp, argv[2], float(argv[3]), argv[4])
    if mode == "discovery":
        return mode_discovery(dp, argv[2], float(argv[3]))
    if mode == "parameter_events":
        return mode_parameter_events(dp, argv[2], float(argv[3]), argv[4])
    if mode == "set_parameters" and len(argv) > 4 and (len(argv) - 4) % 3 == 0:
        return mode_set_parameters(dp, argv[2], float(argv[3]),
                                   [tuple(argv[i:i + 3]) for i in range(4, len(argv), 3)])
    print(f"unknown mode {mode}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
