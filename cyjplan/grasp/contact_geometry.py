"""Hand-object distances with coal: the hand's collision capsules against an object's parts.

An object is a list of convex parts (coal shapes) with placements in the object frame; the
object itself has a placement in the palm frame. Distances are signed (negative when the
shapes overlap, coal's GJK/EPA), witness points and the unit normal from the object to the hand
come with each, so that the distance rate is ``u . (v_hand(p_hand) - v_object(p_object))``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import UnknownName
from ..hand import Hand
from ..model.spec import Box, Capsule
from .part_culling import PartCulling, bounding_radius
from .point_jacobians import JointJacobians as JointJacobians
from .point_jacobians import joint_jacobians as joint_jacobians
from .point_jacobians import object_point_jacobian as object_point_jacobian
from .point_jacobians import point_jacobian as point_jacobian
from .point_jacobians import point_rows, stacked_point_jacobians
from .point_jacobians import skews as skews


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

    The hand's shapes, the pads (tiny spheres on their frames) and the object's parts are one
    Pinocchio geometry model, with a pair for every hand shape (and pad) and every part: one
    ``pinocchio.computeDistances`` call (C++) measures them all, and a shape's distance to
    the object is the smallest over its pairs.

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
        self._pad_frames = [hand.frame_id(p) for p in pads]
        self._pad_joints = [int(hand.model.frames[f].parentJoint) for f in self._pad_frames]
        model = hand.collision_model.copy()
        model.removeAllCollisionPairs()
        self._n_shapes = len(model.geometryObjects)
        self._names = [g.name.removesuffix("_collision") for g in model.geometryObjects]
        self._joints = [int(g.parentJoint) for g in model.geometryObjects]
        pad_shape = coal.Sphere(self.PAD_RADIUS)
        self._pad_ids = [
            model.addGeometryObject(pin.GeometryObject(
                f"pad:{name}", joint, fid, hand.model.frames[fid].placement, pad_shape))
            for name, fid, joint in zip(pads, self._pad_frames, self._pad_joints, strict=True)
        ]
        self._part_ids = [
            model.addGeometryObject(pin.GeometryObject(f"part:{k}", 0, 0, part.placement,
                                                       part.shape))
            for k, part in enumerate(parts)
        ]
        for first in [*range(self._n_shapes), *self._pad_ids]:
            for second in self._part_ids:
                model.addCollisionPair(pin.CollisionPair(first, second))
        self.model = model
        #: Placements (``oMg``) of the hand's shapes after :meth:`links`, hand model's order.
        self.geometry_data = _fresh_data(model)
        # the pairs' results, read once: each entry stays bound to its pair's result
        self._results = list(self.geometry_data.distanceResults)
        #: Geometry data of the hand's own collision pairs (:func:`self_distance_rows`).
        self.self_data = hand.collision_model.createData()
        self.self_results = list(self.self_data.distanceResults)
        self._hull: tuple | None = None  # the screening model, built on first use
        self._disabled = [False] * self._n_shapes
        self._active: np.ndarray | None = None  # pairs measured by pair_distances
        self._masked = False  # whether some pairs are inactive in geometry_data
        self._culling = PartCulling(self)

    def reset(self) -> None:
        """Start the hand's own pairs afresh (Pinocchio keeps each pair's last GJK guess there).

        A planning call resets them first, so that its distances do not depend on an earlier
        call's.
        """
        self.self_data = self.hand.collision_model.createData()
        self.self_results = list(self.self_data.distanceResults)

    def _screen(self, q: np.ndarray, object_pose: pin.SE3) -> list:
        """Each hand shape against the object's hull (one convex shape), hand model's order.

        Coal's results, one per shape (:func:`witnesses` reads one).
        """
        if self._hull is None:
            model = self.model.copy()
            model.removeAllCollisionPairs()
            points = np.vstack([np.asarray(part.shape.points()) @ part.placement.rotation.T
                                + part.placement.translation for part in self.parts])
            vertices = coal.StdVec_Vec3s()
            for point in points:
                vertices.append(point)
            hull = model.addGeometryObject(pin.GeometryObject(
                "object_hull", 0, 0, pin.SE3.Identity(),
                coal.Convex.convexHull(vertices, False, None)))
            for first in range(self._n_shapes):
                model.addCollisionPair(pin.CollisionPair(first, hull))
            data = _fresh_data(model)
            self._hull = (model, data, hull, list(data.distanceResults))
        model, data, hull, results = self._hull
        pin.updateGeometryPlacements(self.hand.model, self.hand.data, model, data, q)
        data.oMg[hull] = object_pose
        pin.computeDistances(model, data)
        return results

    def _measure(self, object_pose: pin.SE3, rows) -> dict[int, tuple]:
        """Each listed row's (shape or pad) nearest pair over the parts (placements set).

        Values: distance [m], witness points (hand, object), normal (object -> hand). With
        several parts, a row's pair with its last nearest part is measured first; a part whose
        bounding sphere is farther from the row's than that distance cannot be the nearest and
        is not measured (:meth:`~cyjplan.grasp.part_culling.PartCulling.measure`): the same
        nearest pair.
        """
        data = self.geometry_data
        for k, part in zip(self._part_ids, self.parts, strict=True):
            data.oMg[k] = object_pose * part.placement
        results, count, out = self._results, len(self.parts), {}
        if count == 1:
            if self._masked:
                self._activate_all()
            pin.computeDistances(self.model, data)
            for row in rows:
                out[row] = witnesses(results[row])
            return out
        rows = list(rows)
        measured = self._culling.measure(self, object_pose, rows)
        self._masked = True
        nearest_parts = self._culling.nearest
        for row, parts in zip(rows, measured, strict=True):
            first = row * count
            if len(parts) == 1:
                nearest = int(parts[0])
            else:
                listed = [int(k) for k in parts]
                values = [results[first + k].min_distance for k in listed]
                nearest = listed[values.index(min(values))]  # the first nearest
            nearest_parts[row] = nearest
            out[row] = witnesses(results[first + nearest])
        return out

    def query(self, q: np.ndarray, object_pose: pin.SE3,
              within: float | None = None) -> tuple[list[Proximity], list[Proximity]]:
        """:meth:`links` and :meth:`pad_proximities` at ``q`` in one distance call.

        Args:
            q: Configuration [rad].
            object_pose: The object's placement in the palm frame.
            within: With several parts, a hand shape (but the palm) farther than this [m]
                from the object's convex hull gets its distance to the hull (a lower bound of
                the true one, which is farther still) and the hull's witnesses; None: every
                shape exact.
        """
        hand = self.hand
        shapes = range(self._n_shapes)
        limit = math.inf if within is None else within
        screened = self._screen(q, object_pose) if limit < math.inf and len(self.parts) > 1 else []
        exact = [i for i in shapes if not screened or screened[i].min_distance <= limit
                 or self._names[i] == "palm"]
        wanted = set(exact)
        self._enable(wanted)
        pin.updateGeometryPlacements(hand.model, hand.data, self.model, self.geometry_data, q)
        pads = range(self._n_shapes, self._n_shapes + len(self.pads))
        measured = self._measure(object_pose, [*exact, *pads])
        links = [self._proximity(i, measured[i] if i in wanted else witnesses(screened[i]))
                 for i in shapes]
        out = []
        for j, (name, joint) in enumerate(zip(self.pads, self._pad_joints, strict=True)):
            d, _, p_object, normal = measured[self._n_shapes + j]
            point = self.geometry_data.oMg[self._pad_ids[j]].translation.copy()
            out.append(Proximity(name, d + self.PAD_RADIUS, point, p_object, normal, joint))
        return links, out

    def _enable(self, wanted) -> None:
        """Measure only the hand shapes in ``wanted`` (indices) at the next distance call."""
        for i in range(self._n_shapes):
            disable = i not in wanted
            if self._disabled[i] != disable:
                self.model.geometryObjects[i].disableCollision = disable
                self._disabled[i] = disable

    @property
    def names(self) -> tuple[str, ...]:
        """The hand shapes' names, in the order of :meth:`links`."""
        return tuple(self._names)

    @property
    def joints(self) -> tuple[int, ...]:
        """The Pinocchio joint each hand shape moves with, :attr:`names` order."""
        return tuple(self._joints)

    def pair_distances(self, q: np.ndarray, object_pose: pin.SE3,
                       pairs: np.ndarray | None = None) -> tuple[list, int]:
        """Measure the (hand shape, part) pairs at ``q``, without reading the results.

        Args:
            q: Configuration [rad].
            object_pose: The object's placement in the palm frame.
            pairs: Mask (shapes, parts) of the pairs to measure (None: all); the others'
                results are left as they were. Pads' pairs are always measured.

        Returns:
            Coal's distance results (row-major: shape or pad, then part; each pair from
            GJK's default guess, so a value does not depend on what was measured before) and
            the index of the first nearest measured pair.
        """
        self._enable(range(self._n_shapes))
        data = self.geometry_data
        if pairs is not None:
            if self._active is None:
                self._active = np.zeros((len(self.model.geometryObjects),) * 2, dtype=bool)
                self._active[np.ix_(self._pad_ids, self._part_ids)] = True
            self._active[:self._n_shapes, self._part_ids] = pairs
            data.setActiveCollisionPairs(self.model, self._active, True)
            self._masked = True
        elif self._masked:
            self._activate_all()
        pin.updateGeometryPlacements(self.hand.model, self.hand.data, self.model, data, q)
        for k, part in zip(self._part_ids, self.parts, strict=True):
            data.oMg[k] = object_pose * part.placement
        return data.distanceResults, int(pin.computeDistances(self.model, data))

    def _activate_all(self) -> None:
        self.geometry_data.setActiveCollisionPairs(
            self.model, np.ones((len(self.model.geometryObjects),) * 2, dtype=bool), True)
        self._masked = False

    def _proximity(self, i: int, measured: tuple) -> Proximity:
        d, p_hand, p_object, normal = measured
        return Proximity(self._names[i], d, p_hand, p_object, normal, self._joints[i])

    def links(self, q: np.ndarray, object_pose: pin.SE3) -> list[Proximity]:
        """Distance of every hand collision shape to the object (after FK at ``q``)."""
        return self.query(q, object_pose)[0]

    def within(self, q: np.ndarray, object_pose: pin.SE3,
               limit: float) -> tuple[float, list[Proximity]]:
        """The hand shapes' smallest distance to the object [m] and those within ``limit`` [m].

        The same values as :meth:`links` (one distance call); only the shapes within
        ``limit`` get witness points.
        """
        if len(self.parts) != 1 or self.pads:
            shapes = self.links(q, object_pose)
            return min(p.distance for p in shapes), [p for p in shapes if p.distance <= limit]
        self._enable(range(self._n_shapes))
        if self._masked:
            self._activate_all()
        data = self.geometry_data
        pin.updateGeometryPlacements(self.hand.model, self.hand.data, self.model, data, q)
        data.oMg[self._part_ids[0]] = object_pose * self.parts[0].placement
        pin.computeDistances(self.model, data)
        values = [float(result.min_distance) for result in self._results[:self._n_shapes]]
        near = [self._proximity(i, witnesses(self._results[i]))
                for i, value in enumerate(values) if value <= limit]
        return min(values), near

    def pad_proximities(self, object_pose: pin.SE3) -> list[Proximity]:
        """Distance of every pad point to the object; needs frame placements up to date."""
        data = self.geometry_data
        for k, fid in zip(self._pad_ids, self._pad_frames, strict=True):
            data.oMg[k] = self.hand.data.oMf[fid]
        rows = range(self._n_shapes, self._n_shapes + len(self.pads))
        measured = self._measure(object_pose, rows)
        return [Proximity(name, measured[row][0] + self.PAD_RADIUS,
                          data.oMg[k].translation.copy(), measured[row][2], measured[row][3],
                          joint)
                for name, joint, k, row in zip(self.pads, self._pad_joints, self._pad_ids, rows,
                                               strict=True)]


def _fresh_data(model: pin.GeometryModel) -> pin.GeometryData:
    """Geometry data whose distance queries start from GJK's default guess every time.

    Pinocchio caches each pair's last GJK guess; then a distance depends (to GJK's tolerance)
    on the call before. Without the cache every call gives coal's stand-alone answer, bit for
    bit, whatever came before.
    """
    data = model.createData()
    with warnings.catch_warnings():  # coal marks the flag deprecated; it still decides
        warnings.simplefilter("ignore", DeprecationWarning)
        for request in data.distanceRequests:
            request.enable_cached_gjk_guess = False
    return data


def witnesses(result) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """Distance [m], witness points (hand, object) and the unit normal object -> hand."""
    normal = -result.normal  # coal: from the hand shape to the part (a new array)
    norm = math.sqrt(normal @ normal)
    normal = normal / norm if norm > 0 else np.array([0.0, 0.0, 1.0])
    # coal's nearest points come as fresh arrays
    return (float(result.min_distance), result.getNearestPoint1(), result.getNearestPoint2(),
            normal)


def rate_rows(hand: Hand, proximities: list[Proximity],
              jacobians: JointJacobians | None = None) -> np.ndarray:
    """Rows ``r`` with d(distance)/dt = r . (dq, xi), one per proximity, shape (k, nv + 6).

    ``xi`` is the object twist at the palm origin (:func:`object_point_jacobian`); the hand
    point moves with :func:`point_jacobian` (:func:`point_rows`). Needs
    ``pinocchio.computeJointJacobians`` for the current ``q`` (``jacobians``: read from it).
    """
    if not proximities:
        return np.zeros((0, hand.nv + 6))
    normals = np.array([p.normal for p in proximities])
    hand_rows = point_rows(hand, [p.joint for p in proximities],
                           np.array([p.point_hand for p in proximities]), normals, jacobians)
    # object_point_jacobian's [I, -skew(p)], stacked
    objects = skews(np.array([p.point_object for p in proximities]))
    eye = np.broadcast_to(np.eye(3), objects.shape)
    object_rows = np.matmul(normals[:, None, :], np.concatenate([eye, -objects], axis=2))[:, 0]
    return np.hstack([hand_rows, -object_rows])


def pad_normal(hand: Hand, site: str) -> np.ndarray:
    """Outward surface normal of a pad site in its link frame (from the link's shape)."""
    for link in hand.spec.links:
        for name, xyz in link.sites:
            if name != site:
                continue
            point = np.array(xyz)
            if isinstance(link.shape, Capsule):
                start, end = np.array(link.shape.start), np.array(link.shape.end)
                axis = end - start
                s = np.clip((point - start) @ axis / (axis @ axis), 0.0, 1.0)
                radial = point - (start + s * axis)
                return radial / np.linalg.norm(radial)
            if isinstance(link.shape, Box):
                offset = (point - np.array(link.shape.center)) / np.array(link.shape.size)
                normal = np.zeros(3)
                normal[int(np.argmax(np.abs(offset)))] = np.sign(offset[np.argmax(np.abs(offset))])
                return normal
    raise UnknownName("pad site", site, hand.spec.site_names)


_SELF_PAIRS: dict[int, tuple] = {}


def _self_pairs(geometry: pin.GeometryModel) -> tuple[np.ndarray, ...]:
    """The hand's own pairs, cached per collision model.

    Returns the pairs' shape indices (first, second), every shape's bounding radius [m] (inf
    if unknown) and the pairs' parent joints (first, second).
    """
    cached = _SELF_PAIRS.get(id(geometry))
    if cached is None or cached[0] is not geometry:
        radii = [bounding_radius(g.geometry) for g in geometry.geometryObjects]
        first = np.array([p.first for p in geometry.collisionPairs], dtype=int)
        second = np.array([p.second for p in geometry.collisionPairs], dtype=int)
        joints = np.array([g.parentJoint for g in geometry.geometryObjects], dtype=int)
        cached = (geometry, first, second, np.array(radii), joints[first], joints[second])
        _SELF_PAIRS[id(geometry)] = cached
    return cached[1:]


def self_distance_rows(distances: HandObjectDistances, q: np.ndarray, within: float):
    """Rows ``r`` with d(distance)/dt = r . dq for the hand's own pairs closer than ``within``.

    Yields ``(row (nv,), distance [m])`` per pair (``hand.collision_model``'s pairs); needs
    ``pinocchio.computeJointJacobians`` to have run for ``q``.
    """
    rows, values = self_distance_arrays(distances, q, within)
    yield from zip(rows, values.tolist(), strict=True)


def self_distance_arrays(distances: HandObjectDistances, q: np.ndarray, within: float,
                         jacobians: JointJacobians | None = None,
                         ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`self_distance_rows` stacked: rows (k, nv) and distances (k,) [m].

    ``jacobians``: the joints' Jacobians at ``q``, if already read.
    """
    hand = distances.hand
    geometry = hand.collision_model
    data = distances.self_data
    pin.computeDistances(hand.model, hand.data, geometry, data, q)
    first, second, radii, first_joints, second_joints = _self_pairs(geometry)
    centers = np.array([placement.translation for placement in data.oMg])
    # bounding spheres: a pair whose spheres are farther apart than ``within`` is farther too
    gaps = np.linalg.norm(centers[first] - centers[second], axis=1) - radii[first] - radii[second]
    results = distances.self_results
    close = [k for k in np.flatnonzero(gaps <= within).tolist()
             if results[k].min_distance <= within]
    if not close:
        return np.zeros((0, hand.nv)), np.zeros(0)
    near = [results[k] for k in close]
    joints = first_joints[close].tolist() + second_joints[close].tolist()
    points = [r.getNearestPoint1() for r in near] + [r.getNearestPoint2() for r in near]
    normals = np.array([-r.normal for r in near])  # from b towards a
    count = len(near)
    # u @ (J_a - J_b): the two points' Jacobians along the pair's normal
    J = stacked_point_jacobians(hand, joints, np.array(points), jacobians)
    rows = np.matmul(normals[:, None, :], J[:count] - J[count:])[:, 0]
    return rows, np.array([r.min_distance for r in near])
