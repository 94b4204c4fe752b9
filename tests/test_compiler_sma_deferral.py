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
from cyjplan.schedule import compiler, deferral
from cyjplan.schedule.sma_deferral import executed_near
from cyjplan.schedule.sma_settle import LAG_TOLERANCE, SETTLE_TIME, lagging, moving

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


def _unfiltered(monkeypatch):
    """The cut search without the planned pre-filter (the executed path alone decides)."""
    monkeypatch.setattr(deferral, "unsettled", lambda *args, **kwargs: set())


def test_the_milk_cartons_thumb_swing_is_refused_on_its_executed_path(hand, milk, monkeypatch):
    """Without the check the thumb CMC swings in while the wrist approaches; with it, the
    compiler keeps the CMC's pre-shape before the approach."""
    obj, grasp, motion = milk
    checker = MotionChecker(hand, obj, grasp)
    found: list[set[str]] = []

    def unchecked(*args):
        found.append(executed_near(*args))
        return set()

    _unfiltered(monkeypatch)
    monkeypatch.setattr(compiler, "executed_near", unchecked)
    deferred = cyjplan.compile_schedule(hand, motion, object_check=checker)
    monkeypatch.setattr(compiler, "executed_near", executed_near)
    assert found == [{"thumb"}]
    cmc = _sma_coordinates(hand)
    window = _approach(deferred)
    moved = deferred.plan.at(window.end)[cmc] - deferred.plan.at(window.start)[cmc]
    assert np.abs(moved).max() > np.radians(20.0)  # the CMC swings during the approach
    checked = cyjplan.compile_schedule(hand, motion, object_check=checker)
    monkeypatch.undo()
    window = _approach(checked)
    assert np.allclose(checked.plan.at(window.start)[cmc], checked.plan.at(window.end)[cmc],
                       atol=1e-9)
    assert checked.makespan.duration > deferred.makespan.duration
    assert not cyjplan.validate_schedule(hand, checked)


def test_the_planned_path_refuses_the_milk_cartons_thumb_before_any_reconstruction(
        hand, milk, monkeypatch):
    """The thumb CMC's planned swing still goes on within 1 s of the thumb coming near: the cut
    search refuses it on the planned path, the executed path is never reconstructed, and the
    schedule is the one the executed check alone gives."""
    obj, grasp, motion = milk
    checker = MotionChecker(hand, obj, grasp)
    _unfiltered(monkeypatch)
    alone = cyjplan.compile_schedule(hand, motion, object_check=checker)
    monkeypatch.undo()
    calls: list[object] = []
    monkeypatch.setattr(compiler, "executed_near", lambda *args: calls.append(args) or set())
    filtered = cyjplan.compile_schedule(hand, motion, object_check=checker)
    assert calls == []
    assert filtered.events == alone.events


def _moved_in_approach(schedule, columns):
    window = _approach(schedule)
    return np.abs(schedule.plan.at(window.end)[columns]
                  - schedule.plan.at(window.start)[columns]).max()


def test_a_refusal_keeps_only_the_failing_digits_sma_pre_shape_before_the_approach(hand):
    """The real bottle's power grasp defers the thumb's and the little finger's SMA pre-shapes
    (its executed path passes). Had the little finger failed, only its ab/ad would wait: the
    thumb's CMC still swings in the approach, and the schedule is shorter than with every SMA
    pre-shape before the approach."""
    obj = load_real("bottle")
    grasp = cyjplan.plan_grasp(hand, obj, "cutkosky/1-large-diameter", seed=0)
    motion = cyjplan.plan_motion(hand, obj, grasp)
    checker = MotionChecker(hand, obj, grasp)
    seen: list[set[str]] = []

    def refusing(digits):
        def check(hand, schedule, object_check, tails):
            seen.append(set(tails.until))
            return set(tails.until) & digits
        return check

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(compiler, "executed_near", refusing({"little"}))
        narrowed = cyjplan.compile_schedule(hand, motion, object_check=checker)
        assert seen[0] == {"thumb", "little"} and "little" not in seen[-1]
        patch.setattr(compiler, "executed_near", refusing({"thumb", "little"}))
        motors_only = cyjplan.compile_schedule(hand, motion, object_check=checker)
    little = [hand.q_names.index("little_mcp_abd")]
    deferred = cyjplan.compile_schedule(hand, motion, object_check=checker)
    assert _moved_in_approach(deferred, little) > LAG_TOLERANCE
    assert _moved_in_approach(narrowed, little) < 1e-9
    assert _moved_in_approach(narrowed, _sma_coordinates(hand)) > LAG_TOLERANCE
    assert _moved_in_approach(motors_only, little + _sma_coordinates(hand)) < 1e-9
    assert narrowed.makespan.duration < motors_only.makespan.duration - 0.02
    assert not cyjplan.validate_schedule(hand, narrowed)


def _ramp(hand, times, values, column):
    """A plan in which one coordinate follows ``values`` [rad] at ``times`` [s]."""
    q = np.zeros((len(times), hand.nq))
    q[:, column] = values
    return Plan(np.asarray(times, dtype=float), q, tuple(["open"] * len(times)),
                q_names=hand.q_names)


def test_a_coordinate_still_moving_before_its_digit_comes_near_is_caught(hand):
    column = hand.q_names.index("thumb_cmc_abd")
    swing = _ramp(hand, [0.0, 1.0, 1.2, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    assert moving(swing, [column], 1.2 - SETTLE_TIME + 0.1, 1.2 + 0.1)
    assert not moving(swing, [column], 1.2, 5.0)
    small = _ramp(hand, [0.0, 1.0, 5.0], [0.0, 0.0, 0.9 * LAG_TOLERANCE], column)
    assert not moving(small, [column], 0.0, 5.0)


def test_an_executed_coordinate_behind_its_plan_is_caught(hand):
    """Planned: the swing ends at 1.2 s; executed: it ends 0.5 s later."""
    column = hand.q_names.index("thumb_cmc_abd")
    planned = _ramp(hand, [0.0, 1.0, 1.2, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    late = _ramp(hand, [0.0, 1.5, 1.7, 5.0], [0.0, 0.0, 0.9, 0.9], column)
    assert lagging(late, planned, [column], 1.2, 5.0)
    assert not lagging(planned, planned, [column], 1.2, 5.0)
    assert not lagging(late, planned, [column], 1.7, 5.0)  # arrived: both at rest after
