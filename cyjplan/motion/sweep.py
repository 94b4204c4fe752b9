"""How far a hand shape can move between two configurations: :class:`Sweep`.

Every joint of the hand is revolute (a mimic joint turns with its PIP), so when the joint
angles change by ``d theta`` along a straight line in ``q``, a point of a shape moves at most
``sum_a |d theta_a| rho_a``, where ``rho_a`` bounds the point's distance from joint ``a``'s
origin in every configuration: the lengths of the joint placements from ``a`` down to the
shape's joint, plus the shape's offset and bounding radius there (triangle inequality). With
the wrist moving too, a point ``x`` of the palm frame moves in the object frame by at most
``|d t| + ||d R|| |x|``. A signed distance between two convex sets changes by at most the
largest displacement of either set's points, so a shape whose last measured distance, less
what it can have moved since, is still above a threshold is above it now: it need not be
measured to decide the threshold.

Units: [m], [rad].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..grasp.contact_geometry import bounding_radius
from ..hand import Hand

REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
            "JointModelMimic"}
"""Pinocchio joint kinds whose motion is a rotation about an axis through the joint origin."""

MARGIN = 5e-4
"""[m] kept on top of the bound: GJK's and EPA's own errors are far below it."""


class Sweep:
    """Displacement bounds of the hand's collision shapes (module docstring).

    Args:
        hand: The hand; its ``collision_model`` shapes, in their order.
    """

    def __init__(self, hand: Hand):
        model = hand.model
        shapes = hand.collision_model.geometryObjects
        names = hand.joint_names
        ids = [model.getJointId(name) for name in names]
        lever = np.zeros((len(shapes), len(names)))  # rho: shape x joint (joint_names order)
        reach = np.zeros(len(shapes))  # bound of |x| in the palm frame over all q
        for i, shape in enumerate(shapes):
            extent = np.linalg.norm(shape.placement.translation) + bounding_radius(shape.geometry)
            joint = int(shape.parentJoint)
            while joint > 0:
                column = ids.index(joint) if joint in ids else -1
                kind = model.joints[joint].shortname()
                if column < 0 or kind not in REVOLUTE:
                    lever[i, :] = np.inf  # a joint this bound does not know: never skipped
                    break
                lever[i, column] = extent
                extent += np.linalg.norm(model.jointPlacements[joint].translation)
                joint = int(model.parents[joint])
            reach[i] = extent
        #: (shapes, nq): a shape moves at most ``levers @ |dq|`` [m] for a step ``dq`` [rad].
        unknown = ~np.all(np.isfinite(lever), axis=1)
        lever[unknown] = 0.0
        self.levers = lever @ np.abs(hand.coupling_matrix)
        self.levers[unknown] = np.inf
        #: (shapes,): bound of each shape's points' distance from the palm origin [m].
        self.reach = reach

    def joints(self, dq: np.ndarray) -> np.ndarray:
        """Bound [m] of each shape's displacement in the palm frame for the step ``dq`` [rad]."""
        return self.levers @ np.abs(dq)

    def relative(self, dq: np.ndarray, a: pin.SE3, b: pin.SE3) -> np.ndarray:
        """Bound [m] of each shape's displacement relative to the object.

        The configuration steps by ``dq`` [rad] while the wrist (the palm in the object frame)
        goes from ``a`` to ``b``.
        """
        out = self.joints(dq)
        if a is b:
            return out
        turn = np.linalg.norm(b.rotation - a.rotation)  # Frobenius >= spectral norm
        return out + np.linalg.norm(b.translation - a.translation) + turn * self.reach
