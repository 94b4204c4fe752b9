r"""The digits' own weight: the torque it puts on each coordinate, for any wrist rotation.

The links of the hand weigh 4-17 g each; on a finger's ab/ad or the thumb's CMC ab/ad that is
up to 0.015 N m, three times a lateral joint's dry friction and half a flexion joint's, so
whether an SMA's weak pull moves such a joint at all can hinge on it (the compiler's executed
path, :mod:`cyjplan.schedule.gravity`, and the grasp's SMA reach check,
:mod:`cyjplan.grasp.sma_reach`, both load it).

The generalized gravity torque is :math:`g(q) = \partial U / \partial q` with
:math:`U = -\sum_l m_l\, \mathbf{g}_h \cdot \mathbf{c}_l(q)`, the gravity vector in the hand's
frame :math:`\mathbf{g}_h = R^T (0, 0, -9.81)` for the wrist rotation :math:`R` (the hand's
frame is the world's without one), computed with the hand's rigid-body model (pinocchio's
``computeGeneralizedGravity``, the coupled DIPs included): the torque the tendons and springs
must supply to hold ``q`` still, the sign of MuJoCo's ``qfrc_bias`` at rest.

Units: [N m], [rad], [m/s^2].
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from ..exceptions import InvalidInput
from ..units import STANDARD_GRAVITY


class RigidHand(Protocol):
    """A hand with a pinocchio model (:class:`cyjplan.hand.Hand` is one)."""

    @property
    def nq(self) -> int: ...  # noqa: D102
    @property
    def model(self) -> Any: ...  # noqa: D102


def gravity_torques(hand: RigidHand, q: NDArray[np.float64],
                    rotation: NDArray[np.float64] | None = None) -> NDArray[np.float64]:
    """The weight's torque on each coordinate [N m], (nq,) (module docstring).

    Args:
        hand: The hand.
        q: Configuration [rad], (nq,).
        rotation: The wrist's rotation in the world (3x3, or a 4x4 pose), or None: the hand's
            frame is the world's.

    Raises:
        InvalidInput: ``q`` or ``rotation`` has the wrong shape or is not finite.
    """
    import pinocchio as pin

    q = np.asarray(q, dtype=float)
    if q.shape != (hand.nq,) or not np.all(np.isfinite(q)):
        raise InvalidInput(f"q must be {hand.nq} finite angles [rad], got shape {q.shape}")
    down = np.array([0.0, 0.0, -STANDARD_GRAVITY])
    if rotation is not None:
        r = np.asarray(rotation, dtype=float)
        if r.shape == (4, 4):
            r = r[:3, :3]
        if r.shape != (3, 3) or not np.all(np.isfinite(r)):
            raise InvalidInput(f"rotation must be a finite 3x3 or 4x4 matrix, got {r.shape}")
        down = r.T @ down
    model = hand.model
    data = _data(model)
    saved = model.gravity.linear.copy()
    try:
        model.gravity.linear = down
        return np.array(pin.computeGeneralizedGravity(model, data, q))
    finally:
        model.gravity.linear = saved


_DATA: dict[int, Any] = {}


def _data(model: Any) -> Any:
    """A pinocchio data for ``model``, made once per model."""
    key = id(model)
    if key not in _DATA:
        _DATA[key] = (model, model.createData())
    return _DATA[key][1]
