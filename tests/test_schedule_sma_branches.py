"""The contraction targets found without building trial states equal the states' own.

:func:`heat_target` and :func:`cool_target` bisect on the stroke of the state reached at a
trial temperature; they compute it from the martensite fraction directly. Here the same
bisection runs on :func:`state_at`'s states and :func:`latched_stroke` /
:func:`effective_stroke`, as before, on states along real heating and cooling runs.
"""

import numpy as np
import pytest

from cyjplan.actuators.sma import SmaParams, initial_state, sma_step
from cyjplan.schedule.sma_branches import (
    TEMPERATURE_MARGIN,
    _bisect,
    cool_target,
    effective_stroke,
    heat_target,
    heating_threshold,
    latched_stroke,
    state_at,
)

PARAMS = SmaParams()


def heat_target_from_states(params, state, contraction, held):
    high = params.max_safe_temperature - TEMPERATURE_MARGIN
    low = state.temperature
    if low >= high:
        return high

    def reached(t):
        s = state_at(params, state, t)
        return (latched_stroke(params, s) if held else effective_stroke(params, s)) >= contraction

    if not reached(high):
        return high
    low = max(low, min(heating_threshold(params, state), high))
    return low if reached(low) else _bisect(reached, high, low)


def cool_target_from_states(params, state, contraction):
    low, high = params.ambient_temperature + 1e-3, state.temperature
    if high <= low:
        return low

    def reached(t):
        return effective_stroke(params, state_at(params, state, t)) <= contraction

    if reached(high):
        return high
    return low if not reached(low) else _bisect(reached, low, high)


def states():
    """States along a heating, a partial cooling and a reheating at several duties."""
    out, state = [], initial_state(PARAMS)
    for duty, seconds in [(1.0, 0.4), (1.0, 0.6), (0.6, 1.0), (0.0, 0.5), (0.0, 1.5),
                          (0.4, 0.7), (1.0, 0.3), (0.2, 2.0), (0.0, 4.0)]:
        for _ in range(4):
            state = sma_step(PARAMS, state, duty, seconds / 4)
            out.append(state)
    return out


@pytest.mark.parametrize("held", [False, True])
def test_heat_targets_equal_the_states_own(held):
    for state in states():
        for contraction in np.linspace(0.0, 0.02, 9):
            assert heat_target(PARAMS, state, contraction, held) == heat_target_from_states(
                PARAMS, state, contraction, held)


def test_cool_targets_equal_the_states_own():
    for state in states():
        for contraction in np.linspace(0.0, 0.02, 9):
            assert cool_target(PARAMS, state, contraction) == cool_target_from_states(
                PARAMS, state, contraction)
