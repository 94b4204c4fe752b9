r"""Relay duty plans for an SMA module, from its thermal model (feed-forward, exact).

The module's lumped thermal model (:mod:`cyjplan.actuators.sma`) is exact for a constant duty
over a step, so a plan can be computed rather than tuned: to bring the wire from
:math:`T_0` to :math:`T_1` in :math:`\Delta`, the duty is

.. math::

    T_\infty = \frac{T_1 - T_0 e^{-\Delta/\tau}}{1 - e^{-\Delta/\tau}}, \qquad
    u = \frac{T_\infty - T_{amb}}{T_\infty(1) - T_{amb}},

quantized to the firmware's 255 levels (:data:`DUTY_LEVELS`); the level is rounded so that the
wire reaches :math:`T_1` within the step, and the step is split where it does (millisecond
resolution), the rest of it holding just short of :math:`T_1`. Heating needs
:math:`u \le 1` and cooling :math:`u \ge 0`; when the step is too short the plan asks for a
longer one (the compiler then slows the path there).

**Using the hysteresis.** The martensite fraction only falls on heating above :math:`A_s`
and only rises on cooling below :math:`M_s`. Once a contraction is reached, the wire is held
at :data:`HOLD_TEMPERATURE` (:math:`M_s` + 5 K): the contraction stays latched, the hold costs
a duty of about 0.15, and releasing later only needs 5 K of cooling before the wire starts to
lengthen. The target of a contraction is computed for the hold temperature (the wire's
thermal expansion between the peak and the hold is tens of micrometres, which matters on the
2.35 mm lateral tendons). Before a contraction the wire is pre-heated at full power to just
below the temperature at which its transformation resumes (:func:`heating_threshold`),
starting as late as possible; before a release it is pre-cooled to just above :math:`M_s`.
The branch computations (the state reached, the temperature that gives a contraction) are in
:mod:`~cyjplan.schedule.sma_branches`.

Temperatures in [degC], times in [ms] on the firmware's 1 ms grid, strokes in [m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import (
    SmaParams,
    SmaState,
    cooling_time,
    heating_time,
    initial_state,
    steady_state_temperature,
)
from .memo import sma_step  # the module's step, bit for bit, with its constants kept
from .sma_branches import (  # noqa: F401 (the branches are read from here too)
    HOLD_MARGIN,
    TEMPERATURE_MARGIN,
    cool_target,
    cooling_threshold,
    effective_stroke,
    heat_target,
    heating_threshold,
    hold_temperature,
    holding_stroke,
    latched_stroke,
    state_at,
)

DUTY_LEVELS = 255
"""Relay duty resolution of the firmware: duty = k / 255 (docs/protocol.md, section 9)."""

READY_MARGIN = 1.0
"""Pre-heating (pre-cooling) stops this far short of the transformation threshold, in [K]."""

SETTLED = 1.0
"""Within this of a hold temperature the plan just holds a constant duty level, in [K]."""

IDLE_STEP_MS = 100
"""Granularity of the pre-heat and pre-cool decisions while the contraction is idle, [ms]."""


def quantize(duty: float) -> float:
    """Nearest firmware duty level k / 255."""
    return round(min(max(duty, 0.0), 1.0) * DUTY_LEVELS) / DUTY_LEVELS


def _level_up(duty: float) -> float:
    return min(math.ceil(min(max(duty, 0.0), 1.0) * DUTY_LEVELS - 1e-9), DUTY_LEVELS) / DUTY_LEVELS


def _level_down(duty: float) -> float:
    return max(math.floor(min(max(duty, 0.0), 1.0) * DUTY_LEVELS + 1e-9), 0) / DUTY_LEVELS


def exact_duty(params: SmaParams, start: float, target: float, duration: float) -> float:
    """Duty (unclipped) that takes the wire from ``start`` to ``target`` in ``duration`` [s]."""
    if duration <= 0.0:
        return math.inf if target > start else -math.inf
    decay = math.exp(-duration / params.time_constant)
    final = (target - start * decay) / (1.0 - decay)
    full = steady_state_temperature(params, 1.0)
    ambient = params.ambient_temperature
    return (final - ambient) / (full - ambient)


def holding_duty(params: SmaParams, temperature: float) -> float:
    """Duty whose steady state is ``temperature`` [degC], clipped to [0, 1] (not quantized)."""
    duty = (temperature - params.ambient_temperature) * params.conductance / params.heating_power
    return min(max(duty, 0.0), 1.0)


def crossing_time(params: SmaParams, start: float, target: float, duty: float) -> float:
    """Time [s] for the wire to go from ``start`` to ``target`` at ``duty`` (inf: never)."""
    final = steady_state_temperature(params, duty)
    if target == start:
        return 0.0
    ratio = (target - final) / (start - final) if start != final else -1.0
    if not 0.0 < ratio <= 1.0:
        return math.inf
    return -params.time_constant * math.log(ratio)


# ---- segments on the millisecond grid ---------------------------------------------------


@dataclass
class DutyPlan:
    """A relay plan being built: ``(start [ms], duty)`` segments and the state at the end.

    Attributes:
        params: The module.
        state: State at :attr:`time`.
        time: End of the plan so far [ms].
        segments: ``(start [ms], duty)``, in order; a duty lasts until the next segment.
        peak: Highest temperature since the last contraction started [degC].
    """

    params: SmaParams
    state: SmaState
    time: int = 0
    segments: list[tuple[int, float]] = field(default_factory=list)
    peak: float = -math.inf

    @classmethod
    def cold(cls, params: SmaParams) -> DutyPlan:
        """A plan starting from a cold module at time 0."""
        state = initial_state(params)
        return cls(params, state, 0, [], state.temperature)

    def run(self, duty: float, milliseconds: int) -> None:
        """Apply a duty (quantized) for a number of milliseconds."""
        if milliseconds <= 0:
            return
        duty = quantize(duty)
        if not self.segments or self.segments[-1][1] != duty:
            self.segments.append((self.time, duty))
        self.state = sma_step(self.params, self.state, duty, milliseconds * 1e-3)
        self.peak = max(self.peak, self.state.temperature)
        self.time += milliseconds

    def land(self, target: float, milliseconds: int) -> int:
        """Bring the wire to ``target`` [degC] within ``milliseconds``, then hold near it.

        Returns:
            The milliseconds the move needs (more than given: not reachable in time; the plan
            then drives at full power, or lets the wire cool unpowered, for the whole time).
        """
        params, start = self.params, self.state.temperature
        if milliseconds <= 0:
            if abs(target - start) < 1e-9:
                return 0
            need = (heating_time(params, target, 1.0, start) if target > start
                    else cooling_time(params, start, target))
            return math.ceil(need * 1e3) if math.isfinite(need) else 10**9
        if abs(target - start) < 1e-9:
            self.run(holding_duty(params, target), milliseconds)
            return milliseconds
        duty = exact_duty(params, start, target, milliseconds * 1e-3)
        rising = target > start
        if rising and duty > 1.0:
            self.run(1.0, milliseconds)
            need = heating_time(params, target, 1.0, start)
            return math.ceil(need * 1e3) if math.isfinite(need) else 10**9
        if not rising and duty < 0.0:
            self.run(0.0, milliseconds)
            need = cooling_time(params, start, target)
            return math.ceil(need * 1e3) if math.isfinite(need) else 10**9
        level = _level_up(duty) if rising else _level_down(duty)
        crossing = round(crossing_time(params, start, target, level) * 1e3)
        crossing = min(max(crossing, 0), milliseconds)
        self.run(level, crossing)
        rest = milliseconds - crossing
        if rest > 0:
            now = self.state.temperature
            hold = holding_duty(params, now)
            self.run(_level_down(hold) if rising else _level_up(hold), rest)
        return milliseconds

    def hold(self, target: float, milliseconds: int, side: int = 0) -> None:
        """Hold the wire at ``target`` [degC]: land on it, then keep one duty level.

        Args:
            target: The temperature.
            milliseconds: For how long.
            side: -1 to stay at or below ``target`` (the level rounded down), +1 at or above,
                0 nearest.
        """
        if abs(self.state.temperature - target) > SETTLED:
            self.land(target, milliseconds)
            return
        duty = holding_duty(self.params, target)
        level = _level_down(duty) if side < 0 else _level_up(duty) if side > 0 else quantize(duty)
        self.run(level, milliseconds)


def plan_sma(
    params: SmaParams,
    role: str,
    times: NDArray[np.int64],
    desired: NDArray[np.float64],
    ceiling: NDArray[np.float64],
    engaged: NDArray[np.bool_],
) -> tuple[DutyPlan, dict[int, int]]:
    """The relay plan of one SMA along its digit's timed path.

    Args:
        params: The module.
        role: Its role (:class:`~cyjplan.tendons.actuation.ChannelActuation`): ``"spring"``
            and ``"pair"`` hold a position (their contraction may also be lowered on purpose),
            ``"extensor"`` only assists and is switched off after each contraction.
        times: Knot times [ms], shape (m + 1,), non-decreasing.
        desired: Contraction wanted at each knot [m] (0: none).
        ceiling: Largest contraction allowed at each knot [m] (beyond it the SMA would pull
            against its antagonist or past the planned pose).
        engaged: Whether the SMA holds its contraction at each knot (else it is switched off
            once idle).

    Returns:
        The plan, and the knot intervals that were too short with the durations they need
        [ms] (empty when the plan keeps up everywhere). The plan itself is made with those
        longer intervals (its times run ahead of ``times`` by the extensions).
    """
    eps_rise, eps_fall, eps_ceiling = 2e-6, 1e-5, 2e-6
    positioning = role in ("spring", "pair")
    plan = DutyPlan.cold(params)
    requests: dict[int, int] = {}
    m = len(times) - 1
    offset = 0  # [ms] the intervals lengthened so far
    ahead = _ahead(desired, ceiling)

    def latched(state: SmaState) -> float:
        return latched_stroke(params, state) if positioning else effective_stroke(params, state)

    def worst(state: SmaState) -> float:
        return max(effective_stroke(params, state), latched_stroke(params, state))

    for k in range(m):
        n = int(times[k + 1]) - int(times[k])
        state = plan.state
        y = latched(state)
        rise = desired[k + 1] > y + eps_rise
        forced = worst(state) > ceiling[k + 1] + eps_ceiling
        lower = positioning and desired[k + 1] < y - eps_fall
        if rise and not forced:
            target = heat_target(params, state, float(desired[k + 1]), held=positioning)
            need = _need(params, state.temperature, target, n)
            ramp = k + 2 <= m and desired[k + 2] > desired[k + 1] + eps_rise
            if ramp and need <= n:
                # in the middle of a ramp one level per interval is enough
                duty = exact_duty(params, state.temperature, target, n * 1e-3)
                plan.run(min(_level_down(duty) if duty < 1.0 else 1.0, 1.0), n)
            else:
                plan.land(target, max(n, need))
        elif forced or lower:
            goal = max(min(float(desired[k + 1]) if positioning else 0.0,
                           float(ceiling[k + 1])), 0.0)
            target = cool_target(params, state, goal)
            needed = (cool_target(params, state, max(float(ceiling[k + 1]), 0.0)) if forced
                      else target)
            need = _need(params, state.temperature, needed, n)
            plan.land(target, max(n, need))
        else:
            _idle(plan, k, plan.time + n, times, offset, desired, ceiling, engaged, positioning,
                  ahead)
            need = n
        if need > n:
            requests[k] = need
            offset += need - n
    return plan, requests


def _need(params: SmaParams, start: float, target: float, milliseconds: int) -> int:
    """Milliseconds needed to take the wire from ``start`` to ``target`` [degC]."""
    if abs(target - start) < 1e-9:
        return milliseconds
    duty = exact_duty(params, start, target, milliseconds * 1e-3)
    if target > start and duty > 1.0:
        need = heating_time(params, target, 1.0, start)
    elif target < start and duty < 0.0:
        need = cooling_time(params, start, target)
    else:
        return milliseconds
    return math.ceil(need * 1e3) + 1 if math.isfinite(need) else 10**9


def _ahead(desired: NDArray[np.float64], ceiling: NDArray[np.float64]
           ) -> tuple[list[float], list[float], list[float]]:
    """From each knot on, the largest and smallest contraction wanted and the lowest ceiling.

    Index ``j`` holds ``max(desired[j:])``, ``min(desired[j:])`` and ``min(ceiling[j:])`` [m]
    (exact: no rounding in a maximum); one past the last knot, -inf, inf, inf.
    """
    def suffix(values: NDArray[np.float64], ufunc: np.ufunc, empty: float) -> list[float]:
        values = np.asarray(values, dtype=float)
        return ufunc.accumulate(values[::-1])[::-1].tolist() + [empty] if len(values) else [
            empty]

    return (suffix(desired, np.maximum, -np.inf), suffix(desired, np.minimum, np.inf),
            suffix(ceiling, np.minimum, np.inf))


def _idle(plan: DutyPlan, k: int, t1: int, times, offset: int, desired, ceiling, engaged,
          positioning: bool, ahead: tuple[list[float], list[float], list[float]]) -> None:
    """Fill [plan.time, t1] while the contraction needs no change: hold, pre-heat, pre-cool.

    ``ahead`` is :func:`_ahead` of ``desired`` and ``ceiling``.
    """
    params = plan.params
    m = len(times) - 1
    j = min(k + 2, len(ahead[0]) - 1)
    ahead_high, ahead_low, ahead_ceiling = ahead[0][j], ahead[1][j], ahead[2][j]
    while plan.time < t1:
        state = plan.state
        y = latched_stroke(params, state) if positioning else effective_stroke(params, state)
        worst = max(effective_stroke(params, state), latched_stroke(params, state))
        rise_at = fall_at = None
        if (ahead_high > y + 2e-6 or worst > ahead_ceiling + 2e-6
                or (positioning and ahead_low < y - 1e-5)):
            for j in range(k + 2, m + 1):
                if desired[j] > y + 2e-6:
                    rise_at = int(times[j - 1]) + offset
                    break
                if worst > ceiling[j] + 2e-6 or (positioning and desired[j] < y - 1e-5):
                    fall_at = int(times[j - 1]) + offset
                    break
        step = min(IDLE_STEP_MS, t1 - plan.time)
        holding = bool(engaged[k + 1]) and y > 2e-6
        base = hold_temperature(params) if holding else None
        floor = base if base is not None else params.ambient_temperature
        if rise_at is not None:
            ready = heating_threshold(params, state) - READY_MARGIN
            remaining = rise_at - (plan.time + step)
            started = state.temperature > floor + SETTLED  # pre-heating is under way
            if ready > floor and (started or remaining * 1e-3 < heating_time(
                params, ready, 1.0, _after(plan, base, step)
            ) + 1e-3):
                plan.hold(ready, step, side=-1)
                continue
        if fall_at is not None:
            ready = cooling_threshold(params, state) + READY_MARGIN
            remaining = fall_at - (plan.time + step)
            if ready < state.temperature and remaining * 1e-3 < cooling_time(
                params, _after(plan, base, step), ready
            ) + 1e-3:
                plan.hold(ready, step, side=+1)
                continue
        if base is None:
            plan.run(0.0, step)
        else:
            plan.hold(base, step)


def _after(plan: DutyPlan, base: float | None, milliseconds: int) -> float:
    """Wire temperature after ``milliseconds`` of the baseline (hold at ``base`` or off)."""
    params, state = plan.params, plan.state
    if base is None:
        return sma_step(params, state, 0.0, milliseconds * 1e-3).temperature
    duty = exact_duty(params, state.temperature, base, milliseconds * 1e-3)
    return sma_step(params, state, min(max(duty, 0.0), 1.0), milliseconds * 1e-3).temperature
