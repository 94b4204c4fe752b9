"""The checks' SMA step (``cyjplan.schedule.memo.sma_step``) is the module's, bit for bit.

It has the module's thermal constants computed once per parameters; every state it reaches, on
random relay sequences and on a compiled gesture's commands, must equal what
:func:`cyjplan.actuators.sma.sma_step` reaches, field by field and exactly.
"""

from __future__ import annotations

import dataclasses
from unittest import mock

import numpy as np
import pytest

import cyjplan
from cyjplan.actuators import sma as module
from cyjplan.exceptions import InvalidInput
from cyjplan.schedule import commands
from cyjplan.schedule.memo import sma_step


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def test_random_relay_sequences_same_states(hand):
    params = hand.actuation.sma
    rng = np.random.default_rng(3)
    reversals = 0
    for _ in range(20):
        fast = reference = module.initial_state(params)
        for _ in range(400):
            duty = float(rng.choice([0.0, 1.0, rng.random()]))
            dt = float(rng.choice([0.0, rng.exponential(0.05), rng.exponential(2.0)]))
            fast = sma_step(params, fast, duty, dt)
            before = reference.heating
            reference = module.sma_step(params, reference, duty, dt)
            assert dataclasses.astuple(fast) == dataclasses.astuple(reference)
            reversals += before != reference.heating
    assert reversals > 100  # the sequences turn the hysteresis both ways


def test_other_parameters_other_constants(hand):
    params = hand.actuation.sma
    thicker = dataclasses.replace(params, wire_diameter=params.wire_diameter * 1.5)
    state = module.initial_state(params)
    for p in (params, thicker, params):
        assert sma_step(p, state, 1.0, 0.7) == module.sma_step(p, state, 1.0, 0.7)
    assert sma_step(thicker, state, 1.0, 0.7) != sma_step(params, state, 1.0, 0.7)


@pytest.mark.parametrize("duty, dt", [(1.5, 0.1), (-0.1, 0.1), (float("nan"), 0.1),
                                      (1.0, -1e-3), (1.0, float("inf"))])
def test_bad_duty_or_step_is_refused(hand, duty, dt):
    state = module.initial_state(hand.actuation.sma)
    with pytest.raises(InvalidInput):
        module.sma_step(hand.actuation.sma, state, duty, dt)
    with pytest.raises(InvalidInput):
        sma_step(hand.actuation.sma, state, duty, dt)


def test_gesture_histories_same_as_the_module_step(hand):
    from cyjplan.motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule

    act = hand.actuation
    schedule = compile_schedule(hand, gesture_trajectory(hand, "10101"))
    times = np.sort(np.random.default_rng(5).uniform(0.0, schedule.duration, 300))
    fast = commands.histories(schedule, act, times)
    with mock.patch.object(commands, "sma_step", module.sma_step):
        reference = commands.histories(schedule, act, times)
    for a, b in zip(fast, reference, strict=True):
        np.testing.assert_array_equal(a, b)
    assert fast.sma_force.max() > 1.0  # the gesture heats its SMAs [N]
