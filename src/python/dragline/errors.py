"""The exceptions the package raises.

``InputError`` and ``RigError`` come from the native module and subclass ``ValueError``: an
``InputError`` carries ``field``, ``value``, ``limit`` (``[low, high]``) and ``unit`` when a value
was out of range, and its message is the command line's (``hoist 26.25 is outside [7.2, 10.4] m;
did you mean 26.25ft (8.001 m)?``). A settle that ends but not at a usable equilibrium raises
``UnreachableError`` or ``NotConvergedError``, both carrying the ``result``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._core import InputError, RigError

if TYPE_CHECKING:
    from .results import SettleResult

__all__ = ["DraglineError", "InputError", "RigError", "UnreachableError", "NotConvergedError"]


class DraglineError(Exception):
    """A settle that ended without an equilibrium the rig can take."""

    def __init__(self, message: str, result: "SettleResult") -> None:
        super().__init__(message)
        #: What the settle reached (its ``status`` says how it ended).
        self.result = result


class UnreachableError(DraglineError):
    """The equilibrium is one the rig cannot take (bucket below the ground, slack hoist): the
    command line's exit 3."""


class OverRatingError(DraglineError):
    """The equilibrium puts a segment past its rated load (the message names it, its load and
    its rating): the command line's exit 3 without ``--over-rating warn``."""


class NotConvergedError(DraglineError):
    """The settle stopped before rest (time, step or wall budget): the pose is not an
    equilibrium. The command line's exit 4."""
