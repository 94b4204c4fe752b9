r"""Forward / reverse / stop commands that make an open-loop motor follow a position profile.

A motor module only runs at its one speed :math:`v` (1.167 mm/s) or stops, so a nut position
profile :math:`X(t)` whose speed stays below :math:`v` (the compiler times the path so) is
followed by switching: the motor *leads* the profile by at most a tolerance :math:`\delta`
and never lags it. In each monotone stretch of :math:`X` it runs until it is :math:`\delta`
ahead (or at the stretch's end value), stops until the profile catches up, runs again:

.. math::

    X(t) \le x(t) \le \min(X(t) + \delta,\ X_{end}) \quad \text{(in the stretch's direction)}.

Every stretch therefore ends with the nut exactly at its end value (to the millisecond
rounding of the switching times, at most :math:`v \times 0.5` ms = 0.6 um) when the profile
gets there, and the motor pays out *before* the plan when a joint extends (the flexor slackens
before its extensor SMA takes up). A profile that never needs the motor to stop (speed
:math:`v`, the path's bottleneck channel) is followed with no switching at all. A larger
:math:`\delta` means fewer switches; ``inf`` runs each stretch at once to its end.

Times are integer milliseconds (the firmware's tick), positions in [m].
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

ARRIVED = 2e-6
"""A nut within this of a stretch's end value counts as arrived, in [m] (about 2 ms)."""


def _stretch_ends(positions: NDArray[np.float64]) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Direction of each interval and the end value of the monotone stretch it belongs to."""
    steps = np.diff(positions)
    direction = np.where(steps > 1e-12, 1, np.where(steps < -1e-12, -1, 0)).astype(np.int64)
    ends = np.empty(len(steps))
    m = len(steps)
    k = m - 1
    while k >= 0:
        j = k
        while j > 0 and direction[j - 1] == direction[k]:
            j -= 1
        ends[j : k + 1] = positions[k + 1]
        k = j - 1
    return direction, ends


class _Tracker:
    """A motor's nut and its command changes while it follows a profile (module docstring).

    Args:
        start: Nut position at the first knot [m].
        speed: Nut speed when driven [m/s].
        tolerance: Largest lead [m] (may be ``inf``).
    """

    def __init__(self, start: float, speed: float, tolerance: float):
        self.v = speed * 1e-3  # [m/ms]
        self.tolerance = tolerance
        self.x = float(start)
        self.command = 0
        self.changes: list[tuple[int, int]] = []

    def switch(self, t: int, new: int) -> None:
        """Command ``new`` from ``t`` [ms] on (a change at the same time replaces the last)."""
        if new == self.command:
            return
        if self.changes and self.changes[-1][0] == t:
            self.changes.pop()
            self.command = self.changes[-1][1] if self.changes else 0
            if new != self.command:
                self.changes.append((t, new))
        else:
            self.changes.append((t, new))
        self.command = new

    def rest(self, ta: int, tb: int, xa: float) -> None:
        """The profile rests at ``xa`` [m] from ``ta`` to ``tb`` [ms]: finish a move, hold."""
        if self.command == 0:
            return
        remaining = abs(xa - self.x)
        if remaining > ARRIVED and np.sign(xa - self.x) == self.command:
            run = min(round(remaining / self.v), tb - ta)
            self.x += self.command * self.v * run
            if run < tb - ta:
                self.switch(ta + run, 0)
            return
        self.switch(ta, 0)

    def _drive(self, t: float, tb: int, d: int, lead: float, slope: float, end: float,
               m: float) -> float:
        """Run until the nut is the tolerance ahead, at the stretch's end, or at ``tb``."""
        gap = lead + self.tolerance - m
        to_end = (end - m) / self.v
        to_lead = gap / (self.v - slope) if self.v > slope and math.isfinite(gap) else math.inf
        dt = min(to_end, to_lead)
        if t + dt >= tb:
            self.x += d * self.v * (tb - t)
            return float(tb)
        stop = max(int(round(t + dt)), int(t) + 1)
        self.x += d * self.v * (stop - t)
        self.switch(stop, 0)
        return float(stop)

    def _wait(self, t: float, tb: int, d: int, lag: float, slope: float) -> float | None:
        """Stay stopped until the profile catches up; the time it starts, or None (not here)."""
        if lag <= 0.0:
            begin = int(round(t))
            self.switch(begin, d)
            return float(begin)
        if slope <= 0.0:
            return None
        wait = lag / slope
        if t + wait >= tb:
            return None
        begin = int(math.ceil(t + wait - 1e-9))
        if begin >= tb:
            return None
        self.switch(begin, d)
        return float(begin)

    def follow(self, ta: int, tb: int, d: int, xa: float, xb: float, end: float) -> None:
        """Follow a moving stretch of the profile, ``xa`` to ``xb`` [m] from ``ta`` to ``tb``.

        ``d`` is its direction (+1, -1), ``end`` the stretch's end value times ``d`` [m].
        """
        slope = abs(xb - xa) / (tb - ta)  # [m/ms]
        t = float(ta)
        while t < tb - 1e-9:
            m = d * self.x
            if self.command == -d:
                self.switch(int(round(t)), 0)
            if m >= end - ARRIVED:
                self.switch(int(round(t)), 0)
                break
            profile = d * (xa + (xb - xa) * (t - ta) / (tb - ta))
            step = (self._drive(t, tb, d, profile, slope, end, m) if self.command == d
                    else self._wait(t, tb, d, m - profile, slope))
            if step is None:
                break
            t = step

    def finish(self, t_end: int, final: float) -> None:
        """Finish the last move at ``t_end`` [ms] (to the profile's final value [m]) and stop."""
        if self.command == 0:
            return
        remaining = abs(final - self.x)
        run = round(remaining / self.v) if remaining > ARRIVED else 0
        self.x += self.command * self.v * run
        self.switch(t_end + run, 0)


def track(
    times: NDArray[np.int64],
    positions: NDArray[np.float64],
    start: float,
    speed: float,
    tolerance: float,
) -> tuple[list[tuple[int, int]], float]:
    r"""Motor commands that follow ``positions`` at ``times`` (module docstring).

    Args:
        times: Knot times [ms], non-decreasing, shape (m + 1,).
        positions: Nut position profile at the knots [m] (linear in between); its speed must
            not exceed ``speed`` (where it does, the nut falls behind and catches up later).
        start: Nut position at ``times[0]`` [m].
        speed: Nut speed when driven [m/s].
        tolerance: Largest lead :math:`\delta` [m] (> 0, may be ``inf``).

    Returns:
        ``(time [ms], command)`` changes (+1 forward, -1 reverse, 0 stop), in time order, and
        the nut position at the last knot [m].
    """
    direction, ends = _stretch_ends(np.asarray(positions, dtype=float))
    tracker = _Tracker(start, speed, tolerance)
    for k in range(len(times) - 1):
        ta, tb = int(times[k]), int(times[k + 1])
        if tb <= ta:
            continue
        d = int(direction[k])
        xa, xb = float(positions[k]), float(positions[k + 1])
        if d == 0:
            tracker.rest(ta, tb, xa)
        else:
            tracker.follow(ta, tb, d, xa, xb, d * float(ends[k]))
    if len(times):
        tracker.finish(int(times[-1]), float(positions[-1]))
    return tracker.changes, tracker.x
