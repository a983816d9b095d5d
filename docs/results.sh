#!/usr/bin/env bash
# Regenerate docs/results.md from the project's benches and examples.
#
#   docs/results.sh [--quick] [--rest-paper-only] [--only NAMES] [--skip NAMES] [--out FILE]
#
# NAMES is a comma-separated list of: settle, statics, tight_line, chart, record, node_latency,
# node_latency_static, cyclone_latency, process, peers, rest_times. Every figure in the page is parsed from the
# output of a command the script ran (criterion's estimates for the criterion benches, the
# printed summary or JSON for the others); the page shows each command exactly as it was run.
# Parts not run are listed in the page as not run.
#
# --quick    criterion's `--quick` mode (stop once the estimate is stable, at most the bench's
#            measurement time), `quick` for the plain-harness benches (fewer runs), `--quick`
#            for the Cyclone DDS peer (20 commands instead of 200), and only the paper's moves
#            for rest_times. Figures from a quick run are noisier.
# --rest-paper-only  rest_times on the paper's moves only (three runs instead of fifteen),
#            without making the benches quick.
#
# The node_latency bench and the Cyclone DDS peer (benches/peers/cyclone_latency.py) open DDS, so
# they run inside `.ci/netns-run` (a loopback-only network namespace, root needed); everything is
# built outside it first, since the namespace has no network. The peer runs the release binary
# (DRAGLINE_BIN if set, else target/release/dragline, built here) with the Python of .ci/venv if
# there is one, else python3, which must import cyclonedds. Needs python3 (to read criterion's
# JSON and write the page).
#
# process (benches/settle_process.py) times `dragline settle` as a whole process; with
# SETTLE_BASELINE_REV=REV set, the build of commit REV runs in turn with it (built once from
# `git archive REV` into $TARGET/baseline/, kept there for the next run). peers
# (benches/peers/hanging_line.py) runs MoorPy and MoorDyn beside dragline on one hanging line,
# with PEERS_PYTHON if set, else .venv-peers/bin/python if there is one, else python3; a tool
# it cannot import is skipped and said so.
set -euo pipefail
cd "$(dirname "$0")/.."

ALL="settle,statics,tight_line,chart,record,node_latency,node_latency_static,cyclone_latency,process,peers,rest_times"
QUICK=0
REST_PAPER_ONLY=0
ONLY="$ALL"
SKIP=""
OUT="docs/results.md"
while [ "$#" -gt 0 ]; do
    case "$1" in
        --quick) QUICK=1 ;;
        --only) ONLY="$2"; shift ;;
        --skip) SKIP="$2"; shift ;;
        --out) OUT="$2"; shift ;;
        --rest-paper-only) REST_PAPER_ONLY=1 ;;
        -h|--help) sed -n '2,31p' "$0"; exit 0 ;;
        *) echo "results.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
    esac
    shift
done
for n in ${ONLY//,/ } ${SKIP//,/ }; do
    case ",$ALL," in *",$n,"*) ;; *) echo "results.sh: unknown part '$n' (one of $ALL)" >&2; exit 2 ;; esac
done
wanted() { case ",$ONLY," in *",$1,"*) case ",$SKIP," in *",$1,"*) return 1 ;; esac; return 0 ;; esac; return 1; }

TARGET="${CARGO_TARGET_DIR:-target}"
LOGS="$(mktemp -d "${TMPDIR:-/tmp}/dragline-results.XXXXXX")"
# The logs are removed once the page is written; kept (and named) if anything fails.
trap 'echo "results.sh: logs kept in $LOGS" >&2' EXIT
touch "$LOGS/start-marker"

# The machine, before anything runs.
{
    echo "date=$(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit=$(git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)"
    if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then echo "dirty=1"; else echo "dirty=0"; fi
    echo "cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "cores=$(nproc)"
    if grep -qw hypervisor /proc/cpuinfo; then echo "vm=1"; else echo "vm=0"; fi
    echo "mem_kib=$(awk '/MemTotal/ {print $2}' /proc/meminfo)"
    echo "load_before=$(cut -d' ' -f1-3 /proc/loadavg)"
    echo "rustc=$(rustc --version)"
    echo "quick=$QUICK"
    echo "rest_paper_only=$REST_PAPER_ONLY"
    echo "all=$ALL"
    echo "only=$ONLY"
    echo "skip=$SKIP"
} >"$LOGS/machine"

CRIT_ARGS=()
PLAIN_ARGS=()
if [ "$QUICK" = 1 ]; then CRIT_ARGS=(-- --quick); PLAIN_ARGS=(-- quick); fi

# Build everything first, outside the namespace (quiet; errors still show).
bench_targets=()
for b in settle statics tight_line chart record node_latency; do
    if wanted "$b" || { [ "$b" = node_latency ] && wanted node_latency_static; }; then
        bench_targets+=(--bench "$b")
    fi
done
if [ "${#bench_targets[@]}" -gt 0 ]; then
    echo "results.sh: building the benches" >&2
    cargo bench --no-run "${bench_targets[@]}" >&2
fi
if { wanted cyclone_latency || wanted process || wanted peers; } && [ -z "${DRAGLINE_BIN:-}" ]; then
    echo "results.sh: building the node" >&2
    cargo build --release --bin dragline >&2
fi
SETTLE_BASELINE_BIN=""
if wanted process && [ -n "${SETTLE_BASELINE_REV:-}" ]; then
    rev=$(git rev-parse --short=7 "$SETTLE_BASELINE_REV^{commit}")
    SETTLE_BASELINE_BIN="$TARGET/baseline/$rev/dragline"
    if [ ! -x "$SETTLE_BASELINE_BIN" ]; then
        echo "results.sh: building the baseline $rev" >&2
        src="$TARGET/baseline/src-$rev"
        rm -rf "$src" && mkdir -p "$src"
        git archive "$rev" | tar -x -C "$src"
        CARGO_TARGET_DIR="$TARGET/baseline/target" cargo build --release --bin dragline \
            --manifest-path "$src/Cargo.toml" >&2
        mkdir -p "$(dirname "$SETTLE_BASELINE_BIN")"
        cp "$TARGET/baseline/target/release/dragline" "$SETTLE_BASELINE_BIN"
        rm -rf "$src"
    fi
fi
if wanted rest_times; then
    echo "results.sh: building the examples" >&2
    cargo build --release --example rest_times >&2
fi

# run NAME ENV... -- CMD...: run CMD (with the environment assignments), log its output, and
# record the command line and its wall time.
run() {
    local name="$1"; shift
    local envs=()
    while [ "$1" != "--" ]; do envs+=("$1"); shift; done
    shift
    local shown="${envs[*]:+${envs[*]} }$*"
    echo "results.sh: $shown" >&2
    echo "$shown" >>"$LOGS/$name.cmd"
    local t0 t1
    t0=$(date +%s.%N)
    if env "${envs[@]}" "$@" >"$LOGS/$name.$(wc -l <"$LOGS/$name.cmd").out" 2>"$LOGS/$name.err"; then
        echo ok >>"$LOGS/$name.status"
    else
        echo "failed ($?)" >>"$LOGS/$name.status"
        tail -5 "$LOGS/$name.err" >&2
    fi
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f\n", b - a }' >>"$LOGS/$name.secs"
}

for b in settle statics tight_line chart; do
    wanted "$b" && run "$b" -- cargo bench --bench "$b" "${CRIT_ARGS[@]}"
done
wanted record && run record -- cargo bench --bench record "${PLAIN_ARGS[@]}"
wanted node_latency && run node_latency -- .ci/netns-run cargo bench --bench node_latency "${PLAIN_ARGS[@]}"
wanted node_latency_static && run node_latency_static NODE_LATENCY_ENGINE=static -- \
    .ci/netns-run cargo bench --bench node_latency "${PLAIN_ARGS[@]}"
if wanted cyclone_latency; then
    peer_py=python3
    [ -x .ci/venv/bin/python3 ] && peer_py=.ci/venv/bin/python3
    peer_args=(--json)
    [ "$QUICK" = 1 ] && peer_args+=(--quick)
    peer_env=()
    [ -n "${DRAGLINE_BIN:-}" ] && peer_env+=("DRAGLINE_BIN=$DRAGLINE_BIN")
    run cyclone_latency "${peer_env[@]}" -- \
        .ci/netns-run "$peer_py" benches/peers/cyclone_latency.py "${peer_args[@]}"
fi
bin_env=()
[ -n "${DRAGLINE_BIN:-}" ] && bin_env+=("DRAGLINE_BIN=$DRAGLINE_BIN")
if wanted process; then
    proc_args=(--json)
    [ "$QUICK" = 1 ] && proc_args+=(--runs 5)
    [ -n "$SETTLE_BASELINE_BIN" ] && proc_args+=(--vs "$SETTLE_BASELINE_BIN")
    run process "${bin_env[@]}" -- python3 benches/settle_process.py "${proc_args[@]}"
fi
if wanted peers; then
    peers_py="${PEERS_PYTHON:-python3}"
    [ -z "${PEERS_PYTHON:-}" ] && [ -x .venv-peers/bin/python ] && peers_py=.venv-peers/bin/python
    peers_env=("${bin_env[@]}")
    [ "$QUICK" = 1 ] && peers_env+=(RUNS=5 MOORDYN_RUNS=1)
    run peers "${peers_env[@]}" -- "$peers_py" benches/peers/hanging_line.py
fi
if wanted rest_times; then
    cases=("PRESET=project" "PRESET=linear" "PRESET=paper")
    if [ "$QUICK" = 0 ] && [ "$REST_PAPER_ONLY" = 0 ]; then
        for p in project linear paper; do
            cases+=("PRESET=$p REVERSE=1" "PRESET=$p HOIST=8.19912" "PRESET=$p HOIST=8.77824" "PRESET=$p HOIST=9.4488")
        done
    fi
    for c in "${cases[@]}"; do
        # shellcheck disable=SC2086
        run rest_times $c -- cargo run --release --quiet --example rest_times
    done
fi

echo "load_after=$(cut -d' ' -f1-3 /proc/loadavg)" >>"$LOGS/machine"
echo "date_after=$(date -u '+%Y-%m-%d %H:%M UTC')" >>"$LOGS/machine"

# Criterion's estimates written by this run (median point estimates, ns).
# (None when no criterion bench ran here yet: find fails on the missing directory.)
{ find "$TARGET/criterion" -path '*/new/benchmark.json' -newer "$LOGS/start-marker" 2>/dev/null || true; } |
    while read -r f; do echo "$f"; done >"$LOGS/criterion-files"

python3 - "$LOGS" "$OUT" <<'PYTHON'
import json, os, re, sys

logs, out = sys.argv[1], sys.argv[2]

def read(path, default=""):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return default

m = dict(l.split("=", 1) for l in read(os.path.join(logs, "machine")).splitlines() if "=" in l)

crit = {}
for f in read(os.path.join(logs, "criterion-files")).splitlines():
    meta = json.load(open(f))
    est = json.load(open(os.path.join(os.path.dirname(f), "estimates.json")))
    crit[meta["full_id"]] = est["median"]["point_estimate"] * 1e-9  # s

def fmt_s(s):
    if s is None:
        return "n/a"
    if s >= 1:
        return f"{s:.3f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3f} ms"
    return f"{s * 1e6:.2f} µs"

def cmds(name):
    return read(os.path.join(logs, name + ".cmd")).splitlines()

def outs(name):
    return [read(os.path.join(logs, f"{name}.{i + 1}.out")) for i in range(len(cmds(name)))]

def status(name):
    return read(os.path.join(logs, name + ".status")).splitlines()

def secs(name):
    return [float(x) for x in read(os.path.join(logs, name + ".secs")).split()]

def ran(name):
    return bool(cmds(name))

def last_json(text):
    """The last line of `text` that starts a JSON object, parsed (None if none, or not JSON)."""
    for l in reversed(text.splitlines()):
        if l.startswith("{"):
            try:
                return json.loads(l)
            except ValueError:
                return None
    return None

def summary_lines(text, pred):
    return [l.rstrip() for l in text.splitlines() if pred(l)]

page = []
w = page.append

cores = int(m.get("cores", "0"))
load_before = [float(x) for x in m.get("load_before", "0 0 0").split()]
load_after = [float(x) for x in m.get("load_after", "0 0 0").split()]
busy = max(load_before[0], load_after[0]) > 0.5 * max(cores, 1)

w("# Measured results")
w("")
w("Generated by `docs/results.sh" + (" --quick" if m.get("quick") == "1" else "") + "`; every figure")
w("below is parsed from the output of the command shown with it. Do not edit this page by hand:")
w("run the script again.")
w("")
w("## The machine")
w("")
kind = "virtual machine" if m.get("vm") == "1" else "machine"
w(f"- {kind}: {m.get('cpu', '?')}, {cores} cores; memory {int(m.get('mem_kib', '0')) / 1048576:.1f} GiB")
w(f"- load average (1, 5, 15 min): {m.get('load_before', '?')} before, {m.get('load_after', '?')} after")
w(f"- date: {m.get('date', '?')} to {m.get('date_after', '?')}; commit `{m.get('commit', '?')}`"
  + (" with uncommitted changes" if m.get("dirty") == "1" else ""))
w(f"- {m.get('rustc', '?')}")
if m.get("quick") == "1":
    w("- quick mode: criterion `--quick`, fewer runs of the plain benches and the Cyclone DDS peer, rest times on the paper's moves only")
if busy:
    w("")
    w(f"The load average shows other work running beside the benches on this {cores}-core {kind}:")
    w("wall times are longer and noisier than on an idle one. Ratios measured within one process")
    w("(the bench's own baseline) are less affected than the absolute times.")
w("")

all_parts = m.get("all", "").split(",")
not_run = [p for p in all_parts if not ran(p)]

def section(name, title):
    """The part's heading, then each command as it was run and its wall time."""
    w(f"## {title}")
    w("")
    for c, st, t in zip(cmds(name), status(name), secs(name)):
        w(f"    {c}")
    tot = sum(secs(name))
    bad = [s for s in status(name) if s != "ok"]
    w("")
    w(f"({len(cmds(name))} run(s), {tot:.0f} s of wall time" + (f"; {len(bad)} FAILED" if bad else "") + ")")
    w("")

# --- settle ---
if ran("settle"):
    section("settle", "The dynamic settle (`benches/settle.rs`)")
    step = crit.get("engine/rk4_step")
    warm = crit.get("engine/warm_settle_0.5ft_drag_step")
    cold = crit.get("engine/cold_settle")
    text = outs("settle")[0]
    sm = re.search(r"steps per settle: warm (\d+) \(([\d.]+) s simulated\), cold (\d+) \(([\d.]+) s simulated\); warm/cold = ([\d.]+)", text)
    w("Reference rig, hoist 26.25 ft, default preset. Criterion medians; the baseline is one RK4 step")
    w("(four derivative evaluations) measured in the same process.")
    w("")
    w("| benchmark | median | RK4 steps taken | median / one step |")
    w("|---|---|---|---|")
    w(f"| one RK4 step | {fmt_s(step)} | 1 | 1 |")
    if sm:
        ws, wsim, cs, csim, ratio = sm.groups()
    else:
        ws = wsim = cs = csim = ratio = None
    def per_step(x):
        return f"{x / step:.0f}" if (x and step) else "n/a"
    w(f"| warm-started settle after a 0.5 ft drag step (14.6 → 14.1 ft) | {fmt_s(warm)} | {ws or 'n/a'} ({wsim or '?'} s simulated) | {per_step(warm)} |")
    w(f"| cold settle from slack (14.1 ft) | {fmt_s(cold)} | {cs or 'n/a'} ({csim or '?'} s simulated) | {per_step(cold)} |")
    w("")
    if sm:
        w(f"Warm / cold in RK4 steps: {ratio}" + (f"; in wall time: {warm / cold:.2f}." if warm and cold else "."))
        w("")

# --- statics ---
if ran("statics"):
    section("statics", "The static solve (`benches/statics.rs`)")
    names = [("statics/warm_shorten_0.5ft", "warm, 14.6 → 14.1 ft"),
             ("statics/warm_pay_out_0.5ft", "warm, 14.1 → 14.6 ft (paid out)"),
             ("statics/unmoved_shorten_0.5ft", "warm, 14.6 → 14.1 ft, guess not moved (`solve`)"),
             ("statics/unmoved_pay_out_0.5ft", "warm, 14.1 → 14.6 ft, guess not moved (`solve`)"),
             ("statics/cold_14.6ft", "cold from slack, 14.6 ft"),
             ("statics/cold_14.1ft", "cold from slack, 14.1 ft"),
             ("statics/polish_settled", "from the settled dynamic state")]
    text = outs("statics")[0]
    iters = {}
    for key, label in zip(["warm 14.6 -> 14.1 ft", "warm 14.1 -> 14.6 ft", "unmoved 14.6 -> 14.1 ft", "unmoved 14.1 -> 14.6 ft", "cold 14.6 ft", "cold 14.1 ft", "polish settled"], names):
        mm = re.search(re.escape(key) + r"\s+[\d.]+ ms\s+(\d+) iterations", text)
        iters[label[0]] = mm.group(1) if mm else "n/a"
    base = crit.get("statics/polish_settled")
    w("Reference rig, hoist 26.25 ft, one thread. Criterion medians; iterations from the bench's")
    w("summary; the baseline is the polish of an already settled state, measured in the same process.")
    w("Warm solves start from the previous equilibrium moved along the solution path")
    w("(`statics::solve_from`, what every command and the node use); the unmoved rows start")
    w("`statics::solve` from the previous equilibrium as it is.")
    w("")
    w("| static solve | median | iterations | median / polish |")
    w("|---|---|---|---|")
    for key, label in names:
        v = crit.get(key)
        w(f"| {label} | {fmt_s(v)} | {iters[key]} | {v / base:.1f} |" if (v and base) else f"| {label} | {fmt_s(v)} | {iters[key]} | n/a |")
    w("")

# --- tight_line ---
if ran("tight_line"):
    section("tight_line", "Rated loads, margins and the payload estimate (`benches/tight_line.rs`)")
    names = [("tight_line/warm_solve", "warm solve, 14.6 → 14.1 ft (baseline)"),
             ("tight_line/assess", "`tight_line::assess` of that equilibrium (every answer carries it)"),
             ("tight_line/margins_hanging", "both margins from it (hanging, hoist 26.25 ft)"),
             ("tight_line/margin_cycle_iii", "drag margin at hoist 26.9 ft, drag 12 ft (near the tight line)"),
             ("tight_line/payload_6kg_cold", "payload estimate of 6 kg at 14.6 ft, cold"),
             ("tight_line/payload_6kg_warm", "the same, warm from the empty rig's equilibrium")]
    base = crit.get("tight_line/warm_solve")
    text = outs("tight_line")[0]
    w("Reference rig, one thread. Criterion medians; the baseline is the warm static solve each is")
    w("built from, measured in the same process. The bench's summary (plain-loop medians):")
    w("")
    w("| what | median | median / warm solve |")
    w("|---|---|---|")
    for key, label in names:
        v = crit.get(key)
        w(f"| {label} | {fmt_s(v)} | {v / base:.2f} |" if (v and base) else f"| {label} | {fmt_s(v)} | n/a |")
    w("")
    summary = text[text.find("tight_line summary"):] if "tight_line summary" in text else ""
    if summary:
        w("```")
        w(summary.strip())
        w("```")
        w("")

# --- chart ---
if ran("chart"):
    section("chart", "The pose chart (`benches/chart.rs`)")
    one = crit.get("chart/three cycles, 51 points, 1 thread(s)")
    two = crit.get("chart/three cycles, 51 points, 2 thread(s)")
    held = crit.get("chart/three cycles, 51 points, 1 thread(s), 0.1 s rest hold")
    quick = crit.get("chart/three cycles, 51 points, 1 thread(s), one-step rest check")
    w("The paper's three cycles (hoist 31, 28.8, 26.9 ft; drag 11 to 15 ft by 0.25 ft; 51 points),")
    w("static method. Criterion medians; the baseline is the chart on one thread with the rig's")
    w("0.1 s real-mass rest hold at every point (the chart's default before the certificate).")
    w("")
    w("| chart | median | baseline / this |")
    w("|---|---|---|")
    vs_held = lambda v: f"{held / v:.1f} |" if held and v else "n/a |"
    w(f"| 1 thread, the rig's 0.1 s rest hold (baseline) | {fmt_s(held)} | 1 |")
    w(f"| 1 thread, rest certificate (the default) | {fmt_s(one)} | " + vs_held(one))
    w(f"| 2 threads, rest certificate (the default) | {fmt_s(two)} | " + vs_held(two))
    w(f"| 1 thread, one-step rest check | {fmt_s(quick)} | " + vs_held(quick))
    w("")
    lines = summary_lines(outs("chart")[0], lambda l: l.startswith("summary:"))
    if lines:
        w("The bench's own summary (alternating runs of both pool sizes):")
        w("")
        w("```")
        page.extend(lines)
        w("```")
        w("")

# --- record ---
if ran("record"):
    section("record", "Recording throughput (`benches/record.rs`)")
    text = outs("record")[0]
    rows = []
    for l in text.splitlines():
        mm = re.match(r"(\S+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)x", l)
        if mm:
            rows.append(mm.groups())
    head = summary_lines(text, lambda l: l.startswith("recording throughput"))
    w("Messages written to a local file, median of the bench's runs" + (f" ({head[0].split('(')[-1].rstrip(')')})" if head else "") + ".")
    w("The baseline is the bare `BagWriter` in the same process; end to end adds the recorder's")
    w("handle, queue and writer thread.")
    w("")
    w("| messages | count | BagWriter msg/s | MB/s | Recorder msg/s | MB/s | Recorder / BagWriter | one `record()` call | payload / file |")
    w("|---|---|---|---|---|---|---|---|---|")
    for name, count, wm, wmb, rm, rmb, ns, ratio in rows:
        w(f"| {name} | {count} | {float(wm):,.0f} | {wmb} | {float(rm):,.0f} | {rmb} | {float(rm) / float(wm):.2f} | {ns} ns | {ratio} |")
    w("")
    w("MB = 10^6 bytes of message payload.")
    w("")

# --- node latency ---
def latency(name, title):
    section(name, title)
    text = outs(name)[0]
    blocks = {}
    cur = None
    for l in text.splitlines():
        if l.endswith(":") and not l.startswith(" "):
            cur = l[:-1]
            blocks[cur] = {}
        mm = re.match(r"\s+(.+?)\s+median\s+([\d.]+) ms\s+p99\s+([\d.]+) ms", l)
        if mm and cur:
            blocks[cur][mm.group(1)] = (float(mm.group(2)), float(mm.group(3)))
    head = summary_lines(text, lambda l: l.startswith("node_latency:"))
    if head:
        h = head[0].replace("node_latency: ", "")
        w(h[:1].upper() + h[1:] + ".")
        w("")
    if blocks:
        w("| node | command → converged state, median | p99 | engine's own settle, median | beyond the engine, median | p99 |")
        w("|---|---|---|---|---|---|")
        # Only the blocks with figures (the node's own startup banner also has `name:` lines).
        for label, b in ((k, v) for k, v in blocks.items() if v):
            lat = b.get("command -> converged state", (float("nan"),) * 2)
            eng = b.get("node engine (report)", (float("nan"),) * 2)
            bey = b.get("beyond node engine", (float("nan"),) * 2)
            w(f"| {label} | {lat[0]:.2f} ms | {lat[1]:.2f} ms | {eng[0]:.2f} ms | {bey[0]:.2f} ms | {bey[1]:.2f} ms |")
        w("")
    lines = summary_lines(text, lambda l: l.startswith("on / off") or l.startswith("recording's share") or l.startswith("bag written"))
    if lines:
        w("The baseline is the `record:=false` node in the same run:")
        w("")
        w("```")
        page.extend(lines)
        w("```")
        w("")
    if not blocks:
        err = summary_lines(read(os.path.join(logs, name + ".err")), lambda l: "SKIPPED" in l or "error" in l.lower())
        w("No figures: the bench printed none" + (f" ({err[0].strip()})" if err else "") + ".")
        w("")

if ran("node_latency"):
    latency("node_latency", "Command to converged state over DDS, dynamic engine (`benches/node_latency.rs`)")
if ran("node_latency_static"):
    latency("node_latency_static", "Command to converged state over DDS, static engine (`benches/node_latency.rs`)")

# --- the Cyclone DDS peer ---
if ran("cyclone_latency"):
    section("cyclone_latency", "Command to answer as a Cyclone DDS peer sees it (`benches/peers/cyclone_latency.py`)")
    r = last_json(outs("cyclone_latency")[0])
    if r:
        w(f"The real node (`dragline node`, engine {r['engine']}, recording on) and an Eclipse Cyclone DDS")
        w(f"{r['cyclonedds']} Python peer on one loopback: hoist {r['hoist_ft']} ft published once, then the drag")
        w(f"length alternated {r['drag_ft'][0]} ↔ {r['drag_ft'][1]} ft, one command in flight, {r['gap_s']} s from an")
        w(f"answer to the next command; {r['samples']} commands measured after {r['warmup']} warm-up ones. Times")
        w("from the peer's write to the arrival of each answer (nearest-rank percentiles); the")
        w("baseline is the node's own engine time, reported in the same `state`.")
        w("")
        w("| | median | p90 | p99 | max |")
        w("|---|---|---|---|---|")
        for key, label in (("state_ms", "command → converged `state`"),
                           ("carry_angle_ms", "command → `carry_angle` sample"),
                           ("engine_ms", "node engine (`state.report.wall_time`)"),
                           ("beyond_engine_ms", "`state` latency − engine time")):
            f = r[key]
            w(f"| {label} | {f['median']:.2f} ms | {f['p90']:.2f} ms | {f['p99']:.2f} ms | {f['max']:.2f} ms |")
        w("")
        # After the warm-up the longer length is always reached by paying the drag rope out.
        longer = str(max(float(d) for d in r["by_step"]))
        steps = "; ".join(f"to {d} ft ({'paying the drag rope out' if d == longer else 'shortening it'}) "
                          f"`state` {b['state_median_ms']:.2f} ms, engine {b['engine_median_ms']:.2f} ms"
                          for d, b in r["by_step"].items())
        w(f"Medians per step: {steps}.")
        w(f"Median `state` latency / median engine time: {r['state_ms']['median'] / r['engine_ms']['median']:.2f}.")
        w("")
        t = r["target"]
        w(f"The target (median ≤ {t['median_ms']:g} ms and p99 ≤ {t['p99_ms']:g} ms, recording on) is "
          + ("met." if t["met"] else "**not met**."))
        w(f"The bag: {r['bag_bytes']:,} bytes in {r['bag_files']} file(s)"
          + (f", {r['bag_finished']}" if r.get("bag_finished") else "") + ".")
        w("")
    else:
        err = summary_lines(read(os.path.join(logs, "cyclone_latency.err")), lambda l: l.startswith("cyclone_latency:"))
        w("No figures: the peer printed none" + (f" ({err[-1].strip()})" if err else "") + ".")
        w("")

# --- dragline settle as a process ---
if ran("process"):
    section("process", "`dragline settle` as a process (`benches/settle_process.py`)")
    r = last_json(outs("process")[0])
    if r:
        w(f"`{r['command']}`, the embedded reference rig.")
        w("Wall time from the process's start to its exit (`time.perf_counter` around")
        w("`subprocess.run`), and the settle's own wall time and iterations from its JSON report.")
        w("With a baseline the two builds run in turn and the ratio is the median of the pairs'")
        w("ratios.")
        w("")
        w("| build | runs | wall, median | min | max | in the engine, median | method, iterations |")
        w("|---|---|---|---|---|---|---|")
        rows = [("this commit", r["this"])]
        if "baseline" in r:
            rows.append((f"baseline `{r['baseline']['binary']}`", r["baseline"]))
        for label, t in rows:
            its = t["iterations"] if t["iterations"] is not None else "RK4"
            w(f"| {label} | {t['runs']} | {fmt_s(t['wall_s'])} | {fmt_s(t['wall_min_s'])} | {fmt_s(t['wall_max_s'])} "
              f"| {fmt_s(t['engine_s'])} | {t['method'] or 'dynamic'}, {its} |")
        w("")
        if "ratio" in r:
            w(f"This commit / baseline, median of the pairs: {r['ratio']:.4f}.")
        w(f"The target ({r['target_s'] * 1e3:.0f} ms) is " + ("met." if r["met"] else "**not met**."))
        w("")
    else:
        w("No figures: the script printed none.")
        w("")

# --- one hanging line beside MoorPy and MoorDyn ---
if ran("peers"):
    section("peers", "One hanging line beside MoorPy and MoorDyn (`benches/peers/hanging_line.py`)")
    text = outs("peers")[0]
    table = [l for l in text.splitlines() if l.startswith("|")]
    w("The line of `config/hanging-line.yaml` solved by each tool in the same run; each end")
    w("tension against Irvine's elastic catenary, solved by the script itself:")
    w("")
    for l in text.splitlines():
        if l.startswith("Irvine"):
            w(f"    {l}")
            w("")
    for l in table:
        w(l)
    w("")
    walls = {}
    for l in table[2:]:
        cells = [c.strip() for c in l.strip("|").split("|")]
        mm = re.match(r"([\d.]+) (ms|s)$", cells[3]) if len(cells) > 3 else None
        if mm:
            walls[cells[0]] = float(mm.group(1)) * (1e-3 if mm.group(2) == "ms" else 1.0)
    moorpy = next((v for k, v in walls.items() if k.startswith("MoorPy")), None)
    lib = walls.get("dragline library (in process)")
    if moorpy and lib:
        w(f"dragline's settle in process / MoorPy's catenary: {lib / moorpy:.2f}.")
    for l in text.splitlines():
        if l.startswith("skipped:"):
            w(f"Skipped: {l[len('skipped:'):].strip()}")
    w("")

# --- rest times ---
if ran("rest_times"):
    w("## Time to rest after the paper's moves (`examples/rest_times.rs`)")
    w("")
    w("Simulated time from the end of each of the paper's four 0.5 ft drag moves (15.1 → 13.1 ft)")
    w("to the accepted rest (§7 of [model.md](model.md)), each move started from its static")
    w("equilibrium; 99 means not at rest within the 10 s hold. Hoist 26.25 ft unless `HOIST` (m)")
    w("says otherwise; `REVERSE=1` runs each move backwards (paying the drag rope out).")
    w("")
    w("| command | worst (s) | each move (s) |")
    w("|---|---|---|")
    worst = {}
    for c, text, st in zip(cmds("rest_times"), outs("rest_times"), status("rest_times")):
        mm = re.search(r"^([\d.]+) \[(.*)\]\s*$", text, re.M)
        if mm and st == "ok":
            each = ", ".join(x.strip().strip('"') for x in mm.group(2).split(","))
            w(f"| `{c}` | {float(mm.group(1)):.2f} | {each} |")
            worst[c] = float(mm.group(1))
        else:
            w(f"| `{c}` | {st} | |")
    w("")
    w("Each row's command (run from the repository root):")
    w("")
    for c in cmds("rest_times"):
        w(f"    {c}")
    w("")
    base = worst.get("PRESET=linear cargo run --release --quiet --example rest_times")
    proj = worst.get("PRESET=project cargo run --release --quiet --example rest_times")
    if base and proj:
        w(f"On the paper's moves the default `project` preset's worst time is {proj / base:.2f} of the")
        w("`linear` preset's (the baseline, run the same way).")
        w("")

w("## Not run")
w("")
if not_run:
    w("These parts of the script were not run for this page: " + ", ".join(f"`{p}`" for p in not_run) + ".")
    w(f"`docs/results.sh --only {','.join(not_run)}` runs them.")
else:
    w("Every part of the script ran.")
if ran("rest_times") and (m.get("quick") == "1" or m.get("rest_paper_only") == "1"):
    w("")
    w("`rest_times` ran on the paper's moves only; the reversed moves and the other hoist lengths")
    w("(`REVERSE=1`, `HOIST=8.19912`, `8.77824`, `9.4488` for each preset) were not run.")
w("")
w("`examples/rates.rs` (a grid search over linear damping rates, a tuning aid) is not part of the")
w("script: it prints a search, not a figure of the program.")

with open(out, "w") as f:
    f.write("\n".join(page).rstrip() + "\n")
print(f"results.sh: wrote {out}", file=sys.stderr)
PYTHON
trap - EXIT
rm -rf "$LOGS"
