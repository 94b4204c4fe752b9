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


def test_bracketed_bisection_takes_the_plain_steps():
    """Known answers outside the bracket change nothing on a monotone predicate."""
    from cyjplan.schedule.sma_branches import _bisect_rising

    rng = np.random.default_rng(3)
    for threshold in rng.uniform(88.0, 120.0, 200):
        def reached(t, threshold=threshold):
            return t >= threshold

        plain = _bisect(reached, 120.0, 88.0)
        for width in (0.0, 1e-9, 1e-7, 1e-3, 5.0):
            false = max(88.0, threshold - width - 1e-12)
            true = min(120.0, threshold + width)
            assert _bisect_rising(reached, 120.0, 88.0, false, true) == plain


def test_held_heating_estimate_gives_the_contraction():
    """The closed form's peak, latched at the hold temperature, has the wanted stroke."""
    from cyjplan.schedule.sma_branches import _held_heating_estimate, hold_temperature

    hold = hold_temperature(PARAMS)
    found = 0
    for state in states() + [initial_state(PARAMS)]:
        for contraction in np.linspace(0.0005, 0.0175, 12):
            peak = _held_heating_estimate(PARAMS, state, float(contraction), hold)
            if peak is None or peak <= state.temperature:
                continue  # no such peak, or the contraction was passed already
            found += 1
            reached = latched_stroke(PARAMS, state_at(PARAMS, state, peak))
            assert abs(reached - contraction) < 1e-9
            assert abs(heat_target(PARAMS, state, float(contraction), True) - peak) < 1e-6
    assert found > 20


def test_heat_targets_are_remembered_by_value():
    state = sma_step(PARAMS, initial_state(PARAMS), 1.0, 0.3)
    first = heat_target(PARAMS, state, 0.01, True)
    again = sma_step(PARAMS, initial_state(PARAMS), 1.0, 0.3)
    assert again is not state and heat_target(PARAMS, again, 0.01, True) == first


def test_constants_follow_the_parameters():
    """The derived numbers are the properties' own, per parameter set."""
    import dataclasses

    from cyjplan.actuators.sma import sma_constants, stroke, stroke_at

    thicker = dataclasses.replace(PARAMS, wire_diameter=PARAMS.wire_diameter * 1.5)
    for params in (PARAMS, thicker, PARAMS):
        c = sma_constants(params)
        assert (c.tau, c.power, c.conductance, c.max_force) == (
            params.time_constant, params.heating_power, params.conductance, params.max_force)
        for state in states():
            assert stroke_at(params, state.temperature, state.martensite_fraction) == stroke(
                params, state)
    assert sma_constants(thicker).tau > sma_constants(PARAMS).tau
