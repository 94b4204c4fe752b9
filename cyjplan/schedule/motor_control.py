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
    v = speed * 1e-3  # [m/ms]
    direction, ends = _stretch_ends(np.asarray(positions, dtype=float))
    x = float(start)
    command = 0
    changes: list[tuple[int, int]] = []

    def switch(t: int, new: int) -> None:
        nonlocal command
        if new == command:
            return
        if changes and changes[-1][0] == t:
            changes.pop()
            previous = changes[-1][1] if changes else 0
            command = previous
            if new != command:
                changes.append((t, new))
        else:
            changes.append((t, new))
        command = new

    for k in range(len(times) - 1):
        ta, tb = int(times[k]), int(times[k + 1])
        if tb <= ta:
            continue
        d = int(direction[k])
        xa, xb = float(positions[k]), float(positions[k + 1])
        slope = abs(xb - xa) / (tb - ta)  # [m/ms]
        t = float(ta)
        if d == 0:
            # The profile rests: finish a move still under way, then hold.
            if command != 0:
                remaining = abs(xa - x)
                if remaining > ARRIVED and np.sign(xa - x) == command:
                    run = min(round(remaining / v), tb - ta)
                    x += command * v * run
                    if run < tb - ta:
                        switch(ta + run, 0)
                    continue
                switch(ta, 0)
            continue
        end = d * float(ends[k])

        def profile(time: float) -> float:
            return d * (xa + (xb - xa) * (time - ta) / (tb - ta))  # noqa: B023

        while t < tb - 1e-9:
            m = d * x
            if command == -d:
                switch(int(round(t)), 0)
            if m >= end - ARRIVED:
                switch(int(round(t)), 0)
                break
            if command == d:
                gap = profile(t) + tolerance - m
                to_end = (end - m) / v
                to_lead = gap / (v - slope) if v > slope and math.isfinite(gap) else math.inf
                dt = min(to_end, to_lead)
                if t + dt >= tb:
                    x += d * v * (tb - t)
                    t = float(tb)
                    break
                stop = max(int(round(t + dt)), int(t) + 1)
                x += d * v * (stop - t)
                t = float(stop)
                switch(stop, 0)
            else:
                lag = m - profile(t)
                if lag <= 0.0:
                    begin = int(round(t))
                    t = float(begin)
                    switch(begin, d)
                    continue
                if slope <= 0.0:
                    break
                wait = lag / slope
                if t + wait >= tb:
                    break
                begin = int(math.ceil(t + wait - 1e-9))
                if begin >= tb:
                    break
                t = float(begin)
                switch(begin, d)
    if command != 0 and len(times):
        # Finish the last move (the profile's final value) and stop.
        final = float(positions[-1])
        remaining = abs(final - x)
        t_end = int(times[-1])
        run = round(remaining / v) if remaining > ARRIVED else 0
        x += command * v * run
        switch(t_end + run, 0)
    return changes, x
