#!/usr/bin/env python3
"""An Eclipse Cyclone DDS peer checking the node's rated loads, tight line and payload estimate
the way a supervisory stack sees them on the wire: `state`, the latched `~/tight_line` and
`payload_estimate`, `/diagnostics`, `/rosout`, and the `command`, `hoist_tension_measured` and
`drag_tension_measured` topics (types and QoS helper from cyclone_peer.py).

Modes (one JSON object per line on stdout; "READY" once the readers exist):
  commands TIMEOUT NS H1,D1 H2,D2 ...
      for each (hoist, drag) at azimuth 0: write it on NS/command, wait for the converged
      `state` answering it and the `~/tight_line` for it, and print
      {"answer": {"state": ..., "tight_line": ..., "diagnostic": <tight line entry>}}.
  refused TIMEOUT NS H D
      write (H, D, 0) on NS/command; wait for the `<node>: command` diagnostics entry refusing
      it and the /rosout warning; watch `state` 1.5 s more; print {"refused": {"diagnostic":
      ..., "rosout": ..., "states_for_it": n, "latched_after": <state a new reader gets>}};
      then call NS/dragline_equilibrium/settle at (H, D, 0) and print {"reply": ...}.
  payload TIMEOUT NS HT DT
      write HT on NS/hoist_tension_measured and DT on NS/drag_tension_measured; wait for the
      `payload_estimate` and print {"estimate": ...}; then write NaN on the hoist topic and DT
      on the drag one, wait for the /rosout warning about it and watch `payload_estimate` 1.5 s
      more: print {"nan": {"rosout": ..., "estimates_after": n, "diagnostic": ...}}.
Exit 0 on success, 2 on a timeout.

Run only inside .ci/netns-run.
"""

import dataclasses
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from cyclone_peer import (  # noqa: E402
    Command_,
    EquilibriumState_,
    Float64_,
    Header_,
    PayloadEstimate_,
    Settle_Request_,
    Settle_Response_,
    TightLine_,
    Time_,
    emit,
    qos,
    wait,
)
from node_record_peer import DiagnosticArray_, Log_  # noqa: E402
from cyclonedds.domain import DomainParticipant  # noqa: E402
from cyclonedds.pub import DataWriter  # noqa: E402
from cyclonedds.sub import DataReader  # noqa: E402
from cyclonedds.topic import Topic  # noqa: E402

NODE = "dragline_equilibrium"


def num(x):
    """JSON has no NaN or infinity: those become null."""
    return x if math.isfinite(x) else None


def fields(value):
    """A message as JSON values, structs as dicts (NaN and infinities as null)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: fields(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [fields(v) for v in value]
    if isinstance(value, float):
        return num(value)
    return value


def state_summary(s):
    return {
        "hoist_length": s.command.hoist_length,
        "drag_length": s.command.drag_length,
        "converged": s.report.converged,
        "load": fields(s.load),
        "segments": [fields(g) for g in s.segments],
    }


def entry(d, name):
    for st in d.status:
        if st.name == name:
            return {"level": st.level, "message": st.message,
                    "values": {kv.key: kv.value for kv in st.values}}
    return None


class Node:
    """Readers of the node's outputs and writers of its inputs."""

    def __init__(self, dp, ns):
        self.dp = dp
        self.ns = ns
        latched = qos(durability_transient_local=True, depth=1)
        self.state = DataReader(dp, Topic(dp, f"rt{ns}/state", EquilibriumState_), qos=latched)
        self.tight = DataReader(dp, Topic(dp, f"rt{ns}/{NODE}/tight_line", TightLine_),
                                qos=latched)
        self.estimate = DataReader(dp, Topic(dp, f"rt{ns}/payload_estimate", PayloadEstimate_),
                                   qos=latched)
        self.diag = DataReader(dp, Topic(dp, "rt/diagnostics", DiagnosticArray_),
                               qos=qos(durability_transient_local=True, depth=10))
        self.rosout = DataReader(dp, Topic(dp, "rt/rosout", Log_),
                                 qos=qos(durability_transient_local=True, depth=1000))
        self.command = DataWriter(dp, Topic(dp, f"rt{ns}/command", Command_), qos=qos())
        self.hoist_t = DataWriter(dp, Topic(dp, f"rt{ns}/hoist_tension_measured", Float64_),
                                  qos=qos())
        self.drag_t = DataWriter(dp, Topic(dp, f"rt{ns}/drag_tension_measured", Float64_),
                                 qos=qos())
        self.last_diag = None
        self.logs = []

    def matched(self, timeout):
        writers = [self.command, self.hoist_t, self.drag_t]
        ok = wait(lambda: all(w.get_publication_matched_status().current_count > 0
                              for w in writers), timeout)
        # Matched here does not mean matched there: give the node a moment to take in our
        # writers' discovery (the tension readers are best effort: an early sample is lost).
        time.sleep(0.5)
        return ok

    def poll_side(self):
        for d in self.diag.take(N=100):
            self.last_diag = d
        for log in self.rosout.take(N=100):
            self.logs.append(log)

    def send_command(self, h, d):
        now = time.time()
        stamp = Time_(int(now), int((now % 1) * 1e9))
        self.command.write(Command_(Header_(stamp, ""), h, d, 0.0))


def mode_commands(dp, timeout, ns, pairs):
    n = Node(dp, ns)
    emit("READY")
    if not n.matched(timeout):
        emit({"error": "the node's command reader never matched"})
        return 2
    for h, d in pairs:
        n.send_command(h, d)
        t0 = time.monotonic()
        state = tight = None
        while time.monotonic() < t0 + timeout and (state is None or tight is None):
            for s in n.state.take(N=10):
                if abs(s.command.drag_length - d) < 1e-9 and abs(s.command.hoist_length - h) < 1e-9:
                    state = s
            for t in n.tight.take(N=10):
                if abs(t.command.drag_length - d) < 1e-9 and abs(t.command.hoist_length - h) < 1e-9:
                    tight = t
            n.poll_side()
            time.sleep(0.005)
        if state is None or tight is None:
            emit({"error": f"no state and tight_line for hoist {h} drag {d}",
                  "state": state is not None, "tight_line": tight is not None})
            return 2
        # The diagnostics sent with the tight line.
        time.sleep(0.2)
        n.poll_side()
        diag = entry(n.last_diag, f"{NODE}: tight line") if n.last_diag else None
        emit({"answer": {"hoist": h, "drag": d, "latency": time.monotonic() - t0,
                         "state": state_summary(state), "tight_line": fields(tight),
                         "diagnostic": diag}})
    return 0


def mode_refused(dp, timeout, ns, h, d):
    n = Node(dp, ns)
    emit("READY")
    if not n.matched(timeout):
        emit({"error": "the node's command reader never matched"})
        return 2
    n.send_command(h, d)
    t0 = time.monotonic()
    diag = log = None
    states_for_it = 0
    while time.monotonic() < t0 + timeout and (diag is None or log is None):
        for s in n.state.take(N=10):
            if abs(s.command.drag_length - d) < 1e-9:
                states_for_it += 1
        n.poll_side()
        if n.last_diag is not None:
            e = entry(n.last_diag, f"{NODE}: command")
            if e is not None and "rated load" in e["message"]:
                diag = e
        for lg in n.logs:
            if "rated load" in lg.msg and log is None:
                log = {"level": lg.level, "msg": lg.msg}
        time.sleep(0.005)
    if diag is None or log is None:
        emit({"error": "no refusal", "diagnostic": diag, "rosout": log})
        return 2
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        for s in n.state.take(N=10):
            if abs(s.command.drag_length - d) < 1e-9:
                states_for_it += 1
        time.sleep(0.01)
    late = DataReader(dp, Topic(dp, f"rt{ns}/state", EquilibriumState_),
                      qos=qos(durability_transient_local=True, depth=1))
    got = []
    wait(lambda: got.extend(late.take(N=10)) or bool(got), timeout)
    emit({"refused": {"diagnostic": diag, "rosout": log, "states_for_it": states_for_it,
                      "latched_after": state_summary(got[-1]) if got else None}})

    service = f"{ns}/{NODE}/settle"
    req_writer = DataWriter(dp, Topic(dp, f"rq{service}Request", Settle_Request_), qos=qos())
    rep_reader = DataReader(dp, Topic(dp, f"rr{service}Reply", Settle_Response_), qos=qos())
    if not wait(lambda: req_writer.get_publication_matched_status().current_count > 0
                and rep_reader.get_subscription_matched_status().current_count > 0, timeout):
        emit({"error": "service not available"})
        return 2
    time.sleep(0.5)
    client_id = req_writer.instance_handle & 0xFFFFFFFFFFFFFFFF
    req_writer.write(Settle_Request_(client_id, 1, h, d, 0.0))
    reply = None
    t0 = time.monotonic()
    while reply is None and time.monotonic() < t0 + timeout:
        for r in rep_reader.take(N=10):
            if r.rmw_client_id == client_id and r.rmw_sequence_number == 1:
                reply = r
        time.sleep(0.005)
    if reply is None:
        emit({"error": "no service reply"})
        return 2
    emit({"reply": {"success": reply.success, "message": reply.message,
                    "load": fields(reply.state.load)}})
    return 0


def mode_payload(dp, timeout, ns, ht, dt):
    n = Node(dp, ns)
    emit("READY")
    if not n.matched(timeout):
        emit({"error": "the node's tension readers never matched"})
        return 2
    # Best effort on the node's side: send the pair again if no estimate comes.
    est = None
    t0 = time.monotonic()
    while est is None and time.monotonic() < t0 + timeout:
        n.hoist_t.write(Float64_(data=ht))
        n.drag_t.write(Float64_(data=dt))
        emit({"sent": [ht, dt]})
        t1 = time.monotonic()
        while est is None and time.monotonic() < t1 + 3.0:
            for e in n.estimate.take(N=10):
                est = e
            time.sleep(0.01)
    if est is None:
        emit({"error": "no payload_estimate"})
        return 2
    emit({"estimate": fields(est)})

    n.poll_side()
    n.logs.clear()
    n.hoist_t.write(Float64_(data=float("nan")))
    n.drag_t.write(Float64_(data=dt))
    t0 = time.monotonic()
    log = None
    after = 0
    while log is None and time.monotonic() < t0 + timeout:
        n.poll_side()
        for lg in n.logs:
            if "payload" in lg.msg and "hoist_tension_measured" in lg.msg:
                log = {"level": lg.level, "msg": lg.msg}
        after += len(n.estimate.take(N=10))
        time.sleep(0.01)
    if log is None:
        emit({"error": "no /rosout warning for the NaN tension"})
        return 2
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        after += len(n.estimate.take(N=10))
        n.poll_side()
        time.sleep(0.01)
    diag = entry(n.last_diag, f"{NODE}: payload") if n.last_diag else None
    emit({"nan": {"rosout": log, "estimates_after": after, "diagnostic": diag}})
    return 0


def main(argv):
    dp = DomainParticipant(int(os.environ.get("ROS_DOMAIN_ID", "") or "0"))
    timeout = float(argv[2])
    ns = argv[3]
    if argv[1] == "commands":
        pairs = [tuple(float(x) for x in p.split(",")) for p in argv[4:]]
        return mode_commands(dp, timeout, ns, pairs)
    if argv[1] == "refused":
        return mode_refused(dp, timeout, ns, float(argv[4]), float(argv[5]))
    if argv[1] == "payload":
        return mode_payload(dp, timeout, ns, float(argv[4]), float(argv[5]))
    print(f"unknown mode {argv[1]}", file=sys.stderr)
    return 64


if __name__ == "__main__":
    sys.exit(main(sys.argv))
