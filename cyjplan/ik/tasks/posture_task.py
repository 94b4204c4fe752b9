"""Pull the hand towards a reference configuration: :class:`PostureTask`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from ...exceptions import InvalidInput
from ..configuration import Configuration
from ..terms import Residual
from .task import Task, check_cost


class PostureTask(Task):
    r"""Regulate the whole configuration to a target posture.

    .. math::

        e(q) = q \ominus q^*, \qquad J = I

    Usually given a small cost, to pick one solution among the many a redundant task leaves
    (the 17 coordinates of the hand against 15 fingertip coordinates).

    Attributes:
        target: Target configuration [rad], read-only, or None until set.
    """

    def __init__(
        self, cost: float | Sequence[float], lm_damping: float = 0.0, gain: float = 1.0
    ):
        """Define the task (pink's ``PostureTask`` arguments, in pink's order).

        Args:
            cost: Cost of joint errors in [cost/rad], scalar or one per coordinate.
            lm_damping: Levenberg-Marquardt damping scale (unitless).
            gain: Task gain in (0, 1].
        """
        super().__init__(gain=gain, lm_damping=lm_damping)
        self._cost = np.atleast_1d(np.asarray(cost, dtype=float))
        check_cost(self._cost, self._cost.size, "posture cost")
        self.target: np.ndarray | None = None
        self._weights: np.ndarray | None = None
        self._A = np.empty((0, 0))

    def set_target(self, q: np.ndarray) -> None:
        """Set the target configuration [rad]; stored as a read-only copy."""
        q = np.array(q, dtype=float)
        if q.ndim != 1 or not np.all(np.isfinite(q)):
            raise InvalidInput(f"posture target must be a finite vector, got {q!r}")
        if self._cost.size not in (1, q.size):
            raise InvalidInput(f"posture cost has {self._cost.size} values for nq = {q.size}")
        q.flags.writeable = False
        self.target = q
        self._weights = check_cost(self._cost, q.size, "posture cost")
        self._A = np.diag(self._weights)
        self._A.flags.writeable = False

    def set_target_from_configuration(self, configuration: Configuration) -> None:
        """Set the target to the current configuration."""
        self.set_target(configuration.q)

    def _checked_target(self, configuration: Configuration) -> np.ndarray:
        if self.target is None:
            raise InvalidInput("PostureTask has no target: call set_target first")
        if self.target.size != configuration.model.nq:
            raise InvalidInput(
                f"posture target has {self.target.size} values, the hand has nq = "
                f"{configuration.model.nq}"
            )
        return self.target

    def weights(self) -> np.ndarray:
        """Cost per coordinate [cost/rad]."""
        if self._weights is None:
            raise InvalidInput("PostureTask has no target: call set_target first")
        return self._weights

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        r"""Error :math:`q \ominus q^*` [rad], shape (nv,)."""
        target = self._checked_target(configuration)
        return pin.difference(configuration.model, target, configuration.q)

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """The identity (nv x nv) (all hand joints are revolute)."""
        self._checked_target(configuration)
        return configuration.eye

    def compute_residual(self, configuration: Configuration) -> Residual:
        r"""Rows :math:`(W, -\alpha W (q \ominus q^*))`; :math:`W` is computed once."""
        target = self._checked_target(configuration)
        error = pin.difference(configuration.model, target, configuration.q)
        b = error * (-self.gain * self.weights())
        mu = self.lm_damping * float(b @ b) if self.lm_damping else 0.0
        return Residual(self._A, b, mu)

    def __repr__(self) -> str:
        return f"PostureTask(cost={self._cost.tolist()}, gain={self.gain})"
