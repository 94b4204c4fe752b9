"""SMA module: lumped thermal model against its closed forms, Liang-Rogers hysteresis, stroke."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from cyjplan.actuators.sma import (
    SmaParams,
    SmaState,
    cooling_time,
    full_stroke_time,
    heating_time,
    hold_duty,
    initial_state,
    martensite_fraction,
    max_on_time,
    max_tension,
    release_time,
    simulate_sma,
    sma_step,
    steady_state_temperature,
    stroke,
)
from cyjplan.exceptions import InvalidInput

P = SmaParams()


def raw_constants(p: SmaParams):
    """m c, I^2 R and h A straight from the table values, not from the properties."""
    area = math.pi * p.wire_diameter**2 / 4
    heat_capacity = p.density * area * p.wire_length * p.specific_heat
    power = p.current**2 * p.resistance_per_length * p.wire_length
    conductance = p.heat_transfer_coefficient * math.pi * p.wire_diameter * p.wire_length
    return heat_capacity, power, conductance


def test_table_iii_constants_and_closed_forms():
    mc, power, ha = raw_constants(P)
    assert P.density == 6450.0 and P.specific_heat == 837.0
    assert P.thermal_conductivity == 18.0
    assert (P.expansion_martensite, P.expansion_austenite) == (6.6e-6, 11.0e-6)
    assert P.austenite_start < 90.0 < P.austenite_finish
    assert P.time_constant == pytest.approx(mc / ha)
    assert P.time_constant == pytest.approx(
        P.density * P.specific_heat * P.wire_diameter / (4 * P.heat_transfer_coefficient)
    )
    assert steady_state_temperature(P) == pytest.approx(P.ambient_temperature + power / ha)
    assert P.biot_number < 0.1  # the lumped model is valid


@pytest.mark.parametrize("duty", [0.1, 0.25, 1.0])
def test_simulation_matches_the_ode_solved_independently(duty):
    mc, power, ha = raw_constants(P)
    ambient = P.ambient_temperature

    def rhs(_, temperature):
        return (duty * power - ha * (temperature - ambient)) / mc

    dt, steps = 0.05, 60
    run = simulate_sma(P, np.full(steps, duty), dt)
    reference = solve_ivp(rhs, (0, dt * steps), [ambient], t_eval=run.time, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(run.temperature, reference.y[0], atol=1e-6)


def test_steady_state_and_time_constant():
    duty = 0.2
    tau = P.time_constant
    run = simulate_sma(P, np.full(100, duty), tau / 10)  # 10 tau
    t_inf = steady_state_temperature(P, duty)
    assert run.temperature[10] - P.ambient_temperature == pytest.approx(
        (1 - math.exp(-1)) * (t_inf - P.ambient_temperature)
    )
    assert run.temperature[-1] == pytest.approx(t_inf, abs=1e-3 * (t_inf - P.ambient_temperature))
    assert hold_duty(P, 110.0) == pytest.approx(
        (110.0 - P.ambient_temperature) * P.conductance / P.heating_power
    )
    held = simulate_sma(P, np.full(200, hold_duty(P, 110.0)), tau / 10)
    assert held.temperature[-1] == pytest.approx(110.0, abs=0.01)


def test_heating_time_to_as_from_closed_form_matches_simulation():
    t_inf = steady_state_temperature(P)
    expected = P.time_constant * math.log(
        (t_inf - P.ambient_temperature) / (t_inf - P.austenite_start)
    )
    assert heating_time(P, P.austenite_start) == pytest.approx(expected)
    dt = 1e-3
    run = simulate_sma(P, np.ones(int(2 * expected / dt)), dt)
    crossing = run.time[np.argmax(run.temperature >= P.austenite_start)]
    assert crossing == pytest.approx(expected, abs=dt)
    # below As nothing has transformed; the stroke starts after it
    assert np.all(run.martensite_fraction[run.temperature <= P.austenite_start] == 1.0)


def test_full_stroke_release_and_safe_on_time():
    assert full_stroke_time(P) == pytest.approx(heating_time(P, P.austenite_finish))
    assert 0.5 < full_stroke_time(P) < 5.0
    assert release_time(P) == pytest.approx(
        P.time_constant
        * math.log(
            (P.austenite_finish - P.ambient_temperature)
            / (P.martensite_finish - P.ambient_temperature)
        )
    )
    on = max_on_time(P)
    assert full_stroke_time(P) < on < math.inf
    dt = on / 1000
    run = simulate_sma(P, np.ones(1000), dt)
    assert run.temperature[-1] == pytest.approx(P.max_safe_temperature)
    assert not run.overheated or run.temperature.max() - P.max_safe_temperature < 1e-9
    assert simulate_sma(P, np.ones(1100), dt).overheated
    assert heating_time(P, 1000.0) == math.inf
    assert cooling_time(P, 100.0, P.ambient_temperature) == math.inf
    assert heating_time(P, 20.0) == 0.0 and cooling_time(P, 50.0, 60.0) == 0.0


def test_full_heating_gives_the_18_mm_stroke_and_force():
    run = simulate_sma(P, np.ones(int(full_stroke_time(P) / 1e-3) + 50), 1e-3)
    hot = run.final
    assert hot.martensite_fraction == 0.0
    thermal = (
        P.amplification
        * P.expansion_austenite
        * P.wire_length
        * (hot.temperature - P.ambient_temperature)
    )
    assert stroke(P, hot) == pytest.approx(P.stroke - thermal)
    assert 17e-3 < stroke(P, hot) <= 18e-3
    assert max_tension(P, hot) == pytest.approx(P.max_force)
    assert P.max_force == pytest.approx(
        P.wire_count * P.recovery_stress * math.pi * P.wire_diameter**2 / 4 / P.amplification
    )
    cold = initial_state(P)
    assert stroke(P, cold) == 0.0 and max_tension(P, cold) == 0.0


def test_liang_rogers_branches_and_hysteresis():
    mid_a = 0.5 * (P.austenite_start + P.austenite_finish)
    mid_m = 0.5 * (P.martensite_start + P.martensite_finish)
    assert martensite_fraction(P, mid_a, True, P.ambient_temperature, 1.0) == pytest.approx(0.5)
    assert martensite_fraction(P, mid_m, False, 120.0, 0.0) == pytest.approx(0.5)
    # the heating and the cooling paths differ at the same temperature
    temperatures = np.linspace(P.martensite_finish, P.austenite_finish, 50)
    heating = np.array([martensite_fraction(P, t, True, 25.0, 1.0) for t in temperatures])
    cooling = np.array([martensite_fraction(P, t, False, 120.0, 0.0) for t in temperatures])
    assert np.all(heating >= cooling) and np.max(heating - cooling) == pytest.approx(1.0)
    assert np.all(np.diff(heating) <= 0) and np.all(np.diff(cooling) <= 0)


def test_simulated_cycle_traces_a_hysteresis_loop():
    dt = 0.01
    on = int(1.2 * full_stroke_time(P) / dt)
    run = simulate_sma(P, np.r_[np.ones(on), np.zeros(1500)], dt)
    heating = np.r_[True, np.diff(run.temperature) > 0]
    at = 80.0
    # crossing 80 degC on the way up the wire is still martensite, on the way down austenite
    up = np.argmax(heating & (run.temperature >= at))
    down = np.argmax(~heating & (run.temperature <= at))
    assert run.martensite_fraction[up] == 1.0
    assert run.martensite_fraction[down] == 0.0
    assert run.final.martensite_fraction == 1.0  # back to martensite when cold again


def test_minor_loop_is_continuous():
    dt = 0.005
    target = 0.5 * (P.austenite_start + P.austenite_finish)
    steps = int(heating_time(P, target) / dt)
    run = simulate_sma(P, np.r_[np.ones(steps), np.zeros(400), np.ones(400)], dt)
    xi = run.martensite_fraction
    assert 0.2 < xi[steps] < 0.8
    assert np.max(np.abs(np.diff(xi))) < 0.05


def test_relay_pwm_averages_to_its_duty():
    dt, period, duty = 0.01, 0.2, 0.3
    steps, per_period, on = 1500, 20, 6  # 0.2 s relay period, 6 of 20 steps on
    pattern = (np.arange(steps) % per_period < on).astype(float)
    assert pattern.mean() == pytest.approx(duty)
    relay = simulate_sma(P, pattern, dt)
    average = simulate_sma(P, np.full(steps, duty), dt)
    # the ripple is bounded by one on-pulse of full-power heating
    ripple = P.heating_power / P.heat_capacity * (duty * period + dt)
    np.testing.assert_allclose(relay.temperature, average.temperature, atol=ripple)
    # and over whole periods the relay's mean temperature is the averaged model's
    last = 5 * per_period
    assert relay.temperature[-last:].mean() == pytest.approx(
        average.temperature[-last:].mean(), abs=0.5
    )


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=60), st.floats(0.01, 1.0))
def test_any_duty_sequence_stays_physical(duties, dt):
    run = simulate_sma(P, duties, dt)
    assert np.all((run.martensite_fraction >= 0) & (run.martensite_fraction <= 1))
    assert np.all(run.temperature >= P.ambient_temperature - 1e-9)
    assert np.all(run.temperature <= steady_state_temperature(P) + 1e-9)
    assert np.all(run.stroke <= P.stroke + 1e-12)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(wire_diameter=0.0),
        dict(martensite_start=50.0),
        dict(austenite_start=100.0),
        dict(current=math.nan),
        dict(ambient_temperature=70.0),
        dict(max_safe_temperature=95.0),
        dict(wire_length=0.1),  # 18 mm would need 9 % strain
    ],
)
def test_bad_params_raise(kwargs):
    with pytest.raises(InvalidInput):
        SmaParams(**kwargs)


def test_bad_step_input_raises():
    state = initial_state(P)
    with pytest.raises(InvalidInput):
        sma_step(P, state, 1.5, 0.1)
    with pytest.raises(InvalidInput):
        sma_step(P, state, 0.5, -0.1)
    with pytest.raises(InvalidInput):
        simulate_sma(P, [0.5, math.nan], 0.1)
    with pytest.raises(InvalidInput):
        SmaState(temperature=30.0, martensite_fraction=1.2)
    with pytest.raises(InvalidInput):
        hold_duty(P, 1000.0)
