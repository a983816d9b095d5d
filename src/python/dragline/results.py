"""Typed, plain-data results: frozen dataclasses of floats, strings and tuples, SI units.

``SettleResult.to_dict()`` is the ``equilibrium`` object of ``dragline settle --json``, value
for value.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple, Type, TypeVar

Vec3 = Tuple[float, float, float]
T = TypeVar("T")


def _tuples(v: Any) -> Any:
    return tuple(_tuples(x) for x in v) if isinstance(v, list) else v


def _build(cls: Type[T], d: Dict[str, Any], **extra: Any) -> T:
    """``cls`` from the fields of ``d`` it names (lists as tuples), plus ``extra``."""
    names = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    kw = {k: _tuples(v) for k, v in d.items() if k in names}
    kw.update(extra)
    return cls(**kw)


@dataclass(frozen=True)
class Attitude:
    """Bucket attitude in the paper's sequence (rad)."""

    pitch_rad: float
    roll_rad: float
    yaw_rad: float


@dataclass(frozen=True)
class Body:
    """A rigid body's pose (world frame, REP 103: x along the boom, z up; m)."""

    name: str
    reference_point_m: Vec3
    cg_m: Vec3
    quaternion_wxyz: Tuple[float, float, float, float]
    attitude: Attitude


@dataclass(frozen=True)
class Segment:
    """One rope or chain at the equilibrium (tensions in N, lengths in m)."""

    name: str
    tension_start_n: float
    tension_end_n: float
    tension_max_n: float
    tension_min_n: float
    slack: bool
    sagging: bool
    unstretched_length_m: float
    polyline_m: Tuple[Vec3, ...]


@dataclass(frozen=True)
class MachinePoint:
    """A point of the machine the rigging hangs from: its position (m) and the force the
    rigging puts on it (N)."""

    name: str
    position_m: Vec3
    force_n: Vec3


@dataclass(frozen=True)
class Balance:
    """Global force balance: the machine points carry the rig weight (N; errors relative)."""

    total_weight_n: float
    vertical_error: float
    horizontal_error: float


@dataclass(frozen=True)
class Certificate:
    """The rest certificate: largest residual (of the rig weight) and stability."""

    residual: float
    worst_mass: str
    tolerance: float
    positive_definite: bool
    smallest_eigenvalue_s2: Optional[float]


@dataclass(frozen=True)
class Report:
    """How the settle went."""

    converged: bool
    #: ``rest``, ``timeout``, ``over_budget``, ``diverged``, ...
    outcome: str
    #: ``dynamic`` or ``static``.
    method: str
    preset: str
    simulated_time_s: float
    steps: int
    wall_time_s: float
    static_iterations: Optional[int]
    #: Largest net force on any mass at the end, relative to the rig weight.
    force_residual: float
    max_speed_m_s: float
    max_angular_rate_rad_s: float
    certificate: Optional[Certificate]


@dataclass(frozen=True)
class SettleResult:
    """One equilibrium: the bucket's pose, carry angle and every segment's tensions."""

    #: ``converged``, ``unreachable``, ``over_rating`` or ``not_converged``.
    status: str
    message: Optional[str]
    rig_name: str
    hoist_length_m: float
    drag_length_m: float
    boom_azimuth_rad: float
    payload_mass_kg: float
    payload_cg_m: Vec3
    #: ``None`` on a rig with no bodies (a line between fixed points).
    bucket: Optional[Body]
    #: Carry angle, lip up positive (rad and deg); ``None`` without a bucket.
    carry_angle_rad: Optional[float]
    carry_angle_deg: Optional[float]
    bodies: Dict[str, Body]
    #: Every segment by name, in the rig's order.
    segments: Dict[str, Segment]
    machine: Dict[str, MachinePoint]
    balance: Balance
    report: Report
    _raw: Dict[str, Any] = dataclasses.field(repr=False, compare=False)

    @property
    def tensions_n(self) -> Dict[str, float]:
        """Each segment's largest element tension (N)."""
        return {k: s.tension_max_n for k, s in self.segments.items()}

    def to_dict(self) -> Dict[str, Any]:
        """The ``equilibrium`` object of ``dragline settle --json``."""
        import copy

        return copy.deepcopy(self._raw)

    @classmethod
    def from_document(cls, doc: Dict[str, Any]) -> "SettleResult":
        """From the ``dragline-settle/1`` document."""
        eq = doc["equilibrium"]
        pose, rep, cmd = eq["pose"], eq["report"], eq["command"]

        def body(b: Dict[str, Any]) -> Body:
            return _build(Body, b, attitude=_build(Attitude, b["attitude"]))

        cert = rep.get("certificate")
        report = _build(
            Report,
            rep,
            force_residual=rep["motion"]["force_residual"],
            max_speed_m_s=rep["motion"]["max_speed_m_s"],
            max_angular_rate_rad_s=rep["motion"]["max_angular_rate_rad_s"],
            static_iterations=rep.get("static_iterations"),
            certificate=_build(Certificate, cert) if cert else None,
        )
        return cls(
            status=doc["status"],
            message=doc.get("message"),
            rig_name=doc["rig_name"],
            hoist_length_m=cmd["hoist_length_m"],
            drag_length_m=cmd["drag_length_m"],
            boom_azimuth_rad=cmd["boom_azimuth_rad"],
            payload_mass_kg=eq["payload"]["mass_kg"],
            payload_cg_m=_tuples(eq["payload"]["cg_m"]),
            bucket=body(pose["bucket"]) if pose["bucket"] is not None else None,
            carry_angle_rad=pose["carry_angle_rad"],
            carry_angle_deg=pose["carry_angle_deg"],
            bodies={b["name"]: body(b) for b in pose["bodies"]},
            segments={s["name"]: _build(Segment, s) for s in pose["segments"]},
            machine={m["name"]: _build(MachinePoint, m) for m in pose["machine"]},
            balance=_build(Balance, pose["balance"]),
            report=report,
            _raw=eq,
        )
