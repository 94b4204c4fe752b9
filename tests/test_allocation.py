"""Tendon-force allocation QP: closed-form answers, feasibility checks, diagnosis, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
import qpsolvers
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan.actuators.motor import FINGERTIP_OVERLOAD_FORCE, OVERLOAD_TENSION
from cyjplan.exceptions import CyjplanError, InvalidInput, UnknownName
from cyjplan.tendons.allocation import (
    DEFAULT_SOLVER,
    TORQUE_TOLERANCE,
    available_solvers,
    build_allocation_problem,
    build_relaxed_problem,
    solve_allocation,
)
from cyjplan.tendons.channels import JOINT_NAMES, channel_names, channels, moment_arms_full

SOLVERS = [s for s in ("daqp", "osqp", "proxqp", "quadprog") if s in available_solvers()]
K = 0.6667


def coupling() -> tuple[np.ndarray, list[str]]:
    q_names = [name for name in JOINT_NAMES if not name.endswith("_dip")]
    E = np.zeros((len(JOINT_NAMES), len(q_names)))
    for row, name in enumerate(JOINT_NAMES):
        source = name.replace("_dip", "_pip")
        E[row, q_names.index(source)] = K if name.endswith("_dip") else 1.0
    return E, q_names


def hand_problem(seed: int = 0):
    """The real-size problem: R = M E (32 x 17) at a random in-range posture."""
    E, q_names = coupling()
    rng = np.random.default_rng(seed)
    q = rng.uniform(0.05, 1.0, len(q_names))
    R = moment_arms_full(E @ q) @ E
    f_max = np.array([c.max_tension for c in channels()])
    return R, f_max, q_names


def check_allocation(result, R, b, f_min, f_max):
    """Recompute everything the Allocation claims, independently of the module."""
    f = result.tensions
    assert np.all(f >= f_min - 1e-9) and np.all(f <= f_max + 1e-9)
    error = R.T @ f - b
    assert result.residual == pytest.approx(float(np.linalg.norm(error)), abs=1e-12)
    np.testing.assert_allclose(result.torque_error, error, atol=1e-12)
    if result.feasible:
        assert np.linalg.norm(error) <= TORQUE_TOLERANCE


def test_default_solver_is_installed():
    assert DEFAULT_SOLVER in available_solvers()


@pytest.mark.parametrize("solver", SOLVERS)
def test_single_joint_closed_form(solver):
    # min sum w_i^2 f_i^2 s.t. sum r_i f_i = tau  ->  f_i = tau (r_i / w_i^2) / sum(r_j^2 / w_j^2)
    r = np.array([0.010, 0.005, 0.002])
    w = np.array([1.0, 2.0, 0.5])
    tau = 0.3
    expected = tau * (r / w**2) / np.sum(r**2 / w**2)
    result = solve_allocation(r[:, None], [tau], 0.0, 1000.0, weights=w, solver=solver)
    assert result.feasible and not result.relaxed
    np.testing.assert_allclose(result.tensions, expected, rtol=1e-6, atol=1e-6)
    # with the largest tension capped, the cap is active and the rest share the remainder
    cap = 0.5 * expected.max()
    i = int(np.argmax(expected))
    capped = solve_allocation(
        r[:, None], [tau], 0.0, np.where(np.arange(3) == i, cap, 1e3), w, solver=solver
    )
    assert capped.feasible
    assert capped.tensions[i] == pytest.approx(cap, abs=1e-6)
    rest = np.arange(3) != i
    remainder = tau - r[i] * cap
    np.testing.assert_allclose(
        capped.tensions[rest],
        remainder * (r[rest] / w[rest] ** 2) / np.sum(r[rest] ** 2 / w[rest] ** 2),
        atol=1e-6,
    )
    assert capped.saturated == (f"channel_{i}",)


@pytest.mark.parametrize("solver", SOLVERS)
def test_random_full_rank_tau_from_in_bound_tensions_is_feasible(solver):
    rng = np.random.default_rng(7)
    for _ in range(5):
        R = rng.normal(size=(32, 17)) * 0.01
        assert np.linalg.matrix_rank(R) == 17
        f_max = rng.uniform(20, 60, 32)
        f_min = rng.uniform(0, 1, 32)
        f = rng.uniform(f_min, f_max)
        tau = R.T @ f
        result = solve_allocation(R, tau, f_min, f_max, solver=solver)
        assert result.feasible, result.residual
        assert result.residual < 1e-6
        check_allocation(result, R, tau, f_min, f_max)
        # optimality: no worse than the in-bound tensions tau was built from
        assert np.sum(result.tensions**2) <= np.sum(f**2) + 1e-6


@pytest.mark.parametrize("solver", SOLVERS)
def test_hand_sized_problem_from_the_channel_map(solver):
    for seed in range(3):
        R, f_max, q_names = hand_problem(seed)
        f = np.random.default_rng(seed).uniform(0.0, f_max)
        result = solve_allocation(R, R.T @ f, 0.0, f_max, solver=solver, joint_names=q_names)
        assert result.feasible and result.residual < 1e-6
        check_allocation(result, R, R.T @ f, 0.0, f_max)
        np.testing.assert_allclose(result.utilization, result.tensions / f_max)


@pytest.mark.parametrize("solver", SOLVERS)
def test_load_beyond_the_actuators_is_infeasible_and_names_the_flexors(solver):
    # 3 kgf at the index fingertip, twice the load that burned the paper's motor
    E, q_names = coupling()
    q = np.zeros(len(q_names))
    q[q_names.index("index_mcp")] = math.radians(30)
    q[q_names.index("index_pip")] = math.radians(60)
    theta = E @ q
    R = moment_arms_full(theta) @ E
    t3 = math.radians(60)
    t4 = K * t3
    force = 2 * FINGERTIP_OVERLOAD_FORCE
    tau_full = np.zeros(21)
    a2, a3, a4 = 0.047, 0.029, 0.0235
    tau_full[JOINT_NAMES.index("index_mcp")] = -force * (
        a4 + a3 * math.cos(t4) + a2 * math.cos(t3 + t4)
    )
    tau_full[JOINT_NAMES.index("index_pip")] = -force * (a4 + a3 * math.cos(t4))
    tau_full[JOINT_NAMES.index("index_dip")] = -force * a4
    tau = E.T @ tau_full
    f_max = np.array([c.max_tension for c in channels()])
    result = solve_allocation(R, tau, 0.0, f_max, solver=solver, joint_names=q_names)
    assert not result.feasible and result.relaxed
    assert result.residual > 1e-6
    check_allocation(result, R, tau, 0.0, f_max)
    assert result.saturated
    assert all(name.startswith("index_flex_") for name in result.saturated)
    assert set(result.unmet_joints) <= {"index_mcp", "index_pip"}
    assert result.unmet_joints
    # at half the load (the overload itself) the same posture is feasible, just
    assert solve_allocation(R, tau / 2, 0.0, f_max * 1.001, solver=solver).feasible
    assert OVERLOAD_TENSION == pytest.approx(channels()[0].max_tension)


@pytest.mark.parametrize("solver", SOLVERS)
def test_relaxed_residual_strictly_decreases_as_the_limits_grow(solver):
    rng = np.random.default_rng(3)
    R = rng.normal(size=(32, 17)) * 0.01
    tau = R.T @ rng.uniform(0, 100, 32)
    residuals = [
        solve_allocation(R, tau, 0.0, limit, solver=solver).residual
        for limit in (5.0, 10.0, 20.0, 40.0)
    ]
    assert all(a > b for a, b in zip(residuals, residuals[1:], strict=False))
    assert solve_allocation(R, tau, 0.0, 100.0, solver=solver).feasible


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.1, 5.0))
def test_never_feasible_with_a_large_residual(seed, scale):
    rng = np.random.default_rng(seed)
    R = rng.normal(size=(8, 4)) * 0.01
    f_max = rng.uniform(1, 10, 8)
    tau = R.T @ rng.uniform(0, f_max) * scale
    result = solve_allocation(R, tau, 0.0, f_max)
    check_allocation(result, R, tau, 0.0, f_max)
    exact = np.linalg.norm(R.T @ result.tensions - tau)
    assert result.feasible == (exact <= TORQUE_TOLERANCE)
    if scale <= 1.0:
        assert result.feasible


def test_spring_torque_is_added_to_tau():
    R, f_max, _ = hand_problem(1)
    f = np.random.default_rng(1).uniform(0, f_max)
    spring = np.random.default_rng(2).normal(size=17) * 0.01
    result = solve_allocation(R, R.T @ f - spring, 0.0, f_max, spring_torque=spring)
    assert result.feasible
    np.testing.assert_allclose(R.T @ result.tensions, R.T @ f, atol=1e-6)


def test_problem_replays_through_qpsolvers():
    R, f_max, _ = hand_problem(2)
    tau = R.T @ (0.5 * f_max)
    problem = build_allocation_problem(R, tau, 0.0, f_max)
    assert isinstance(problem, qpsolvers.Problem)
    assert problem.A.shape == (17, 32) and problem.P.shape == (32, 32)
    replay = qpsolvers.solve_problem(problem, solver="daqp")
    result = solve_allocation(R, tau, 0.0, f_max)
    np.testing.assert_allclose(replay.x, result.tensions, atol=1e-8)
    assert result.problem.A.shape == problem.A.shape
    relaxed = build_relaxed_problem(R, tau, 0.0, f_max)
    assert relaxed.A is None and relaxed.lb is not None


def test_default_names():
    R, f_max, _ = hand_problem(0)
    result = solve_allocation(R, np.zeros(17), 0.0, f_max)
    assert result.feasible and np.allclose(result.tensions, 0.0)
    assert result.saturated == ()
    R21 = moment_arms_full(np.full(21, 0.3))
    huge = np.zeros(21)
    huge[JOINT_NAMES.index("thumb_ip")] = -100.0
    result = solve_allocation(R21, huge, 0.0, 50.0)
    assert not result.feasible
    assert "thumb_ip" in result.unmet_joints
    assert "thumb_flex_distal" in result.saturated
    assert set(result.saturated) <= set(channel_names())


GOOD = dict(R=np.eye(3) * 0.01, tau=np.zeros(3), f_min=0.0, f_max=10.0)


@pytest.mark.parametrize(
    "change",
    [
        dict(R=np.zeros(3)),
        dict(R=np.zeros((0, 3))),
        dict(R=np.array([[np.nan, 0, 0], [0, 1, 0], [0, 0, 1]])),
        dict(R=[["a", 0, 0]]),
        dict(tau=np.zeros(4)),
        dict(tau=np.array([0.0, np.inf, 0.0])),
        dict(f_min=-1.0),
        dict(f_min=np.zeros(2)),
        dict(f_max=np.array([10.0, 10.0, np.nan])),
        dict(f_min=5.0, f_max=4.0),
        dict(f_max=math.inf),
        dict(weights=np.array([1.0, 0.0, 1.0])),
        dict(weights=np.ones(4)),
        dict(spring_torque=np.ones(2)),
    ],
)
def test_bad_input_raises_a_clear_error(change):
    arguments = {**GOOD, **change}
    with pytest.raises(InvalidInput) as info:
        solve_allocation(**arguments)
    assert isinstance(info.value, CyjplanError)
    with pytest.raises(InvalidInput):
        build_allocation_problem(**arguments)


def test_a_looser_tolerance_is_refused():
    with pytest.raises(InvalidInput):
        solve_allocation(**GOOD, tolerance=1e-3)
    with pytest.raises(InvalidInput):
        solve_allocation(**GOOD, tolerance=math.nan)
    assert solve_allocation(**GOOD, tolerance=1e-9).feasible


def test_unknown_solver_lists_the_installed_ones():
    with pytest.raises(UnknownName) as info:
        solve_allocation(**GOOD, solver="gurobi-please")
    assert set(info.value.valid) == set(available_solvers())


def test_results_are_read_only():
    result = solve_allocation(**GOOD)
    with pytest.raises(ValueError):
        result.tensions[0] = 1.0
    with pytest.raises(AttributeError):
        result.feasible = False  # type: ignore[misc]
