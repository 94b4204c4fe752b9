"""The canonical form of a schedule and the limits of what the loader accepts.

Times are whole milliseconds, the firmware's tick: a time within :data:`GRID_TOLERANCE` of a
tick is written as ``k / 1000`` exactly (the nearest double to the decimal ``0.007``), once,
when the schedule is built, so that the validator, the reconstruction and the encoder all see
the same numbers; any other time is refused (:class:`~cyjplan.exceptions.ScheduleFormatError`
at load, the ``time_grid`` rule of the validator for a :class:`Schedule` built in Python).

The limits bound the memory and time of everything that reads a schedule (the reconstruction
samples every 50 ms). Units: [s], [m].
"""

from __future__ import annotations

import math

from ..exceptions import ScheduleFormatError

TICK = 1e-3
"""The firmware's tick, the resolution of event times [s]."""

GRID_TOLERANCE = 1e-6
"""Largest distance of a time from its tick that is taken for the tick, in ticks [-]
(1 ns: the rounding of ``k * 0.001`` and of a decimal, never a real sub-tick offset)."""

MAX_DURATION = 600.0
"""Longest schedule (its ``duration`` and every event time) [s]: 10 minutes."""

MAX_EVENTS = 20_000
"""Most events in one schedule."""

MAX_CHANNELS = 64
"""Most channel records in one schedule (the hand has 32)."""

MAX_BYTES = 16 * 1024 * 1024
"""Largest schedule file or JSON text [bytes]."""

POSITION_RANGE = (-0.032, 0.032)
"""Allowed ``initial.motor_position`` values [m]: what the link's signed 16-bit micrometres
carry (the validator then requires the 0..20 mm stroke)."""

PWM_PERIOD_RANGE = (0.001, 1.0)
"""Allowed ``sma_pwm_period`` [s] (the firmware takes 10..255 ms; the sender checks it)."""


def on_grid(t: float) -> bool:
    """Whether ``t`` [s] is a whole number of ticks (within :data:`GRID_TOLERANCE`)."""
    if not math.isfinite(t):
        return False
    ticks = t / TICK
    return abs(ticks - round(ticks)) <= GRID_TOLERANCE


def canonical_time(t: float) -> float:
    """``t`` [s] on the tick grid (``k / 1000``), or ``t`` itself when it is off the grid."""
    return round(t / TICK) / 1000.0 if on_grid(t) else t


def grid_time(t: float, where: str) -> float:
    """The canonical time of an event read from a file, or ScheduleFormatError.

    Args:
        t: The time read [s] (finite).
        where: The field, e.g. ``"events[3].t"``.
    """
    if not -MAX_DURATION <= t <= MAX_DURATION:
        raise ScheduleFormatError(where, f"{t!r} s is outside the allowed -{MAX_DURATION:g}.."
                                         f"{MAX_DURATION:g} s")
    if not on_grid(t):
        ticks = t / TICK
        raise ScheduleFormatError(
            where, f"{t!r} s is not a whole number of milliseconds (the firmware's 1 ms tick); "
            f"the nearest are {math.floor(ticks) / 1000.0!r} s and {math.ceil(ticks) / 1000.0!r} s"
        )
    return canonical_time(t)
