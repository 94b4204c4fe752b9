"""Point Jacobians of the hand's links, stacked: the rows distance rates are made of.

A point fixed to a link moves with ``J_p = J_v - [p - o]_x J_w`` (the joint's Jacobian,
LOCAL_WORLD_ALIGNED, and origin ``o``); an object point with the object twist at the palm
origin. :func:`joint_jacobians` reads every joint's Jacobian once, so that the many rows of
one synthesis iteration share it.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..hand import Hand


def point_jacobian(hand: Hand, joint: int, point: np.ndarray) -> np.ndarray:
    """Linear Jacobian (3 x nv) of a point [m, palm frame] fixed to ``joint``'s body.

    Needs ``pinocchio.computeJointJacobians`` to have run for the current ``q``.
    """
    J = pin.getJointJacobian(hand.model, hand.data, joint, pin.LOCAL_WORLD_ALIGNED)
    origin = hand.data.oMi[joint].translation
    return J[:3] - pin.skew(point - origin) @ J[3:]


def object_point_jacobian(point: np.ndarray) -> np.ndarray:
    """Velocity (3 x 6) of an object point [m, palm frame] under the object twist (v, w).

    The twist is expressed in the palm frame at the palm origin: ``v(p) = v + w x p``.
    """
    return np.hstack([np.eye(3), -pin.skew(point)])


def skews(vectors: np.ndarray) -> np.ndarray:
    """``pinocchio.skew`` of each row of ``vectors`` (k, 3): shape (k, 3, 3), the same values."""
    x, y, z = vectors[:, 0], vectors[:, 1], vectors[:, 2]
    out = np.zeros((len(vectors), 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -z, y, -x
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = z, -y, x
    return out


class JointJacobians(NamedTuple):
    """Every joint's Jacobian and origin at one configuration, read once.

    ``J`` (njoints, 6, nv), LOCAL_WORLD_ALIGNED; ``origins`` (njoints, 3) [m], palm frame.
    """

    J: np.ndarray
    origins: np.ndarray


def joint_jacobians(hand: Hand) -> JointJacobians:
    """:class:`JointJacobians` of ``hand.data`` (after ``pinocchio.computeJointJacobians``)."""
    model, data = hand.model, hand.data
    joints = range(model.njoints)
    J = np.array([pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED) for j in joints])
    return JointJacobians(J, np.array([data.oMi[j].translation for j in joints]))


def stacked_point_jacobians(hand: Hand, joints, points: np.ndarray,
                     jacobians: JointJacobians | None = None) -> np.ndarray:
    """:func:`point_jacobian` of each point (k, 3, nv), stacked: the same arithmetic per point.

    Each joint's Jacobian and origin are read once (or taken from ``jacobians``, read at the
    same ``q``). Needs ``pinocchio.computeJointJacobians`` for ``q``.
    """
    joints = [int(j) for j in joints]
    if not joints:
        return np.zeros((0, 3, hand.nv))
    if jacobians is not None:
        J, origins = jacobians.J[joints], jacobians.origins[joints]
    else:
        order: dict[int, int] = {}
        index = [order.setdefault(j, len(order)) for j in joints]
        read = np.array([pin.getJointJacobian(hand.model, hand.data, j,
                                              pin.LOCAL_WORLD_ALIGNED)
                         for j in order]).reshape(-1, 6, hand.nv)
        J = read[index]
        origins = np.array([hand.data.oMi[j].translation for j in order]).reshape(-1, 3)[index]
    return J[:, :3] - np.matmul(skews(np.asarray(points).reshape(-1, 3) - origins), J[:, 3:])


def point_rows(hand: Hand, joints, points: np.ndarray, normals: np.ndarray,
               jacobians: JointJacobians | None = None) -> np.ndarray:
    """Rows ``u . J_p`` (k, nv): each point's :func:`point_jacobian` along its unit vector.

    ``jacobians``: the joints' Jacobians at the current ``q``, if already read.
    """
    linear = stacked_point_jacobians(hand, joints, points, jacobians)
    return np.matmul(np.asarray(normals).reshape(-1, 1, 3), linear)[:, 0]
