r"""What each primitive contact wrench costs the hand's joints: the holding programs' hand load.

A primitive wrench :math:`w_k = (f_k, \tau_k / s)` of contact ``i`` (unit normal force, torque
scaled by the length ``s``; :func:`~cyjplan.grasp.contact_model.contact_wrenches`) is what the
hand applies to the object there; the joints feel

.. math:: h_k = J_{v,i}^T R f_k + J_{\omega,i}^T R (s\, \tau_k / s - p_i \times f_k),

with :math:`R` the object's rotation in the palm frame, :math:`p_i` the contact (object frame),
:math:`J_{\omega}` the contact link's joint's angular Jacobian and :math:`J_v` its linear
Jacobian moved to the contact point (Pinocchio, ``LOCAL_WORLD_ALIGNED``). A palm contact costs
the joints nothing. :func:`hand_load` gives the columns :math:`h_k`, the same numbers as the
loop over primitives it replaces (each matrix-vector product as before; only the cross
products are taken per contact, all of its primitives at once).

Units: [m], [N m] per [N] of primitive coefficient.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..hand import Hand


def hand_load(hand: Hand, object_pose: pin.SE3, positions: np.ndarray, links, W: np.ndarray,
              scale: float) -> np.ndarray:
    """The joint torques [N m] per unit coefficient of each primitive wrench, (nv, k).

    Needs ``pin.computeJointJacobians`` and ``pin.updateFramePlacements`` of ``hand.data`` at
    the grasp's configuration first.

    Args:
        hand: The hand.
        object_pose: The object's placement in the palm frame.
        positions: Contact points (n, 3), object frame [m].
        links: The link (or ``"palm"``) of each contact.
        W: The primitive wrenches (k, 6), contact ``i``'s rows ``i k/n .. (i + 1) k/n - 1``.
        scale: The length [m] the wrenches' torques were divided by.
    """
    per_contact = len(W) // max(len(links), 1)
    R_po = object_pose.rotation
    out = np.zeros((hand.nv, len(W)))
    for i, link in enumerate(links):
        if link == "palm":
            continue
        joint = hand.model.frames[hand.frame_id(link)].parentJoint
        point = object_pose.act(positions[i])
        J = pin.getJointJacobian(hand.model, hand.data, joint, pin.LOCAL_WORLD_ALIGNED)
        J_lin = J[:3] - pin.skew(point - hand.data.oMi[joint].translation) @ J[3:]
        rows = slice(i * per_contact, (i + 1) * per_contact)
        spins = W[rows, 3:] * scale - np.cross(positions[i], W[rows, :3])
        for k, force, spin in zip(range(rows.start, rows.stop), W[rows, :3], spins,
                                  strict=True):
            out[:, k] = J_lin.T @ (R_po @ force) + J[3:].T @ (R_po @ spin)
    return out
