#!/usr/bin/env python3
"""An Eclipse Cyclone DDS subscriber for `dragline replay --publish`, reading the played topics
the way `ros2 topic echo` does (reliable readers, `rt/` topic prefix, XCDR1).

Mode (one JSON object per line on stdout):
  listen TIMEOUT NS N
      1. a volatile reader on NS/carry_angle prints READY, then takes N samples, each with its
         arrival time ({"carry": [[t_monotonic_s, value_bits], ...]});
      2. only then (a late joiner) a transient-local reader on NS/state: the player's latched
         sample must still arrive ({"late_state": {...}}).
Doubles are printed as the hex of their little-endian bytes ("bits"), so they compare exactly.
Exit 0 on success, 2 on a timeout.

Run only inside .ci/netns-run.
"""

import os
import struct
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cyclone_peer import EquilibriumState_, Float64_, emit, qos, wait  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402


def bits(x):
    return struct.pack("<d", x).hex()


def mode_listen(dp, timeout, ns, n):
    carry_reader = DataReader(dp, Topic(dp, f"rt{ns}/carry_angle", Float64_), qos=qos(depth=1000))
    emit("READY")
    got = []
    end = time.monotonic() + timeout
    while len(got) < n and time.monotonic() < end:
        for s in carry_reader.take(N=100):
            got.append([time.monotonic(), bits(s.data)])
        time.sleep(0.0005)
    emit({"carry": got})
    if len(got) < n:
        emit({"error": f"only {len(got)} of {n} carry_angle samples"})
        return 2
    state_reader = DataReader(dp, Topic(dp, f"rt{ns}/state", EquilibriumState_),
                              qos=qos(durability_transient_local=True, depth=1))
    late = []

    def latched():
        late.extend(state_reader.take(N=10))
        return bool(late)

    if not wait(latched, timeout):
        emit({"error": "no latched state for a late joiner"})
        return 2
    s = late[-1]
    emit({"late_state": {"drag_length": bits(s.command.drag_length),
                         "carry_angle": bits(s.carry_angle),
                         "bucket_z": bits(s.bucket_pose.position.z),
                         "segments": [[g.name, bits(g.tension_max)] for g in s.segments]}})
    return 0


def main(argv):
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "") or "0"))
    if argv[1] == "listen":
        return mode_listen(dp, float(argv[2]), argv[3], int(argv[4]))
    print(f"unknown mode {argv[1]}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
