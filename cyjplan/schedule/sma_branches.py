r"""The hysteresis branches of an SMA module: the temperatures that give a contraction.

The martensite fraction only falls on heating above :math:`A_s` and only rises on cooling
below :math:`M_s` (:mod:`cyjplan.actuators.sma`); a contraction reached is kept while the wire
is held at :func:`hold_temperature`. These are the branch computations the relay plans
(:mod:`~cyjplan.schedule.sma_control`) and the reachability checks use: the state reached by
moving monotonically to a temperature, the contraction latched there, and by bisection the
temperature at which heating (cooling) reaches a contraction.

Temperatures in [degC], strokes in [m].
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple, cast

from ..actuators.sma import SmaParams, SmaState, martensite_fraction, stroke
from ..actuators.sma_hold import HOLD_MARGIN as HOLD_MARGIN
from ..actuators.sma_hold import hold_temperature

TEMPERATURE_MARGIN = 10.0
"""A plan never aims the wire above its safe temperature minus this, in [K]."""


def effective_stroke(params: SmaParams, state: SmaState) -> float:
    """Contraction the tendon sees, in [m]: the model's stroke, never below 0.

    A cold (or hot but untransformed, thermally expanded) wire lets the module's slider rest
    on its end stop: the tendon is then held at the module's zero, not beyond.
    """
    return max(stroke(params, state), 0.0)


class _Trial(NamedTuple):
    """The two fields of an :class:`SmaState` its stroke reads: a trial state, unchecked."""

    temperature: float  # [degC]
    martensite_fraction: float


def _effective_stroke_at(params: SmaParams, temperature: float, fraction: float) -> float:
    """:func:`effective_stroke` of the state at ``temperature`` [degC] with ``fraction``, [m]."""
    return max(stroke(params, cast(SmaState, _Trial(temperature, fraction))), 0.0)


# ---- hysteresis branches ----------------------------------------------------------------


def _branch(state: SmaState, heating: bool) -> tuple[float, float]:
    """Reversal point of the branch that heating (cooling) from ``state`` would follow."""
    if state.heating == heating:
        return state.reversal_temperature, state.reversal_fraction
    return state.temperature, state.martensite_fraction


def state_at(params: SmaParams, state: SmaState, temperature: float) -> SmaState:
    """The state reached by moving monotonically from ``state`` to ``temperature``."""
    if temperature == state.temperature:
        return state
    heating = temperature > state.temperature
    reversal_temperature, reversal_fraction = _branch(state, heating)
    xi = martensite_fraction(params, temperature, heating, reversal_temperature,
                             reversal_fraction)
    return SmaState(temperature, xi, reversal_temperature, reversal_fraction, heating)


def _fraction_at(params: SmaParams, state: SmaState, temperature: float) -> float:
    """The martensite fraction of :func:`state_at` (without building the state)."""
    if temperature == state.temperature:
        return state.martensite_fraction
    heating = temperature > state.temperature
    return martensite_fraction(params, temperature, heating, *_branch(state, heating))


def latched_stroke(params: SmaParams, state: SmaState) -> float:
    """Effective stroke once the wire sits at its hold temperature with the present phase.

    Above :math:`M_s` the phase is latched, so this is the contraction the module keeps while
    held; below, the present effective stroke.
    """
    if state.temperature < params.martensite_start:
        return effective_stroke(params, state)
    return _effective_stroke_at(params, hold_temperature(params), state.martensite_fraction)


def holding_stroke(params: SmaParams, tension: float) -> float:
    r"""Smallest latched contraction [m] whose wire holds ``tension`` [N] (:func:`max_tension`).

    The wire holds :math:`F_{max}(1 - \xi)`; the contraction is taken at the hold
    temperature.
    """
    fraction = min(max(tension / params.max_force, 0.0), 1.0)
    return _effective_stroke_at(params, hold_temperature(params), 1.0 - fraction)


def heating_threshold(params: SmaParams, state: SmaState) -> float:
    """Lowest temperature above which heating from ``state`` changes the phase [degC]."""
    reversal_temperature, reversal_fraction = _branch(state, True)
    if reversal_fraction <= 0.0:
        return math.inf
    if reversal_temperature <= params.austenite_start:
        return max(params.austenite_start, state.temperature)
    return state.temperature


def cooling_threshold(params: SmaParams, state: SmaState) -> float:
    """Highest temperature below which cooling from ``state`` changes the phase [degC]."""
    reversal_temperature, reversal_fraction = _branch(state, False)
    if reversal_fraction >= 1.0:
        return -math.inf
    if reversal_temperature >= params.martensite_start:
        return min(params.martensite_start, state.temperature)
    return state.temperature


def _bisect(reached: Callable[[float], bool], good: float, bad: float) -> float:
    """Where ``reached`` starts to hold between ``good`` and ``bad`` [degC], to 1e-7 K.

    ``reached(good)`` holds and ``reached(bad)`` does not; the result is on the good side.
    """
    for _ in range(60):
        middle = 0.5 * (good + bad)
        if reached(middle):
            good = middle
        else:
            bad = middle
        if abs(good - bad) < 1e-7:
            break
    return good


def heat_target(params: SmaParams, state: SmaState, contraction: float, held: bool) -> float:
    """Peak temperature [degC] at which heating from ``state`` reaches ``contraction`` [m].

    Args:
        params: The module.
        state: Where the wire is.
        contraction: The wanted effective stroke [m].
        held: Whether it is wanted at the hold temperature (:func:`latched_stroke`) rather
            than at the peak itself.

    Returns:
        The temperature; capped at the safe temperature minus :data:`TEMPERATURE_MARGIN`
        when the contraction is out of reach.
    """
    cap = params.max_safe_temperature - TEMPERATURE_MARGIN
    low, high = state.temperature, cap
    if low >= high:
        return high

    hold = hold_temperature(params)

    def reached(temperature: float) -> bool:  # latched_stroke of state_at, without the states
        fraction = _fraction_at(params, state, temperature)
        at = hold if held and temperature >= params.martensite_start else temperature
        return _effective_stroke_at(params, at, fraction) >= contraction

    if not reached(high):
        return high
    low = max(low, min(heating_threshold(params, state), high))
    if reached(low):
        return low
    return _bisect(reached, high, low)


def cool_target(params: SmaParams, state: SmaState, contraction: float) -> float:
    """Highest temperature [degC] at which cooling from ``state`` reaches ``contraction`` [m].

    On the cooling branch the phase then stays there while the wire is not reheated.
    """
    floor = params.ambient_temperature + 1e-3
    low, high = floor, state.temperature
    if high <= low:
        return low

    def reached(temperature: float) -> bool:
        fraction = _fraction_at(params, state, temperature)
        return _effective_stroke_at(params, temperature, fraction) <= contraction

    if reached(high):
        return high
    if not reached(low):
        return low
    return _bisect(reached, low, high)
