#!/usr/bin/env python3
"""One hanging line, three tools: MoorPy, MoorDyn and `dragline settle`, timed in one run.

The line is config/hanging-line.yaml: 3.5 m unstretched, EA 89 kN, 0.0675 kg/m, from
A = (0, 0, 0) to B = (3, 0, 1) m, in air (g = 9.80665 m/s^2); 20 beads for dragline, 20
segments for MoorDyn. For each tool the script prints the wall time per equilibrium (median of
several runs) and both end tensions against Irvine's elastic catenary, solved here by Newton's
method on its two equations (independently of the Rust code's src/catenary.rs).

The end tension is the support load at each end, the magnitude of the force the line puts on
its fixed point: MoorPy's end forces; for MoorDyn the net force on each end node (its end
segment's tension plus the half segment's weight, which the fixed point balances); for dragline
the machine point's pull plus the half element's weight that the point carries.

    pip install moorpy moordyn          # in a venv; a missing package skips its row
    cargo build --release --bin dragline
    python3 benches/peers/hanging_line.py

Environment: DRAGLINE_BIN (default target/release/dragline), RUNS (timed runs of the fast
tools, default 21), MOORDYN_RUNS (default 3), MOORDYN_THRESH (its threshIC, default 1e-6).
"""

import contextlib
import importlib.metadata
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
RIG = REPO / "config" / "hanging-line.yaml"

# The line of config/hanging-line.yaml (checked against dragline's own output below).
A_M = (0.0, 0.0, 0.0)
B_M = (3.0, 0.0, 1.0)
L0_M = 3.5
EA_N = 89000.0
MASS_PER_LENGTH_KG_M = 0.0675
G_M_S2 = 9.80665
BEADS = 20
W_N_M = MASS_PER_LENGTH_KG_M * G_M_S2
SPAN_M = math.hypot(B_M[0] - A_M[0], B_M[1] - A_M[1])
RISE_M = B_M[2] - A_M[2]

RUNS = int(os.environ.get("RUNS", "21"))
MOORDYN_RUNS = int(os.environ.get("MOORDYN_RUNS", "3"))
MOORDYN_THRESH = float(os.environ.get("MOORDYN_THRESH", "1e-6"))


def irvine_residual(h, v):
    """Irvine's two geometric equations at horizontal tension h and vertical tension v at B (N):
    the span and rise they give minus the line's (m)."""
    weight = W_N_M * L0_M
    va = v - weight  # vertical tension component at A (negative: A pulls down on the line)
    x = h * L0_M / EA_N + h / W_N_M * (math.asinh(v / h) - math.asinh(va / h))
    z = (v * v - va * va) / (2.0 * W_N_M * EA_N) + h / W_N_M * (
        math.hypot(1.0, v / h) - math.hypot(1.0, va / h)
    )
    return x - SPAN_M, z - RISE_M


def irvine():
    """(H, T_A, T_B) of Irvine's elastic catenary (N), by damped Newton with a finite-difference
    Jacobian from a parabolic guess."""
    chord = math.hypot(SPAN_M, RISE_M)
    sag = math.sqrt(max(3.0 * chord * (L0_M - chord) / 8.0, 1e-6))
    h = W_N_M * SPAN_M * SPAN_M / (8.0 * sag)
    v = W_N_M * L0_M / 2.0 + h * RISE_M / SPAN_M
    for _ in range(100):
        fx, fz = irvine_residual(h, v)
        if math.hypot(fx, fz) < 1e-14:
            break
        dh, dv = 1e-7 * h, 1e-7 * max(abs(v), h)
        a11, a21 = [(f - f0) / dh for f, f0 in zip(irvine_residual(h + dh, v), (fx, fz))]
        a12, a22 = [(f - f0) / dv for f, f0 in zip(irvine_residual(h, v + dv), (fx, fz))]
        det = a11 * a22 - a12 * a21
        step_h = (a22 * fx - a12 * fz) / det
        step_v = (a11 * fz - a21 * fx) / det
        t = 1.0
        while h - t * step_h <= 0.0:
            t *= 0.5
        h, v = h - t * step_h, v - t * step_v
    else:
        raise RuntimeError("Irvine's equations did not converge")
    weight = W_N_M * L0_M
    return h, math.hypot(h, v - weight), math.hypot(h, v)


def version(package):
    """The installed version of `package`, or `?`."""
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return "?"


@contextlib.contextmanager
def captured_fds(sink):
    """Send what C code writes to stdout and stderr (file descriptors 1 and 2) to `sink`."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


def median_time(fn, runs):
    """Median wall time of `runs` calls of fn (s), and the last call's result."""
    times, result = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), result


def moorpy_row():
    try:
        from moorpy.Catenary import catenary
    except ImportError as e:
        return None, f"moorpy not installed ({e}): pip install moorpy"

    def solve():
        # CB < 0: no seabed contact, the seabed 100 m below A (the line may hang below A).
        fah, fav, fbh, fbv, _info = catenary(SPAN_M, RISE_M, L0_M, EA_N, W_N_M, CB=-100.0)
        return math.hypot(fah, fav), math.hypot(fbh, fbv)

    t, (ta, tb) = median_time(solve, RUNS)
    return {
        "tool": f"MoorPy {version('moorpy')}",
        "how": "analytic catenary (moorpy.Catenary.catenary)",
        "runs": RUNS,
        "wall_s": t,
        "ta": ta,
        "tb": tb,
        "note": "",
    }, None


MOORDYN_INPUT = """--------------------- MoorDyn Input File ------------------------------------
A hanging line between two fixed points (the case of config/hanging-line.yaml)
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam     Mass/m    EA      BA/-zeta   EI    Cd    Ca    CdAx   CaAx
(name)     (m)      (kg/m)    (N)     (N-s/-)    (N-m^2) (-) (-)   (-)    (-)
line       1e-6     {m}    {ea}   -1.0       0.0   0.0   0.0   0.0    0.0
---------------------- POINTS --------------------------------
ID  Attachment  X      Y      Z      Mass  Volume  CdA  Ca
(#)  (-)        (m)    (m)    (m)    (kg)  (m^3)   (m^2) (-)
1   Fixed       {ax}   {ay}   {az}   0     0       0    0
2   Fixed       {bx}   {by}   {bz}   0     0       0    0
---------------------- LINES --------------------------------------
ID   LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    line      1        2        {l0}      {n}      -
---------------------- OPTIONS -----------------------------------------
{g}      g           gravity (m/s^2)
1e-9     WtrDnsty    water density (kg/m^3): practically in air
100      WtrDpth     water depth (m), far below the line
0        ICgenDynamic  0: the stationary solver for the initial conditions
120      TmaxIC      longest time of the initial-condition solve (s)
{thresh}  threshIC   convergence threshold of the initial-condition solve
0.0001   dtM         time step (s)
------------------------- need this line -------------------------------------
"""


def moordyn_row():
    try:
        import moordyn
    except ImportError as e:
        return None, f"moordyn not installed ({e}): pip install moordyn"
    # The line is moved 10 m down (all below the water line, z = 0); tensions do not change.
    down = 10.0
    text = MOORDYN_INPUT.format(
        m=MASS_PER_LENGTH_KG_M,
        ea=EA_N,
        ax=A_M[0], ay=A_M[1], az=A_M[2] - down,
        bx=B_M[0], by=B_M[1], bz=B_M[2] - down,
        l0=L0_M,
        n=BEADS,
        g=G_M_S2,
        thresh=MOORDYN_THRESH,
    )
    with tempfile.TemporaryDirectory(prefix="moordyn-") as tmp:
        path = Path(tmp) / "hanging_line.dat"
        path.write_text(text)
        log = Path(tmp) / "console.txt"
        times, codes, result = [], [], None
        with open(log, "w") as sink:
            for _ in range(MOORDYN_RUNS):
                with captured_fds(sink):
                    system = moordyn.Create(str(path))
                    t0 = time.perf_counter()
                    code = moordyn.Init(system, [], [])
                    times.append(time.perf_counter() - t0)
                codes.append(code)
                line = moordyn.GetLine(system, 1)
                ends = (0, moordyn.GetLineN(line))
                forces = [moordyn.GetLineNodeForce(line, i) for i in ends]
                result = [math.sqrt(sum(f * f for f in fp)) for fp in forces]
                with captured_fds(sink):
                    moordyn.Close(system)
        # What the solver said of its convergence (the last such line of the last run).
        said = [s.strip() for s in log.read_text().splitlines() if "error after" in s]
    note = f"Init returned {sorted(set(codes))} (0 = success)"
    if said:
        note += f"; it printed `{said[-1]}`"
    return {
        "tool": f"MoorDyn {version('moordyn')}",
        "how": f"stationary initial-condition solver (Init), {BEADS} segments, "
               f"threshIC {MOORDYN_THRESH:g}",
        "runs": MOORDYN_RUNS,
        "wall_s": statistics.median(times),
        "ta": result[0],
        "tb": result[1],
        "note": note,
    }, None


def dragline_tensions(doc):
    """Both support loads from `dragline settle --json` (N), after checking it ran our line."""
    pose = doc["equilibrium"]["pose"]
    seg = pose["segments"][0]
    machine = pose["machine"]
    positions = [tuple(m["position_m"]) for m in machine]
    if positions != [A_M, B_M] or abs(seg["unstretched_length_m"] - L0_M) > 1e-12:
        raise RuntimeError(f"{RIG} is not the line this script describes: {positions}")
    half = 0.5 * W_N_M * L0_M / (BEADS + 1)
    out = []
    for m in machine:
        fx, fy, fz = m["force_n"]
        out.append(math.sqrt(fx * fx + fy * fy + (fz - half) ** 2))
    return out


def dragline_rows():
    exe = Path(os.environ.get("DRAGLINE_BIN", REPO / "target" / "release" / "dragline"))
    if not exe.is_file():
        return [], f"{exe} not found: cargo build --release --bin dragline (or set DRAGLINE_BIN)"
    cmd = [str(exe), "settle", "--rig", str(RIG), "--method", "static", "--json"]
    docs = []

    def run():
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
        docs.append(json.loads(p.stdout))
        return docs[-1]

    t, doc = median_time(run, RUNS)
    ta, tb = dragline_tensions(doc)
    report = doc["equilibrium"]["report"]
    its = report.get("static_iterations")
    rows = [{
        "tool": "dragline settle (process)",
        "how": f"--method static --json, {BEADS} beads, {its} Newton/LM iterations, certified",
        "runs": RUNS,
        "wall_s": t,
        "ta": ta,
        "tb": tb,
        "note": f"status {doc['status']}",
    }]
    if "wall_time_s" in report:
        inner = statistics.median(d["equilibrium"]["report"]["wall_time_s"] for d in docs)
        rows.append({**rows[0], "tool": "dragline library (in process)",
                     "how": "the settle's own wall time (report.wall_time_s)", "wall_s": inner})
    return rows, None


def fmt_time(s):
    return f"{s * 1e3:.3f} ms" if s < 1.0 else f"{s:.2f} s"


def main():
    h, ta, tb = irvine()
    print(f"# Hanging line: {L0_M} m, EA {EA_N:g} N, {MASS_PER_LENGTH_KG_M} kg/m, "
          f"A {A_M} m, B {B_M} m, g {G_M_S2} m/s^2")
    print(f"Irvine's elastic catenary (Newton, this script): H {h:.9f} N, "
          f"T_A {ta:.9f} N, T_B {tb:.9f} N\n")
    rows, skipped = [], []
    for make in (moorpy_row, moordyn_row):
        try:
            row, why = make()
        except Exception as e:  # a peer that fails is reported, not fatal
            row, why = None, f"{make.__name__}: {type(e).__name__}: {e}"
        if row:
            rows.append(row)
        else:
            skipped.append(why)
    try:
        more, why = dragline_rows()
    except Exception as e:
        more, why = [], f"dragline: {type(e).__name__}: {e}"
    rows += more
    if why:
        skipped.append(why)
    print("| tool | how | runs | wall per equilibrium (median) | T_A (N) | T_A rel. error "
          "| T_B (N) | T_B rel. error | note |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        ea, eb = (r["ta"] - ta) / ta, (r["tb"] - tb) / tb
        print(f"| {r['tool']} | {r['how']} | {r['runs']} | {fmt_time(r['wall_s'])} "
              f"| {r['ta']:.6f} | {ea:+.2e} | {r['tb']:.6f} | {eb:+.2e} | {r['note']} |")
    for s in skipped:
        print(f"\nskipped: {s}")
    return 0 if rows else 1


if __name__ == "__main__":
    sys.exit(main())
