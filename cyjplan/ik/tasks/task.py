"""The base class of every kinematic task: :class:`Task`."""

from __future__ import annotations

import abc
from collections.abc import Sequence

import numpy as np

from ...exceptions import InvalidInput
from ..configuration import Configuration
from ..terms import Objective, Residual


def check_cost(cost: float | Sequence[float] | np.ndarray, size: int, what: str) -> np.ndarray:
    """Return ``cost`` broadcast to ``size`` non-negative finite values, or raise."""
    array = np.array(np.broadcast_to(np.asarray(cost, dtype=float), (size,)))
    if not np.all(np.isfinite(array)) or np.any(array < 0.0):
        raise InvalidInput(f"{what} must be finite and >= 0, got {cost!r}")
    return array


class Task(abc.ABC):
    r"""A kinematic task: an error :math:`e(q)` to drive to zero.

    The task asks for the first-order dynamics :math:`J(q) \Delta q = -\alpha e(q)` and
    contributes the weighted least-squares term

    .. math::

        \tfrac12 \| W (J \Delta q + \alpha e) \|^2 + \tfrac12 \mu \|\Delta q\|^2,
        \qquad \mu = \lambda_{LM} \| \alpha W e \|^2

    to the QP objective, where :math:`W` is the diagonal cost matrix.

    Attributes:
        gain: Task gain :math:`\alpha \in (0, 1]` (1: dead-beat).
        lm_damping: Unitless Levenberg-Marquardt scale :math:`\lambda_{LM} \ge 0`.
    """

    def __init__(self, gain: float = 1.0, lm_damping: float = 0.0):
        if not 0.0 < gain <= 1.0:
            raise InvalidInput(f"task gain must be in (0, 1], got {gain}")
        if not lm_damping >= 0.0:
            raise InvalidInput(f"lm_damping must be >= 0, got {lm_damping}")
        self.gain = float(gain)
        self.lm_damping = float(lm_damping)

    @abc.abstractmethod
    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Task error :math:`e(q)` (units per task)."""

    @abc.abstractmethod
    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        r"""Task Jacobian :math:`J = \partial e / \partial q` (k x nv)."""

    @abc.abstractmethod
    def weights(self) -> np.ndarray:
        """Diagonal of the cost matrix :math:`W` (k,), [cost] per unit of error."""

    def compute_residual(self, configuration: Configuration) -> Residual:
        r"""The task's weighted rows :math:`(W J, -\alpha W e, \mu)`; zero-cost rows dropped."""
        weights = self.weights()
        rows = np.flatnonzero(weights)
        if rows.size == weights.size:
            w = weights[:, None]
            A = w * self.compute_jacobian(configuration)
            b = -self.gain * weights * self.compute_error(configuration)
        else:
            w = weights[rows, None]
            A = w * self.compute_jacobian(configuration)[rows]
            b = -self.gain * weights[rows] * self.compute_error(configuration)[rows]
        mu = self.lm_damping * float(b @ b)
        return Residual(A, b, mu)

    def compute_qp_objective(self, configuration: Configuration) -> Objective:
        r"""The task's contribution :math:`(H, c)` to the QP objective.

        .. math::

            H = (W J)^T W J + \mu I, \qquad c = \alpha (W J)^T W e
        """
        A, b, mu = self.compute_residual(configuration)
        H = A.T @ A
        if mu:
            H = H + mu * configuration.eye
        return Objective(H, -A.T @ b)
