"""Bound every joint velocity: :class:`VelocityLimit`."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ...exceptions import InvalidInput
from ...hand import Hand
from ..configuration import Configuration
from ..terms import Bounds
from .limit import Limit


class VelocityLimit(Limit):
    r"""Joint velocity limits as box bounds on the displacement.

    .. math::

        -v_{max}\, \mathrm{d}t \le \Delta q \le v_{max}\, \mathrm{d}t

    Attributes:
        velocity: Maximum joint speed per coordinate [rad/s] (nv,).
    """

    def __init__(self, hand: Hand, velocity: float | Sequence[float] | None = None):
        """Define the limit.

        Args:
            hand: The hand.
            velocity: Maximum speed [rad/s], scalar or one per coordinate; default the
                model's ``velocityLimit``.
        """
        nv = hand.nv
        if velocity is None:
            limit = np.array(hand.model.velocityLimit, dtype=float)
        else:
            limit = np.array(np.broadcast_to(np.asarray(velocity, dtype=float), (nv,)))
        if not np.all(limit > 0.0) or not np.all(np.isfinite(limit)):
            raise InvalidInput(f"velocity limits must be finite and > 0, got {limit}")
        limit.flags.writeable = False
        self.velocity = limit
        self._dt = 0.0
        self._bounds = Bounds(np.zeros(nv), np.zeros(nv))

    def compute_qp_bounds(self, configuration: Configuration, dt: float) -> Bounds:
        r"""Bounds [rad] on :math:`\Delta q`: plus or minus ``velocity * dt``."""
        if dt != self._dt:
            step = dt * self.velocity
            self._bounds = Bounds(-step, step)
            self._dt = dt
        return self._bounds

    def __repr__(self) -> str:
        return f"VelocityLimit(velocity={self.velocity.tolist()})"
