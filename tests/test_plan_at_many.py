"""The plan at many times at once (``interpolate_many``, ``Plan.at_many``) is the plan at each,
bit for bit.

The recorder asks the plan once for all the free ticks of a run; the answers must be what
``interpolate`` and ``Plan.at`` give at each time alone, exactly, including before the first
knot, after the last, on a knot and between repeated knots.
"""

from __future__ import annotations

import numpy as np
import pytest

from cyjplan.motion.interpolation import interpolate, interpolate_many
from cyjplan.motion.phase import Phase
from cyjplan.motion.plan import Plan


def _times(knots, rng):
    inside = rng.uniform(knots[0], knots[-1], 200)
    return np.concatenate([inside, knots, [knots[0] - 1.0, knots[-1] + 1.0]])


def test_interpolate_many_equals_interpolate_at_each_time():
    rng = np.random.default_rng(5)
    knots = np.sort(rng.uniform(0.0, 3.0, 12))
    knots[4] = knots[5]  # two knots at one time
    values = rng.normal(size=(12, 5))
    times = _times(knots, rng)
    many = interpolate_many(knots, values, times)
    assert many.shape == (len(times), 5)
    for t, row in zip(times, many, strict=True):
        assert np.array_equal(row, interpolate(knots, values, float(t)))


def test_interpolate_many_with_one_knot_holds_it():
    values = np.array([[0.25, -1.0]])
    assert np.array_equal(interpolate_many(np.array([2.0]), values, np.array([0.0, 5.0])),
                          np.repeat(values, 2, axis=0))


def test_plan_at_many_equals_plan_at_with_clocks():
    rng = np.random.default_rng(7)
    n, names = 9, ("a_1", "a_2", "b_1", "c_1")
    q = rng.normal(size=(n, len(names)))
    times = np.linspace(0.0, 4.0, n)
    clock_a = np.sort(rng.uniform(0.0, 3.0, n))
    plan = Plan(times, q, [Phase.CLOSE] * n, q_names=names,
                clocks={"a": ("a_1", "a_2"), "b": ("b_1",)},
                clock_times={"a": clock_a, "b": times * 0.8})
    queries = _times(times, rng)
    many = plan.at_many(queries)
    for t, row in zip(queries, many, strict=True):
        assert np.array_equal(row, plan.at(float(t)))
    assert np.all(many[:, 3] == q[-1, 3])  # a coordinate no clock times stays at the last sample


@pytest.mark.parametrize("clocks", [False, True])
def test_plan_at_many_on_a_plan_without_clocks(clocks):
    rng = np.random.default_rng(11)
    q = rng.normal(size=(6, 3))
    times = np.array([0.0, 0.5, 0.5, 1.0, 2.0, 2.5])
    extra = {"q_names": ("x_1", "x_2", "x_3")}
    if clocks:
        extra.update(clocks={"x": ("x_1", "x_2", "x_3")}, clock_times={"x": times})
    plan = Plan(times, q, [Phase.OPEN] * 6, **extra)
    queries = _times(times, rng)
    for t, row in zip(queries, plan.at_many(queries), strict=True):
        assert np.array_equal(row, plan.at(float(t)))
