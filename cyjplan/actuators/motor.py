r"""The lead-screw motor module that pulls a flexor tendon.

A GA12-N20-298 gear motor (12 V, 0.18 A, 100 rpm, rated 1.5 kg.cm) turns a lead screw
of pitch 0.7 mm, so the nut, and the tendon tied to it, moves at

.. math::

    v = \frac{100\ \text{rpm}}{60\ \text{s/min}} \times 0.7\ \text{mm} = 1.17\ \text{mm/s}

over a 20 mm working stroke. The module is driven open loop (forward / reverse / stop,
no encoder) and the screw is self-locking: unpowered, it holds its position whatever
the tendon pulls, up to the structure's strength.

**Forces.** The paper rates the module at 400 N: the screw thrust of a 0.147 N.m
motor torque through a 0.7 mm pitch at about 30 % efficiency. In the hand the limit is
much lower: the paper's motor *overloaded and burned out* when the fingertip load went
above 1.5 kgf (it held 1.2 kgf). The usable tendon tension is that overload, expressed
at the tendon: :data:`OVERLOAD_TENSION`, the smallest largest-flexor-tension with which
the universal finger can hold 1.5 kgf at its fingertip in the calibration posture
(``docs/actuators.md``; the test ``tests/test_motor.py`` recomputes it from the channel
map). Calibrated this way, the model says the finger holds exactly 1.5 kgf at the
fingertip before some flexor reaches the overload, which brackets the paper's 1.2 kgf
(held) and 1.5 kgf (burned).

**Model.** Position :math:`x \in [0, x_{max}]` is how far the nut has retracted the
tendon, in [m] (0 = fully paid out, the finger free to extend). A command
:math:`u \in \{-1, 0, +1\}` (reverse / stop / forward) moves it at :math:`u v`, clipped
to the stroke. Forward against a tension above the rated force stalls. Driving (either
direction) while the tendon tension exceeds the overload burns the motor: the state
latches ``burned`` and the nut never moves again. Unpowered (``u = 0``) the screw holds.
All quantities in SI: [m], [s], [N].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput
from ..units import STANDARD_GRAVITY
from .defaults import from_file

FINGERTIP_OVERLOAD_FORCE = 1.5 * STANDARD_GRAVITY
"""Fingertip load above which the paper's motor burned out: 1.5 kgf = 14.71 [N]."""

FINGERTIP_HELD_FORCE = 1.2 * STANDARD_GRAVITY
"""Largest fingertip load the paper's universal finger held: 1.2 kgf = 11.77 [N]."""

OVERLOAD_CALIBRATION_POSTURE: dict[str, float] = {
    "mcp": math.radians(30.0),
    "pip": math.radians(60.0),
}
"""Universal-finger joint angles in [rad] at which :data:`OVERLOAD_TENSION` is calibrated.

The DIP follows the PIP through the coupling, DIP = k PIP (``hand.toml`` ``coupling_k``,
about 2/3: 40 deg here)."""


@dataclass(frozen=True)
class MotorParams:
    """Parameters of one lead-screw motor module.

    Attributes:
        speed: Nut (tendon) speed when driven, in [m/s]. Paper: 1.17 mm/s.
        stroke: Working stroke, in [m]. Paper: 20 mm.
        rated_force: Rated screw thrust, in [N]; forward motion stalls above it.
            Paper: 400 N.
        overload_tension: Tendon tension above which driving the motor burns it, in [N]:
            :data:`OVERLOAD_TENSION` (60.17 N), the flexor tension that holds 1.5 kgf at the
            universal finger's tip in the calibration posture of ``docs/actuators.md`` (the
            minimum over flexor-tension distributions of the largest flexor tension; coupled
            statics, return springs included). Recomputed by ``tests/test_motor.py``.

    Every default is the ``[motor]`` table of ``robots/cyj_hand0/actuation.toml``
    (:mod:`cyjplan.actuators.defaults`), read on the first construction.
        voltage: Supply voltage, in [V]. Paper: 12 V.
        current: Rated current, in [A]. Paper: 0.18 A.
    """

    speed: float = from_file("motor", "speed")
    stroke: float = from_file("motor", "stroke")
    rated_force: float = from_file("motor", "rated_force")
    overload_tension: float = from_file("motor", "overload_tension")
    voltage: float = from_file("motor", "voltage")
    current: float = from_file("motor", "current")

    def __post_init__(self) -> None:
        for name in ("speed", "stroke", "rated_force", "overload_tension", "voltage", "current"):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0.0:
                raise InvalidInput(f"MotorParams.{name} must be finite and > 0, got {value!r}")

    @property
    def self_locking(self) -> bool:
        """The lead screw holds its position unpowered (always true for this module)."""
        return True

    @property
    def full_stroke_time(self) -> float:
        """Time to run the whole stroke, in [s] (about 17.1 s)."""
        return self.stroke / self.speed

    @property
    def electrical_power(self) -> float:
        """Rated electrical power, in [W]."""
        return self.voltage * self.current

    def travel_time(self, distance: float) -> float:
        """Time to move the nut by ``distance``, in [s].

        Args:
            distance: Signed or unsigned travel, in [m].

        Returns:
            :math:`|distance| / v` in [s].
        """
        return abs(distance) / self.speed


@dataclass(frozen=True)
class MotorState:
    """State of one motor module.

    Attributes:
        position: Tendon retraction, in [m], within ``[0, stroke]``.
        burned: Whether the motor burned out (it then never moves again).
    """

    position: float = 0.0
    burned: bool = False


def motor_step(
    params: MotorParams,
    state: MotorState,
    command: int,
    dt: float,
    tension: float = 0.0,
) -> MotorState:
    """Advance one motor module by one time step.

    Args:
        params: The module's parameters.
        state: State at the start of the step.
        command: ``+1`` forward (retract the tendon, flex), ``-1`` reverse (pay out),
            ``0`` stop (the self-locking screw holds).
        dt: Time step, in [s].
        tension: Tendon tension during the step, in [N] (>= 0).

    Returns:
        The state at the end of the step.

    Raises:
        InvalidInput: If the command is not -1, 0 or +1, or ``dt`` / ``tension`` is
            negative or not finite.
    """
    if command not in (-1, 0, 1):
        raise InvalidInput(f"motor command must be -1, 0 or +1, got {command!r}")
    if not math.isfinite(dt) or dt < 0.0:
        raise InvalidInput(f"dt must be finite and >= 0 [s], got {dt!r}")
    if not math.isfinite(tension) or tension < 0.0:
        raise InvalidInput(f"tension must be finite and >= 0 [N], got {tension!r}")
    if state.burned:
        return state
    if command != 0 and tension > params.overload_tension:
        return replace(state, burned=True)
    if command == 1 and tension > params.rated_force:
        velocity = 0.0  # stalled
    else:
        velocity = command * params.speed
    position = min(max(state.position + velocity * dt, 0.0), params.stroke)
    return MotorState(position=position, burned=False)


@dataclass(frozen=True)
class MotorTrajectory:
    """A simulated motor run, sampled at the start of each step and after the last.

    Attributes:
        time: Sample times, in [s], shape ``(N + 1,)``.
        position: Tendon retraction, in [m], shape ``(N + 1,)``.
        burned: Whether the motor had burned out, shape ``(N + 1,)``.
    """

    time: NDArray[np.float64]
    position: NDArray[np.float64]
    burned: NDArray[np.bool_]


def simulate_motor(
    params: MotorParams,
    commands: ArrayLike,
    dt: float,
    tension: ArrayLike = 0.0,
    state: MotorState | None = None,
) -> MotorTrajectory:
    """Run :func:`motor_step` over a command sequence.

    Args:
        params: The module's parameters.
        commands: One command in {-1, 0, +1} per step, shape ``(N,)``.
        dt: Time step, in [s].
        tension: Tendon tension per step, in [N], scalar or shape ``(N,)``.
        state: Initial state (default: fully paid out, healthy).

    Returns:
        The sampled trajectory (read-only arrays).
    """
    commands = np.asarray(commands)
    if commands.ndim != 1:
        raise InvalidInput(f"commands must be 1-D, got shape {commands.shape}")
    tensions = np.broadcast_to(np.asarray(tension, dtype=float), commands.shape)
    current = state if state is not None else MotorState()
    positions = [current.position]
    burned = [current.burned]
    for command, load in zip(commands, tensions, strict=True):
        current = motor_step(params, current, int(command), dt, float(load))
        positions.append(current.position)
        burned.append(current.burned)
    time = dt * np.arange(len(commands) + 1, dtype=float)
    result = MotorTrajectory(time, np.array(positions), np.array(burned, dtype=bool))
    for array in (result.time, result.position, result.burned):
        array.flags.writeable = False
    return result


def __getattr__(name: str) -> float:
    """``OVERLOAD_TENSION``: the ``[motor]`` table's ``overload_tension_n``, read when asked."""
    if name == "OVERLOAD_TENSION":
        return float(MotorParams().overload_tension)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
