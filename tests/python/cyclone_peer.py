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
Exit 0 on success, 2 on timeout.

Run only inside .ci/netns-run.
"""

import json
import os
import sys
import time
from dataclasses import dataclass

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
    report: SettleReport_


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
    print(f"unknown mode {mode}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
