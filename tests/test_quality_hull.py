"""The subset hull's epsilon (``hull_epsilon``) against closed forms and the whole hull."""

import itertools

import numpy as np
import pytest
import scipy.optimize

from cyjplan.grasp import wrench_space
from cyjplan.grasp.contact_model import primitive_sets
from cyjplan.grasp.inscribed_ball import CERTIFY_TOLERANCE, full_hull_epsilon, hull_epsilon
from cyjplan.grasp.wrench_space import positive_span_margin

R = 0.03  # [m] torque scale


def _random_wrenches(rng: np.random.Generator, most: int, tilt: float, mu_low: float,
                     radius: float) -> np.ndarray:
    """Primitive wrenches (m, 6) of 2..most-1 contacts on a sphere, normals tilted up by <= tilt."""
    n = int(rng.integers(2, most))
    normals = rng.normal(size=(n, 3)) + rng.uniform(0.0, tilt) * np.array([0.0, 0.0, 1.0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return primitive_sets(radius * normals, normals, float(rng.uniform(mu_low, 0.9)),
                          torque_scale=R).wrenches.reshape(-1, 6)


def test_cross_polytope_epsilon_is_one_over_root_d():
    # conv(+-e_i) in 6-D: its facets x . s = 1 (s in {+-1}^6) lie 1/sqrt(6) from the origin.
    points = np.vstack([np.eye(6), -np.eye(6)])
    assert hull_epsilon(points) == pytest.approx(1 / np.sqrt(6), abs=1e-14)
    assert hull_epsilon(2.5 * points) == pytest.approx(2.5 / np.sqrt(6), abs=1e-14)


def test_hypercube_epsilon_is_its_half_width_with_interior_points_ignored():
    cube = np.array(list(itertools.product((-1.0, 1.0), repeat=6)))
    inside = np.random.default_rng(0).uniform(-0.9, 0.9, size=(200, 6))
    assert hull_epsilon(cube) == pytest.approx(1.0, abs=1e-14)
    assert hull_epsilon(np.vstack([inside, cube])) == pytest.approx(1.0, abs=1e-14)


def test_regular_simplex_epsilon_is_its_inradius():
    # The 7 vertices of a regular 6-simplex on the unit sphere: inradius = 1/d.
    vertices = np.eye(7) - 1 / 7
    basis = np.linalg.svd(vertices)[2][:6]
    points = vertices @ basis.T
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    assert hull_epsilon(points) == pytest.approx(1 / 6, abs=1e-12)


def test_an_off_centre_origin_is_its_distance_to_the_nearest_facet():
    # A box low <= x <= high around the origin: epsilon is the nearest face's distance.
    low = np.array([-1.0, -3.0, -1.5, -2.0, -1.2, -4.0])
    high = np.array([2.0, 3.0, 1.0, 2.5, 1.1, 4.0])
    for shift in (0.0, 0.5, -1.5, -2.5):
        offset = np.array([shift, 0, 0, 0, 0, 0])
        lo, hi = low + offset, high + offset
        corners = np.array([np.where(s, hi, lo) for s in itertools.product((0, 1), repeat=6)])
        expected = max(0.0, float(min((-lo).min(), hi.min())))  # 0: outside
        assert hull_epsilon(corners) == pytest.approx(expected, abs=1e-14)


def test_outside_flat_and_too_few_points_give_zero():
    rng = np.random.default_rng(1)
    assert hull_epsilon(rng.normal(size=(50, 6)) + 10.0) == 0.0  # origin outside
    flat = rng.normal(size=(50, 6))
    flat[:, 5] = 0.0
    assert hull_epsilon(flat) == 0.0
    assert hull_epsilon(rng.normal(size=(6, 6))) == 0.0
    assert hull_epsilon(np.zeros((0, 6))) == 0.0


@pytest.mark.parametrize("seed", range(20))
def test_subset_hull_equals_the_whole_hull_on_random_wrench_sets(seed):
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(int(rng.integers(10, 200)), 6)) * rng.uniform(0.2, 3.0, size=6)
    points += rng.normal(scale=0.3, size=6)  # the origin off the centre, sometimes outside
    fast, whole = hull_epsilon(points), full_hull_epsilon(points)
    assert (fast > 0) == (whole > 0)
    assert fast == pytest.approx(whole, abs=1e-10)


@pytest.mark.parametrize("seed", range(12))
def test_subset_hull_equals_the_whole_hull_on_grasp_primitives(seed):
    # Contacts spread over a sphere (with friction cones and soft torsion, as the planner's),
    # many of them nearly coplanar: the sets Qhull finds hardest.
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(3, 24))
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    positions = 0.04 * normals
    W = primitive_sets(positions, normals, 0.5, torque_scale=R).wrenches.reshape(-1, 6)
    fast, whole = hull_epsilon(W), full_hull_epsilon(W)
    assert (fast > 0) == (whole > 0)
    assert fast == pytest.approx(whole, abs=1e-10, rel=1e-9)
    if fast > 0:  # every direction's support reaches the ball, and one facet touches it
        u = rng.normal(size=(4000, 6))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        assert (u @ W.T).max(axis=1).min() >= fast - 1e-12


def test_facets_cut_by_left_out_points_are_not_the_answer():
    # The axes' supporting points (+-e_i, the first subset) span the cross-polytope, whose
    # every facet x . s = 1 the left-out corner 0.3 s cuts: the answer must come from the
    # grown subset, larger than the cross-polytope's 1/sqrt(6).
    corners = 0.3 * np.array(list(itertools.product((-1.0, 1.0), repeat=6)))
    assert 0.3 * 6 > 1 + CERTIFY_TOLERANCE
    points = np.vstack([np.eye(6), -np.eye(6), corners])
    eps = hull_epsilon(points)
    assert eps > 1 / np.sqrt(6) + 0.01
    assert eps == pytest.approx(full_hull_epsilon(points), abs=1e-14)


def test_separated_wrenches_have_no_closure_and_the_screen_agrees_with_the_program(monkeypatch):
    rng = np.random.default_rng(5)
    screened = closed = 0
    for _ in range(60):
        W = _random_wrenches(rng, 12, 3.0, 0.1, 0.04)
        with monkeypatch.context() as patch:
            patch.setattr(wrench_space, "_separated", lambda W: False)
            reference = positive_span_margin(W)
        separated = wrench_space._separated(W)
        if separated:  # a plane through the origin with every wrench behind it: no closure
            assert reference == 0.0
            assert full_hull_epsilon(W) == 0.0
        screened += separated
        closed += reference > 0
        assert positive_span_margin(W) == reference
    assert screened >= 10 and closed >= 10


def _margin_over_inequalities(W: np.ndarray) -> float:
    """The positive-span program as stated (one row per lambda_j >= t), solved by SciPy."""
    m, dim = W.shape
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    A_eq = np.vstack([np.hstack([W.T, np.zeros((dim, 1))]), np.append(np.ones(m), 0.0)])
    result = scipy.optimize.linprog(
        cost, A_ub=np.hstack([-np.eye(m), np.ones((m, 1))]), b_ub=np.zeros(m), A_eq=A_eq,
        b_eq=np.append(np.zeros(dim), 1.0), bounds=[(0.0, None)] * m + [(None, None)],
        method="highs")
    return float(result.x[-1]) * m if result.status == 0 else 0.0


def test_positive_span_margin_is_the_optimum_of_the_program_as_stated():
    rng = np.random.default_rng(7)
    closed = open_ = 0
    for _ in range(40):
        W = _random_wrenches(rng, 9, 2.0, 0.2, 0.03)
        stated, margin = _margin_over_inequalities(W), positive_span_margin(W)
        assert (margin > 0.0) == (stated > 1e-9)
        if margin > 0.0:
            assert margin == pytest.approx(stated, rel=1e-9, abs=1e-12)
        closed, open_ = closed + (margin > 0.0), open_ + (margin == 0.0)
    assert closed >= 5 and open_ >= 5
