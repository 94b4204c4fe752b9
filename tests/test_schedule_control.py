"""The actuator-level planners: motor switching (motor_control) and SMA duties (sma_control)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan.actuators.sma import SmaParams, SmaState, initial_state, max_tension, sma_step
from cyjplan.schedule.motor_control import track
from cyjplan.schedule.sma_control import (
    DUTY_LEVELS,
    DutyPlan,
    cool_target,
    effective_stroke,
    exact_duty,
    heat_target,
    hold_temperature,
    holding_stroke,
    latched_stroke,
    plan_sma,
    state_at,
)

V = 1.1667e-3  # [m/s]
PARAMS = SmaParams()


def position(changes, start, t):
    """Nut position [m] at time t [ms] under the command changes."""
    x, last, command = start, 0, 0
    for time, new in changes:
        if time > t:
            break
        x += command * V * 1e-3 * (time - last)
        last, command = time, new
    return x + command * V * 1e-3 * (t - last)


@st.composite
def profiles(draw):
    """A piecewise-linear nut profile whose speed never exceeds the motor's."""
    n = draw(st.integers(2, 12))
    times, x = [0], [draw(st.floats(0.0, 5e-3))]
    for _ in range(n):
        duration = draw(st.integers(1, 3000))
        ratio = draw(st.floats(-1.0, 1.0))
        times.append(times[-1] + duration)
        x.append(x[-1] + ratio * V * duration * 1e-3)
    return np.array(times), np.array(x)


@settings(max_examples=150, deadline=None)
@given(profiles(), st.sampled_from([0.05e-3, 0.1e-3, 0.5e-3]))
def test_motor_leads_by_at_most_the_tolerance_and_arrives(profile, tolerance):
    times, x = profile
    changes, final = track(times, x, float(x[0]), V, tolerance)
    assert all(a[0] <= b[0] for a, b in zip(changes, changes[1:], strict=False))
    assert all(c in (-1, 0, 1) for _, c in changes)
    assert final == pytest.approx(x[-1], abs=2e-6)
    assert position(changes, x[0], int(times[-1]) + 10**6) == pytest.approx(x[-1], abs=2e-6)
    for k in range(len(times) - 1):
        step = x[k + 1] - x[k]
        if abs(step) < 1e-12:
            continue
        d = np.sign(step)
        for t in np.linspace(times[k], times[k + 1], 7):
            planned = np.interp(t, times, x)
            lead = d * (position(changes, x[0], t) - planned)
            assert -3e-6 <= lead <= tolerance + 3e-6


def test_a_bottleneck_motor_never_stops():
    times = np.array([0, 1000, 3000])
    x = np.array([0.0, V * 1.0, V * 3.0])
    changes, _ = track(times, x, 0.0, V, 0.1e-3)
    assert changes == [(0, 1), (3000, 0)]


def test_infinite_tolerance_runs_straight_to_each_end():
    times = np.array([0, 4000, 5000, 9000])
    x = np.array([0.0, 1e-3, 1e-3, 0.5e-3])
    changes, final = track(times, x, 0.0, V, math.inf)
    assert [c for _, c in changes] == [1, 0, -1, 0]
    assert changes[1][0] == round(1e-3 / V * 1e3)
    assert final == pytest.approx(0.5e-3, abs=2e-6)


# ---- SMA ------------------------------------------------------------------------------------


def test_heat_and_cool_targets_invert_the_phase_model():
    cold = initial_state(PARAMS)
    for wanted in (0.2e-3, 1.0e-3, 5e-3):
        peak = heat_target(PARAMS, cold, wanted, held=False)
        assert effective_stroke(PARAMS, state_at(PARAMS, cold, peak)) == pytest.approx(
            wanted, abs=1e-7)
        held = heat_target(PARAMS, cold, wanted, held=True)
        assert latched_stroke(PARAMS, state_at(PARAMS, cold, held)) == pytest.approx(
            wanted, abs=1e-7)
        hot = state_at(PARAMS, cold, held)
        back = cool_target(PARAMS, hot, 0.5 * wanted)
        assert effective_stroke(PARAMS, state_at(PARAMS, hot, back)) == pytest.approx(
            0.5 * wanted, abs=1e-6)
        assert back < PARAMS.martensite_start


def test_exact_duty_lands_on_the_target():
    for start, target, dt in ((25.0, 80.0, 2.0), (90.0, 85.0, 1.0), (77.0, 77.0, 3.0)):
        duty = exact_duty(PARAMS, start, target, dt)
        reached = sma_step(PARAMS, SmaState(start), duty, dt).temperature
        assert reached == pytest.approx(target, abs=1e-9)
    assert exact_duty(PARAMS, 25.0, 120.0, 0.5) > 1.0  # not reachable that fast


def test_holding_stroke_is_where_the_wire_holds_the_tension():
    for tension in (1.0, 2.0, 10.0):
        y = holding_stroke(PARAMS, tension)
        xi = 1.0 - tension / PARAMS.max_force
        assert max_tension(PARAMS, SmaState(hold_temperature(PARAMS), xi)) == pytest.approx(
            tension)
        assert y > 0.0


def _replay(plan: DutyPlan, until: int):
    state = initial_state(PARAMS)
    segments = plan.segments + [(until, 0.0)]
    states = []
    for (t, duty), (t_next, _) in zip(segments, segments[1:], strict=False):
        state = sma_step(PARAMS, state, duty, (t_next - t) * 1e-3)
        states.append((t_next, state))
    return states


def test_plan_reaches_holds_and_releases():
    times = np.array([0, 500, 2000, 2500, 3000, 6000, 6500, 7000, 12000])
    wanted = np.array([0, 0, 0.3, 0.6, 1.0, 1.0, 0.5, 0.0, 0.0]) * 1e-3
    plan, requests = plan_sma(PARAMS, "spring", times, wanted, wanted + 1e-9, wanted > 0)
    assert requests == {} or all(k >= 5 for k in requests)  # the rise fits after pre-heating
    assert all(duty in {k / DUTY_LEVELS for k in range(DUTY_LEVELS + 1)}
               for _, duty in plan.segments)
    states = dict(_replay(plan, plan.time))
    at = {t: s for t, s in states.items()}
    # at the end of the rise and through the hold, the latched contraction is the target
    hold = [s for t, s in at.items() if 3000 <= t <= 6000]
    assert hold and all(latched_stroke(PARAMS, s) == pytest.approx(1.0e-3, abs=3e-5)
                        for s in hold)
    assert max(s.temperature for s in at.values()) < PARAMS.max_safe_temperature - 5.0
    final = max(at.items())[1]
    assert effective_stroke(PARAMS, final) == pytest.approx(0.0, abs=1e-6)


def test_a_too_short_preheat_asks_for_more_time():
    times = np.array([0, 100, 200])
    wanted = np.array([0.0, 0.5e-3, 0.5e-3])
    plan, requests = plan_sma(PARAMS, "spring", times, wanted, wanted, wanted > 0)
    assert 1 not in requests or requests[1] > 100
    assert requests and min(requests.values()) > 1000  # ~1.3 s from cold to A_s
    assert latched_stroke(PARAMS, plan.state) == pytest.approx(0.5e-3, abs=3e-5)


def test_an_extensor_never_exceeds_its_ceiling_and_switches_off():
    times = np.arange(0, 9000, 250)
    ceiling = np.clip((times - 2000) / 4000, 0, 1) * 4e-3  # the joint extends, then stays
    wanted = np.where(np.diff(np.concatenate([[0], ceiling])) > 0, ceiling - 0.05e-3, 0.0)
    plan, _ = plan_sma(PARAMS, "extensor", times, np.maximum(wanted, 0.0), ceiling,
                       np.zeros(len(times), dtype=bool))
    for t, state in _replay(plan, plan.time):
        allowed = np.interp(t, times, ceiling)
        assert effective_stroke(PARAMS, state) <= allowed + 2e-5
    assert plan.segments[-1][1] == 0.0
