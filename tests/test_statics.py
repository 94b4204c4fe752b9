"""allocate_tensions on the hand: feasible / infeasible cases, springs, bounds, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cyjplan
from cyjplan import CyjplanError, InvalidInput, UnknownName, allocate_tensions
from cyjplan.actuators.sma import SmaParams, SmaState, initial_state
from cyjplan.tendons.allocation import available_solvers
from cyjplan.tendons.statics import spring_torque, tension_bounds

SOLVERS = [s for s in ("daqp", "proxqp", "osqp") if s in available_solvers()]


def random_q(hand, count, seed=0):
    return np.random.default_rng(seed).uniform(hand.lower, hand.upper, size=(count, hand.nq))


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("model_name", ["hand", "uncoupled"])
def test_torques_made_by_in_bound_tensions_are_feasible(request, model_name, solver):
    hand = request.getfixturevalue(model_name)
    rng = np.random.default_rng(1)
    f_min, f_max = tension_bounds(hand.channels)
    for q in random_q(hand, 4):
        f = rng.uniform(f_min, 0.5 * f_max)
        tau = hand.moment_arms(q).T @ f - spring_torque(hand, q)
        result = allocate_tensions(hand, q, tau, solver=solver)
        assert result.feasible, result.unmet_joints
        assert result.residual < 1e-6
        error = hand.moment_arms(q).T @ result.tensions - tau - spring_torque(hand, q)
        assert np.max(np.abs(error)) < 1e-6
        assert np.all(result.tensions >= f_min - 1e-7) and np.all(result.tensions <= f_max + 1e-7)


def test_springs_alone_are_held_by_the_flexors_and_lateral_smas(hand):
    q = hand.q_from_joints({"index_mcp": 0.5, "index_pip": 0.8, "thumb_cmc_flex": 0.4})
    result = allocate_tensions(hand, q, np.zeros(hand.nv))
    assert result.feasible
    tensions = dict(zip(hand.tendons.channel_names, result.tensions, strict=True))
    assert tensions["index_flex_proximal"] > 0.0 and tensions["index_lat_radial"] > 0.0
    assert tensions["index_ext_proximal"] == pytest.approx(0.0, abs=1e-6)
    free = allocate_tensions(hand, q, np.zeros(hand.nv), include_springs=False)
    assert np.allclose(free.tensions, 0.0, atol=1e-9)


def test_a_load_beyond_the_motors_is_infeasible_and_names_the_flexors(hand):
    q = hand.q_from_joints({"index_mcp": math.radians(30), "index_pip": math.radians(60)})
    J = hand.frame_jacobian(q, "index_tip")[:3]
    normal = -hand.frame_placement(q, "index_distal").rotation[:, 2]
    tau = J.T @ (-100.0 * normal)  # 100 N pushing the fingertip dorsally
    result = allocate_tensions(hand, q, tau)
    assert not result.feasible and result.relaxed
    assert {"index_flex_middle", "index_flex_distal"} <= set(result.saturated)
    assert "index_pip" in result.unmet_joints


def test_sma_states_bound_the_sma_channels(hand):
    cold = initial_state(SmaParams())
    f_min, f_max = tension_bounds(hand.channels, cold)
    kinds = np.array([c.kind for c in hand.channels])
    assert np.all(f_max[kinds == "sma"] == 0.0) and np.all(f_min == 0.0)
    assert np.all(f_max[kinds == "motor"] == pytest.approx(cyjplan.actuators.OVERLOAD_TENSION))
    half = SmaState(temperature=93.0, martensite_fraction=0.5)
    _, f_max = tension_bounds(hand.channels, {"index_ext_proximal": half})
    row = hand.tendons.channel_names.index("index_ext_proximal")
    assert f_max[row] == pytest.approx(0.5 * SmaParams().max_force)
    # cold lateral SMAs cannot hold the ab/ad springs
    q = hand.q_from_joints({"index_mcp": 0.5})
    result = allocate_tensions(hand, q, np.zeros(hand.nv), sma_states=cold)
    assert not result.feasible and "index_mcp_abd" in result.unmet_joints


@pytest.mark.parametrize(
    "change",
    [
        {"q": np.zeros(21)},
        {"q": np.full(17, np.nan)},
        {"tau": np.zeros(21)},
        {"tau": np.r_[np.nan, np.zeros(16)]},
        {"tau": "abc"},
        {"weights": -np.ones(32)},
        {"sma_states": {"index_flex_middle": SmaState(25.0)}},
        {"sma_states": 3.0},
    ],
)
def test_bad_input_raises_a_clear_error(hand, change):
    args = {"q": hand.neutral(), "tau": np.zeros(hand.nv), **change}
    with pytest.raises(InvalidInput) as info:
        allocate_tensions(hand, **args)
    assert isinstance(info.value, CyjplanError)


def test_unknown_names_list_the_valid_ones(hand):
    with pytest.raises(UnknownName, match="index_ext_proximal"):
        allocate_tensions(hand, hand.neutral(), np.zeros(hand.nv),
                          sma_states={"index_ext_tip": SmaState(25.0)})
    with pytest.raises(UnknownName, match="daqp"):
        allocate_tensions(hand, hand.neutral(), np.zeros(hand.nv), solver="nope")


def test_coupled_spring_torque_is_the_chain_rule(hand, uncoupled):
    order = [uncoupled.joint_index(name) for name in hand.joint_names]
    for q in random_q(hand, 3, seed=4):
        full = uncoupled.q_from_joints(hand.joint_values(q))
        expected = hand.coupling_matrix.T @ spring_torque(uncoupled, full)[order]
        assert np.allclose(spring_torque(hand, q), expected, atol=1e-15)
