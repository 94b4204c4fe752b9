"""The firmware's safety limits follow from the actuator models."""

import math

import pytest

from cyjplan.actuators.motor import MotorParams
from cyjplan.actuators.sma import SmaParams, initial_state, max_on_time, sma_step
from cyjplan.exceptions import InvalidInput
from cyjplan.hardware.limits import HEAT_SCALE, device_limits, simulate_heat


def test_motor_dead_reckoning_matches_the_module_speed():
    limits = device_limits()
    motor = MotorParams()
    assert limits.motor_speed_nm_per_ms == 1167  # 1.1667 mm/s
    assert abs(limits.motor_speed_nm_per_ms * 1e-6 - motor.speed) / motor.speed < 3e-4
    assert limits.travel_min_nm == -100_000 and limits.travel_max_nm == 20_100_000


def test_heat_estimate_is_the_thermal_model():
    """Full power from cold: the integer estimate equals T - T_amb of the lumped model."""
    sma, limits = SmaParams(), device_limits()
    per_kelvin = sma.heat_capacity / sma.heating_power * 1e3 * HEAT_SCALE  # H per K
    heat = simulate_heat(limits, [True] * 2000)
    for ms in (100, 500, 1000, 2000):
        model = sma_step(sma, initial_state(sma), 1.0, ms * 1e-3)
        rise = heat[ms - 1] / per_kelvin
        assert rise == pytest.approx(model.temperature - sma.ambient_temperature, rel=2e-3)


def test_trip_level_is_5_kelvin_above_the_planners_limit():
    sma, limits = SmaParams(), device_limits()
    assert limits.trip_temperature == sma.max_safe_temperature + 5
    heat = simulate_heat(limits, [True] * 4000)
    trip_ms = next(i + 1 for i, h in enumerate(heat) if h >= limits.sma_trip_heat)
    # closed form: the time to reach 135 degC at full power from ambient
    tau = sma.time_constant
    rise = (limits.trip_temperature - sma.ambient_temperature) * sma.conductance
    expected = -tau * math.log(1 - rise / sma.heating_power)
    assert trip_ms * 1e-3 == pytest.approx(expected, abs=5e-3)
    assert trip_ms * 1e-3 > max_on_time(sma)  # the planner's own limit comes first


def test_release_is_below_martensite_finish():
    sma, limits = SmaParams(), device_limits()
    assert limits.release_temperature == sma.martensite_finish
    assert 0 < limits.sma_release_heat < limits.sma_trip_heat


def test_limits_that_overflow_the_firmware_are_refused():
    with pytest.raises(InvalidInput):
        device_limits(sma=SmaParams(heat_transfer_coefficient=1.0))  # tau of minutes
