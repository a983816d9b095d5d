"""dragline: static equilibrium of a dragline excavator's bucket and rigging.

The physics core of dragline-equilibrium (the 2004 bead-and-rigid-body model: ropes and chains
as beads joined by visco-elastic elements, the bucket, spreader bar and clusters as 6-DOF rigid
bodies, the static state found by the damped settle loop) with no ROS: load a rig, settle a
command, chart a grid. Units are SI everywhere: lengths in m (from the drum), angles in rad,
masses in kg, forces in N. Frames follow REP 103 (x along the boom at azimuth 0, z up).

    >>> import dragline
    >>> r = dragline.settle(8.001, 4.45, method="static")
    >>> round(r.carry_angle_deg, 1)
    -50.3

Large studies over many hoist, drag, azimuth, payload and rig variants: ``dragline.study``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

from . import _core
from ._core import Rig
from .errors import (
    DraglineError,
    InputError,
    NotConvergedError,
    OverRatingError,
    RigError,
    UnreachableError,
)
from .results import SettleResult

__version__ = _core.__version__

__all__ = [
    "Rig",
    "load_rig",
    "settle",
    "chart",
    "SettleResult",
    "DraglineError",
    "InputError",
    "RigError",
    "UnreachableError",
    "OverRatingError",
    "NotConvergedError",
    "RigLike",
    "PayloadLike",
]

#: A rig: ``None`` (the embedded reference rig), a :class:`Rig`, a path to a rig file, or a
#: mapping with a rig file's content.
RigLike = Union[None, Rig, str, "os.PathLike[str]", Mapping[str, Any]]
#: A payload: ``None`` (the rig file's), a mass in kg (at the rig's payload CG), or a mapping
#: ``{"mass_kg": m, "cg_m": (x, y, z)}`` (CG in the bucket frame, m).
PayloadLike = Union[None, float, Mapping[str, Any]]


def load_rig(rig: RigLike = None) -> Rig:
    """A :class:`Rig` from ``None`` (the embedded 1/16-scale reference rig), a rig, a path to a
    ``dragline-rig/1`` YAML file (SI units), or a mapping holding such a file's content.
    Raises :class:`RigError` naming the source, field and problem."""
    if rig is None:
        return Rig.reference()
    if isinstance(rig, Rig):
        return rig
    if isinstance(rig, Mapping):
        return Rig.from_yaml(json.dumps(rig, allow_nan=False), "rig mapping")
    if isinstance(rig, (str, os.PathLike)):
        return Rig.from_file(os.fspath(rig))
    raise TypeError(f"rig: expected None, a Rig, a path or a mapping, not {type(rig).__name__}")


def _payload(p: PayloadLike) -> Tuple[Optional[float], Optional[Tuple[float, float, float]]]:
    if p is None:
        return None, None
    if isinstance(p, Mapping):
        unknown = set(p) - {"mass_kg", "cg_m"}
        if unknown or "mass_kg" not in p:
            raise TypeError(f"payload: give {{'mass_kg': kg, 'cg_m': (x, y, z)}}, not {dict(p)!r}")
        cg = p.get("cg_m")
        return float(p["mass_kg"]), None if cg is None else tuple(float(c) for c in cg)  # type: ignore[return-value]
    return float(p), None


def settle(
    hoist: float,
    drag: float,
    azimuth: float = 0.0,
    payload: PayloadLike = None,
    *,
    rig: RigLike = None,
    method: str = "static",
    preset: Optional[str] = None,
    max_wall: float = 120.0,
    over_rating: str = "refuse",
) -> SettleResult:
    """The static equilibrium for one command, as ``dragline settle --json`` computes it.

    hoist, drag: commanded hoist and drag rope lengths from the drums (m).
    azimuth: boom azimuth (rad).
    payload: ``None`` (the rig's), a mass (kg) or ``{"mass_kg": kg, "cg_m": (x, y, z)}`` (m).
    rig: see :func:`load_rig`; the embedded reference rig by default.
    method: ``"static"`` (the default: a Newton solve certified at rest, milliseconds) or
        ``"dynamic"`` (the paper's damped RK4 settle from slack, seconds).
    preset: the artificial-load preset (a name from the rig file, or ``"none"``).
    max_wall: wall-clock budget of the settle (s).
    over_rating: ``"refuse"`` (the default: raise :class:`OverRatingError` when a segment is
        past its rated load) or ``"warn"`` (return it, ``status`` ``"over_rating"``).

    Returns a :class:`SettleResult` (pose, carry angle, every segment's tensions in N, the
    report). Raises :class:`InputError` for a value out of range (the message names it and the
    limit), :class:`UnreachableError` or :class:`NotConvergedError` (carrying the result) when
    the equilibrium cannot be used. The GIL is released while the engine runs.
    """
    r = load_rig(rig)
    mass, cg = _payload(payload)
    text = _core.settle(
        r, float(hoist), float(drag), float(azimuth), mass, cg, method, preset, float(max_wall)
    )
    result = SettleResult.from_document(json.loads(text))
    if result.status == "unreachable":
        raise UnreachableError(result.message or "unreachable", result)
    if result.status == "over_rating" and over_rating != "warn":
        raise OverRatingError(result.message or "over rating", result)
    if result.status == "not_converged":
        hint = "raise max_wall" + (", or try method='static'" if method == "dynamic" else "")
        raise NotConvergedError(f"{result.message}: {hint}", result)
    return result


def chart(
    hoist: Sequence[float],
    drag: Sequence[float],
    azimuth: float = 0.0,
    payload: PayloadLike = None,
    *,
    rig: RigLike = None,
    method: str = "static",
    preset: Optional[str] = None,
    max_wall: float = 120.0,
    threads: int = 1,
    as_frame: Optional[bool] = None,
) -> Any:
    """The pose chart over ``hoist`` x ``drag`` (m), as ``dragline chart`` computes it: one
    cycle per hoist length, its drag lengths swept in the order given, each point warm-started
    from the one before.

    Returns the chart's table, one row per point (cycle by cycle), the columns of
    ``dragline chart``'s CSV (``hoist_m``, ``drag_m``, ``azimuth_rad``, ``status``,
    ``bucket_cg_x_m`` ..., ``carry_angle_deg``, per segment ``<name>_tension_max_n`` (N) ...,
    ``force_residual``, ``message``): a pandas DataFrame when pandas is installed (or
    ``as_frame=True``), otherwise (or ``as_frame=False``) a dict of NumPy arrays. A point that
    cannot be reached or did not converge is marked in ``status``, not raised.
    ``threads``: cycles run in parallel (1 up to the machine's cores).
    """
    r = load_rig(rig)
    mass, cg = _payload(payload)
    cols = _core.chart(
        r,
        [float(h) for h in hoist],
        [float(d) for d in drag],
        float(azimuth),
        mass,
        cg,
        method,
        preset,
        float(max_wall),
        int(threads),
    )
    return _table(cols, as_frame)


def _table(cols: Sequence[Tuple[str, Sequence[Any]]], as_frame: Optional[bool]) -> Any:
    """Columns as NumPy arrays (float64, bool, int, or object for text), or a DataFrame."""
    import numpy as np

    arrays: Dict[str, Any] = {}
    for name, values in cols:
        text = len(values) > 0 and isinstance(values[0], str)
        arrays[name] = np.array(values, dtype=object) if text else np.asarray(values)
    if as_frame is False:
        return arrays
    try:
        import pandas as pd  # type: ignore[import-untyped,unused-ignore]
    except ImportError:
        if as_frame:
            raise
        return arrays
    return pd.DataFrame(arrays)
