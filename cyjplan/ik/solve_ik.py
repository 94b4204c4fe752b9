r"""Build and solve the differential-IK quadratic program: :func:`build_ik`, :func:`solve_ik`.

The QP, in the displacement :math:`\Delta q = v\,\mathrm{d}t` [rad]:

.. math::

    \min_{\Delta q} \; \sum_{\text{tasks}} \tfrac12 \| W (J \Delta q + \alpha e) \|^2
        + \tfrac12 \lambda \|\Delta q\|^2
    \quad \text{s.t.} \quad G \Delta q \le h, \quad l \le \Delta q \le u
    \;(,\; A \Delta q = b)

Box limits (joint ranges, joint speeds) become the bounds :math:`l, u`; collision limits the
rows of :math:`G`. In the uncoupled hand model the coupling DIP = k PIP (Eq. 1) is added as
the equality :math:`A \Delta q = b`; the coupled model has it exactly through mimic joints.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import qpsolvers

from ..exceptions import InvalidInput, NoSolutionFound, UnknownName
from .configuration import Configuration
from .limits import ConfigurationLimit, Limit, VelocityLimit
from .tasks import Task

#: Default QP solver, chosen by measurement (``benchmarks/bench_ik.py``): DAQP solves the
#: hand's dense 17-variable QP exactly in about 10-20 us; ProxQP takes about 10x longer and
#: OSQP through qpsolvers 30x (and is inaccurate at its default tolerances).
DEFAULT_SOLVER = "daqp"


def default_limits(configuration: Configuration) -> list[Limit]:
    """Joint ranges and the model's joint speed limits (used when ``limits`` is None)."""
    return [ConfigurationLimit(configuration.hand), VelocityLimit(configuration.hand)]


def _coupling_equality(configuration: Configuration) -> tuple[np.ndarray, np.ndarray] | None:
    """Rows keeping DIP = k PIP (Eq. 1) in the uncoupled model: restore it in one step."""
    hand = configuration.hand
    if hand.coupled:
        return None
    rows = []
    for joint in hand.spec.joints:
        if joint.mimic is not None:
            source, k = joint.mimic
            row = np.zeros(hand.nv)
            row[hand.joint_index(joint.name)] = 1.0
            row[hand.joint_index(source)] = -k
            rows.append(row)
    if not rows:
        return None
    A = np.array(rows)
    return A, -(A @ configuration.q)


def build_ik(
    configuration: Configuration,
    tasks: Iterable[Task],
    dt: float,
    damping: float = 1e-12,
    limits: Sequence[Limit] | None = None,
    *,
    coupling: bool = True,
) -> qpsolvers.Problem:
    r"""Build the IK quadratic program at a configuration.

    The positional parameters are pink's (``pink.build_ik``); ``coupling`` is cyjplan's own
    and keyword-only.

    Args:
        configuration: Where the hand is.
        tasks: The tasks, weighted into the objective.
        dt: Integration step [s].
        damping: Tikhonov damping :math:`\lambda` on :math:`\Delta q` [cost^2/rad^2], keeps
            the Hessian positive definite.
        limits: Hard limits; None means joint ranges and joint speeds (:func:`default_limits`),
            ``[]`` none at all.
        coupling: In the uncoupled model, constrain DIP = k PIP as an equality.

    Returns:
        The problem in :math:`\Delta q` [rad] as a ``qpsolvers.Problem`` (save it to replay a
        failure).
    """
    if not dt > 0.0:
        raise InvalidInput(f"dt must be > 0 [s], got {dt}")
    nv = configuration.model.nv
    residuals = [task.compute_residual(configuration) for task in tasks]
    diagonal = float(damping)
    if residuals:
        A = np.concatenate([r.A for r in residuals])
        b = np.concatenate([r.b for r in residuals])
        H = A.T @ A
        c = b @ A
        np.negative(c, out=c)
        for residual in residuals:
            diagonal += residual.mu
    else:
        H = np.zeros((nv, nv))
        c = np.zeros(nv)
    H.flat[:: nv + 1] += diagonal
    if limits is None:
        limits = default_limits(configuration)
    lower: np.ndarray | None = None
    upper: np.ndarray | None = None
    G_rows, h_rows = [], []
    for limit in limits:
        bounds = limit.compute_qp_bounds(configuration, dt)
        if bounds is not None:
            if lower is None or upper is None:
                lower, upper = bounds
            else:
                lower = np.maximum(lower, bounds.lower)
                upper = np.minimum(upper, bounds.upper)
        inequality = limit.compute_qp_inequalities(configuration, dt)
        if inequality is not None:
            G_rows.append(inequality.G)
            h_rows.append(inequality.h)
    G = h = None
    if G_rows:
        G = G_rows[0] if len(G_rows) == 1 else np.concatenate(G_rows)
        h = h_rows[0] if len(h_rows) == 1 else np.concatenate(h_rows)
    equality = _coupling_equality(configuration) if coupling else None
    A_eq, b_eq = equality if equality is not None else (None, None)
    return qpsolvers.Problem(H, c, G, h, A_eq, b_eq, lower, upper)


def solve_problem(problem: qpsolvers.Problem, solver: str, **solver_options) -> qpsolvers.Solution:
    """Solve an IK problem through ``qpsolvers.solve_problem``, naming a missing solver.

    Args:
        problem: A problem from :func:`build_ik`.
        solver: A solver name from ``qpsolvers.available_solvers``.
        **solver_options: Passed to the solver.

    Returns:
        The solver's ``qpsolvers.Solution``.
    """
    if solver not in qpsolvers.available_solvers:
        raise UnknownName("QP solver", solver, qpsolvers.available_solvers)
    return qpsolvers.solve_problem(problem, solver=solver, **solver_options)


def solve_ik(
    configuration: Configuration,
    tasks: Iterable[Task],
    dt: float,
    solver: str = DEFAULT_SOLVER,
    damping: float = 1e-12,
    limits: Sequence[Limit] | None = None,
    *,
    coupling: bool = True,
    safety_break: bool = True,
    **solver_options,
) -> np.ndarray:
    r"""Compute the joint velocity that best achieves the tasks within the limits.

    The positional parameters are pink's (``pink.solve_ik``); ``coupling`` and
    ``safety_break`` are keyword-only (pink's ``safety_break`` comes after parameters cyjplan
    does not have).

    Args:
        configuration: Where the hand is.
        tasks: The tasks.
        dt: Integration step [s].
        solver: A QP solver name known to qpsolvers (``qpsolvers.available_solvers``).
        damping: Tikhonov damping [cost^2/rad^2].
        limits: Hard limits; None means joint ranges and joint speeds.
        coupling: In the uncoupled model, constrain DIP = k PIP.
        safety_break: Raise :class:`~cyjplan.exceptions.OutOfLimits` if the configuration
            is outside the joint ranges.
        **solver_options: Passed to the solver (e.g. ``primal_tol`` for daqp).

    Returns:
        The velocity :math:`v = \Delta q / \mathrm{d}t` [rad/s], shape (nv,).

    Raises:
        NoSolutionFound: The QP is infeasible or the solver failed; carries the problem and
            the solver's result.
    """
    if safety_break:
        configuration.check_limits()
    problem = build_ik(configuration, tasks, dt, damping, limits, coupling=coupling)
    try:
        result = solve_problem(problem, solver, **solver_options)
    except UnknownName:
        raise
    except Exception as e:  # qpsolvers and the backends raise many types
        raise NoSolutionFound(f"QP solver {solver!r} failed: {e}", problem) from e
    x = result.x
    if not result.found or x is None or not np.isfinite(x).all():
        raise NoSolutionFound(
            f"the IK QP has no solution with {solver!r} (infeasible limits, or the solver "
            "failed); the problem and the result are attached",
            problem,
            result,
        )
    return x / dt
