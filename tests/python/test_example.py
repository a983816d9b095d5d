"""The notebook-style example draws the paper's pose chart from the package, with the same
converged points as the command line; the type stubs let mypy check user code (and catch a
misuse); the package itself passes mypy --strict."""

import csv
import os
import subprocess
import sys

import matplotlib.image

from test_package import BIN

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
EXAMPLE = os.path.join(ROOT, "examples", "python", "pose_chart.py")


def test_the_example_draws_the_pose_chart(tmp_path):
    png = tmp_path / "pose.png"
    out = subprocess.run([sys.executable, EXAMPLE, str(png)], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    ref = subprocess.run(
        [BIN, "chart", "--hoist", "31ft,28.8ft,26.9ft", "--drag", "11ft:15ft:0.25ft",
         "--out", str(tmp_path / "cli")],
        capture_output=True, text=True, timeout=300,
    )
    assert ref.returncode == 0, ref.stderr
    with open(tmp_path / "cli" / "chart.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    converged = sum(r["status"] == "converged" for r in rows)
    assert f"{converged} of {len(rows)} points converged" in out.stdout, out.stdout
    image = matplotlib.image.imread(png)
    assert image.shape[:2] == (450, 1100)
    # Not blank: the lines and labels put many colours on it.
    assert len({tuple(p) for p in image.reshape(-1, image.shape[2])[::97]}) > 20


def mypy(*args):
    return subprocess.run([sys.executable, "-m", "mypy", "--strict", "--no-incremental", *args],
                          capture_output=True, text=True, timeout=300)


def test_the_stubs_type_check_user_code(tmp_path):
    ok = mypy(EXAMPLE)
    assert ok.returncode == 0, ok.stdout
    bad = tmp_path / "bad.py"
    bad.write_text(
        "import dragline\n"
        "r = dragline.settle('8.0', 4.4)\n"
        "a: str = r.carry_angle_deg\n"
        "b = dragline._core.shard_cycles('x', 1, 2)\n"
        "c: int = dragline.Rig.reference().name\n"
    )
    out = mypy(str(bad))
    assert out.returncode == 1, out.stdout
    for line in (2, 3, 4, 5):
        assert f"bad.py:{line}: error" in out.stdout, out.stdout


def test_the_package_passes_mypy_strict():
    out = mypy("-p", "dragline")
    assert out.returncode == 0, out.stdout
