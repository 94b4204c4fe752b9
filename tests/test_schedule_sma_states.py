"""``commands.sma_states`` and ``histories`` against a step at every time, bit for bit.

``sma_states`` does not step a module that sits at its steady state for its duty (a cold
unpowered wire): each such step would return the state unchanged. The states must be those of
the plain loop that steps at every time, and the histories' strokes and forces those of
``effective_stroke`` and ``max_tension`` of each state.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import cyjplan
from cyjplan.actuators.sma import initial_state, max_tension
from cyjplan.schedule import commands
from cyjplan.schedule.memo import sma_step
from cyjplan.schedule.sma_branches import effective_stroke


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def _stepped(changes, values, params, times):
    """The states at ``times``, stepping through every change and every time in time order."""
    points = sorted([(float(t), 0, float(v)) for t, v in zip(changes, values, strict=True)]
                    + [(float(t), 1, 0.0) for t in times])  # a change before a time at one time
    state, duty, now, out = initial_state(params), 0.0, 0.0, []
    for when, is_time, value in points:
        state = sma_step(params, state, duty, max(when - now, 0.0))
        now = max(when, now)
        if is_time:
            out.append(state)
        else:
            duty = value
    return out


@pytest.mark.parametrize("seed", range(6))
def test_states_equal_a_step_at_every_time(hand, seed):
    params = hand.actuation.sma
    rng = np.random.default_rng(seed)
    changes = np.sort(rng.uniform(0.5, 20.0, 8))
    values = rng.choice([0.0, 0.0, 1.0, 0.3], 8)
    times = np.unique(np.concatenate([np.sort(rng.uniform(0.0, 25.0, 400)), changes[:3]]))
    command = commands.Commands(("sma",), (changes,), (values,))
    fast = commands.sma_states(command, 0, params, times)
    reference = _stepped(changes, values, params, times)
    assert len(fast) == len(times)
    for a, b in zip(fast, reference, strict=True):
        assert dataclasses.astuple(a) == dataclasses.astuple(b)
    assert fast[0] == initial_state(params)  # cold and unpowered until the first change
    assert max(s.temperature for s in fast) > params.ambient_temperature + 5.0


def test_histories_strokes_and_forces_are_each_states(hand):
    from cyjplan.motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule

    act = hand.actuation
    schedule = compile_schedule(hand, gesture_trajectory(hand, "10101"))
    times = np.linspace(0.0, schedule.duration, 200)
    history = commands.histories(schedule, act, times)
    command = commands.Commands.from_schedule(schedule, act.names)
    heated = 0
    for j, c in enumerate(act.sma_index):
        if len(command.times[int(c)]) == 0:
            continue
        states = _stepped(command.times[int(c)], command.values[int(c)], act.sma, times)
        assert np.array_equal(history.sma_stroke[:, j], [effective_stroke(act.sma, s)
                                                         for s in states])
        assert np.array_equal(history.sma_force[:, j], [max_tension(act.sma, s) for s in states])
        assert np.array_equal(history.sma_temperature[:, j], [s.temperature for s in states])
        heated += history.sma_force[:, j].max() > 1.0
    assert heated >= 1  # the gesture heats an SMA [N]
