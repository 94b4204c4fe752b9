r"""The motor rules, exact: ``motor_stroke`` and ``motor_overload`` between the samples too.

A motor's command is piecewise constant, so its nut position is piecewise linear between
events: its extremes lie at the events. Every motor's position is linear between two
consecutive *knots* (the reconstruction's samples and every motor event time), and a tendon's
tension is continuous, growing as its own motor pulls, so the worst tension of a piece lies at
one of its ends. The rules are therefore checked at every knot:

- ``motor_stroke``: the unbounded nut position :math:`x_0 + \int u\,v\,dt` at each of the
  motor's events, at 0 and at the end, within [0, stroke] (:data:`STROKE_TOLERANCE`);
- ``motor_overload``: at each knot where the motor is driven on either side (the piece that
  ends there or the one that starts there), the tendon's tension below the overload tension.
  A pulse train (forward 30 ms, stop 20 ms, repeated) is judged by its real cumulative travel,
  at the end of each pulse, wherever the 50 ms samples fall.

Tensions at the event times are solved like the samples
(:func:`~cyjplan.schedule.executed.tensions_at`), except where an upper bound from the energy
the solve starts from (:mod:`~cyjplan.schedule.tension_bound`) already keeps every motor driven
there below the overload tension. Units: [s], [m], [N].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..hand import Hand
from ..tendons.actuation import Actuation
from .commands import Commands, histories, motor_positions
from .executed import ExecutedPath, object_stops, tensions_at
from .format import Schedule
from .tension_bound import motor_tension_bounds
from .violation import Violation, first_time

STROKE_TOLERANCE = 5e-6
"""Slack allowed beyond a motor's stroke [m] (millisecond rounding of the commands)."""


def _stroke_violation(act: Actuation, schedule: Schedule, path: ExecutedPath,
                      commands: Commands, j: int, c: int) -> Violation | None:
    """``motor_stroke`` of motor ``j`` (channel ``c``) at its events, 0 and the end."""
    stroke = act.motor.stroke
    knots = np.unique(np.concatenate([commands.times[c], [0.0, schedule.duration]]))
    start = float(path.motor_travel[0, j])
    travel = motor_positions(commands, c, start, act.motor.speed, stroke, knots, clip=False)
    bad = (travel < -STROKE_TOLERANCE) | (travel > stroke + STROKE_TOLERANCE)
    when = first_time(knots, bad)
    if when is None:
        return None
    value = travel[np.flatnonzero(bad)[0]]
    return Violation("motor_stroke", act.names[c], when,
                     f"nut at {value * 1e3:.3f} mm, outside its 0..{stroke * 1e3:.0f} mm stroke")


def _driven(commands: Commands, c: int, times: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Whether motor channel ``c`` is driven just before or from each of ``times`` [s]."""
    changes, values = commands.times[c], commands.values[c]
    if len(changes) == 0:
        return np.zeros(len(times), dtype=bool)
    after = np.searchsorted(changes, times, side="right") - 1
    before = np.searchsorted(changes, times, side="left") - 1
    from_here = np.where(after >= 0, values[np.maximum(after, 0)], 0.0)
    until_here = np.where(before >= 0, values[np.maximum(before, 0)], 0.0)
    return (from_here != 0.0) | (until_here != 0.0)


def _event_tensions(hand: Hand, act: Actuation, schedule: Schedule, path: ExecutedPath,
                    commands: Commands, times: NDArray[np.float64]) -> NDArray[np.float64]:
    """Tensions [N] at the event times, (len(times), 32), where they decide the overload rule.

    A time where every motor driven there is bound below the overload tension
    (:mod:`~cyjplan.schedule.tension_bound`) is not solved: its row is NaN, which no rule
    reads as an overload.
    """
    actuators = histories(schedule, act, times)
    bounds = motor_tension_bounds(act, path, times, actuators, object_stops(hand, schedule))
    driven = np.column_stack([_driven(commands, int(c), times) for c in act.motor_index])
    safe = bounds * (1.0 + 1e-9) <= act.motor.overload_tension
    where = np.any(driven & ~safe, axis=1)
    return tensions_at(hand, schedule, path, times, act, actuators=actuators, where=where)


def motor_violations(hand: Hand, act: Actuation, schedule: Schedule, path: ExecutedPath,
                     commands: Commands) -> list[Violation]:
    """``motor_stroke`` and ``motor_overload`` (module docstring), one of each per motor."""
    out: list[Violation] = []
    events = np.concatenate([commands.times[int(c)] for c in act.motor_index] + [np.zeros(0)])
    events = events[(events >= 0.0) & (events <= schedule.duration)]
    extra = np.setdiff1d(events, path.times)
    times = np.concatenate([path.times, extra])
    tensions = np.concatenate([path.tensions, _event_tensions(hand, act, schedule, path,
                                                              commands, extra)])
    order = np.argsort(times, kind="stable")
    times, tensions = times[order], tensions[order]
    limit = act.motor.overload_tension
    for j, c in enumerate(act.motor_index):
        c = int(c)
        stroke = _stroke_violation(act, schedule, path, commands, j, c)
        if stroke is not None:
            out.append(stroke)
        over = (tensions[:, c] > limit) & _driven(commands, c, times)
        when = first_time(times, over)
        if when is not None:
            value = tensions[np.flatnonzero(over)[0], c]
            out.append(Violation("motor_overload", act.names[c], when,
                                 f"driven at {value:.1f} N, above the {limit:.2f} N overload "
                                 "tension"))
    return out
