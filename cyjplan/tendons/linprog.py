r"""Small linear programs solved by HiGHS directly: SciPy's answers without SciPy's wrapper.

:func:`linprog` takes the arguments of ``scipy.optimize.linprog(..., method="highs")`` that
cyjplan uses (dense ``A_ub``/``A_eq``, bounds as a pair or one pair per variable) and gives
the same HiGHS model, options and post-check, so the same solution bit for bit (same HiGHS
version) for less: SciPy's input cleaning, option validation (five option checks per
call) and per-column marginal loop cost 1.5 ms of CPU per program on the grasp checks'
holding programs (23 rows, ~300 columns), beside HiGHS's own 2 ms. One HiGHS instance per
thread is reused (each solve starts afresh: the answers do not depend on the order). The
dual values are computed only when read (:attr:`LinearProgram.eqlin`,
:attr:`LinearProgram.upper`).

The model: minimise :math:`c^T x` subject to :math:`A_{ub} x \le b_{ub}`,
:math:`A_{eq} x = b_{eq}`, :math:`l \le x \le u` (rows in that order, as SciPy passes them).
HiGHS options as SciPy's: presolve on, the dual simplex, no output. Statuses are SciPy's:
0 optimal, 1 limit reached, 2 infeasible, 3 unbounded, 4 numerical trouble, including
SciPy's check of the solution against the constraints (:data:`CHECK_TOLERANCE`).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import highspy
import numpy as np

from ..exceptions import InvalidInput

CHECK_TOLERANCE = math.sqrt(1e-9) * 10
"""How far a solution HiGHS calls optimal may violate a bound or a row (in the programs' own
units) before it is reported as status 4: SciPy's ``_check_result`` with its default
``tol=1e-9``."""

_STATUS = {
    highspy.HighsModelStatus.kOptimal: 0,
    highspy.HighsModelStatus.kTimeLimit: 1,
    highspy.HighsModelStatus.kIterationLimit: 1,
    highspy.HighsModelStatus.kInfeasible: 2,
    highspy.HighsModelStatus.kModelError: 2,
    highspy.HighsModelStatus.kUnbounded: 3,
}
_LOWER, _UPPER = highspy.HighsBasisStatus.kLower, highspy.HighsBasisStatus.kUpper
_LOCAL = threading.local()
_COLWISE, _MINIMIZE = int(highspy.MatrixFormat.kColwise), int(highspy.ObjSense.kMinimize)


class Marginals(NamedTuple):
    """Sensitivities of the optimum to a group of right-hand sides or bounds (SciPy's)."""

    marginals: np.ndarray


def _solver() -> Any:
    """This thread's HiGHS instance with SciPy's options (made once per thread)."""
    highs = getattr(_LOCAL, "highs", None)
    if highs is None:
        highs = highspy.Highs()
        for name, value in (("output_flag", False), ("log_to_console", False),
                            ("presolve", "on"), ("highs_debug_level", 0),
                            ("simplex_strategy", 1)):  # 1: the dual simplex
            highs.setOptionValue(name, value)
        _LOCAL.highs = highs
    return highs


@dataclass(frozen=True)
class LinearProgram:
    """A solved program: the fields of SciPy's ``OptimizeResult`` that cyjplan reads.

    Attributes:
        status: 0 optimal, 1 limit, 2 infeasible, 3 unbounded, 4 numerical trouble.
        x: The solution (read-only; None unless HiGHS found an optimum).
        fun: The optimal objective (None without a solution).
        message: HiGHS's model status in words.
    """

    status: int
    x: Any  # np.ndarray, or None without a solution (callers test status first)
    fun: Any  # float or None
    message: str
    _duals: tuple | None = field(default=None, repr=False, compare=False)

    @property
    def success(self) -> bool:
        """Whether the program was solved to optimality."""
        return self.status == 0

    @property
    def eqlin(self) -> Marginals:
        """Duals of the equality rows: d(optimum) / d(b_eq)."""
        row, _, _, n_ub = self._require()
        return Marginals(np.array(row[n_ub:], dtype=float))

    @property
    def ineqlin(self) -> Marginals:
        """Duals of the inequality rows: d(optimum) / d(b_ub)."""
        row, _, _, n_ub = self._require()
        return Marginals(np.array(row[:n_ub], dtype=float))

    @property
    def lower(self) -> Marginals:
        """Duals of the lower bounds (0 where a variable is not at its lower bound)."""
        return Marginals(self._bound_duals(_LOWER))

    @property
    def upper(self) -> Marginals:
        """Duals of the upper bounds (0 where a variable is not at its upper bound)."""
        return Marginals(self._bound_duals(_UPPER))

    def _require(self) -> tuple:
        if self._duals is None:
            raise InvalidInput(f"the program has no solution, so no duals ({self.message})")
        return self._duals

    def _bound_duals(self, which) -> np.ndarray:
        _, col, basis, _ = self._require()
        return np.array([d if s == which else 0.0 for d, s in zip(col, basis, strict=True)])


def _bounds(bounds, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds (n,) from SciPy's forms: a pair, or n pairs; None: unbounded."""
    if bounds is None:
        return np.zeros(n), np.full(n, np.inf)
    table = np.array(bounds, dtype=float)  # None becomes NaN
    if table.shape == (2,):
        table = np.broadcast_to(table, (n, 2))
    if table.shape != (n, 2):
        raise InvalidInput(f"bounds must be one (low, high) pair or {n} pairs, got shape "
                           f"{table.shape}")
    lb, ub = table[:, 0].copy(), table[:, 1].copy()
    lb[np.isnan(lb)], ub[np.isnan(ub)] = -np.inf, np.inf
    return lb, ub


def _rows(A, b, n: int) -> tuple[np.ndarray, np.ndarray]:
    if A is None:
        return np.zeros((0, n)), np.zeros(0)
    A, b = np.asarray(A, dtype=float).reshape(-1, n), np.asarray(b, dtype=float).reshape(-1)
    if len(A) != len(b):
        raise InvalidInput(f"{len(A)} constraint rows but {len(b)} right-hand sides")
    return A, b


def _pass(highs, c: np.ndarray, A: np.ndarray, lhs, rhs, lb, ub) -> None:
    """Pass the model to HiGHS, its matrix column-wise without zeros (as ``scipy.sparse``)."""
    m, n = A.shape
    columns, rows = np.nonzero(A.T)
    starts = np.zeros(n, dtype=np.int32)
    starts[1:] = np.cumsum(np.bincount(columns, minlength=n))[:-1]
    highs.passModel(n, m, len(rows), _COLWISE, _MINIMIZE, 0.0, c, lb, ub, lhs, rhs, starts,
                    rows.astype(np.int32), A.T[columns, rows], np.zeros(n, dtype=np.int32))


def linprog(
    c: Sequence[float] | np.ndarray,
    A_ub=None,
    b_ub=None,
    A_eq=None,
    b_eq=None,
    bounds=(0.0, None),
    method: str = "highs",
) -> LinearProgram:
    """``scipy.optimize.linprog(c, A_ub, b_ub, A_eq, b_eq, bounds, method="highs")``, directly.

    Args:
        c: Costs (n,) (minimised).
        A_ub: Inequality rows (m_ub, n), dense, or None.
        b_ub: Their right-hand sides (m_ub,): ``A_ub x <= b_ub``.
        A_eq: Equality rows (m_eq, n), dense, or None.
        b_eq: Their right-hand sides (m_eq,): ``A_eq x == b_eq``.
        bounds: ``(low, high)`` for every variable, or one pair per variable; None in a pair
            means unbounded that way (SciPy's default: ``x >= 0``).
        method: ``"highs"`` only (HiGHS chooses the algorithm, as SciPy's ``"highs"``).

    Returns:
        The :class:`LinearProgram` (SciPy's status codes and fields).
    """
    if method != "highs":
        raise InvalidInput(f"unknown LP method {method!r}; the only choice is 'highs'")
    c = np.asarray(c, dtype=float).reshape(-1)
    n = len(c)
    A_u, b_u = _rows(A_ub, b_ub, n)
    A_e, b_e = _rows(A_eq, b_eq, n)
    lb, ub = _bounds(bounds, n)
    A = np.vstack([A_u, A_e])
    lhs = np.concatenate([np.full(len(b_u), -np.inf), b_e])
    rhs = np.concatenate([b_u, b_e])
    highs = _solver()
    _pass(highs, c, A, lhs, rhs, lb, ub)
    highs.run()
    model_status = highs.getModelStatus()
    message = highs.modelStatusToString(model_status)
    status = _STATUS.get(model_status, 4)
    if model_status != highspy.HighsModelStatus.kOptimal:
        return LinearProgram(status, None, None, message)
    solution = highs.getSolution()
    x = np.array(solution.col_value)
    x.flags.writeable = False
    row_value = np.array(solution.row_value)
    fun = highs.getInfo().objective_function_value
    if not _satisfies(x, fun, rhs - row_value, len(b_u), lb, ub):
        status = 4
    duals = (solution.row_dual, solution.col_dual, highs.getBasis().col_status, len(b_u))
    return LinearProgram(status, x, fun, message, duals)


def _satisfies(x, fun, slack, n_ub: int, lb, ub) -> bool:
    """SciPy's check of an optimal solution: bounds and rows within :data:`CHECK_TOLERANCE`."""
    tol = CHECK_TOLERANCE
    if np.isnan(x).any() or np.isnan(fun) or np.isnan(slack).any():
        return False
    return bool(np.all((x >= lb - tol) & (x <= ub + tol)) and not (slack[:n_ub] < -tol).any()
                and not (np.abs(slack[n_ub:]) > tol).any())
