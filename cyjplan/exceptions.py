"""The one exception tree of cyjplan: every error it raises derives from :class:`CyjplanError`."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class CyjplanError(Exception):
    """Root of every error raised by cyjplan."""


class InvalidInput(CyjplanError, ValueError):
    """An argument has the wrong shape, a non-finite value or is out of its domain."""


class UnknownName(InvalidInput, KeyError):
    """A joint, frame, channel, digit, object or posture name that does not exist.

    Attributes:
        kind: What was looked up ("joint", "frame", ...).
        name: The name that was asked for.
        valid: The names that exist.
    """

    def __init__(self, kind: str, name: object, valid: Iterable[str]):
        self.kind = kind
        self.name = name
        self.valid = tuple(valid)
        super().__init__(f"unknown {kind} {name!r}; valid {kind}s: {', '.join(self.valid)}")

    def __str__(self) -> str:
        return str(self.args[0])


class ModelError(CyjplanError):
    """The hand description (spec, URDF, MJCF) is inconsistent or cannot be built."""


class NoSolutionFound(CyjplanError):
    """A QP or optimisation problem had no solution.

    Attributes:
        problem: The problem that was solved (e.g. a ``qpsolvers.Problem``), for replay.
        result: What the solver returned, if anything.
    """

    def __init__(self, message: str, problem: Any = None, result: Any = None):
        self.problem = problem
        self.result = result
        super().__init__(message)


class Unreachable(CyjplanError):
    """A target lies outside a digit's workspace.

    Attributes:
        distance: How far outside the workspace the target is, in [m].
    """

    def __init__(self, message: str, distance: float):
        self.distance = distance
        super().__init__(message)


class RenderError(CyjplanError):
    """Offscreen rendering is not available or failed."""
