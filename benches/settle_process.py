#!/usr/bin/env python3
"""`dragline settle` as a whole process: wall time from start to exit, against a baseline build.

Runs `dragline settle --hoist 26.25ft --drag 14.6ft --json` (the reference rig, the default
method) RUNS times after WARMUP untimed runs and prints the median wall time of the process
(`time.perf_counter` around `subprocess.run`, output discarded but for the JSON it parses),
the settle's own wall time (`report.wall_time_s`) and its iterations. With `--vs BIN` the two
binaries run in turn, A B A B ..., and the ratio A/B is taken pair by pair, so that a machine
whose speed drifts during the run still gives a meaningful ratio.

    cargo build --release --bin dragline
    python3 benches/settle_process.py [--runs 15] [--warmup 2] [--vs OTHER_BINARY] [--json]

Environment: DRAGLINE_BIN (default target/release/dragline). Exit status 1 if a run fails or
does not converge; the issue's target (30 ms) is reported, not enforced.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ARGS = ["settle", "--hoist", "26.25ft", "--drag", "14.6ft", "--json"]
TARGET_S = 0.030


def one_run(binary):
    """(process wall s, the settle's report) of one run; raises on a failed run."""
    t0 = time.perf_counter()
    out = subprocess.run([binary, *ARGS], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    if out.returncode != 0:
        raise RuntimeError(f"{binary} exited {out.returncode}")
    doc = json.loads(out.stdout)
    report = doc["equilibrium"]["report"]
    if doc.get("status") != "converged" or not report.get("converged"):
        raise RuntimeError(f"{binary}: status {doc.get('status')!r}, not converged")
    return wall, report


def summary(runs):
    walls = [w for w, _ in runs]
    return {
        "runs": len(runs),
        "wall_s": statistics.median(walls),
        "wall_min_s": min(walls),
        "wall_max_s": max(walls),
        "engine_s": statistics.median(r["wall_time_s"] for _, r in runs),
        "iterations": runs[0][1].get("static_iterations"),
        "method": runs[0][1].get("method"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--warmup", type=int, default=2)
    ap.add_argument("--vs", help="a baseline binary, run in turn with this one")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    binary = os.environ.get("DRAGLINE_BIN", str(REPO / "target" / "release" / "dragline"))
    bins = [binary] + ([a.vs] if a.vs else [])
    try:
        for _ in range(a.warmup):
            for b in bins:
                one_run(b)
        timed = {b: [] for b in bins}
        for _ in range(a.runs):
            for b in bins:
                timed[b].append(one_run(b))
    except (OSError, RuntimeError, ValueError, KeyError) as e:
        print(f"settle_process: {e}", file=sys.stderr)
        return 1
    res = {"command": "dragline " + " ".join(ARGS), "target_s": TARGET_S,
           "this": summary(timed[binary])}
    if a.vs:
        res["baseline"] = summary(timed[a.vs])
        res["baseline"]["binary"] = a.vs
        res["ratio"] = statistics.median(
            x[0] / y[0] for x, y in zip(timed[binary], timed[a.vs]))
    res["met"] = res["this"]["wall_s"] <= TARGET_S
    if a.json:
        print(json.dumps(res))
        return 0
    t = res["this"]
    print(f"{res['command']}: median of {t['runs']} runs {t['wall_s'] * 1e3:.1f} ms wall "
          f"(min {t['wall_min_s'] * 1e3:.1f}, max {t['wall_max_s'] * 1e3:.1f}); engine "
          f"{t['engine_s'] * 1e3:.2f} ms, {t['iterations']} iterations ({t['method']})")
    if a.vs:
        b = res["baseline"]
        print(f"baseline {a.vs}: {b['wall_s'] * 1e3:.1f} ms wall, engine "
              f"{b['engine_s'] * 1e3:.2f} ms, {b['iterations']} iterations; "
              f"ratio pair by pair {res['ratio']:.3f}")
    print(f"target {TARGET_S * 1e3:.0f} ms: {'met' if res['met'] else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
