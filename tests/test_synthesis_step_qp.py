"""The synthesis step's QP (cyjplan.grasp.step_qp): the direct DAQP call is qpsolvers' answer."""

import numpy as np
import pytest
import qpsolvers

from cyjplan.exceptions import NoSolutionFound
from cyjplan.grasp.step_qp import least_squares, solve_step, step_box


def _problem(seed: int, rows: int, n: int = 23):
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(n + 4, n))
    H = M.T @ M + 1e-3 * np.eye(n)
    c = rng.normal(size=n)
    G = rng.normal(size=(rows, n)) if rows else None
    h = rng.uniform(0.0, 0.5, size=rows) if rows else None
    return H, c, G, h, np.full(n, -0.2), np.full(n, 0.3)


@pytest.mark.parametrize("rows", [0, 1, 40])
def test_direct_daqp_is_qpsolvers_daqp_bit_for_bit(rows):
    for seed in range(5):
        H, c, G, h, lower, upper = _problem(seed, rows)
        direct = solve_step(H, c, G, h, lower, upper)
        through = qpsolvers.solve_problem(qpsolvers.Problem(H, c, G, h, lb=lower, ub=upper),
                                          solver="daqp").x
        assert np.array_equal(direct, through)
        # and it is feasible
        assert np.all(direct >= lower - 1e-9) and np.all(direct <= upper + 1e-9)
        if G is not None:
            assert np.all(G @ direct <= h + 1e-9)


def test_other_solvers_go_through_qpsolvers():
    H, c, G, h, lower, upper = _problem(3, 10)  # HiGHS: installed with highspy, a dependency
    assert np.allclose(solve_step(H, c, G, h, lower, upper, "highs"),
                       solve_step(H, c, G, h, lower, upper), atol=1e-5)


def test_an_infeasible_step_raises():
    n = 4
    G = np.vstack([np.eye(n)[:1], -np.eye(n)[:1]])
    h = np.array([-1.0, -1.0])  # x0 <= -1 and x0 >= 1
    with pytest.raises(NoSolutionFound):
        solve_step(np.eye(n), np.zeros(n), G, h, np.full(n, -5.0), np.full(n, 5.0))


def test_least_squares_is_the_normal_equations():
    rng = np.random.default_rng(0)
    blocks = [rng.normal(size=(3, 5)), rng.normal(size=(2, 5))]
    targets = [rng.normal(size=3), rng.normal(size=2)]
    weights = [np.full(3, 2.0), np.full(2, 0.5)]
    H, c = least_squares(blocks, targets, weights, 5)
    A, b = np.vstack(blocks), np.concatenate(targets)
    W = np.diag(np.concatenate(weights))
    assert np.allclose(H, A.T @ W @ A) and np.allclose(c, -A.T @ W @ b)
    # the minimiser of sum w (a.x - b)^2 solves H x = -c
    x = np.linalg.lstsq(np.sqrt(W) @ A, np.sqrt(W) @ b, rcond=None)[0]
    assert np.allclose(H @ x, -c)
    H0, c0 = least_squares([], [], [], 5)
    assert not H0.any() and not c0.any() and H0.shape == (5, 5)


def test_step_box_keeps_joints_in_range_and_step():
    q = np.array([0.0, 1.0, -0.5])
    box = step_box(q, np.array([-1.0, 0.0, -0.55]), np.array([1.0, 1.05, 0.0]), 0.1,
                   (0.006, 0.12))
    assert np.allclose(box.lower, [-0.1, -0.1, -0.05, *[-0.006] * 3, *[-0.12] * 3])
    assert np.allclose(box.upper, [0.1, 0.05, 0.1, *[0.006] * 3, *[0.12] * 3])
