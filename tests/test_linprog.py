"""cyjplan.tendons.linprog: HiGHS called directly gives SciPy's answers, statuses and duals."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.optimize
from scipy.optimize._highspy import _core as scipy_highs

from cyjplan.exceptions import InvalidInput
from cyjplan.tendons import linprog as lp

#: Bit-identical answers need the same HiGHS release as SciPy's own copy.
SAME_HIGHS = (lp.highspy.Highs().versionMajor(), lp.highspy.Highs().versionMinor()) == (
    scipy_highs.HIGHS_VERSION_MAJOR, scipy_highs.HIGHS_VERSION_MINOR)


def _same(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if SAME_HIGHS:
        return np.array_equal(np.asarray(a), np.asarray(b))
    return np.allclose(a, b, atol=1e-9)


def _random_program(rng: np.random.Generator):
    """A dense LP with equality and inequality rows and mixed bounds, often degenerate."""
    n, m_eq, m_ub = int(rng.integers(3, 40)), int(rng.integers(1, 8)), int(rng.integers(0, 10))
    A_eq = rng.normal(size=(m_eq, n)) * (rng.random((m_eq, n)) < 0.7)
    x0 = rng.uniform(0.0, 2.0, n)
    b_eq = A_eq @ x0 if rng.random() < 0.8 else rng.normal(size=m_eq) * 10  # else often infeasible
    A_ub = rng.normal(size=(m_ub, n))
    b_ub = A_ub @ x0 + rng.uniform(0.0, 1.0, m_ub)
    bounds = [(0.0, None) if rng.random() < 0.5 else (-1.0, float(rng.uniform(2.0, 5.0)))
              for _ in range(n)]
    if rng.random() < 0.1:
        bounds[0] = (None, None)
    return dict(c=rng.normal(size=n), A_ub=A_ub if m_ub else None, b_ub=b_ub if m_ub else None,
                A_eq=A_eq, b_eq=b_eq, bounds=bounds)


def test_answers_are_scipys_bit_for_bit_on_random_programs():
    rng = np.random.default_rng(18)
    statuses = set()
    for _ in range(150):
        problem = _random_program(rng)
        expected = scipy.optimize.linprog(**problem, method="highs")
        got = lp.linprog(**problem)
        statuses.add(got.status)
        assert got.status == expected.status
        assert _same(got.x, expected.x) and _same(got.fun, expected.fun)
        if got.status == 0:
            assert _same(got.eqlin.marginals, expected.eqlin.marginals)
            assert _same(got.upper.marginals, expected.upper.marginals)
            assert _same(got.lower.marginals, expected.lower.marginals)
            if problem["A_ub"] is not None:
                assert _same(got.ineqlin.marginals, expected.ineqlin.marginals)
    assert {0, 2} <= statuses  # both solved and infeasible programs were compared


def test_known_optimum_duals_and_unbounded():
    # max x + 2y s.t. x + y <= 4, x - y = 0, 0 <= x, y <= 3: x = y = 2, objective -6
    result = lp.linprog([-1.0, -2.0], A_ub=[[1.0, 1.0]], b_ub=[4.0], A_eq=[[1.0, -1.0]],
                        b_eq=[0.0], bounds=(0.0, 3.0))
    assert result.success and np.allclose(result.x, [2.0, 2.0]) and result.fun == pytest.approx(-6)
    # d(objective)/d(b_ub) = -1.5: one more unit of x + y gives 0.5 of each
    assert result.ineqlin.marginals == pytest.approx([-1.5])
    assert not result.x.flags.writeable
    assert lp.linprog([-1.0], bounds=(0.0, None)).status == 3
    infeasible = lp.linprog([1.0], A_eq=[[1.0]], b_eq=[-1.0])
    assert infeasible.status == 2 and infeasible.x is None
    with pytest.raises(InvalidInput, match="no duals"):
        _ = infeasible.eqlin


def test_bad_input_is_named():
    with pytest.raises(InvalidInput, match="pairs"):
        lp.linprog([1.0, 1.0], bounds=[(0, 1), (0, 1), (0, 1)])
    with pytest.raises(InvalidInput, match="right-hand sides"):
        lp.linprog([1.0, 1.0], A_eq=[[1.0, 1.0]], b_eq=[1.0, 2.0])
    with pytest.raises(InvalidInput, match="'highs'"):
        lp.linprog([1.0], method="simplex")


def test_a_solve_does_not_depend_on_the_program_solved_before():
    rng = np.random.default_rng(3)
    problems = [_random_program(rng) for _ in range(12)]
    first = [lp.linprog(**p) for p in problems]
    again = [lp.linprog(**p) for p in reversed(problems)][::-1]
    for a, b in zip(first, again, strict=True):
        assert a.status == b.status
        assert (a.x is None and b.x is None) or np.array_equal(a.x, b.x)
