#!/usr/bin/env python3
"""An Eclipse Cyclone DDS peer driving the real node the way ROS 2 tools do on the wire.

`ros2 topic pub /dragline/drag_length_cmd std_msgs/msg/Float64 "{data: X}"` is a reliable,
volatile DataWriter on `rt/dragline/drag_length_cmd`, type `std_msgs::msg::dds_::Float64_`,
XCDR1 little-endian; `ros2 topic echo /dragline/state` a reliable reader that asks for
transient-local durability when the writer offers it. The types, QoS helper and the rmw_cyclonedds
request header come from cyclone_peer.py.

Mode (one JSON object per line on stdout):
  manoeuvre TIMEOUT NS HOIST D1,D2,... SETTLE_DRAG
      1. join late: transient-local readers on NS/state and NS/carry_angle; print the latched
         samples ({"latched_state": ...}, {"latched_carry": ...});
      2. for each drag length: write it on NS/drag_length_cmd, wait for the next converged state
         answering it and a carry angle published after the write ({"step": ...});
      3. call NS/dragline_equilibrium/settle for (HOIST, SETTLE_DRAG, 0) ({"reply": ...}), then
         watch NS/state for 1.5 s more: the node's own target must not move
         ({"states_after_service": n}).
Exit 0 on success, 2 on a timeout or a non-converged state.

Run only inside .ci/netns-run.
"""

import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cyclone_peer import (  # noqa: E402
    EquilibriumState_,
    Float64_,
    Settle_Request_,
    Settle_Response_,
    emit,
    qos,
    wait,
)
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402


def state_summary(s):
    return {
        "drag_length": s.command.drag_length,
        "hoist_length": s.command.hoist_length,
        "boom_azimuth": s.command.boom_azimuth,
        "carry_angle": s.carry_angle,
        "converged": s.report.converged,
        "message": s.report.message,
        "wall_time": s.report.wall_time,
        "method": s.report.method,
        "static_iterations": s.report.static_iterations,
        "stiffness_positive_definite": s.report.stiffness_positive_definite,
        # JSON has no NaN: a missing certificate's omega^2 is null.
        "smallest_omega_squared": (
            s.report.smallest_omega_squared
            if math.isfinite(s.report.smallest_omega_squared)
            else None
        ),
        "frame_id": s.header.frame_id,
        "bucket_z": s.bucket_pose.position.z,
        "bodies": [b.name for b in s.bodies],
        "segments": [g.name for g in s.segments],
    }


def mode_manoeuvre(dp, timeout, ns, hoist, drags, settle_drag):
    state_reader = DataReader(dp, Topic(dp, f"rt{ns}/state", EquilibriumState_),
                              qos=qos(durability_transient_local=True, depth=1))
    carry_reader = DataReader(dp, Topic(dp, f"rt{ns}/carry_angle", Float64_),
                              qos=qos(durability_transient_local=True, depth=1))
    emit("READY")

    # 1. The late joiner gets the latched samples.
    got = {}

    def latched():
        for s in state_reader.take(N=10):
            got["state"] = s
        for c in carry_reader.take(N=10):
            got["carry"] = c
        return "state" in got and "carry" in got

    if not wait(latched, timeout):
        emit({"error": "no latched state/carry_angle", "got": list(got)})
        return 2
    emit({"latched_state": state_summary(got["state"])})
    emit({"latched_carry": got["carry"].data})

    # 2. The paper's drag steps, as `ros2 topic pub` sends them.
    writer = DataWriter(dp, Topic(dp, f"rt{ns}/drag_length_cmd", Float64_), qos=qos())
    if not wait(lambda: writer.get_publication_matched_status().current_count > 0, timeout):
        emit({"error": "the node's drag_length_cmd reader never matched"})
        return 2
    time.sleep(0.2)
    for d in drags:
        t0 = time.monotonic()
        writer.write(Float64_(data=d))
        emit({"sent": d})
        answer = None
        carry = None
        while time.monotonic() < t0 + timeout and (answer is None or carry is None):
            for s in state_reader.take(N=10):
                if abs(s.command.drag_length - d) < 1e-9:
                    if not s.report.converged:
                        emit({"error": "not converged", "state": state_summary(s)})
                        return 2
                    answer = s
            for c in carry_reader.take(N=10):
                carry = c.data
            time.sleep(0.005)
        if answer is None or carry is None:
            emit({"error": f"no converged answer for drag {d}", "carry": carry})
            return 2
        emit({"step": {"drag": d, "carry_angle": carry, "latency": time.monotonic() - t0,
                       "state": state_summary(answer)}})

    # 3. The service, which must not move the node.
    service = f"{ns}/dragline_equilibrium/settle"
    rq = Topic(dp, f"rq{service}Request", Settle_Request_)
    rr = Topic(dp, f"rr{service}Reply", Settle_Response_)
    req_writer = DataWriter(dp, rq, qos=qos())
    rep_reader = DataReader(dp, rr, qos=qos())
    if not wait(lambda: req_writer.get_publication_matched_status().current_count > 0
                and rep_reader.get_subscription_matched_status().current_count > 0, timeout):
        emit({"error": "service not available"})
        return 2
    # Matched here does not mean matched there: the node may not have taken in our reply
    # reader's discovery yet, and a volatile reply written before that is lost. Give it a moment.
    time.sleep(0.5)
    client_id = req_writer.instance_handle & 0xFFFFFFFFFFFFFFFF
    req_writer.write(Settle_Request_(client_id, 1, hoist, settle_drag, 0.0))
    t0 = time.monotonic()
    reply = None
    while reply is None and time.monotonic() < t0 + timeout:
        for r in rep_reader.take(N=10):
            if r.rmw_client_id == client_id and r.rmw_sequence_number == 1:
                reply = r
        time.sleep(0.005)
    if reply is None:
        emit({"error": "no service reply"})
        return 2
    emit({"reply": {"success": reply.success, "message": reply.message,
                    "latency": time.monotonic() - t0, "state": state_summary(reply.state)}})
    end = time.monotonic() + 1.5
    n = 0
    while time.monotonic() < end:
        n += len(state_reader.take(N=10))
        time.sleep(0.01)
    emit({"states_after_service": n})
    return 0


def main(argv):
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "") or "0"))
    if argv[1] == "manoeuvre":
        return mode_manoeuvre(dp, float(argv[2]), argv[3], float(argv[4]),
                              [float(x) for x in argv[5].split(",")], float(argv[6]))
    print(f"unknown mode {argv[1]}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
