#!/usr/bin/env python3
"""A Cyclone DDS peer for the recording tests: it listens to every topic the node publishes,
drives the paper's manoeuvre the way `ros2 topic pub` does, and prints everything it sent and
received, so the Rust test can compare the node's bag with it.

  node_record_peer.py manoeuvre TIMEOUT NS HOIST D1,D2,... [SETTLE_DRAG]

1. reliable readers on every output (transient-local for the latched ones, deep histories so
   nothing is overwritten before it is taken); print {"ready": ...} once the node's latched
   state has arrived;
2. write HOIST on NS/hoist_length_cmd, then each drag length on NS/drag_length_cmd, waiting
   after each for the converged `state` answering it ({"step": ...});
3. with SETTLE_DRAG, call NS/dragline_equilibrium/settle once ({"settle_call": ...} with the
   client id and sequence number in rmw_cyclonedds' header and the request, then
   {"reply": ...});
4. keep listening 1.5 s, then stop taking and print {"done": ...}.
Every sample taken is printed at once as {"rx": TOPIC, "t": UNIX_S, "value": ...} and every
command written as {"tx": TOPIC, "t": UNIX_S, "value": ...} (values as node_record_check.py's
`canonical`), so a killed node's bag can be compared with what was seen before the kill.
Exit 0 on success, 2 on a timeout or a non-converged state. Run only inside .ci/netns-run.
"""

import os
import sys
import time
from dataclasses import dataclass

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cyclone_peer import (  # noqa: E402
    EquilibriumState_,
    Float64_,
    Header_,
    Point_,
    Pose_,
    Quaternion_,
    Settle_Request_,
    Settle_Response_,
    TightLine_,
    Time_,
    emit,
    qos,
    wait,
)
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.idl import IdlStruct  # noqa: E402
from cyclonedds.idl import types as t  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402
from node_record_check import canonical  # noqa: E402


@dataclass
class PoseStamped_(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header_
    pose: Pose_


@dataclass
class Vector3_(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Transform_(IdlStruct, typename="geometry_msgs::msg::dds_::Transform_"):
    translation: Vector3_
    rotation: Quaternion_


@dataclass
class TransformStamped_(IdlStruct, typename="geometry_msgs::msg::dds_::TransformStamped_"):
    header: Header_
    child_frame_id: str
    transform: Transform_


@dataclass
class TFMessage_(IdlStruct, typename="tf2_msgs::msg::dds_::TFMessage_"):
    transforms: t.sequence[TransformStamped_]


@dataclass
class Duration_(IdlStruct, typename="builtin_interfaces::msg::dds_::Duration_"):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class ColorRGBA_(IdlStruct, typename="std_msgs::msg::dds_::ColorRGBA_"):
    r: t.float32
    g: t.float32
    b: t.float32
    a: t.float32


@dataclass
class CompressedImage_(IdlStruct, typename="sensor_msgs::msg::dds_::CompressedImage_"):
    header: Header_
    format: str
    data: t.sequence[t.uint8]


@dataclass
class UVCoordinate_(IdlStruct, typename="visualization_msgs::msg::dds_::UVCoordinate_"):
    u: t.float32
    v: t.float32


@dataclass
class MeshFile_(IdlStruct, typename="visualization_msgs::msg::dds_::MeshFile_"):
    filename: str
    data: t.sequence[t.uint8]


@dataclass
class Marker_(IdlStruct, typename="visualization_msgs::msg::dds_::Marker_"):
    header: Header_
    ns: str
    id: t.int32
    type: t.int32
    action: t.int32
    pose: Pose_
    scale: Vector3_
    color: ColorRGBA_
    lifetime: Duration_
    frame_locked: bool
    points: t.sequence[Point_]
    colors: t.sequence[ColorRGBA_]
    texture_resource: str
    texture: CompressedImage_
    uv_coordinates: t.sequence[UVCoordinate_]
    text: str
    mesh_resource: str
    mesh_file: MeshFile_
    mesh_use_embedded_materials: bool


@dataclass
class MarkerArray_(IdlStruct, typename="visualization_msgs::msg::dds_::MarkerArray_"):
    markers: t.sequence[Marker_]


@dataclass
class KeyValue_(IdlStruct, typename="diagnostic_msgs::msg::dds_::KeyValue_"):
    key: str
    value: str


@dataclass
class DiagnosticStatus_(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticStatus_"):
    level: t.uint8
    name: str
    message: str
    hardware_id: str
    values: t.sequence[KeyValue_]


@dataclass
class DiagnosticArray_(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticArray_"):
    header: Header_
    status: t.sequence[DiagnosticStatus_]


@dataclass
class Log_(IdlStruct, typename="rcl_interfaces::msg::dds_::Log_"):
    stamp: Time_
    level: t.uint8
    name: str
    msg: str
    file: str
    function: str
    line: t.uint32


SEGMENTS = ["hoist_rope", "drag_rope", "dump_rope", "left_drag_chain", "right_drag_chain",
            "left_upper_hoist_chain", "right_upper_hoist_chain", "left_lower_hoist_chain",
            "right_lower_hoist_chain"]


def outputs(ns):
    """(ROS topic, DDS type, transient-local?) of every published topic but the service."""
    node = f"{ns}/dragline_equilibrium"
    out = [(f"{ns}/state", EquilibriumState_, True),
           (f"{ns}/bucket_pose", PoseStamped_, True),
           (f"{ns}/carry_angle", Float64_, True),
           (f"{node}/markers", MarkerArray_, True),
           (f"{node}/transient", EquilibriumState_, False),
           ("/tf", TFMessage_, True),
           ("/diagnostics", DiagnosticArray_, True),
           (f"{node}/tight_line", TightLine_, True),
           ("/rosout", Log_, True)]
    out += [(f"{ns}/tension/{s}", Float64_, True) for s in SEGMENTS]
    return out


class Listener:
    """Every output's reader; `poll` takes and prints what has arrived."""

    def __init__(self, dp, ns):
        self.readers = []
        for topic, ty, latched in outputs(ns):
            reader = DataReader(dp, Topic(dp, "rt" + topic, ty),
                                qos=qos(durability_transient_local=latched, depth=5000))
            self.readers.append((topic, reader))
        self.states = []

    def poll(self):
        for topic, reader in self.readers:
            for sample in reader.take(N=500):
                now = time.time()
                emit({"rx": topic, "t": now, "value": canonical(sample)})
                if topic.endswith("/state"):
                    self.states.append(sample)

    def sleep(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.poll()
            time.sleep(0.005)


def send(writer, topic, value):
    emit({"tx": topic, "t": time.time(), "value": {"data": value}})
    writer.write(Float64_(data=value))


def converged_answer(listener, drag, hoist, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        listener.poll()
        for s in listener.states:
            if (abs(s.command.drag_length - drag) < 1e-12 and abs(s.command.hoist_length - hoist) < 1e-12):
                return s
        time.sleep(0.005)
    return None


def mode_manoeuvre(dp, timeout, ns, hoist, drags, settle_drag):
    listener = Listener(dp, ns)
    hoist_w = DataWriter(dp, Topic(dp, f"rt{ns}/hoist_length_cmd", Float64_), qos=qos())
    drag_w = DataWriter(dp, Topic(dp, f"rt{ns}/drag_length_cmd", Float64_), qos=qos())
    if not wait(lambda: hoist_w.get_publication_matched_status().current_count > 0
                and drag_w.get_publication_matched_status().current_count > 0, timeout):
        emit({"error": "the node's command readers never matched"})
        return 2
    if not wait(lambda: listener.poll() or any(s.report.converged for s in listener.states),
                timeout, step=0.005):
        emit({"error": "no latched converged state"})
        return 2
    emit({"ready": True})
    time.sleep(0.2)
    send(hoist_w, f"{ns}/hoist_length_cmd", hoist)
    listener.sleep(0.3)
    for d in drags:
        listener.states.clear()
        t0 = time.monotonic()
        send(drag_w, f"{ns}/drag_length_cmd", d)
        s = converged_answer(listener, d, hoist, timeout)
        if s is None or not s.report.converged:
            emit({"error": f"no converged answer for drag {d}"})
            return 2
        emit({"step": {"drag": d, "latency": time.monotonic() - t0, "carry_angle": s.carry_angle,
                       "state": canonical(s)}})
    if settle_drag is not None:
        service = f"{ns}/dragline_equilibrium/settle"
        req_w = DataWriter(dp, Topic(dp, f"rq{service}Request", Settle_Request_), qos=qos())
        rep_r = DataReader(dp, Topic(dp, f"rr{service}Reply", Settle_Response_), qos=qos())
        if not wait(lambda: req_w.get_publication_matched_status().current_count > 0
                    and rep_r.get_subscription_matched_status().current_count > 0, timeout):
            emit({"error": "service not available"})
            return 2
        listener.sleep(0.2)
        client_id = req_w.instance_handle & 0xFFFFFFFFFFFFFFFF
        req = Settle_Request_(client_id, 1, hoist, settle_drag, 0.0)
        emit({"settle_call": {"client_id": client_id, "seq": 1, "t": time.time(),
                              "request": {"hoist_length": hoist, "drag_length": settle_drag,
                                          "boom_azimuth": 0.0}}})
        req_w.write(req)
        end = time.monotonic() + timeout
        reply = None
        while reply is None and time.monotonic() < end:
            listener.poll()
            for r in rep_r.take(N=10):
                if r.rmw_client_id == client_id and r.rmw_sequence_number == 1:
                    reply = r
            time.sleep(0.005)
        if reply is None:
            emit({"error": "no service reply"})
            return 2
        value = canonical(reply)
        del value["rmw_client_id"], value["rmw_sequence_number"]
        emit({"reply": value})
    listener.sleep(1.5)
    emit({"done": time.time()})
    return 0


def main(argv):
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "") or "0"))
    if argv[1] == "manoeuvre":
        settle = float(argv[6]) if len(argv) > 6 else None
        return mode_manoeuvre(dp, float(argv[2]), argv[3], float(argv[4]),
                              [float(x) for x in argv[5].split(",")], settle)
    print(f"unknown mode {argv[1]}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
