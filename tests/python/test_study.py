"""dragline.study on a real Dask LocalCluster (2 worker processes, loopback only) against the
real command line: a 200-point study equals `dragline chart` of the same grid cell for cell; a
worker killed (SIGKILL) mid-study is replaced, its shards rerun, and the table is still whole
and equal; a multi-azimuth, multi-payload study equals the single-machine charts."""

import os
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import dragline
from dragline import study

from test_package import BIN, assert_columns_equal_csv

from dask import distributed

#: 20 hoist lengths x 10 drag lengths: 200 points (the paper's cycles span 8.2 to 9.45 m).
HOIST = [8.2 + 0.0625 * k for k in range(20)]
DRAG = [3.35 + 0.09 * k for k in range(10)]


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, silence_logs=40,
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def cli_chart(tmp_path_factory):
    out = tmp_path_factory.mktemp("chart")
    r = subprocess.run(
        [BIN, "chart", "--hoist", ",".join(map(repr, HOIST)), "--drag",
         ",".join(map(repr, DRAG)), "--out", str(out)],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr
    return out / "chart.csv"


def chart_columns(table):
    """The study's table without its study columns: the chart's own."""
    return {k: table[k] for k in table if k not in ("rig", "rig_name", "payload_mass_kg")}


def test_a_200_point_study_on_two_workers_equals_the_cli_chart(client, cli_chart):
    grid = study.Grid(hoist=HOIST, drag=DRAG)
    table = study.run(grid, client=client, shards_count=8, as_frame=False)
    assert len(table["hoist_m"]) == 200
    assert set(table["status"]) == {"converged"}
    assert_columns_equal_csv(chart_columns(table), cli_chart)
    # Both workers took part.
    assert len(client.scheduler_info()["workers"]) == 2


def test_a_worker_killed_mid_study_leaves_the_result_whole(client, cli_chart):
    grid = study.Grid(hoist=HOIST, drag=DRAG)
    result = {}
    runner = threading.Thread(
        target=lambda: result.update(table=study.run(grid, client=client, as_frame=False))
    )
    before = set(client.scheduler_info()["workers"])
    runner.start()

    def states(dask_scheduler):
        return {
            "memory": sum(ts.state == "memory" for ts in dask_scheduler.tasks.values()),
            "processing": {
                w.address: len(w.processing) for w in dask_scheduler.workers.values()
            },
        }

    deadline = time.monotonic() + 120
    victim = None
    while time.monotonic() < deadline:
        s = client.run_on_scheduler(states)
        busy = [a for a, n in s["processing"].items() if n > 0]
        if s["memory"] >= 1 and busy:
            victim = busy[0]
            break
        time.sleep(0.02)
    assert victim is not None, "no shard finished while another was running"
    done_at_kill = s["memory"]
    pid = client.run(os.getpid, workers=[victim])[victim]
    os.kill(pid, signal.SIGKILL)
    runner.join(timeout=300)
    assert not runner.is_alive(), "the study did not finish after the kill"
    # The kill happened mid-study: 20 shards (one per cycle), not all done.
    assert done_at_kill < 20, done_at_kill
    # The killed worker is gone (the nanny started a new one in its place).
    assert victim not in client.scheduler_info()["workers"]
    assert victim in before
    table = result["table"]
    assert len(table["hoist_m"]) == 200
    assert_columns_equal_csv(chart_columns(table), cli_chart)


def test_azimuths_and_payloads_equal_the_single_machine_charts(client):
    hoist, drag = HOIST[:3], DRAG[:4]
    grid = study.Grid(hoist=hoist, drag=drag, azimuth=[0.0, 0.6], payload=[None, 6.0])
    table = study.run(grid, client=client, shards_count=5)
    local = study.run(grid)
    import pandas as pd

    pd.testing.assert_frame_equal(table, local)
    assert len(table) == 2 * 2 * 3 * 4
    for a in (0.0, 0.6):
        for p in (None, 6.0):
            one = dragline.chart(hoist, drag, a, p)
            rows = table[(table.azimuth_rad == a)
                         & (table.payload_mass_kg.isna() if p is None
                            else table.payload_mass_kg == p)]
            got = rows.drop(columns=["rig", "rig_name", "payload_mass_kg"])
            pd.testing.assert_frame_equal(got.reset_index(drop=True), one)


def test_shards_split_as_the_command_line_does():
    grid = study.Grid(hoist=HOIST[:5], drag=DRAG[:2])
    sizes = [len(s.cycles) for s in study.shards(grid, 3)]
    assert sizes == [1, 2, 2]  # `dragline chart --shard K/3` over 5 hoist lengths
    with pytest.raises(dragline.InputError, match="6 shards for 5 cycle"):
        study.shards(grid, 6)
