"""Penalise joint motion: :class:`DampingTask`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..configuration import Configuration
from ..terms import Residual
from .task import Task, check_cost


class DampingTask(Task):
    r"""Keep the displacement small: the task error is zero and :math:`J = I`.

    It adds :math:`\frac12 \|W \Delta q\|^2` to the objective, i.e. Tikhonov damping with a
    cost per joint (pink's ``DampingTask``).
    """

    def __init__(self, cost: float | Sequence[float]):
        """Define the task.

        Args:
            cost: Cost of a displacement in [cost/rad], scalar or one per coordinate.
        """
        super().__init__(gain=1.0, lm_damping=0.0)
        self._cost = np.atleast_1d(np.asarray(cost, dtype=float))
        check_cost(self._cost, self._cost.size, "damping cost")
        self._weights: np.ndarray | None = None

    def weights(self) -> np.ndarray:
        """Cost per coordinate [cost/rad] (broadcast to the hand's nv on first use)."""
        return self._cost if self._weights is None else self._weights

    def compute_residual(self, configuration: Configuration) -> Residual:
        r"""Rows :math:`(W, 0)`: the objective :math:`\frac12 \|W \Delta q\|^2`."""
        self._resolve(configuration)
        return super().compute_residual(configuration)

    def _resolve(self, configuration: Configuration) -> None:
        if self._weights is None or self._weights.size != configuration.nv:
            self._weights = check_cost(self._cost, configuration.nv, "damping cost")

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Zero (nv,): damping has no target."""
        self._resolve(configuration)
        return np.zeros(configuration.nv)

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """The identity (nv x nv)."""
        self._resolve(configuration)
        return configuration.eye

    def __repr__(self) -> str:
        return f"DampingTask(cost={self._cost.tolist()})"
