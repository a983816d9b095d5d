"""Large studies: a grid of hoist x drag x azimuth x payload x rig variants, split into
deterministic shards and run on a Dask cluster (or here, one shard after another).

The grid's cycles (one per rig, payload, azimuth and hoist length, in that nesting order) are
each one warm-started sweep of the drag lengths, exactly as ``dragline chart`` runs them. Shard
K of N is a contiguous block of cycles, split by the rule ``dragline chart --shard K/N`` uses.
A cycle's points depend on nothing outside it, so the gathered table is identical, to the bit,
to the single-machine chart of the same grid, whatever the number of shards or workers. Dask
retries a shard whose worker is lost (and, with ``retries``, one that raised), so the result is
whole or the call raises.

    >>> from dask.distributed import Client
    >>> from dragline import study
    >>> grid = study.Grid(hoist=[9.45, 8.78, 8.2], drag=[3.35, 3.43, 3.51],
    ...                   azimuth=[0.0, 0.5], payload=[None, 5.0])
    >>> table = study.run(grid, client=Client())  # doctest: +SKIP
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

from . import _core
from . import _payload, _table, load_rig
from . import PayloadLike, RigLike

__all__ = ["Grid", "Cycle", "Shard", "cycles", "shards", "run_shard", "run"]


@dataclass(frozen=True)
class Grid:
    """What to study. Lengths in m (from the drums), azimuths in rad, payloads as
    :func:`dragline.settle` takes them, rigs as :func:`dragline.load_rig` takes them."""

    hoist: Sequence[float]
    drag: Sequence[float]
    azimuth: Sequence[float] = (0.0,)
    payload: Sequence[PayloadLike] = (None,)
    rigs: Sequence[RigLike] = (None,)
    #: ``static`` (the chart's default) or ``dynamic``.
    method: str = "static"
    preset: Optional[str] = None
    #: Wall-clock budget of one point's settle (s).
    max_wall: float = 120.0


@dataclass(frozen=True)
class Cycle:
    """One sweep of the drag lengths: indices into the grid's rigs, payloads and azimuths, and
    the hoist length (m)."""

    rig: int
    payload: int
    azimuth: int
    hoist_m: float


@dataclass(frozen=True)
class Shard:
    """Shard ``index`` of ``count`` (1-based) and its cycles."""

    index: int
    count: int
    cycles: Tuple[Cycle, ...]
    #: Everything a worker needs: rig texts, payloads, azimuths, drag lengths, options.
    job: Dict[str, Any] = field(repr=False, compare=False)


def cycles(grid: Grid) -> List[Cycle]:
    """The grid's cycles in table order: rig, then payload, then azimuth, then hoist length."""
    return [
        Cycle(r, p, a, float(h))
        for r in range(len(grid.rigs))
        for p in range(len(grid.payload))
        for a in range(len(grid.azimuth))
        for h in grid.hoist
    ]


def _job(grid: Grid) -> Dict[str, Any]:
    rigs = [load_rig(r) for r in grid.rigs]
    return {
        "rigs": [(r.text, r.source) for r in rigs],
        "payloads": [_payload(p) for p in grid.payload],
        "azimuths": [float(a) for a in grid.azimuth],
        "drag": [float(d) for d in grid.drag],
        "method": grid.method,
        "preset": grid.preset,
        "max_wall": float(grid.max_wall),
    }


def shards(grid: Grid, count: Optional[int] = None) -> List[Shard]:
    """The grid split into ``count`` shards (default: one per cycle), as ``dragline chart
    --shard K/N`` splits: shard K holds cycles ``[(K-1)*C/N, K*C/N)``."""
    if not grid.hoist or not grid.drag:
        raise _core.InputError("a study needs at least one hoist and one drag length")
    all_cycles = cycles(grid)
    n = len(all_cycles) if count is None else int(count)
    job = _job(grid)
    out = []
    for k in range(1, n + 1):
        start, end = _core.shard_cycles(len(all_cycles), k, n)
        out.append(Shard(k, n, tuple(all_cycles[start:end]), job))
    return out


def run_shard(shard: Shard) -> List[Tuple[str, List[Any]]]:
    """One shard's table (``rig``, ``rig_name``, ``payload_mass_kg``, then the chart's
    columns), its cycles in order. Pure: the same shard gives the same table on any machine."""
    job = shard.job
    rigs = [_core.Rig.from_yaml(text, source) for text, source in job["rigs"]]
    # Consecutive cycles that differ only in hoist length run as one chart call.
    groups: List[Tuple[Tuple[int, int, int], List[float]]] = []
    for c in shard.cycles:
        key = (c.rig, c.payload, c.azimuth)
        if groups and groups[-1][0] == key:
            groups[-1][1].append(c.hoist_m)
        else:
            groups.append((key, [c.hoist_m]))
    parts = []
    for (r, p, a), hoist in groups:
        mass, cg = job["payloads"][p]
        cols = _core.chart(
            rigs[r],
            hoist,
            job["drag"],
            job["azimuths"][a],
            mass,
            cg,
            job["method"],
            job["preset"],
            job["max_wall"],
            1,
        )
        n = len(cols[0][1])
        extra: List[Tuple[str, List[Any]]] = [
            ("rig", [r] * n),
            ("rig_name", [rigs[r].name] * n),
            ("payload_mass_kg", [float("nan") if mass is None else mass] * n),
        ]
        parts.append(extra + [(name, list(v)) for name, v in cols])
    return _join(parts)


def _token(shard: Shard) -> str:
    """A key naming the shard's work, so a resubmitted study reuses finished shards."""
    text = json.dumps([shard.job, [c.__dict__ for c in shard.cycles]], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _join(parts: Sequence[List[Tuple[str, List[Any]]]]) -> List[Tuple[str, List[Any]]]:
    names = [c[0] for c in parts[0]]
    for p in parts[1:]:
        if [c[0] for c in p] != names:
            raise _core.InputError(
                "the rig variants have different segments: study them in separate grids"
            )
    return [(name, [x for p in parts for x in p[i][1]]) for i, name in enumerate(names)]


def run(
    grid: Grid,
    client: Any = None,
    shards_count: Optional[int] = None,
    *,
    retries: int = 2,
    as_frame: Optional[bool] = None,
) -> Any:
    """Run the study: on ``client`` (a ``dask.distributed.Client``: ``Client()`` for a local
    cluster, ``Client("tcp://scheduler:8786")`` for a remote one) when given, else here, one
    shard after another. ``shards_count``: how many shards (default one per cycle). A shard
    that raises is retried ``retries`` times; one whose worker dies is rerun by Dask.

    Returns the table: columns ``rig`` (index into ``grid.rigs``), ``rig_name``,
    ``payload_mass_kg`` (NaN: the rig's payload), then the columns of ``dragline chart``'s CSV,
    rows in :func:`cycles` order (as a DataFrame when pandas is installed, else a dict of NumPy
    arrays; ``as_frame`` as in :func:`dragline.chart`).
    """
    parts_of = shards(grid, shards_count)
    if client is None:
        parts = [run_shard(s) for s in parts_of]
    else:
        futures = [
            client.submit(
                run_shard,
                s,
                key=f"dragline-shard-{s.index}-of-{s.count}-{_token(s)}",
                retries=retries,
                pure=False,
            )
            for s in parts_of
        ]
        parts = client.gather(futures)
    return _table(_join(parts), as_frame)
