"""Type stubs of the native module (src/python/mod.rs)."""

from os import PathLike
from typing import Dict, List, Optional, Sequence, Tuple, Union

__version__: str

class InputError(ValueError):
    """A refused value: ``field``, ``value``, ``limit`` ([low, high]) and ``unit`` name it."""

    field: str
    value: float
    limit: Tuple[float, float]
    unit: str

class RigError(ValueError):
    """A rig that cannot be read or is not valid: the message names source, field, problem."""

class Rig:
    """A rig: its parsed spec and the text it was read from. Picklable."""

    @staticmethod
    def reference() -> Rig: ...
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Rig: ...
    @staticmethod
    def from_yaml(text: str, source: str = "rig text") -> Rig: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def segment_names(self) -> List[str]: ...
    @property
    def presets(self) -> List[str]: ...
    @property
    def limits(self) -> Dict[str, object]: ...

def settle(
    rig: Rig,
    hoist: float,
    drag: float,
    azimuth: float = 0.0,
    payload_mass: Optional[float] = None,
    payload_cg: Optional[Tuple[float, float, float]] = None,
    method_name: str = "static",
    preset: Optional[str] = None,
    max_wall: float = 120.0,
) -> str:
    """The ``dragline-settle/1`` JSON document of one settle."""

def chart(
    rig: Rig,
    hoist: Sequence[float],
    drag: Sequence[float],
    azimuth: float = 0.0,
    payload_mass: Optional[float] = None,
    payload_cg: Optional[Tuple[float, float, float]] = None,
    method_name: str = "static",
    preset: Optional[str] = None,
    max_wall: float = 120.0,
    threads: int = 1,
) -> List[Tuple[str, Union[List[float], List[bool], List[str]]]]:
    """The chart's columns, in ``dragline chart``'s CSV order."""

def shard_cycles(total: int, index: int, count: int) -> Tuple[int, int]:
    """Cycles ``[start, end)`` of ``total`` that shard ``index`` of ``count`` runs."""
