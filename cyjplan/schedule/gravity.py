r"""The digits' own weight in the compiler: the torque it puts on each coordinate.

The links of the hand weigh 4-17 g each; on a finger's ab/ad or the thumb's CMC ab/ad that is
up to 0.015 N m, three times a lateral joint's dry friction and half a flexion joint's. An SMA
module holds a small contraction with a weak pull (:math:`F_{max}(1 - \xi)`, 4-7 N at the
2-3 mm of an abduction), so whether it moves the joint at all can hinge on the weight: in
MuJoCo, where gravity acts on every link, a wire whose capped pull beats the spring and the
friction but not the weight leaves its joint where it was.

The generalized gravity torque is :math:`g(q) = \partial U / \partial q` with
:math:`U = -\sum_l m_l\, \mathbf{g}_h \cdot \mathbf{c}_l(q)`, the gravity vector in the hand's
frame :math:`\mathbf{g}_h = R^T (0, 0, -9.81)` for the wrist rotation :math:`R` (the plan's
wrist path; the hand's frame is the world's without one), computed with the hand's rigid-body
model (pinocchio's ``computeGeneralizedGravity``, the coupled DIPs included): the torque the
tendons and springs must supply to hold ``q`` still, the sign of MuJoCo's ``qfrc_bias`` at rest.

The executed path loads only the coordinates SMA modules alone move (:func:`sma_coordinates`),
where it is checked against MuJoCo (``tests/test_sim_weight.py``): on a flexion coordinate,
whose cold extensor is slack by design, the quasi-static solve lets the weight and one flexor
roll the MCP on past its nut while the PIP stays (not what MuJoCo does), so the flexions are
left without it.

Units: [N m], [rad], [m/s^2].
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..tendons.weight import gravity_torques

__all__ = ["gravity_torques", "wrist_rotations"]


def wrist_rotations(plan: Any, times: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The wrist's rotation at each time [s], (n, 3, 3), or None without a wrist path.

    Args:
        plan: A schedule's plan (:attr:`cyjplan.Schedule.plan`), or None.
        times: Sample times [s].
    """
    if plan is None or getattr(plan, "wrist", None) is None:
        return None
    return np.array([plan.wrist_at(float(t))[:3, :3] for t in times])
