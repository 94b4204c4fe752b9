"""The IK loop helper: closed-form steps, each stopping rule, the hooks, the record."""

import numpy as np
import pytest

from cyjplan.ik import (
    Configuration,
    ConfigurationLimit,
    PostureTask,
    Stop,
    converge,
)
from cyjplan.ik.limits import Limit
from cyjplan.ik.terms import Bounds

pytestmark = pytest.mark.filterwarnings("ignore::Warning")


def _posture(target, gain=0.5):
    task = PostureTask(cost=1.0, gain=gain)
    task.set_target(target)
    return task


def test_a_posture_task_halves_the_error_each_step(hand):
    """No limits, gain 1/2: q_k - q* = (q_0 - q*) / 2^k exactly (up to the damping)."""
    target = hand.pose("fist")
    result = converge(Configuration(hand, hand.neutral()), [_posture(target)], 0.1,
                      limits=[], max_steps=5, tolerance=0.0, norm_ord=np.inf, record=True)
    assert result.steps == 5 and result.stop is Stop.MAX_STEPS and not result.converged
    errors = [np.abs(q - target).max() for q in result.path]
    assert errors == pytest.approx([errors[0] / 2**k for k in range(6)], rel=1e-9)
    assert np.array_equal(result.q, result.path[-1]) and not result.q.flags.writeable
    assert result.residual == pytest.approx(errors[0] / 2**5, rel=1e-9)


def test_the_tolerance_stops_and_the_small_step_is_kept_or_not(hand):
    target = hand.pose("fist")
    start = np.abs(target).max()
    # step k moves max |dq| = start / 2^(k+1): under start / 100 first at k = 6
    kept = converge(Configuration(hand, hand.neutral()), [_posture(target)], 0.1, limits=[],
                    max_steps=50, tolerance=start / 100, norm_ord=np.inf)
    assert kept.stop is Stop.TOLERANCE and kept.converged and kept.steps == 7
    skipped = converge(Configuration(hand, hand.neutral()), [_posture(target)], 0.1, limits=[],
                       max_steps=50, tolerance=start / 100, norm_ord=np.inf,
                       apply_small_step=False)
    assert skipped.steps == 6
    late = converge(Configuration(hand, hand.neutral()), [_posture(target)], 0.1, limits=[],
                    max_steps=50, tolerance=start / 100, norm_ord=np.inf, min_steps=9)
    assert late.steps == 10


def test_the_goal_is_tested_before_each_step(hand):
    target = hand.pose("fist")
    configuration = Configuration(hand, hand.neutral())
    result = converge(configuration, [_posture(target)], 0.1, limits=[], max_steps=50,
                      tolerance=0.0, goal=lambda c: np.abs(c.q - target).max() < 0.01)
    assert result.stop is Stop.GOAL
    assert np.abs(configuration.q - target).max() < 0.01
    assert np.abs(configuration.q - target).max() * 2 >= 0.01  # not one step more


class _Infeasible(Limit):
    def compute_qp_bounds(self, configuration, dt):
        return Bounds(np.ones(configuration.nv), -np.ones(configuration.nv))


def test_no_solution_stops_where_the_last_step_left(hand):
    configuration = Configuration(hand, hand.neutral())
    result = converge(configuration, [_posture(hand.pose("fist"))], 0.1,
                      limits=[_Infeasible()], max_steps=10, tolerance=0.0)
    assert result.stop is Stop.NO_SOLUTION and result.steps == 0
    assert np.array_equal(result.q, hand.neutral()) and result.residual == np.inf


def test_hooks_clipping_and_bounds(hand):
    target = hand.pose("fist")
    seen = []
    half = 0.5 * hand.upper
    result = converge(
        Configuration(hand, hand.neutral()), [_posture(target, gain=1.0)], 1.0,
        limits=[ConfigurationLimit(hand, gain=1.0)], max_steps=3, tolerance=0.0,
        max_displacement=0.1, bounds=(hand.lower, half), record=True,
        before_step=lambda step, c: seen.append(("before", step)),
        after_step=lambda step, c: seen.append(("after", step)),
    )
    assert seen == [(kind, k) for k in range(3) for kind in ("before", "after")]
    steps = np.diff(np.array(result.path), axis=0)
    assert np.abs(steps).max() <= 0.1 + 1e-12
    assert np.all(result.q <= half + 1e-12)
