#!/usr/bin/env python3
"""Command -> answer latency of the real node as an Eclipse Cyclone DDS peer sees it.

The node (`dragline node`, the release binary) runs as its own process with its defaults: the
static engine and recording on, to a bag directory under a temporary directory that is removed
afterwards. This script is a Cyclone DDS participant on the same domain, speaking the node's
ROS 2 wire format (types and QoS from tests/python/cyclone_peer.py):

1. it joins late and waits for the latched, converged startup `state`;
2. it publishes the hoist length once (26.25 ft on `/dragline/hoist_length_cmd`) and waits for
   its answer;
3. it alternates the drag length between 14.6 ft and 14.1 ft on `/dragline/drag_length_cmd`
   (`std_msgs/Float64`, reliable, volatile, as `ros2 topic pub` sends it), one command in
   flight: the next is written once both answers to the last have arrived and `--gap` seconds
   have passed. For each command it times, from just before the write:
   - `state`: the arrival of the converged `/dragline/state` whose command is the one written;
   - `carry_angle`: the arrival of the first `/dragline/carry_angle` sample after the write
     (the node publishes it just before `state`, so it is the latched carry angle answering
     this command; its value is checked against the state's).
   Arrivals are taken as a Cyclone WaitSet on both readers wakes, not by polling.

Printed: median, p90 and p99 (nearest rank) of both latencies, the node's own engine time
(`state.report.wall_time`) and the rest (`state` latency - engine time), the issue's target
(median <= 10 ms, p99 <= 30 ms, recording on), the bag's size and the machine's load. `--json`
prints one JSON object with the same figures instead (for docs/results.sh).

    PATH=.ci/venv/bin:$PATH .ci/netns-run python3 benches/peers/cyclone_latency.py [--quick]

Options: `-n N` samples (default 200, or CYCLONE_LATENCY_RUNS), `--quick` (20), `--warmup W`
(5, at least 1), `--gap S` (0.1 s from an answer to the next command), `--json`, `-v` (each
command's figures on stderr). Environment: DRAGLINE_BIN (default target/release/dragline of
this repository), ROS_DOMAIN_ID (default 94).

Run only inside .ci/netns-run: it refuses to open DDS when /proc/net/dev lists an interface
other than `lo`.
"""

import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tests", "python"))

FT = 0.3048
HOIST_FT = 26.25
DRAG_FT = (14.6, 14.1)
DEFAULT_DOMAIN = 94
TARGET_MEDIAN_MS = 10.0
TARGET_P99_MS = 30.0
NS = "/dragline"


def interfaces():
    """Interfaces of this process's network namespace (/proc/net/dev is per namespace)."""
    with open("/proc/net/dev") as f:
        return [line.split(":", 1)[0].strip() for line in f.readlines()[2:] if ":" in line]


def percentile(values, p):
    """Nearest rank, as benches/node_latency.rs: with few samples p99 is the largest."""
    s = sorted(values)
    if not s:
        return math.nan
    rank = max(1, math.ceil(p / 100.0 * len(s)))
    return s[min(rank, len(s)) - 1]


def figures(values_s):
    """Median, p90, p99, min and max of `values_s` (seconds), in ms."""
    return {
        "median": percentile(values_s, 50) * 1e3,
        "p90": percentile(values_s, 90) * 1e3,
        "p99": percentile(values_s, 99) * 1e3,
        "min": min(values_s) * 1e3,
        "max": max(values_s) * 1e3,
    }


def load_average():
    with open("/proc/loadavg") as f:
        return [float(x) for x in f.read().split()[:3]]


def log(*args):
    print("cyclone_latency:", *args, file=sys.stderr, flush=True)


class Node:
    """The node binary in a child process on `domain`, recording to `bag_dir`; stderr kept."""

    def __init__(self, binary, domain, workdir, bag_dir):
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
        env.pop("RUST_LOG", None)
        self.proc = subprocess.Popen(
            [binary, "node", "--ros-args", "-p", f"bag_directory:={bag_dir}"],
            cwd=workdir, env=env, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        self.lines = []
        self._reader = threading.Thread(target=self._collect, daemon=True)
        self._reader.start()

    def _collect(self):
        for line in self.proc.stderr:
            self.lines.append(line.rstrip("\n"))

    def tail(self, n=15):
        return "\n".join(self.lines[-n:])

    def stop(self):
        """SIGINT (a clean shutdown that finishes the bag), then SIGKILL after 10 s."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(2)
        return self.proc.returncode


class Peer:
    """The Cyclone DDS side: state and carry_angle readers behind one WaitSet, command writers."""

    def __init__(self, domain):
        from cyclone_peer import EquilibriumState_, Float64_, qos
        from cyclonedds.core import InstanceState, ReadCondition, SampleState, ViewState, WaitSet
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.pub import DataWriter
        from cyclonedds.sub import DataReader
        from cyclonedds.topic import Topic

        self.Float64_ = Float64_
        self.dp = DomainParticipant(domain)
        # As `ros2 topic echo` of a latched topic: transient local, keep last 1.
        latched = qos(durability_transient_local=True, depth=1)
        self.state = DataReader(self.dp, Topic(self.dp, f"rt{NS}/state", EquilibriumState_), qos=latched)
        self.carry = DataReader(self.dp, Topic(self.dp, f"rt{NS}/carry_angle", Float64_), qos=latched)
        self.hoist_cmd = DataWriter(self.dp, Topic(self.dp, f"rt{NS}/hoist_length_cmd", Float64_), qos=qos())
        self.drag_cmd = DataWriter(self.dp, Topic(self.dp, f"rt{NS}/drag_length_cmd", Float64_), qos=qos())
        mask = SampleState.NotRead | ViewState.Any | InstanceState.Any
        self.waitset = WaitSet(self.dp)
        # Keep the conditions referenced: the WaitSet holds them only by handle.
        self.conditions = [ReadCondition(self.state, mask), ReadCondition(self.carry, mask)]
        for c in self.conditions:
            self.waitset.attach(c)

    def take(self, timeout_s):
        """Waits up to `timeout_s` for data; (arrival time, states, carry samples)."""
        self.waitset.wait(max(1, int(timeout_s * 1e9)))
        now = time.perf_counter()
        return now, self.state.take(N=100), self.carry.take(N=100)

    def drain(self):
        self.state.take(N=100)
        self.carry.take(N=100)

    def matched(self):
        return (self.hoist_cmd.get_publication_matched_status().current_count > 0
                and self.drag_cmd.get_publication_matched_status().current_count > 0)


def wait_state(peer, pred, timeout_s):
    """The first state satisfying `pred` within `timeout_s`, or None."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        _, states, _ = peer.take(min(0.5, end - time.monotonic()))
        for s in states:
            if pred(s):
                return s
    return None


def one_command(peer, drag_m, timeout_s):
    """Writes `drag_m` and waits for both answers: (state latency, carry latency, state, carry)."""
    peer.drain()
    t0 = time.perf_counter()
    peer.drag_cmd.write(peer.Float64_(data=drag_m))
    state = carry = None
    t_state = t_carry = None
    while state is None or carry is None:
        left = t0 + timeout_s - time.perf_counter()
        if left <= 0:
            raise RuntimeError(f"no answer to drag {drag_m:.5f} m within {timeout_s} s "
                               f"(state {'seen' if state else 'missing'}, "
                               f"carry_angle {'seen' if carry else 'missing'})")
        now, states, carries = peer.take(left)
        if carry is None and carries:
            carry, t_carry = carries[0].data, now
        for s in states:
            if state is None and abs(s.command.drag_length - drag_m) < 1e-9:
                if not s.report.converged:
                    raise RuntimeError(f"drag {drag_m:.5f} m: not converged: {s.report.message}")
                state, t_state = s, now
    return t_state - t0, t_carry - t0, state, carry


def bag_bytes(bag_dir):
    total, files = 0, 0
    for root, _, names in os.walk(bag_dir):
        for n in names:
            total += os.path.getsize(os.path.join(root, n))
            files += n.endswith(".mcap")
    return total, files


def run(args):
    binary = os.environ.get("DRAGLINE_BIN") or os.path.join(REPO, "target", "release", "dragline")
    domain = int(os.environ.get("ROS_DOMAIN_ID", "") or DEFAULT_DOMAIN)
    if not (os.path.isfile(binary) and os.access(binary, os.X_OK)):
        log(f"{binary} is not an executable (cargo build --release --bin dragline, or set DRAGLINE_BIN)")
        return 2
    try:
        import cyclonedds  # noqa: F401
        from importlib.metadata import version
        cyclone_version = version("cyclonedds")
    except ImportError as e:
        log(f"the Cyclone DDS Python binding is missing ({e}); .ci/run installs it into .ci/venv: "
            "put .ci/venv/bin first on PATH")
        return 2

    load_before = load_average()
    with tempfile.TemporaryDirectory(prefix="cyclone_latency.") as work:
        bag_dir = os.path.join(work, "bags")
        node = Node(binary, domain, work, bag_dir)
        try:
            result = measure(args, node, domain)
        except RuntimeError as e:
            log(f"{e}\nthe node's log:\n{node.tail()}")
            return 1
        finally:
            # Also on Ctrl-C: the node never outlives the script.
            code = node.stop()
        size, files = bag_bytes(bag_dir)
    # "bag finished: N written, N flushed, 0 dropped (...), queue 0/10000 logger=..."
    finished = [line.split("bag finished: ", 1)[1].split(" logger=")[0]
                for line in node.lines if "bag finished: " in line]
    result.update({
        "cyclonedds": cyclone_version,
        "domain": domain,
        "bag_bytes": size,
        "bag_files": files,
        "bag_finished": finished[-1] if finished else None,
        "node_exit": code,
        "load_before": load_before,
        "load_after": load_average(),
        "cores": os.cpu_count(),
    })
    if args.json:
        print(json.dumps(result), flush=True)
    else:
        report(result)
    if files == 0 or code != 0:
        log(f"the node exited with {code} and left {files} bag file(s); its log:\n{node.tail()}")
        return 1
    return 0


def measure(args, node, domain):
    peer = Peer(domain)

    # 1. The latched startup answer (the node's startup settle: hoist 26.25 ft, drag 15.1 ft).
    if wait_state(peer, lambda s: s.report.converged, 60) is None:
        raise RuntimeError("no converged startup state within 60 s")
    end = time.monotonic() + 10
    while not peer.matched():
        if time.monotonic() > end:
            raise RuntimeError("the node's command readers did not match within 10 s")
        time.sleep(0.02)
    # Matched here does not mean matched there: give the node time to take in our writers.
    time.sleep(0.5)

    # 2. The hoist length, once.
    hoist = HOIST_FT * FT
    peer.drain()
    peer.hoist_cmd.write(peer.Float64_(data=hoist))
    if wait_state(peer, lambda s: abs(s.command.hoist_length - hoist) < 1e-9 and s.report.converged, 10) is None:
        raise RuntimeError("no converged answer to the hoist command within 10 s")
    time.sleep(args.gap)

    # 3. The drag steps.
    lat_state, lat_carry, engine = [], [], []
    by_step = {d: ([], []) for d in DRAG_FT}  # per target: state latencies, engine times
    for i in range(args.warmup + args.samples):
        drag = DRAG_FT[i % 2] * FT
        dt_state, dt_carry, state, carry = one_command(peer, drag, 10.0)
        if abs(carry - state.carry_angle) > 1e-12:
            raise RuntimeError(f"carry_angle {carry} disagrees with the state's {state.carry_angle}")
        if abs(state.command.hoist_length - hoist) > 1e-9:
            raise RuntimeError(f"the hoist length moved: {state.command.hoist_length}")
        warm = i < args.warmup
        if not warm:
            lat_state.append(dt_state)
            lat_carry.append(dt_carry)
            engine.append(state.report.wall_time)
            by_step[DRAG_FT[i % 2]][0].append(dt_state)
            by_step[DRAG_FT[i % 2]][1].append(state.report.wall_time)
        if args.verbose:
            log(f"{'warm-up' if warm else 'sample'} {i:>4} drag {DRAG_FT[i % 2]:.1f} ft   "
                f"state {dt_state * 1e3:7.2f} ms   carry_angle {dt_carry * 1e3:7.2f} ms   "
                f"engine {state.report.wall_time * 1e3:6.2f} ms")
        time.sleep(args.gap)

    st = figures(lat_state)
    return {
        "samples": len(lat_state),
        "warmup": args.warmup,
        "gap_s": args.gap,
        "engine": "static",
        "recording": True,
        "hoist_ft": HOIST_FT,
        "drag_ft": list(DRAG_FT),
        "state_ms": st,
        "carry_angle_ms": figures(lat_carry),
        "engine_ms": figures(engine),
        "beyond_engine_ms": figures([a - b for a, b in zip(lat_state, engine)]),
        # After the warm-up every 14.6 ft command pays the drag rope out from 14.1 ft and every
        # 14.1 ft one shortens it from 14.6 ft; the static solve's cost differs between them.
        "by_step": {f"{d}": {"samples": len(v[0]),
                             "state_median_ms": percentile(v[0], 50) * 1e3,
                             "engine_median_ms": percentile(v[1], 50) * 1e3}
                    for d, v in by_step.items() if v[0]},
        "target": {
            "median_ms": TARGET_MEDIAN_MS,
            "p99_ms": TARGET_P99_MS,
            "met": st["median"] <= TARGET_MEDIAN_MS and st["p99"] <= TARGET_P99_MS,
        },
    }


def report(r):
    print(f"cyclone_latency: {r['samples']} drag commands ({r['drag_ft'][0]} <-> {r['drag_ft'][1]} ft, "
          f"hoist {r['hoist_ft']} ft) from a Cyclone DDS {r['cyclonedds']} peer on domain {r['domain']}, "
          f"engine {r['engine']}, recording on; one in flight, {r['gap_s']} s between an answer and "
          f"the next command, after {r['warmup']} warm-up commands")
    print()
    rows = [("command -> converged state", r["state_ms"]),
            ("command -> carry_angle", r["carry_angle_ms"]),
            ("node engine (report)", r["engine_ms"]),
            ("state beyond node engine", r["beyond_engine_ms"])]
    for name, f in rows:
        print(f"  {name:<28} median {f['median']:8.2f} ms   p90 {f['p90']:8.2f} ms   "
              f"p99 {f['p99']:8.2f} ms   min {f['min']:8.2f} ms   max {f['max']:8.2f} ms")
    for d, b in r["by_step"].items():
        what = "paying out from" if float(d) == DRAG_FT[0] else "shortening from"
        other = DRAG_FT[1] if float(d) == DRAG_FT[0] else DRAG_FT[0]
        print(f"  to {d} ft ({what} {other} ft, {b['samples']} samples): state median "
              f"{b['state_median_ms']:.2f} ms, engine median {b['engine_median_ms']:.2f} ms")
    print()
    t = r["target"]
    print(f"target (command -> converged state, recording on): median <= {t['median_ms']:g} ms and "
          f"p99 <= {t['p99_ms']:g} ms: {'met' if t['met'] else 'NOT met'}")
    print(f"bag: {r['bag_bytes']} bytes in {r['bag_files']} file(s)"
          + (f"; {r['bag_finished']}" if r["bag_finished"] else ""))
    print(f"load average (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in r['load_before'])} before, "
          f"{' '.join(f'{x:.2f}' for x in r['load_after'])} after, {r['cores']} cores")


def main(argv):
    p = argparse.ArgumentParser(description="Command -> answer latency of the node from a Cyclone DDS peer.")
    env_runs = os.environ.get("CYCLONE_LATENCY_RUNS")
    p.add_argument("-n", "--samples", type=int, default=int(env_runs) if env_runs else None,
                   help="measured commands (default 200, or CYCLONE_LATENCY_RUNS)")
    p.add_argument("--quick", action="store_true", help="20 samples unless -n says otherwise")
    p.add_argument("--warmup", type=int, default=5, help="commands before the measured ones (5)")
    p.add_argument("--gap", type=float, default=0.1, help="seconds from an answer to the next command (0.1)")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    p.add_argument("-v", "--verbose", action="store_true", help="each command's figures on stderr")
    args = p.parse_args(argv[1:])
    if args.samples is None:
        args.samples = 20 if args.quick else 200
    # At least one warm-up command: the first leaves the startup drag length (15.1 ft), so only
    # after it does every 14.6 ft command pay out and every 14.1 ft one shorten.
    if args.samples < 1 or args.warmup < 1 or args.gap < 0:
        p.error("need -n >= 1, --warmup >= 1 and --gap >= 0")

    ifaces = interfaces()
    if ifaces != ["lo"]:
        log(f"not inside a loopback-only network namespace (interfaces: {ifaces}); refusing to open "
            "DDS. Run: .ci/netns-run python3 benches/peers/cyclone_latency.py")
        return 2
    return run(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
