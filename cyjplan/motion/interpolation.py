r"""Piecewise-linear interpolation of sampled values, the one used by every timed path.

Between knots :math:`t_i \le t < t_{i+1}` the value is :math:`(1 - s) v_i + s v_{i+1}` with
:math:`s = (t - t_i) / (t_{i+1} - t_i)`; it is held at the first value before the first knot
and at the last after the last. :func:`interpolate_many` gives, over an array of times, the
same floats as :func:`interpolate` at each.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput


def locate(times: NDArray[Any], t: float) -> tuple[int, float]:
    """Segment index ``i`` (knot ``i`` to ``i + 1``) and the fraction ``s`` along it at ``t``.

    The knot ``i`` is the last one at or before ``t`` (of knots at one time, the last); before
    the first knot ``(0, 0)``, from the last on ``(n - 2, 1)``.

    Args:
        times: Knot times [s] (or [ms]), non-decreasing, at least two.
        t: The time, in the same unit.
    """
    if not np.isfinite(t):
        raise InvalidInput(f"t must be finite [s], got {t}")
    i = int(np.searchsorted(times, t, side="right")) - 1
    if i < 0:
        return 0, 0.0
    if i >= len(times) - 1:
        return len(times) - 2, 1.0
    return i, (t - times[i]) / (times[i + 1] - times[i])


def interpolate(times: ArrayLike, values: NDArray[np.float64], t: float) -> NDArray[np.float64]:
    """The value at ``t`` of the samples ``values[i]`` at ``times[i]`` (module docstring).

    Args:
        times: Knot times, shape (n,), non-decreasing.
        values: Values at the knots, shape (n, ...).
        t: The time, in the unit of ``times``.
    """
    knots = np.asarray(times)
    i, s = locate(knots, float(t)) if len(knots) > 1 else (0, 1.0)
    if s == 1.0:
        return np.array(values[i + 1 if len(knots) > 1 else 0], dtype=float)
    return (1.0 - s) * values[i] + s * values[i + 1]


def interpolate_many(knots: NDArray[np.float64], values: NDArray[np.float64],
                     times: NDArray[np.float64]) -> NDArray[np.float64]:
    """The values (m, ...) at ``times`` (m,) of the samples ``values[i]`` at ``knots[i]``.

    :func:`interpolate` at each time, bit for bit: the same knot search and arithmetic per
    element.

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
