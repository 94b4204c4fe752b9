r"""Tendon-force allocation: which tensions hold a set of joint torques.

With the moment-arm matrix :math:`R = \partial l / \partial q` (channels x joints, [m/rad])
a tension vector :math:`f` [N] exerts the joint torques :math:`-R^T f`. To hold the
hand still against the generalized torque :math:`\tau` of external loads (e.g.
:math:`J^T F` of contact forces, gravity) and the torque :math:`\tau_s` of the return
springs, the tendons must satisfy :math:`-R^T f + \tau + \tau_s = 0`. The allocation QP
picks the least-effort tensions that do:

.. math::

    \min_f \; \|W f\|^2 \quad \text{s.t.} \quad R^T f = \tau + \tau_s, \quad
    f_{min} \le f \le f_{max},

:math:`W = \mathrm{diag}(w)` weighting the channels, :math:`0 \le f_{min}` because
tendons only pull, and :math:`f_{max}` per channel kind (a motor's overload tension,
an SMA's state-dependent force; see :mod:`cyjplan.actuators`).

:func:`build_allocation_problem` returns it as a ``qpsolvers.Problem``
(:math:`\frac12 f^T P f` with :math:`P = 2 W^2`), so a failing case can be saved and
replayed. :func:`solve_allocation` solves it with a named solver and checks the answer:
it reports ``feasible`` only when the returned tensions are within their bounds and
:math:`\|R^T f - \tau - \tau_s\|_2 \le 10^{-6}` N.m. Otherwise it solves the relaxed
problem of :func:`build_relaxed_problem`,

.. math::

    \min_f \; \|R^T f - \tau - \tau_s\|^2 + \epsilon \|W f\|^2 \quad \text{s.t.} \quad
    f_{min} \le f \le f_{max},

which always has a solution, and names the channels that sit at their maximum there
(the actuators that run out) and the joints whose torque is not met.

The default solver is DAQP, the fastest installed one measured on the hand's real-size
problem (32 tensions, 17 coordinates; ``benchmarks/bench_allocation.py``: about 20 us
per DAQP call and 48 us per :func:`solve_allocation` call, checks included; ProxQP and
OSQP 7 and 17 times slower). DAQP is called directly with the problem's matrices;
OSQP goes through its own API with tight tolerances and polishing, as NOTES.md advises;
other solvers through ``qpsolvers.solve_problem``. Units: [N], [m/rad], [N.m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np
import qpsolvers
from numpy.typing import ArrayLike, NDArray

from ..exceptions import InvalidInput, NoSolutionFound, UnknownName
from .channels import JOINT_NAMES
from .channels import channel_names as _channel_names

TORQUE_TOLERANCE = 1e-6
r"""Largest torque residual :math:`\|R^T f - \tau\|_2` reported feasible, in [N.m]."""

DEFAULT_SOLVER = "daqp"
"""Default QP solver for the allocation (fastest measured; see the module docstring)."""

_BOUND_SLACK = 1e-7  # [N]: solver round-off tolerated on the tension bounds
_SATURATION = 1e-6  # a channel within this fraction of its maximum is saturated


def available_solvers() -> tuple[str, ...]:
    """QP solvers :func:`solve_allocation` can use on this machine."""
    return tuple(sorted(qpsolvers.available_solvers))


def _vector(value: ArrayLike, size: int, what: str, unit: str) -> NDArray[np.float64]:
    if type(value) is float or type(value) is int:  # fast path for scalars
        if not math.isfinite(value):
            raise InvalidInput(f"{what} must be finite, got {value!r}")
        return np.full(size, float(value))
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"{what} must be numbers in [{unit}]: {e}") from e
    if array.ndim == 0:
        array = np.full(size, float(array))
    if array.shape != (size,):
        raise InvalidInput(f"{what} must have shape ({size},), got {array.shape}")
    if not np.isfinite(array).all():
        raise InvalidInput(f"{what} must be finite, got {array}")
    return array


class _Inputs(NamedTuple):
    R: NDArray[np.float64]
    target: NDArray[np.float64]
    f_min: NDArray[np.float64]
    f_max: NDArray[np.float64]
    weights: NDArray[np.float64]
    unit_weights: bool
    positive_max: bool  # every f_max > 0


_Candidate = tuple[NDArray[np.float64], NDArray[np.float64], float]
"""Checked tensions [N], their torque error per joint [N.m] and its norm [N.m]."""


def _check(
    R: ArrayLike,
    tau: ArrayLike,
    f_min: ArrayLike,
    f_max: ArrayLike,
    weights: ArrayLike | None,
    spring_torque: ArrayLike | None,
) -> _Inputs:
    try:
        matrix = np.array(R, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"R must be a numeric (channels x joints) matrix: {e}") from e
    if matrix.ndim != 2 or matrix.shape[0] == 0 or matrix.shape[1] == 0:
        raise InvalidInput(f"R must be a (channels x joints) matrix, got shape {matrix.shape}")
    if not np.isfinite(matrix).all():
        raise InvalidInput("R must be finite")
    channels, joints = matrix.shape
    target = _vector(tau, joints, "tau", "N.m")
    if spring_torque is not None:
        target = target + _vector(spring_torque, joints, "spring_torque", "N.m")
    lower = _vector(f_min, channels, "f_min", "N")
    upper = _vector(f_max, channels, "f_max", "N")
    if lower.min() < 0.0:
        raise InvalidInput(f"f_min must be >= 0 (tendons only pull), got {lower}")
    if (upper < lower).any():
        bad = np.flatnonzero(lower > upper).tolist()
        raise InvalidInput(f"f_min > f_max for channels {bad}")
    positive = bool(upper.min() > 0.0)
    if weights is None:
        return _Inputs(matrix, target, lower, upper, np.ones(channels), True, positive)
    w = _vector(weights, channels, "weights", "1")
    if (w <= 0.0).any():
        raise InvalidInput(f"weights must be > 0, got {w}")
    return _Inputs(matrix, target, lower, upper, w, False, positive)


def build_allocation_problem(
    R: ArrayLike,
    tau: ArrayLike,
    f_min: ArrayLike,
    f_max: ArrayLike,
    weights: ArrayLike | None = None,
    spring_torque: ArrayLike | None = None,
) -> qpsolvers.Problem:
    r"""Build :math:`\min \|W f\|^2` s.t. :math:`R^T f = \tau + \tau_s`, bounds.

    Args:
        R: Moment arms :math:`\partial l / \partial q`, shape (channels, joints), in
            [m/rad].
        tau: External generalized torque the tendons must hold, shape (joints,), in
            [N.m].
        f_min: Lowest tension per channel (scalar or (channels,)), in [N], >= 0.
        f_max: Highest tension per channel (scalar or (channels,)), in [N].
        weights: Positive channel weights :math:`w` (dimensionless; default ones).
        spring_torque: Generalized torque of the springs :math:`\tau_s`, shape
            (joints,), in [N.m] (default zero).

    Returns:
        The QP :math:`\frac12 f^T P f` with :math:`P = 2 W^2`, :math:`A = R^T`,
        :math:`b = \tau + \tau_s`, :math:`lb = f_{min}`, :math:`ub = f_{max}`.

    Raises:
        InvalidInput: Wrong shapes, non-finite values, negative or crossed bounds.
    """
    data = _check(R, tau, f_min, f_max, weights, spring_torque)
    return _allocation_problem(data)


@lru_cache(maxsize=16)
def _twice_identity(size: int) -> NDArray[np.float64]:
    """:math:`2 I`, read-only; each problem gets its own (writable) copy."""
    matrix = 2.0 * np.eye(size)
    matrix.flags.writeable = False
    return matrix


def _allocation_problem(data: _Inputs) -> qpsolvers.Problem:
    size = len(data.weights)
    unit = data.unit_weights
    return qpsolvers.Problem(
        P=_twice_identity(size).copy() if unit else np.diag(2.0 * data.weights**2),
        q=np.zeros(size),
        A=np.ascontiguousarray(data.R.T),
        b=data.target,
        lb=data.f_min,
        ub=data.f_max,
    )


def build_relaxed_problem(
    R: ArrayLike,
    tau: ArrayLike,
    f_min: ArrayLike,
    f_max: ArrayLike,
    weights: ArrayLike | None = None,
    spring_torque: ArrayLike | None = None,
    regularization: float = 1e-6,
) -> qpsolvers.Problem:
    r"""Build :math:`\min \|R^T f - \tau - \tau_s\|^2 + \epsilon \|W f\|^2` within bounds.

    Always feasible (the bounds are consistent). :math:`\epsilon` is ``regularization``
    times :math:`\|R\|_F^2 / \sum w^2`, so it is small against the torque term whatever
    the units of :math:`R`.

    Args:
        R: Moment arms, shape (channels, joints), in [m/rad].
        tau: External generalized torque, shape (joints,), in [N.m].
        f_min: Lowest tension per channel, in [N].
        f_max: Highest tension per channel, in [N].
        weights: Positive channel weights (default ones).
        spring_torque: Spring torque, shape (joints,), in [N.m] (default zero).
        regularization: Relative weight of the effort term (dimensionless, > 0).

    Returns:
        The bound-constrained least-squares QP.
    """
    if not (math.isfinite(regularization) and regularization > 0.0):
        raise InvalidInput(f"regularization must be finite and > 0, got {regularization!r}")
    data = _check(R, tau, f_min, f_max, weights, spring_torque)
    return _relaxed_problem(data, regularization)


def _relaxed_problem(data: _Inputs, regularization: float) -> qpsolvers.Problem:
    R, w = data.R, data.weights
    epsilon = regularization * float(np.sum(R * R)) / float(np.sum(w * w))
    return qpsolvers.Problem(
        P=2.0 * (R @ R.T + np.diag(epsilon * w**2)),
        q=-2.0 * (R @ data.target),
        lb=data.f_min,
        ub=data.f_max,
    )


@dataclass(frozen=True)
class Allocation:
    r"""Tendon tensions for a set of joint torques, and how well they hold them.

    Attributes:
        tensions: Channel tensions, in [N], shape (channels,), read-only.
        feasible: Whether the tensions are within bounds and meet the torques to
            :data:`TORQUE_TOLERANCE`.
        residual: :math:`\|R^T f - \tau - \tau_s\|_2`, in [N.m].
        torque_error: :math:`R^T f - \tau - \tau_s` per joint, in [N.m], read-only.
        utilization: :math:`f / f_{max}` per channel (0 where :math:`f_{max} = 0`),
            read-only.
        saturated: Names of the channels at their maximum tension, to a relative
            1e-6 (channels whose maximum is 0, e.g. a cold SMA, are off rather than
            saturated).
        unmet_joints: Names of the joints whose torque error exceeds the tolerance
            (empty when feasible).
        solver: The QP solver used.
        relaxed: Whether the tensions come from the relaxed problem.
        problem: The allocation QP, for replay.
    """

    tensions: NDArray[np.float64]
    feasible: bool
    residual: float
    torque_error: NDArray[np.float64]
    utilization: NDArray[np.float64]
    saturated: tuple[str, ...]
    unmet_joints: tuple[str, ...]
    solver: str
    relaxed: bool
    problem: qpsolvers.Problem


@lru_cache(maxsize=32)
def _default_names(size: int, what: str) -> tuple[str, ...]:
    default = _channel_names() if what == "channel" else JOINT_NAMES
    if len(default) == size:
        return tuple(default)
    return tuple(f"{what}_{i}" for i in range(size))


def _names(names: tuple[str, ...] | list[str] | None, size: int, what: str) -> tuple[str, ...]:
    if names is None:
        return _default_names(size, what)
    result = tuple(names)
    if len(result) != size:
        raise InvalidInput(f"{size} {what} names needed, got {len(result)}")
    return result


# ---- solver backends: each returns x or None --------------------------------------------


@lru_cache(maxsize=16)
def _daqp_sense(bounds: int, equalities: int) -> NDArray[np.intc]:
    """DAQP constraint types: simple bounds first, then equality rows (flag 5)."""
    sense = np.zeros(bounds + equalities, dtype=np.intc)
    sense[bounds:] = 5
    sense.flags.writeable = False
    return sense


def _solve_daqp(problem: qpsolvers.Problem, options: dict[str, Any]) -> NDArray[np.float64] | None:
    import daqp  # imported here: an optional backend, cached by Python after the first call

    n = problem.P.shape[0]
    A = problem.A if problem.A is not None else np.zeros((0, n))
    b: NDArray[np.float64] = problem.b if problem.b is not None else np.zeros(0)
    lb: NDArray[np.float64] = problem.lb if problem.lb is not None else np.full(n, -np.inf)
    ub: NDArray[np.float64] = problem.ub if problem.ub is not None else np.full(n, np.inf)
    upper = np.concatenate((ub, b))
    lower = np.concatenate((lb, b))
    sense = _daqp_sense(n, len(b)).copy()
    x, _, exitflag, _ = daqp.solve(problem.P, problem.q, A, upper, lower, sense, **options)
    return np.asarray(x, dtype=float) if exitflag > 0 else None


def _solve_osqp(problem: qpsolvers.Problem, options: dict[str, Any]) -> NDArray[np.float64] | None:
    import osqp
    from scipy import sparse

    n = problem.P.shape[0]
    rows = [sparse.identity(n, format="csc")]
    lb = problem.lb if problem.lb is not None else np.full(n, -np.inf)
    ub = problem.ub if problem.ub is not None else np.full(n, np.inf)
    lower: list[NDArray[np.float64]] = [lb]
    upper: list[NDArray[np.float64]] = [ub]
    if problem.A is not None and problem.b is not None:
        rows.append(sparse.csc_matrix(problem.A))
        lower.append(problem.b)
        upper.append(problem.b)
    settings = {
        "eps_abs": 1e-10,
        "eps_rel": 1e-10,
        "eps_prim_inf": 1e-9,
        "max_iter": 20000,
        "polishing": True,
        "verbose": False,
    }
    settings.update(options)
    solver = osqp.OSQP()
    solver.setup(
        sparse.triu(sparse.csc_matrix(problem.P), format="csc"),
        problem.q,
        sparse.vstack(rows, format="csc"),
        np.concatenate(lower),
        np.concatenate(upper),
        **settings,
    )
    result = solver.solve(raise_error=False)
    if result.info.status_val not in (1, 2) or result.x is None:  # solved, solved inaccurate
        return None
    return np.asarray(result.x, dtype=float)


def _solve_qpsolvers(
    problem: qpsolvers.Problem, solver: str, options: dict[str, Any]
) -> NDArray[np.float64] | None:
    defaults: dict[str, dict[str, Any]] = {
        "proxqp": {"eps_abs": 1e-10, "eps_rel": 0.0, "max_iter": 10000},
    }
    settings = {**defaults.get(solver, {}), **options}
    try:
        solution = qpsolvers.solve_problem(problem, solver=solver, **settings)
    except (qpsolvers.SolverError, ValueError) as e:
        raise NoSolutionFound(f"{solver} failed on the allocation QP: {e}", problem) from e
    return solution.x if solution.found and solution.x is not None else None


def _run(
    problem: qpsolvers.Problem, solver: str, options: dict[str, Any]
) -> NDArray[np.float64] | None:
    if solver == "daqp":
        return _solve_daqp(problem, options)
    if solver == "osqp":
        return _solve_osqp(problem, options)
    return _solve_qpsolvers(problem, solver, options)


def solve_allocation(
    R: ArrayLike,
    tau: ArrayLike,
    f_min: ArrayLike,
    f_max: ArrayLike,
    weights: ArrayLike | None = None,
    spring_torque: ArrayLike | None = None,
    solver: str = DEFAULT_SOLVER,
    channel_names: tuple[str, ...] | list[str] | None = None,
    joint_names: tuple[str, ...] | list[str] | None = None,
    tolerance: float = TORQUE_TOLERANCE,
    **solver_options: Any,
) -> Allocation:
    r"""Solve the allocation QP; if it has no solution, diagnose with the relaxed one.

    Args:
        R: Moment arms :math:`\partial l / \partial q`, shape (channels, joints), in
            [m/rad].
        tau: External generalized torque the tendons must hold, shape (joints,), in
            [N.m].
        f_min: Lowest tension per channel (scalar or (channels,)), in [N], >= 0.
        f_max: Highest tension per channel (scalar or (channels,)), in [N].
        weights: Positive channel weights (default ones).
        spring_torque: Generalized torque of the springs, shape (joints,), in [N.m].
        solver: QP solver name, one of :func:`available_solvers`.
        channel_names: Names of the rows of ``R`` (default: the 32 channels of
            :func:`~cyjplan.tendons.channels.channels` when there are 32 rows, else
            ``channel_i``).
        joint_names: Names of the columns of ``R`` (default: ``JOINT_NAMES`` when there
            are 21 columns, else ``joint_i``).
        tolerance: Largest torque residual reported feasible, in [N.m], at most
            :data:`TORQUE_TOLERANCE`.
        **solver_options: Passed to the solver.

    Returns:
        The allocation. ``feasible`` is False when no in-bound tensions meet the torques;
        the tensions are then the relaxed problem's, with the saturating channels and
        unmet joints named.

    Raises:
        InvalidInput: Wrong shapes, non-finite values, bad bounds or weights.
        UnknownName: The solver is not installed.
        NoSolutionFound: The solver failed even on the relaxed problem.
    """
    if solver not in qpsolvers.available_solvers:
        raise UnknownName("solver", solver, available_solvers())
    if not 0.0 < tolerance <= TORQUE_TOLERANCE:
        raise InvalidInput(
            f"tolerance must be in (0, {TORQUE_TOLERANCE}] N.m, got {tolerance!r}: "
            "a looser check could pass off unmet torques as feasible"
        )
    data = _check(R, tau, f_min, f_max, weights, spring_torque)
    problem = _allocation_problem(data)
    candidate = _assess(data, _run(problem, solver, solver_options))
    relaxed = candidate is None or candidate[2] > tolerance
    if candidate is None or relaxed:
        candidate = _solve_relaxed(data, solver, solver_options)
    return _allocation(data, candidate, problem, solver, relaxed, tolerance,
                       _names(channel_names, data.R.shape[0], "channel"),
                       _names(joint_names, data.R.shape[1], "joint"))


def _solve_relaxed(data: _Inputs, solver: str, options: dict[str, Any]) -> _Candidate:
    """The relaxed problem's checked solution (it always has one, so a failure raises)."""
    relaxed_problem = _relaxed_problem(data, 1e-6)
    y = _run(relaxed_problem, solver, options)
    candidate = _assess(data, y)
    if candidate is None:
        raise NoSolutionFound(
            f"{solver} found no in-bound solution to the relaxed allocation problem",
            relaxed_problem,
            y,
        )
    return candidate


def _allocation(data: _Inputs, candidate: _Candidate, problem: qpsolvers.Problem, solver: str,
                relaxed: bool, tolerance: float, names: tuple[str, ...],
                joint_labels: tuple[str, ...]) -> Allocation:
    """The :class:`Allocation` of checked tensions: utilization, saturated and unmet names."""
    tensions, error, residual = candidate
    ok = residual <= tolerance
    if data.positive_max:
        utilization = tensions / data.f_max
    else:
        utilization = np.divide(tensions, data.f_max, out=np.zeros(len(tensions)),
                                where=data.f_max > 0.0)
    at_max = utilization >= 1.0 - _SATURATION
    for array in (tensions, error, utilization):
        array.flags.writeable = False
    unmet = () if ok else tuple(joint_labels[i] for i in np.flatnonzero(np.abs(error) > tolerance))
    return Allocation(
        tensions=tensions,
        feasible=ok,
        residual=residual,
        torque_error=error,
        utilization=utilization,
        saturated=tuple(names[i] for i in np.flatnonzero(at_max)) if at_max.any() else (),
        unmet_joints=unmet,
        solver=solver,
        relaxed=relaxed,
        problem=problem,
    )


def _assess(data: _Inputs, x: NDArray[np.float64] | None) -> _Candidate | None:
    """Check a candidate: round-off on the bounds is clipped, the residual is recomputed.

    Returns:
        ``(tensions, torque error, residual norm in [N.m])``, or None if there is no
        candidate, it is not finite, or it leaves the bounds by more than round-off.
    """
    if x is None or x.shape != data.f_min.shape:
        return None
    tensions = np.minimum(np.maximum(x, data.f_min), data.f_max)
    if np.abs(tensions - x).max() > _BOUND_SLACK:  # NaN compares False; caught below
        return None
    error = tensions @ data.R - data.target
    norm = math.sqrt(float(error @ error))
    if not math.isfinite(norm):  # a NaN in x passes the bound test but not this one
        return None
    return tensions, error, norm
