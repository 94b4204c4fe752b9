"""Keep every joint within its range: :class:`ConfigurationLimit`."""

from __future__ import annotations

import numpy as np

from ...exceptions import InvalidInput
from ...hand import Hand
from ..configuration import Configuration
from ..terms import Bounds
from .limit import Limit


class ConfigurationLimit(Limit):
    r"""Joint ranges as box bounds on the displacement.

    .. math::

        \gamma (q_{min} - q) \le \Delta q \le \gamma (q_{max} - q)

    With a gain :math:`\gamma \in (0, 1]` a joint covers at most that fraction of the way to
    its bound in one step, so the bound is approached smoothly and never crossed. In the
    coupled model each DIP follows its PIP (Eq. 1); its own range (0-90 deg) is implied by the
    PIP range (0-110 deg, times k = 2/3), so the PIP bounds cover it.

    Attributes:
        lower: Lower joint limits [rad] (nq,).
        upper: Upper joint limits [rad] (nq,).
        gain: The gain :math:`\gamma`.
    """

    def __init__(self, hand: Hand, gain: float = 0.5):
        """Define the limit.

        Args:
            hand: The hand whose ranges apply.
            gain: Fraction in (0, 1] of the distance to a bound a joint may cover per step.
        """
        if not 0.0 < gain <= 1.0:
            raise InvalidInput(f"configuration limit gain must be in (0, 1], got {gain}")
        self.lower = np.array(hand.lower)
        self.upper = np.array(hand.upper)
        self.gain = float(gain)

    def compute_qp_bounds(self, configuration: Configuration, dt: float) -> Bounds:
        r"""Bounds [rad] on :math:`\Delta q` (independent of ``dt``)."""
        q = configuration.q
        return Bounds(self.gain * (self.lower - q), self.gain * (self.upper - q))

    def __repr__(self) -> str:
        return f"ConfigurationLimit(gain={self.gain})"
