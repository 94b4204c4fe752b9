"""A schedule's checks computed once and shared give exactly what computing them afresh gives.

Each comparison is bit for bit: the shared reconstruction and verdict of a schedule (the
compiler's gate check, the caller's validation, the path without the object going on from the
path with it) against the same computations made from scratch on a fresh copy of the schedule
(read back from its JSON, so nothing is shared), in the order the code before the memo made
them.
"""

import dataclasses
from unittest import mock

import numpy as np
import pytest

from cyjplan.motion import gesture_trajectory
from cyjplan.schedule import (
    Schedule,
    compile_schedule,
    motor_rules,
    reconstruct,
    validate_schedule,
    validator,
)
from cyjplan.schedule import memo as schedule_memo
from cyjplan.schedule.commands import Commands, histories, motor_positions
from cyjplan.schedule.executed import object_stops, tensions_at

GESTURES = ("01100", "10101", "11111")


def fresh(schedule: Schedule) -> Schedule:
    """An equal schedule that shares nothing computed with ``schedule``."""
    copy = Schedule.from_json(schedule.to_json())
    assert copy == schedule and copy is not schedule
    return copy


def assert_same_path(a, b):
    for field in dataclasses.fields(a):
        x, y = getattr(a, field.name), getattr(b, field.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and np.array_equal(x, y), field.name
        else:
            assert x == y, field.name


def every_event_solved(hand, act, schedule, path, commands, times):
    return tensions_at(hand, schedule, path, times, act)


def old_violations(hand, schedule):
    """The validator as it was before the memo: every path reconstructed in full, afresh, and
    the equilibrium solved at every motor event."""
    act = hand.actuation
    path = reconstruct(hand, fresh(schedule))
    free = path
    stops = object_stops(hand, schedule)
    if stops is not None:
        without = reconstruct(hand, fresh(schedule), with_object=False)
        if validator._past_stops(without, stops) > validator.SQUEEZE_ALLOWANCE:
            free = without
    commands = Commands.from_schedule(schedule, act.names)
    antagonists = validator._antagonist_violations(act, path)
    named = {v.channel for v in antagonists}
    antagonists += [v for v in validator._antagonist_violations(act, free)
                    if v.channel not in named]
    with mock.patch.object(motor_rules, "_event_tensions", every_event_solved):
        motors = validator.motor_violations(hand, act, schedule, path, commands)
    out = (motors
           + validator._sma_violations(act, schedule, path, commands)
           + antagonists + validator._collision_violations(free))
    return sorted(out, key=lambda v: (-1.0 if v.time is None else v.time, v.rule))


def check_shared(hand, schedule):
    """Every shared result of ``schedule`` against its afresh computation."""
    path = reconstruct(hand, schedule)
    assert reconstruct(hand, schedule) is path  # computed once
    violations = validate_schedule(hand, schedule, executed=path)
    assert violations == old_violations(hand, schedule)
    assert validate_schedule(hand, schedule) == violations
    assert validate_schedule(hand, fresh(schedule)) == violations
    assert_same_path(path, reconstruct(hand, fresh(schedule)))
    # without the object: going on from the path with it, and solved alone
    assert_same_path(reconstruct(hand, schedule, with_object=False),
                     reconstruct(hand, fresh(schedule), with_object=False))
    other = fresh(schedule)  # the other order: without the object first
    without = reconstruct(hand, other, with_object=False, collisions=False)
    assert_same_path(reconstruct(hand, other), path)
    assert np.array_equal(without.q, reconstruct(hand, fresh(schedule), with_object=False).q)
    # with friction, the prediction's model
    assert_same_path(reconstruct(hand, schedule, friction=True),
                     reconstruct(hand, fresh(schedule), friction=True))
    return violations


@pytest.fixture(scope="module")
def gesture_schedules(hand):
    return {name: compile_schedule(hand, gesture_trajectory(hand, name)) for name in GESTURES}


@pytest.mark.parametrize("name", GESTURES)
def test_a_gesture_schedule_shares_exactly(hand, gesture_schedules, name):
    assert check_shared(hand, gesture_schedules[name]) == []


def test_remembered_self_distances_do_not_change_a_compile(hand):
    trajectory = gesture_trajectory(hand, "11011")
    schedule_memo.clear()
    cold = compile_schedule(hand, trajectory)
    warm = compile_schedule(hand, trajectory)  # every self distance remembered
    assert warm == cold and warm.events == cold.events


def test_motor_commands_at_many_times_equal_one_at_a_time(hand, gesture_schedules):
    schedule = gesture_schedules["10101"]
    act = hand.actuation
    commands = Commands.from_schedule(schedule, act.names)
    times = np.unique(np.concatenate([np.linspace(-0.1, schedule.duration + 0.1, 777),
                                      *commands.times]))
    for c in range(len(act.names)):
        expected = [commands.value_at(c, float(t)) for t in times]
        assert np.array_equal(commands.values_at(c, times), expected)
    states = histories(schedule, act, times)
    for j, c in enumerate(act.motor_index):
        start = schedule.initial.position(act.names[int(c)])
        assert np.array_equal(states.motor_position[:, j], motor_positions(
            commands, int(c), start, act.motor.speed, act.motor.stroke, times))


def test_a_schedule_read_again_is_checked_afresh(hand, gesture_schedules):
    schedule = gesture_schedules["01100"]
    validate_schedule(hand, schedule)
    copy = fresh(schedule)
    assert schedule_memo.schedule_memo(copy, hand, hand.actuation) == {}
    assert reconstruct(hand, copy) is not reconstruct(hand, schedule)


@pytest.mark.parametrize("obj, posture", [("bottle_550ml", "schlesinger/cylindrical"),
                                          ("tennis_ball", "cutkosky/14-tripod"),
                                          ("sphere_40mm", "schlesinger/three-finger-pinch")])
def test_a_grasp_schedule_shares_exactly(hand, plans, obj, posture):
    _, motion = plans.motion(obj, posture)
    schedule = compile_schedule(hand, motion)  # a wrap's gate check is made in here
    assert object_stops(hand, schedule) is not None  # the path without the object differs
    check_shared(hand, schedule)
    again = compile_schedule(hand, motion)
    assert again == schedule and again.events == schedule.events


def test_the_default_path_passed_in_shares_the_verdict(hand, gesture_schedules):
    """A caller that reconstructs first and passes the path (``check_schedule``) gets the
    verdict worked out once: the physical rules are not judged a second time."""
    from cyjplan.schedule.executed import is_reconstruction

    schedule = fresh(gesture_schedules["11111"])
    path = reconstruct(hand, schedule)
    assert is_reconstruction(hand, schedule, hand.actuation, path)
    assert not is_reconstruction(hand, schedule, hand.actuation,
                                 reconstruct(hand, schedule, collisions=False))
    first = validate_schedule(hand, schedule, executed=path)
    with mock.patch.object(validator, "physics_violations",
                           side_effect=AssertionError("judged again")):
        assert validate_schedule(hand, schedule, executed=path) == first
        assert validate_schedule(hand, schedule) == first
    assert first == validate_schedule(hand, fresh(schedule))
