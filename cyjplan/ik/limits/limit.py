"""The base class of every limit: :class:`Limit`."""

from __future__ import annotations

import abc

from ..configuration import Configuration
from ..terms import Bounds, Constraint


class Limit(abc.ABC):  # noqa: B024 - both hooks have a default
    r"""A hard constraint of the IK QP on the displacement :math:`\Delta q = v\,\mathrm{d}t`.

    A limit gives box bounds (:meth:`compute_qp_bounds`), linear inequalities
    (:meth:`compute_qp_inequalities`), or both; the default of each is "none".
    """

    def compute_qp_bounds(self, configuration: Configuration, dt: float) -> Bounds | None:
        r"""Box bounds on :math:`\Delta q` [rad], or None.

        Args:
            configuration: Current configuration.
            dt: Integration step [s].
        """
        return None

    def compute_qp_inequalities(
        self, configuration: Configuration, dt: float
    ) -> Constraint | None:
        r"""Inequalities :math:`G \Delta q \le h`, or None.

        Args:
            configuration: Current configuration.
            dt: Integration step [s].
        """
        return None
