"""The one exception tree of cyjplan: every error it raises derives from :class:`CyjplanError`."""

from __future__ import annotations

from collections.abc import Iterable
from enum import StrEnum
from typing import Any


class CyjplanError(Exception):
    """Root of every error raised by cyjplan.

    Every one pickles (so one raised in a process-pool worker reaches the caller as itself):
    it is rebuilt from its message and attributes, not by calling ``__init__`` again.
    """

    def __reduce__(self) -> tuple[Any, ...]:
        return _rebuild, (type(self), self.args, dict(self.__dict__))


def _rebuild(cls: type[CyjplanError], args: tuple[Any, ...], state: dict[str, Any]
             ) -> CyjplanError:
    """The error ``cls`` with ``args`` and attributes ``state``, without its ``__init__``."""
    error = cls.__new__(cls)
    error.args = args
    error.__dict__.update(state)
    return error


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


class CyjplanWarning(UserWarning):
    """Root of every warning cyjplan issues."""


class MeshWarning(CyjplanWarning):
    """A mesh was repaired on import, or its size or density is unusual (what and why is said)."""


class GraspFailure(StrEnum):
    """Why no grasp of a posture was found: :attr:`GraspNotFound.reason`.

    A member equals its value (``GraspFailure.COLLISION == "collision"``).
    """

    UNREACHABLE_CONTACT = "unreachable contact"
    COLLISION = "collision"
    NO_CLOSURE = "no closure"
    ACTUATORS_TOO_WEAK = "actuators too weak"


class GraspNotFound(CyjplanError):
    """No grasp of the posture satisfies its template on this object.

    Attributes:
        posture: The posture's id.
        object: The object's name.
        reason: What failed first (:class:`GraspFailure`).
        problems: Everything the best attempt fails, in words.
        best: The best attempt (a :class:`cyjplan.grasp.Grasp`) or None, for inspection.
    """

    def __init__(self, posture: str, obj: str, reason: GraspFailure, problems: Iterable[str],
                 best: Any = None):
        self.posture = posture
        self.object = obj
        self.reason = GraspFailure(reason)
        self.problems = tuple(problems)
        self.best = best
        super().__init__(f"no {posture} grasp of {obj}: " + "; ".join(self.problems))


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


class ScheduleFormatError(InvalidInput):
    """A schedule file or mapping is not the ``cyjplan.schedule`` JSON format.

    Attributes:
        where: Where in the document the problem is (``"events[3].t"``), or ``""``.
        problem: What is wrong there, and what the format expects.
    """

    def __init__(self, where: str, problem: str):
        self.where = where
        self.problem = problem
        location = f"{where}: " if where else ""
        super().__init__(
            f"not a cyjplan schedule: {location}{problem} (the format: docs/schedule-format.md)"
        )


class UnsafeSchedule(CyjplanError):
    """A schedule breaks a safety rule of the hardware, so it must not be run or exported.

    Attributes:
        violations: The :class:`cyjplan.schedule.Violation` records (rule, channel, time,
            message), in time order.
    """

    def __init__(self, violations: Iterable[Any]):
        self.violations = tuple(violations)
        rules = sorted({v.rule for v in self.violations})
        lines = [f"  {v}" for v in self.violations[:8]]
        more = len(self.violations) - len(lines)
        if more > 0:
            lines.append(f"  ... and {more} more")
        super().__init__(
            f"unsafe schedule: {len(self.violations)} violation(s) of {', '.join(rules)}:\n"
            + "\n".join(lines)
            + "\nrecompile it with cyjplan.compile_schedule, or fix the events named above"
        )


class HardwareError(CyjplanError):
    """The hand's controller (or the link to it) did not do what was asked."""


class LinkError(HardwareError):
    """The serial link failed: no answer after every retransmission, or the port failed.

    Attributes:
        stats: The link's counters (``cyjplan.hardware.link.LinkStats``) when it failed.
    """

    def __init__(self, message: str, stats: Any = None):
        self.stats = stats
        super().__init__(message)


class HandshakeError(HardwareError):
    """HELLO failed: the device speaks another protocol version or drives another pin map.

    Attributes:
        host: The host's (version, pin-map hash).
        device: The device's (version, pin-map hash), or None if it never answered.
    """

    def __init__(self, message: str, host: tuple[int, int], device: tuple[int, int] | None):
        self.host = host
        self.device = device
        super().__init__(message)


class DeviceRefused(HardwareError):
    """The device answered a request with a NACK: the request had no effect.

    Attributes:
        request: The refused message type's name (``"LOAD"``).
        reason: The NACK reason's name (``"BUFFER_FULL"``).
        detail: The NACK's reason-specific detail.
        nack: The parsed NACK.
    """

    def __init__(self, request: str, reason: str, detail: int, nack: Any = None):
        self.request = request
        self.reason = reason
        self.detail = detail
        self.nack = nack
        super().__init__(f"the device refused {request}: {reason} (detail {detail}); "
                         "docs/protocol.md, section 5.4 says what it means")


class RunFailed(HardwareError):
    """A schedule was sent but did not complete on the device.

    Attributes:
        outcome: The device's outcome (``cyjplan.hardware.messages.Outcome``): STOPPED,
            WATCHDOG or UNDERRUN.
        result: What was done up to then (``cyjplan.hardware.SendResult``).
    """

    def __init__(self, message: str, outcome: Any, result: Any = None):
        self.outcome = outcome
        self.result = result
        super().__init__(message)


class FirmwareBuildError(HardwareError):
    """Building the firmware or the simulator harness failed (a missing toolchain, say).

    Attributes:
        command: The command that failed.
        output: Its output.
    """

    def __init__(self, command: str, output: str):
        self.command = command
        self.output = output
        super().__init__(f"{command} failed:\n{output[-2000:]}\ninstall the toolchain: apt-get "
                         "install gcc-avr avr-libc libsimavr-dev libsimavrparts1 libelf-dev")


class SimulationError(CyjplanError):
    """A MuJoCo validation run cannot go on: the simulation diverged (non-finite state).

    Attributes:
        time: Simulated time at which it happened [s].
    """

    def __init__(self, message: str, time: float = float("nan")):
        self.time = time
        super().__init__(message)


class MissingExtra(CyjplanError, ImportError):
    """An optional dependency is not installed.

    Attributes:
        extra: The extra of cyjplan that installs it (``pip install "cyjplan[EXTRA]"``).
        needed_by: What needs it.
    """

    def __init__(self, extra: str, needed_by: str):
        self.extra = extra
        self.needed_by = needed_by
        super().__init__(f"{needed_by} needs the {extra!r} extra: pip install \"cyjplan[{extra}]\""
                         f" (or, from a clone, pip install -e \".[{extra}]\")")


class PlanningTimeout(CyjplanError, TimeoutError):
    """A planning call ran past its ``timeout``.

    Attributes:
        stage: The stage that was running ("grasp", "motion", "schedule", "mujoco", ...).
        seconds: The time allowed [s].
        elapsed: The time spent when it stopped [s].
    """

    def __init__(self, stage: str, seconds: float, elapsed: float):
        self.stage = stage
        self.seconds = seconds
        self.elapsed = elapsed
        super().__init__(f"{stage} ran past its {seconds:.3g} s timeout (stopped after "
                         f"{elapsed:.3g} s)")
