"""The Python package against the real command line (tests/python_package.rs runs this with
DRAGLINE_BIN set to the binary cargo built): settle values equal to `dragline settle --json`
to 1e-9, chart columns equal to `dragline chart`'s CSV exactly, errors carrying the command
line's messages, rigs from a file, a mapping and a pickle, and the GIL released while the
engine runs."""

import json
import os
import pickle
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
import yaml

import dragline

BIN = os.environ["DRAGLINE_BIN"]
REFERENCE = os.path.join(os.path.dirname(__file__), "..", "..", "config", "reference-rig.yaml")
#: Agreement with the command line: |a - b| <= TOL * max(1, |b|).
TOL = 1e-9


def cli(*args):
    return subprocess.run([BIN, *args], capture_output=True, text=True, timeout=300)


def test_the_default_method_is_static_as_on_the_command_line():
    r = dragline.settle(8.001, 4.45)
    ref = cli_settle(8.001, 4.45, method=None)
    assert r.report.method == "static" and ref["equilibrium"]["report"]["method"] == "static"
    compare(r.to_dict(), ref["equilibrium"])


def cli_settle(hoist, drag, azimuth=0.0, mass=None, method="static", rig=None):
    a = ["settle", "--hoist", repr(hoist), "--drag", repr(drag), "--azimuth", repr(azimuth)]
    a += (["--method", method] if method else []) + ["--json"]
    if mass is not None:
        a += ["--payload-mass", repr(mass)]
    if rig is not None:
        a += ["--rig", rig]
    out = cli(*a)
    assert out.returncode in (0, 3), out.stderr
    return json.loads(out.stdout)


def compare(py, ref, path="equilibrium"):
    """Every number within TOL, every other value equal; wall times skipped."""
    if isinstance(ref, dict):
        assert set(py) == set(ref), path
        for k in ref:
            if k != "wall_time_s":
                compare(py[k], ref[k], f"{path}.{k}")
    elif isinstance(ref, list):
        assert len(py) == len(ref), path
        for i, (a, b) in enumerate(zip(py, ref)):
            compare(a, b, f"{path}[{i}]")
    elif isinstance(ref, float) and not isinstance(ref, bool):
        assert abs(py - ref) <= TOL * max(1.0, abs(ref)), f"{path}: {py} != {ref}"
    else:
        assert py == ref, f"{path}: {py!r} != {ref!r}"


@pytest.mark.parametrize(
    "hoist, drag, azimuth, mass",
    [(8.001, 4.45, 0.0, None), (8.5, 3.9, 0.7, 12.5), (9.4488, 3.3528, -0.3, 5.0)],
)
def test_static_settle_equals_the_command_line(hoist, drag, azimuth, mass):
    r = dragline.settle(hoist, drag, azimuth, mass, method="static")
    ref = cli_settle(hoist, drag, azimuth, mass)
    assert r.status == ref["status"] == "converged"
    compare(r.to_dict(), ref["equilibrium"])
    assert r.carry_angle_deg == ref["equilibrium"]["pose"]["carry_angle_deg"]
    assert list(r.segments) == dragline.load_rig().segment_names
    assert r.report.certificate is not None and r.report.certificate.positive_definite
    # Plain data: frozen dataclasses of floats and tuples.
    assert isinstance(r.bucket.cg_m, tuple) and isinstance(r.tensions_n["hoist_rope"], float)
    with pytest.raises(Exception):
        r.carry_angle_deg = 0.0


def test_dynamic_settle_equals_the_command_line():
    r = dragline.settle(8.001, 4.45, method="dynamic")
    ref = cli_settle(8.001, 4.45, method="dynamic")
    assert r.report.method == "dynamic" and r.report.steps > 10_000
    compare(r.to_dict(), ref["equilibrium"])


def cli_error(*args):
    out = cli("settle", *args)
    assert out.returncode == 2, out.stdout
    line = out.stderr.strip().splitlines()[-1]
    assert line.startswith("error: --"), line
    return line[len("error: --"):]


@pytest.mark.parametrize(
    "kwargs, flags, name",
    [
        ({"hoist": 26.25, "drag": 4.45}, ["--hoist", "26.25", "--drag", "4.45"], "hoist"),
        ({"hoist": 8.0, "drag": float("nan")}, ["--hoist", "8", "--drag", "NaN"], "drag"),
        ({"hoist": 8.0, "drag": -1.0}, ["--hoist", "8", "--drag=-1"], "drag"),
        ({"hoist": 8.0, "drag": 4.4, "azimuth": 15.0},
         ["--hoist", "8", "--drag", "4.4", "--azimuth", "15"], "azimuth"),
    ],
)
def test_a_refused_value_raises_the_command_lines_message(kwargs, flags, name):
    with pytest.raises(dragline.InputError) as e:
        dragline.settle(**kwargs)
    cli_text = cli_error(*flags)
    # The command line names its flag (`--drag`), Python its argument (`drag`); the value,
    # the limit and the advice are the same words.
    assert str(e.value).split(" ", 2)[2] == cli_text.split(" ", 2)[2]
    assert str(e.value).startswith(name + " ")
    assert e.value.field == name
    lo, hi = e.value.limit
    assert lo < hi and e.value.unit in ("m", "rad")
    assert isinstance(e.value, ValueError)


def test_payload_and_budget_errors_name_the_value_and_limit():
    with pytest.raises(dragline.InputError) as e:
        dragline.settle(8.0, 4.4, payload=50.0)
    assert str(e.value) == "payload mass 50 is outside [0, 20] kg"
    assert (e.value.value, list(e.value.limit), e.value.unit) == (50.0, [0.0, 20.0], "kg")
    with pytest.raises(dragline.InputError, match=r"max_wall 0 s is outside \[0.1, 3600\] s"):
        dragline.settle(8.0, 4.4, max_wall=0.0)
    with pytest.raises(dragline.InputError, match="'fast': must be 'static' or 'dynamic'"):
        dragline.settle(8.0, 4.4, method="fast")
    with pytest.raises(dragline.InputError, match="no artificial-load preset named `x`"):
        dragline.settle(8.0, 4.4, preset="x")


def test_past_a_rating_raises_unless_warned_and_reports_its_loads():
    with pytest.raises(dragline.OverRatingError) as e:
        dragline.settle(8.19912, 3.3528)
    ref = cli("settle", "--hoist", "8.19912", "--drag", "3.3528")
    assert ref.returncode == 3
    assert str(e.value) in ref.stderr and "hoist_rope would carry" in str(e.value)
    r = dragline.settle(8.19912, 3.3528, over_rating="warn")
    assert r.status == "over_rating"
    t = r.to_dict()["tight_line"]
    assert t["highest_ratio"]["segment"] == "hoist_rope" and t["highest_ratio"]["ratio"] > 1
    assert t["tight"] and t["load_factor"] > 40
    ok = dragline.settle(8.001, 4.45).to_dict()["tight_line"]
    assert not ok["tight"] and ok["highest_ratio"]["ratio"] < 1


def test_unreachable_and_not_converged_raise_with_the_result():
    with pytest.raises(dragline.UnreachableError) as e:
        dragline.settle(10.4, 6.1, method="static")
    ref = cli("settle", "--hoist", "10.4", "--drag", "6.1", "--method", "static")
    assert ref.returncode == 3
    assert str(e.value) in ref.stderr
    assert e.value.result.status == "unreachable"
    with pytest.raises(dragline.NotConvergedError) as e:
        dragline.settle(8.001, 4.45, method="dynamic", max_wall=0.1)
    r = e.value.result
    assert r.status == "not_converged" and r.report.outcome == "over_budget"
    assert not r.report.converged and "raise max_wall" in str(e.value)
    assert "try method='static'" in str(e.value)


def test_rigs_from_a_file_a_mapping_and_a_pickle_settle_alike():
    with open(REFERENCE) as f:
        mapping = yaml.safe_load(f)
    base = dragline.settle(8.5, 4.0, method="static")
    for rig in (REFERENCE, mapping, pickle.loads(pickle.dumps(dragline.load_rig(REFERENCE)))):
        r = dragline.settle(8.5, 4.0, method="static", rig=rig)
        assert r.to_dict()["pose"] == base.to_dict()["pose"]
    # The CLI on the file gives the same too.
    compare(base.to_dict(), cli_settle(8.5, 4.0, rig=REFERENCE)["equilibrium"])


def test_a_bad_rig_raises_naming_the_source_and_field():
    with open(REFERENCE) as f:
        mapping = yaml.safe_load(f)
    mapping["gravity"] = 32.174
    with pytest.raises(dragline.RigError) as e:
        dragline.load_rig(mapping)
    assert str(e.value).startswith("rig mapping: ")
    assert "gravity" in str(e.value) and "32.174" in str(e.value)
    with pytest.raises(dragline.RigError) as e:
        dragline.load_rig("/nonexistent/rig.yaml")
    cli_text = cli_error("--hoist", "8", "--drag", "4", "--rig", "/nonexistent/rig.yaml")
    assert cli_text == "rig " + str(e.value)


def read_csv(path):
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_columns_equal_csv(cols, csv_path, names=None):
    """Every cell of the CLI's CSV equals the Python column: numbers exactly (both are the
    shortest text of the same f64), flags as 0/1, text as is."""
    head, rows = read_csv(csv_path)
    assert list(names if names is not None else cols) == head
    for j, name in enumerate(head):
        col = cols[name]
        cells = [r[j] for r in rows]
        assert len(col) == len(cells), name
        if col.dtype == bool:
            assert [str(int(v)) for v in col] == cells, name
        elif col.dtype == object:
            assert list(col) == cells, name
        else:
            assert [float(c) for c in cells] == [float(v) for v in col], name


def test_chart_equals_the_command_lines_csv(tmp_path):
    hoist = [9.4488, 8.77824, 8.19912]
    drag = [3.3528 + 0.0762 * k for k in range(6)]
    out = cli(
        "chart", "--hoist", ",".join(map(repr, hoist)), "--drag", ",".join(map(repr, drag)),
        "--azimuth", "0.4", "--payload-mass", "7.5", "--out", str(tmp_path),
    )
    assert out.returncode == 0, out.stderr
    frame = dragline.chart(hoist, drag, 0.4, 7.5, threads=2)
    arrays = dragline.chart(hoist, drag, 0.4, 7.5, as_frame=False)
    assert isinstance(arrays["carry_angle_deg"], np.ndarray)
    assert arrays["carry_angle_deg"].dtype == np.float64
    assert_columns_equal_csv(arrays, tmp_path / "chart.csv")
    assert_columns_equal_csv({k: frame[k].to_numpy() for k in frame.columns},
                             tmp_path / "chart.csv", frame.columns)
    assert set(frame["status"]) == {"converged"}


def test_the_gil_is_released_while_the_engine_runs():
    """A Python thread counts while a chart runs in another: with the GIL held by the engine
    it could not count at all during the call. The chart runs the paper's dynamic settle (two
    points, seconds), long enough to tell; the static one takes about 0.1 s."""
    counts = {"during": 0}
    running = threading.Event()
    stop = threading.Event()

    def count():
        while not stop.is_set():
            if running.is_set():
                counts["during"] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        running.set()
        t0 = time.perf_counter()
        dragline.chart([9.4488], [3.3528, 3.429], method="dynamic")
        wall = time.perf_counter() - t0
        running.clear()
    finally:
        stop.set()
        t.join()
    # A pure-Python loop counts millions a second; one interpreter switch interval (5 ms)
    # before the call would allow a few tens of thousands at most.
    assert wall > 0.2, wall
    assert counts["during"] > 100_000 * wall, (counts, wall)


def test_help_gives_the_units():
    doc = dragline.settle.__doc__
    for unit in ["(m)", "(rad)", "(kg)", "(s)", "in N"]:
        assert unit in doc, unit
    assert "(m)" in dragline.chart.__doc__


def test_the_wheel_holds_the_package_and_settles_alike(tmp_path):
    """The wheel `maturin build --release --out target/wheels` made (.ci/run builds it) holds
    this checkout's Python files, the stubs and the native module, and works on its own."""
    import glob
    import zipfile

    root = os.path.join(os.path.dirname(__file__), "..", "..")
    wheels = glob.glob(os.path.join(root, "target", "wheels", "dragline-*-abi3-*.whl"))
    assert wheels, "no wheel: build it with maturin build --release --out target/wheels"
    with zipfile.ZipFile(max(wheels, key=os.path.getmtime)) as z:
        names = set(z.namelist())
        src = os.path.join(root, "src", "python", "dragline")
        for f in os.listdir(src):
            if f.endswith((".py", ".pyi", ".typed")):
                with open(os.path.join(src, f), "rb") as mine:
                    assert z.read(f"dragline/{f}") == mine.read(), f"{f} in the wheel is stale"
        assert "dragline/_core.abi3.so" in names, names
        z.extractall(tmp_path)
    code = (
        "import dragline, json; assert dragline.__file__.startswith(%r);"
        "print(json.dumps(dragline.settle(8.5, 4.0, method='static').to_dict()['pose']))"
        % str(tmp_path)
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "PYTHONPATH": str(tmp_path)}, timeout=120)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == dragline.settle(8.5, 4.0, method="static").to_dict()["pose"]
