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


class OutOfLimits(InvalidInput):
    """A configuration lies outside the joint ranges.

    Attributes:
        joint: Name of the first joint found out of its range.
        value: Its value [rad].
        lower: Its lower limit [rad].
        upper: Its upper limit [rad].
    """

    def __init__(self, joint: str, value: float, lower: float, upper: float):
        self.joint = joint
        self.value = value
        self.lower = lower
        self.upper = upper
        super().__init__(
            f"{joint} = {value:.6g} rad is outside its range [{lower:.6g}, {upper:.6g}] rad;"
            " clip the configuration into the range (or pass safety_break=False)"
        )


class MeshError(InvalidInput):
    """An object's mesh is missing, unreadable, empty, open, non-finite or of an absurd size.

    Attributes:
        source: The file (or object name) the mesh came from.
        problem: What is wrong with it, and how to fix it.
    """

    def __init__(self, source: object, problem: str):
        self.source = str(source)
        self.problem = problem
        super().__init__(f"mesh {self.source}: {problem}")


class GraspNotFound(CyjplanError):
    """No grasp of the posture satisfies its template on this object.

    Attributes:
        reason: What failed: ``"unreachable contact"``, ``"collision"``, ``"no closure"``,
            ``"actuators too weak"``, ...
        best: The best attempt (a :class:`cyjplan.grasp.Grasp`) or None, for inspection.
    """

    def __init__(self, message: str, reason: str, best: Any = None):
        self.reason = reason
        self.best = best
        super().__init__(message)


class Infeasible(NoSolutionFound):
    """A statics problem has no solution within the actuator limits.

    Attributes:
        rows: Names of the constraint rows that cannot be met (e.g. the joints whose torque
            the tendons cannot balance).
        saturated: Names of the channels at their limit in the closest solution.
    """

    def __init__(
        self,
        message: str,
        rows: Iterable[str] = (),
        saturated: Iterable[str] = (),
        problem: Any = None,
        result: Any = None,
    ):
        self.rows = tuple(rows)
        self.saturated = tuple(saturated)
        super().__init__(message, problem, result)
