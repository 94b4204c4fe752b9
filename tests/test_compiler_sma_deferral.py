"""An SMA pre-shape deferred into the approach is kept only where its executed path passes.

The real milk carton's adducted-thumb wrap: deferring the thumb CMC's heating and swing into
the approach keeps its planned path clear, but in MuJoCo the swing lags and knocks the carton
over (measured: moved 109 mm, 90 deg, not lifted); the executed-path check refuses it. The
closed-form parts: a coordinate that is still moving, or moves otherwise than planned.
"""

import numpy as np
import pytest

import cyjplan
from cyjplan.motion import Plan
from cyjplan.motion.collision import MotionChecker
from cyjplan.motion.phase import Phase
from cyjplan.objects.real_set import load_real
from cyjplan.schedule import compiler
from cyjplan.schedule.sma_deferral import (
    LAG_TOLERANCE,
    SETTLE_TIME,
    _lagging,
    _moving,
    executed_near,
)

POSTURE = "cutkosky/4-adducted-thumb"


@pytest.fixture(scope="module")
def milk(hand):
    obj = load_real("milk_carton")
    grasp = cyjplan.plan_grasp(hand, obj, POSTURE, seed=0)
    motion = cyjplan.plan_motion(hand, obj, grasp)
    return obj, grasp, motion


def _sma_coordinates(hand):
    return [hand.q_names.index(n) for n in ("thumb_cmc_abd", "thumb_cmc_rot")]


def _approach(schedule):
    return next(w for w in schedule.timing.phases if w.phase.phase is Phase.APPROACH)


def test_the_milk_cartons_thumb_swing_is_refused_on_its_executed_path(hand, milk, monkeypatch):
    """Without the check the thumb CMC swings in while the wrist approaches; with it, the
    compiler keeps the CMC's pre-shape before the approach."""
    obj, grasp, motion = milk
    checker = MotionChecker(hand, obj, grasp)
    found: list[set[str]] = []

    def unchecked(*args):
        found.append(executed_near(*args))
        return set()

    monkeypatch.setattr(compiler, "executed_near", unchecked)
    deferred = cyjplan.compile_schedule(hand, motion, object_check=checker)
    monkeypatch.undo()
    assert found == [{"thumb"}]
    cmc = _sma_coordinates(hand)
    window = _approach(deferred)
    moved = deferred.plan.at(window.end)[cmc] - deferred.plan.at(window.start)[cmc]
    assert np.abs(moved).max() > np.radians(20.0)  # the CMC swings during the approach
    checked = cyjplan.compile_schedule(hand, motion, object_check=checker)
    window = _approach(checked)
    assert np.allclose(checked.plan.at(window.start)[cmc], checked.plan.at(window.end)[cmc],
                       atol=1e-9)
    assert checked.makespan.duration > deferred.makespan.duration
    assert not cyjplan.validate_schedule(hand, checked)


def _ramp(hand, times, values, column):
    """A plan in which one coordinate follows ``values`` [rad] at ``times`` [s]."""
    q = np.zeros((len(times), hand.nq))
    q[:, column] = values
    return Plan(np.asarray(times, dtype=float), q, tuple(["open"] * len(times)),
                q_names=hand.q_names)


def test_a_coordinate_still_moving_before_its_digit_comes_near_is_caught(hand):
    column = hand.q_names.index("thumb_cmc_abd")
    swing = _ramp(hand, [0.0, 1.0, 1.2, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    assert _moving(swing, [column], 1.2 - SETTLE_TIME + 0.1, 1.2 + 0.1)
    assert not _moving(swing, [column], 1.2, 5.0)
    small = _ramp(hand, [0.0, 1.0, 5.0], [0.0, 0.0, 0.9 * LAG_TOLERANCE], column)
    assert not _moving(small, [column], 0.0, 5.0)


def test_an_executed_coordinate_behind_its_plan_is_caught(hand):
    """Planned: the swing ends at 1.2 s; executed: it ends 0.5 s later."""
    column = hand.q_names.index("thumb_cmc_abd")
    planned = _ramp(hand, [0.0, 1.0, 1.2, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    late = _ramp(hand, [0.0, 1.5, 1.7, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    assert _lagging(late, planned, [column], 1.2, 5.0)
    assert not _lagging(planned, planned, [column], 1.2, 5.0)
    assert not _lagging(late, planned, [column], 1.7, 5.0)  # arrived: both at rest after
