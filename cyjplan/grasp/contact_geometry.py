"""Hand-object distances with coal: the hand's collision capsules against an object's parts.

An object is a list of convex parts (coal shapes) with placements in the object frame; the
object itself has a placement in the palm frame. Distances are signed (negative when the
shapes overlap, coal's GJK/EPA), witness points and the unit normal from the object to the hand
come with each, so that the distance rate is ``u . (v_hand(p_hand) - v_object(p_object))``.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..hand import Hand


@dataclass(frozen=True)
class ObjectPart:
    """One convex part of an object: a coal shape and its placement in the object frame."""

    shape: coal.CollisionGeometry
    placement: pin.SE3


@dataclass(frozen=True)
class Proximity:
    """Signed distance between a hand shape and an object, with witness points.

    Attributes:
        name: The hand shape (link name or pad site name).
        distance: Signed distance [m], negative when overlapping.
        point_hand: Witness point on the hand, palm frame [m].
        point_object: Witness point on the object, palm frame [m].
        normal: Unit vector from the object towards the hand, palm frame.
        joint: Pinocchio joint the hand shape moves with.
    """

    name: str
    distance: float
    point_hand: np.ndarray
    point_object: np.ndarray
    normal: np.ndarray
    joint: int


def _transform(placement: pin.SE3) -> coal.Transform3s:
    return coal.Transform3s(placement.rotation, placement.translation)


def shape_distance(
    shape_a: coal.CollisionGeometry,
    placement_a: pin.SE3,
    parts: tuple[ObjectPart, ...],
    object_pose: pin.SE3,
) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Smallest signed distance [m] from a shape to any object part, witnesses and normal."""
    request = coal.DistanceRequest()
    best = None
    for part in parts:
        result = coal.DistanceResult()
        d = coal.distance(
            shape_a, _transform(placement_a), part.shape, _transform(object_pose * part.placement),
            request, result,
        )
        if best is None or d < best[0]:
            p_a = np.array(result.getNearestPoint1())
            p_b = np.array(result.getNearestPoint2())
            normal = -np.array(result.normal)  # coal: from shape a to the part; we want b -> a
            norm = np.linalg.norm(normal)
            normal = normal / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
            best = (float(d), p_a, p_b, normal)
    assert best is not None
    return best


class HandObjectDistances:
    """Distances between the hand's collision model (and pad points) and an object.

    Args:
        hand: The hand.
        parts: The object's convex parts.
        pads: Site names to treat as contact points (tiny spheres just inside the surface).
    """

    PAD_RADIUS = 1e-4  # [m] a pad is a point; a tiny sphere keeps GJK well-defined

    def __init__(self, hand: Hand, parts: tuple[ObjectPart, ...], pads: tuple[str, ...] = ()):
        self.hand = hand
        self.parts = parts
        self.pads = pads
        self.geometry_data = hand.collision_model.createData()
        self._pad_shape = coal.Sphere(self.PAD_RADIUS)
        self._pad_frames = [hand.frame_id(p) for p in pads]

    def links(self, q: np.ndarray, object_pose: pin.SE3) -> list[Proximity]:
        """Distance of every hand collision shape to the object (after FK at ``q``)."""
        hand = self.hand
        pin.updateGeometryPlacements(
            hand.model, hand.data, hand.collision_model, self.geometry_data, q
        )
        out = []
        for i, geometry in enumerate(hand.collision_model.geometryObjects):
            d, p_hand, p_obj, n = shape_distance(
                geometry.geometry, self.geometry_data.oMg[i], self.parts, object_pose
            )
            out.append(
                Proximity(geometry.name.removesuffix("_collision"), d, p_hand, p_obj, n,
                          int(geometry.parentJoint))
            )
        return out

    def pad_proximities(self, object_pose: pin.SE3) -> list[Proximity]:
        """Distance of every pad point to the object; needs frame placements up to date."""
        hand = self.hand
        out = []
        for name, fid in zip(self.pads, self._pad_frames, strict=True):
            placement = hand.data.oMf[fid]
            d, _, p_obj, n = shape_distance(self._pad_shape, placement, self.parts, object_pose)
            point = placement.translation.copy()
            out.append(
                Proximity(name, d + self.PAD_RADIUS, point, p_obj, n,
                          int(hand.model.frames[fid].parentJoint))
            )
        return out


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


def self_distance_rows(distances: HandObjectDistances, q: np.ndarray, within: float):
    """Rows ``r`` with d(distance)/dt = r . dq for the hand's own pairs closer than ``within``.

    Yields ``(row (nv,), distance [m])`` per pair (``hand.collision_model``'s pairs); needs
    ``pinocchio.computeJointJacobians`` to have run for ``q``.
    """
    hand = distances.hand
    geometry = hand.collision_model
    data = distances.geometry_data
    pin.computeDistances(hand.model, hand.data, geometry, data, q)
    for pair, result in zip(geometry.collisionPairs, data.distanceResults, strict=True):
        if result.min_distance > within:
            continue
        p_a = np.array(result.getNearestPoint1())
        p_b = np.array(result.getNearestPoint2())
        u = -np.array(result.normal)  # from b towards a
        joint_a = geometry.geometryObjects[pair.first].parentJoint
        joint_b = geometry.geometryObjects[pair.second].parentJoint
        row = u @ (point_jacobian(hand, joint_a, p_a) - point_jacobian(hand, joint_b, p_b))
        yield row, float(result.min_distance)
