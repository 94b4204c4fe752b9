r"""The planned joint angles at many times at once, bit for bit as at each time alone.

:func:`interpolate_many` is :func:`cyjplan.motion.interpolation.interpolate` over an array of
times: the same knot search and the same arithmetic per element, :math:`(1 - s) v_i + s
v_{i+1}`, held at the first value before the first knot and at the last from the last on.
:func:`plan_angles_many` is :meth:`cyjplan.motion.plan.Plan.at` over an array of times (each
clock's coordinates follow their own times, the others stay at the last sample), from the
plan's public fields.

The recorder compares the simulated hand with the plan in the free phases at every control
tick; asking the plan tick by tick cost a third of the recorder's time (one interpolation per
clock and tick), so it asks once for all the free ticks at the end of a run.

Units: [s], [rad].
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray


def interpolate_many(knots: NDArray[np.float64], values: NDArray[np.float64],
                     times: NDArray[np.float64]) -> NDArray[np.float64]:
    """The values (m, ...) at ``times`` (m,) of the samples ``values[i]`` at ``knots[i]``.

    Args:
        knots: Knot times (n,), non-decreasing [s].
        values: Values at the knots, shape (n, ...).
        times: Query times (m,), finite, in the unit of ``knots``.
    """
    knots = np.asarray(knots, dtype=float)
    values = np.asarray(values, dtype=float)
    times = np.asarray(times, dtype=float)
    n = len(knots)
    if n < 2:
        return np.repeat(values[:1], len(times), axis=0)
    i = np.searchsorted(knots, times, side="right") - 1
    before, after = i < 0, i >= n - 1
    segment = np.clip(i, 0, n - 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (times - knots[segment]) / (knots[segment + 1] - knots[segment])
    s = np.where(before, 0.0, np.where(after, 1.0, s))
    shape = (len(times),) + (1,) * (values.ndim - 1)
    s = s.reshape(shape)
    low, high = values[segment], values[segment + 1]
    return np.where(s == 1.0, high, (1.0 - s) * low + s * high)


def plan_angles_many(plan: Any, times: NDArray[np.float64]) -> NDArray[np.float64]:
    """``plan.at(t)`` [rad] for each of ``times`` [s], shape (m, nq).

    ``plan`` is a :class:`cyjplan.motion.plan.Plan` (``times``, ``q``, ``q_names``,
    ``clocks``, ``clock_times``).
    """
    times = np.asarray(times, dtype=float)
    if not plan.clocks:
        return interpolate_many(plan.times, plan.q, times)
    out = np.repeat(np.asarray(plan.q[-1], dtype=float)[None, :], len(times), axis=0)
    for clock, names in plan.clocks.items():
        columns = [plan.q_names.index(name) for name in names]
        if columns:
            out[:, columns] = interpolate_many(plan.clock_times[clock], plan.q[:, columns], times)
    return out
