r"""The synthesis step's QP: least-squares rows -> ``H, c``, velocity dampers, box, solve.

One synthesis iteration (:class:`~cyjplan.grasp.synthesis.GraspSynthesis`) solves

.. math::

    \min_x \tfrac12 x^T H x + c^T x \quad \text{s.t.} \quad G x \le h, \;
    l \le x \le u

in the step ``x = (dq, xi)``. With DAQP (the default) the problem goes straight to
``daqp.solve`` in the layout qpsolvers' DAQP interface gives it (the box first, then the
inequalities; the same arrays, so the same answer bit for bit) without qpsolvers' problem
and solution objects, whose checks cost more than the ~20 us solve of a small QP. Other
solvers go through qpsolvers.
"""

from __future__ import annotations

from ctypes import c_int

import numpy as np
import qpsolvers

from ..exceptions import NoSolutionFound
from ..ik.terms import Bounds

#: DAQP's "no bound" on a row's lower side (qpsolvers' value).
_NO_BOUND = -1e30


def least_squares(rows: list[np.ndarray], targets: list[np.ndarray],
                  weights: list[np.ndarray], n: int) -> tuple[np.ndarray, np.ndarray]:
    """``H = A^T W A`` and ``c = -A^T W b`` of weighted rows ``A x ~ b`` (blocks stacked).

    Args:
        rows: Blocks of rows, each (k, n).
        targets: Their targets, each (k,).
        weights: Their weights, each (k,).
        n: Number of variables.
    """
    A = np.vstack(rows) if rows else np.zeros((0, n))
    b = np.concatenate(targets) if targets else np.zeros(0)
    W = np.concatenate(weights) if weights else np.zeros(0)
    return A.T @ (W[:, None] * A), -A.T @ (W * b)


def solve_step(H: np.ndarray, c: np.ndarray, G: np.ndarray | None, h: np.ndarray | None,
               lower: np.ndarray, upper: np.ndarray, solver: str = "daqp") -> np.ndarray:
    """The minimiser ``x`` of the step's QP (module docstring).

    Args:
        H: (n, n) positive definite cost matrix.
        c: (n,) linear cost.
        G: (m, n) inequality rows, or None.
        h: (m,) their bounds, or None.
        lower: (n,) lower bounds of ``x``.
        upper: (n,) upper bounds of ``x``.
        solver: ``"daqp"`` (direct) or any other qpsolvers solver name.

    Raises:
        NoSolutionFound: The QP is infeasible (or the solver failed).
    """
    if solver != "daqp":
        problem = qpsolvers.Problem(H, c, G, h, lb=lower, ub=upper)
        solution = qpsolvers.solve_problem(problem, solver=solver)
        if not solution.found or solution.x is None:
            raise NoSolutionFound("grasp synthesis step has no solution", problem, solution)
        return np.asarray(solution.x)
    import daqp

    n = len(c)
    m = 0 if G is None else len(G)
    bupper = np.empty(n + m)
    blower = np.full(n + m, _NO_BOUND)
    bupper[:n] = upper
    blower[:n] = lower
    if m:
        bupper[n:] = h
    A = G if m else np.zeros((0, n))
    x, _, exitflag, _ = daqp.solve(H, c, A, bupper, blower, np.zeros(n + m, dtype=c_int))
    if exitflag <= 0:
        problem = qpsolvers.Problem(H, c, G, h, lb=lower, ub=upper)
        raise NoSolutionFound("grasp synthesis step has no solution", problem,
                              qpsolvers.Solution(problem))
    return np.asarray(x)


def step_box(q: np.ndarray, lower: np.ndarray, upper: np.ndarray, joint_step: float,
             object_step: tuple[float, float]) -> Bounds:
    """The step's box (:class:`~cyjplan.ik.terms.Bounds` of ``x = (dq, xi)``).

    Joints within ``[lower, upper]`` [rad] and ``joint_step`` [rad] of ``q``; the object's
    translation within ``object_step[0]`` [m], its rotation within ``object_step[1]`` [rad].
    """
    n = len(q)
    low, high = np.empty(n + 6), np.empty(n + 6)
    np.maximum(lower - q, -joint_step, out=low[:n])
    np.minimum(upper - q, joint_step, out=high[:n])
    low[n:n + 3], low[n + 3:] = -object_step[0], -object_step[1]
    high[n:n + 3], high[n + 3:] = object_step[0], object_step[1]
    return Bounds(low, high)
