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

from ..actuators.sma import SmaParams, SmaState, martensite_fraction, stroke, stroke_at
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


def _effective_stroke_at(params: SmaParams, temperature: float, fraction: float) -> float:
    """:func:`effective_stroke` of the state at ``temperature`` [degC] with ``fraction``, [m]."""
    return max(stroke_at(params, temperature, fraction), 0.0)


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


def _bisect_rising(reached: Callable[[float], bool], high: float, low: float,
                   false: float, true: float) -> float:
    """:func:`_bisect` (``good = high``) on a predicate False up to a point and True above it.

    ``false`` and ``true`` [degC] are points already seen False and True: a midpoint at or
    below (above) the highest False (lowest True) seen has that answer without asking
    ``reached``. On a monotone predicate every midpoint gets the answer ``reached`` would
    give, so the steps and the result are :func:`_bisect`'s, bit for bit.
    """
    good, bad = high, low
    for _ in range(60):
        middle = 0.5 * (good + bad)
        if middle <= false:
            bad = middle
        elif middle >= true:
            good = middle
        elif reached(middle):
            good = true = middle
        else:
            bad = false = middle
        if abs(good - bad) < 1e-7:
            break
    return good


TARGETS_KEPT = 100_000
"""Most heating targets remembered per parameter set (then forgotten all at once)."""
_HEAT_TARGETS: dict[int, tuple[SmaParams, dict[tuple[SmaState, float, bool], float]]] = {}
"""By the parameters' identity (hashing a parameter set costs more than a lookup)."""

PROBE = 2e-8
"""Half-width of the bracket probed around a heating target's closed form, in [K]."""


def _held_heating_estimate(params: SmaParams, state: SmaState, contraction: float,
                           hold: float) -> float | None:
    r"""Closed-form peak temperature [degC] whose latched contraction is ``contraction`` [m].

    At the hold temperature the stroke is affine in the martensite fraction,
    :math:`y = a[(\varepsilon_r L - \alpha_A L \Delta T) - \xi(\varepsilon_r L +
    (\alpha_M - \alpha_A) L \Delta T)]`, and heating from the reversal point
    :math:`(T_r, \xi_r)` gives :math:`\xi = \xi_r g_A(T) / g_A(T_r)`: the fraction that
    gives the contraction, then the cosine inverted. None when there is no such temperature
    inside :math:`(A_s, A_f)` or the stroke does not fall with the fraction.
    """
    reversal_temperature, reversal_fraction = _branch(state, True)
    a_s, a_f = params.austenite_start, params.austenite_finish
    span = params.wire_length * (hold - params.ambient_temperature)
    strain = params.recoverable_strain * params.wire_length
    slope = strain + (params.expansion_martensite - params.expansion_austenite) * span
    shape = 1.0 if reversal_temperature <= a_s else (
        0.0 if reversal_temperature >= a_f else 0.5 * (1.0 + math.cos(
            math.pi * (reversal_temperature - a_s) / (a_f - a_s))))
    if slope <= 0.0 or contraction <= 0.0 or reversal_fraction <= 0.0 or shape <= 1e-12:
        return None
    fraction = (strain - params.expansion_austenite * span
                - contraction / params.amplification) / slope
    wanted = fraction * shape / reversal_fraction  # g_A at the peak
    if not 0.0 < wanted < 1.0:
        return None
    return a_s + (a_f - a_s) / math.pi * math.acos(2.0 * wanted - 1.0)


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
        when the contraction is out of reach. Remembered per (parameters, state,
        contraction, held): a relay plan asks the same question again on each pass.
    """
    key = (state, contraction, held)
    known = _HEAT_TARGETS.get(id(params))
    if known is None or known[0] is not params:
        if len(_HEAT_TARGETS) > 64:
            _HEAT_TARGETS.clear()
        known = _HEAT_TARGETS[id(params)] = (params, {})
    found = known[1].get(key)
    if found is None:
        if len(known[1]) > TARGETS_KEPT:
            known[1].clear()
        found = known[1][key] = _heat_target(params, state, contraction, held)
    return found


def _heat_target(params: SmaParams, state: SmaState, contraction: float, held: bool) -> float:
    """:func:`heat_target`, computed."""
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
    if not held or low < params.martensite_start:
        return _bisect(reached, high, low)
    # latched at the hold temperature, the stroke only grows with the peak: probe a narrow
    # bracket around the closed form, and the bisection asks only inside what it leaves open
    false, true = low, high
    estimate = _held_heating_estimate(params, state, contraction, hold)
    if estimate is not None and low < estimate - PROBE and estimate + PROBE < high:
        if reached(estimate + PROBE):
            true = estimate + PROBE
            if not reached(estimate - PROBE):
                false = estimate - PROBE
        else:
            false = estimate + PROBE
    return _bisect_rising(reached, high, low, false, true)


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
