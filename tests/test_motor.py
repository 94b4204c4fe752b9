"""Lead-screw motor module: speed, stroke, self-locking, overload, and the overload calibration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import linprog

from cyjplan.actuators.motor import (
    FINGERTIP_HELD_FORCE,
    FINGERTIP_OVERLOAD_FORCE,
    OVERLOAD_CALIBRATION_POSTURE,
    OVERLOAD_TENSION,
    MotorParams,
    MotorState,
    motor_step,
    simulate_motor,
)
from cyjplan.exceptions import InvalidInput
from cyjplan.tendons.channels import JOINT_NAMES, channel_names, moment_arms_full, spring_torques

K = 0.6667
A2, A3, A4 = 0.047, 0.029, 0.0235  # universal finger phalanges, Table II [m]


def test_speed_and_stroke_from_the_datasheet():
    params = MotorParams()
    # 100 rpm x 0.7 mm pitch
    assert params.speed == pytest.approx(1.17e-3, abs=0.005e-3)
    assert params.stroke == pytest.approx(0.020)
    assert params.full_stroke_time == pytest.approx(0.020 / (100 / 60 * 0.7e-3))
    assert params.travel_time(-0.005) == pytest.approx(0.005 / params.speed)
    assert params.self_locking
    assert params.electrical_power == pytest.approx(12 * 0.18)


def test_forward_then_reverse_matches_closed_form_and_clips_to_the_stroke():
    params = MotorParams()
    dt = 0.01
    run = simulate_motor(params, [1] * 500, dt)
    np.testing.assert_allclose(run.position, params.speed * run.time, atol=1e-12)
    long = simulate_motor(params, [1] * 2500, dt)
    assert long.position.max() == pytest.approx(params.stroke)
    back = simulate_motor(params, [-1] * 3000, dt, state=MotorState(position=params.stroke))
    assert back.position[-1] == 0.0
    assert np.all(np.diff(back.position) <= 0)


def test_self_locking_holds_under_load_unpowered():
    params = MotorParams()
    held = simulate_motor(
        params,
        [0] * 1000,
        0.01,
        tension=0.9 * params.overload_tension,
        state=MotorState(position=0.01),
    )
    assert np.all(held.position == 0.01)
    # even above the overload: unpowered, nothing burns, the screw holds
    held = simulate_motor(
        params, [0] * 10, 0.01, tension=2 * params.overload_tension, state=MotorState(position=0.01)
    )
    assert not held.burned.any() and np.all(held.position == 0.01)


def test_driving_above_the_overload_burns_the_motor_for_good():
    params = MotorParams()
    commands = [1] * 10 + [1] * 10 + [-1] * 10
    tension = np.r_[np.full(10, 10.0), np.full(10, params.overload_tension * 1.01), np.zeros(10)]
    run = simulate_motor(params, commands, 0.01, tension=tension)
    assert not run.burned[10]
    assert run.burned[11:].all()
    assert np.all(run.position[11:] == run.position[10])


def test_forward_stalls_above_the_rated_force():
    params = MotorParams(overload_tension=1000.0)
    stalled = motor_step(params, MotorState(0.005), 1, 1.0, tension=450.0)
    assert stalled.position == 0.005 and not stalled.burned
    assert motor_step(params, MotorState(0.005), -1, 1.0, tension=450.0).position < 0.005


@pytest.mark.parametrize(
    "args",
    [(2, 0.1, 0.0), (1, -0.1, 0.0), (1, math.nan, 0.0), (1, 0.1, -1.0), (1, 0.1, math.inf)],
)
def test_bad_step_input_raises(args):
    with pytest.raises(InvalidInput):
        motor_step(MotorParams(), MotorState(), *args)


def test_bad_params_raise():
    with pytest.raises(InvalidInput):
        MotorParams(speed=0.0)
    with pytest.raises(InvalidInput):
        MotorParams(overload_tension=math.nan)


def _calibration_statics(force: float):
    """Coupled statics of the index finger in the calibration posture.

    Returns R (3 flexors x 2 coordinates: MCP, PIP with DIP = k PIP), the torque the
    flexors must hold for a fingertip load ``force`` [N] normal to the distal phalanx
    (pushing it dorsally), and the spring torque.
    """
    t2 = OVERLOAD_CALIBRATION_POSTURE["mcp"]
    t3 = OVERLOAD_CALIBRATION_POSTURE["pip"]
    t4 = K * t3  # DIP = k PIP
    theta = {"index_mcp": t2, "index_pip": t3, "index_dip": t4}
    columns = [JOINT_NAMES.index(f"index_{j}") for j in ("mcp", "pip", "dip")]
    rows = [channel_names().index(f"index_flex_{p}") for p in ("proximal", "middle", "distal")]
    M = moment_arms_full(theta)[np.ix_(rows, columns)]
    E = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, K]])
    # tau = J^T F for F normal to the distal phalanx: each joint's lever to the tip
    lever = np.array([A4 + A3 * math.cos(t4) + A2 * math.cos(t3 + t4), A4 + A3 * math.cos(t4), A4])
    tau = E.T @ (-lever) * force
    spring = E.T @ spring_torques(theta)[columns]
    return M @ E, tau, spring


def test_overload_tension_is_the_calibrated_flexor_tension():
    # min over f >= 0 of max_i f_i s.t. R^T f = tau + tau_s  (an LP in (f, t))
    R, tau, spring = _calibration_statics(FINGERTIP_OVERLOAD_FORCE)
    cost = np.r_[np.zeros(3), 1.0]
    result = linprog(
        cost,
        A_ub=np.c_[np.eye(3), -np.ones(3)],
        b_ub=np.zeros(3),
        A_eq=np.c_[R.T, np.zeros(2)],
        b_eq=tau + spring,
        bounds=[(0, None)] * 4,
    )
    assert result.status == 0
    assert result.x[3] == pytest.approx(OVERLOAD_TENSION, abs=0.01)
    assert OVERLOAD_TENSION < MotorParams().rated_force


def test_calibrated_limit_puts_fingertip_capacity_between_held_and_burned():
    # max F s.t. R^T f = F g + tau_s, 0 <= f <= overload: exactly the 1.5 kgf it was calibrated at
    R, unit_tau, spring = _calibration_statics(1.0)
    cost = np.r_[np.zeros(3), -1.0]
    result = linprog(
        cost,
        A_eq=np.c_[R.T, -unit_tau],
        b_eq=spring,
        bounds=[(0, OVERLOAD_TENSION)] * 3 + [(0, None)],
    )
    assert result.status == 0
    capacity = result.x[3]
    assert FINGERTIP_HELD_FORCE <= capacity <= 20.0
    assert capacity == pytest.approx(FINGERTIP_OVERLOAD_FORCE, rel=1e-3)
