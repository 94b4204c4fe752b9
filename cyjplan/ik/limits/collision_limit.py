r"""Keep hand links apart, and away from obstacles: :class:`CollisionLimit`.

Distances come from coal through Pinocchio's geometry model (the hand's capsules and palm box,
see ``Hand.collision_model``). Obstacles are added as coal shapes, Pinocchio
``GeometryObject``\ s or python-fcl shapes, placed in the palm frame; python-fcl shapes are
converted to their coal twins once, so each shape has one representation.
"""

from __future__ import annotations

from typing import Any

import coal
import numpy as np
import pinocchio as pin

from ...exceptions import InvalidInput
from ...hand import Hand
from ..configuration import Configuration
from ..terms import Constraint
from .limit import Limit

#: Convergence tolerance [m] of coal's GJK/EPA distance queries.
GJK_TOLERANCE = 1e-9


def as_coal_shape(shape: Any) -> coal.CollisionGeometry:
    """Return a coal shape for a coal or python-fcl shape; sizes in [m].

    python-fcl Box, Sphere, Capsule, Cylinder and Ellipsoid are converted to their coal twins.
    """
    if isinstance(shape, coal.CollisionGeometry):
        return shape
    try:
        import fcl
    except ImportError:  # pragma: no cover - python-fcl is a core dependency
        fcl = None
    if fcl is not None and isinstance(shape, fcl.CollisionGeometry):
        if isinstance(shape, fcl.Box):
            return coal.Box(*np.asarray(shape.side, dtype=float))
        if isinstance(shape, fcl.Sphere):
            return coal.Sphere(float(shape.radius))
        if isinstance(shape, fcl.Capsule):
            return coal.Capsule(float(shape.radius), float(shape.lz))
        if isinstance(shape, fcl.Cylinder):
            return coal.Cylinder(float(shape.radius), float(shape.lz))
        if isinstance(shape, fcl.Ellipsoid):
            return coal.Ellipsoid(*np.asarray(shape.radii, dtype=float))
    raise InvalidInput(
        f"cannot use {type(shape).__name__} as an obstacle: give a coal shape, a "
        "pinocchio.GeometryObject, or a python-fcl Box/Sphere/Capsule/Cylinder/Ellipsoid"
    )


def as_placement(placement: Any) -> pin.SE3:
    """Return a ``pin.SE3`` from any accepted placement.

    Accepted: None (identity), a ``pin.SE3``, a 4 x 4 matrix, a position (3,) [m] or a
    python-fcl ``Transform``.
    """
    if placement is None:
        return pin.SE3.Identity()
    if isinstance(placement, pin.SE3):
        return placement.copy()
    if hasattr(placement, "getRotation") and hasattr(placement, "getTranslation"):
        return pin.SE3(np.asarray(placement.getRotation()), np.asarray(placement.getTranslation()))
    array = np.asarray(placement, dtype=float)
    if array.shape == (3,):
        return pin.SE3(np.eye(3), array)
    if array.shape == (4, 4):
        rotation = array[:3, :3]
        if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-9):
            raise InvalidInput("placement rotation is not orthonormal")
        return pin.SE3(rotation, array[:3, 3])
    raise InvalidInput(f"cannot read a placement from {placement!r}")


class CollisionLimit(Limit):
    r"""Hard velocity-damper constraints on the distance of every checked pair.

    For each pair with distance :math:`d` below the influence distance :math:`d_i`, with
    :math:`J_d` the Jacobian of that distance (:math:`\dot d = J_d \dot q`):

    .. math::

        -J_d \Delta q \le \xi (d - d_s)

    so the distance may shrink by at most the fraction :math:`\xi` of its margin over the
    safety distance :math:`d_s` in one step: it tends to :math:`d_s` and never crosses it (to
    first order). A pair already closer than :math:`d_s` must move apart. :math:`J_d` is
    built from the nearest points :math:`p_1, p_2` and the unit normal :math:`n` (from body 1
    to body 2) that coal returns:

    .. math::

        J_d = n^T (J_{p_2} - J_{p_1}), \qquad J_p = J_v - [p]_\times J_\omega

    with :math:`(J_v, J_\omega)` the world-frame Jacobian of the body's joint.

    The pairs checked are the hand's own (``Hand.collision_model``: all non-adjacent links)
    if ``self_collision``, plus every moving hand link against every obstacle.

    Attributes:
        geometry_model: This limit's ``pinocchio.GeometryModel`` (hand copy + obstacles).
        safety_distance: :math:`d_s` [m].
        influence_distance: :math:`d_i` [m].
        gain: :math:`\xi \in (0, 1]`.
    """

    def __init__(
        self,
        hand: Hand,
        safety_distance: float = 1e-3,
        influence_distance: float = 1e-2,
        gain: float = 0.5,
        self_collision: bool = True,
    ):
        """Define the limit.

        Args:
            hand: The hand.
            safety_distance: Smallest distance allowed between any pair [m] (may be 0 or
                negative to tolerate contact or a slight overlap).
            influence_distance: Pairs farther apart than this [m] get no constraint row.
            gain: Fraction in (0, 1] of the margin a pair may close per step.
            self_collision: Check the hand's own link pairs.
        """
        if not 0.0 < gain <= 1.0:
            raise InvalidInput(f"collision limit gain must be in (0, 1], got {gain}")
        if not influence_distance > safety_distance:
            raise InvalidInput(
                f"influence distance ({influence_distance} m) must exceed the safety distance"
                f" ({safety_distance} m)"
            )
        self.hand = hand
        self.safety_distance = float(safety_distance)
        self.influence_distance = float(influence_distance)
        self.gain = float(gain)
        self.geometry_model: pin.GeometryModel = hand.collision_model.copy()
        if not self_collision:
            self.geometry_model.removeAllCollisionPairs()
        self._hand_geometries = list(range(self.geometry_model.ngeoms))
        self._obstacles: list[str] = []
        self._refresh()

    def _refresh(self) -> None:
        model = self.geometry_model
        self.geometry_data = model.createData()
        for request in self.geometry_data.distanceRequests:
            request.enable_signed_distance = True
            # coal's default 1e-6 m makes box distances jitter at the micrometre level, which
            # is what a 1 mm safety margin and the distance Jacobians are built on.
            request.gjk_tolerance = GJK_TOLERANCE
            request.epa_tolerance = GJK_TOLERANCE
        objects = model.geometryObjects
        pairs = model.collisionPairs
        self._first_joint = np.array([objects[p.first].parentJoint for p in pairs], dtype=int)
        self._second_joint = np.array([objects[p.second].parentJoint for p in pairs], dtype=int)
        self._pair_names = tuple(
            (
                objects[p.first].name.removesuffix("_collision"),
                objects[p.second].name.removesuffix("_collision"),
            )
            for p in pairs
        )
        self._results = list(self.geometry_data.distanceResults)

    @property
    def obstacle_names(self) -> tuple[str, ...]:
        """Names of the obstacles added so far."""
        return tuple(self._obstacles)

    @property
    def pair_names(self) -> tuple[tuple[str, str], ...]:
        """The checked pairs, by link or obstacle name."""
        return self._pair_names

    def add_obstacle(self, name: str, shape: Any, placement: Any = None) -> None:
        """Add a fixed obstacle, checked against every moving link of the hand.

        Args:
            name: A new name for the obstacle.
            shape: A coal shape, a ``pinocchio.GeometryObject`` (its own placement is used
                when ``placement`` is None), or a python-fcl Box/Sphere/Capsule/Cylinder/
                Ellipsoid. Sizes in [m].
            placement: Pose of the shape in the palm frame: ``pin.SE3``, 4 x 4 matrix, a
                position (3,) [m], a python-fcl ``Transform``, or None (identity).
        """
        if name in self._obstacles or self.geometry_model.existGeometryName(name):
            raise InvalidInput(f"an obstacle or link named {name!r} exists already")
        if isinstance(shape, pin.GeometryObject):
            where = shape.placement if placement is None else as_placement(placement)
            geometry = shape.geometry
        else:
            where = as_placement(placement)
            geometry = as_coal_shape(shape)
        obstacle = pin.GeometryObject(name, 0, 0, where, geometry)
        index = self.geometry_model.addGeometryObject(obstacle)
        for link in self._hand_geometries:
            if self.geometry_model.geometryObjects[link].parentJoint != 0:
                self.geometry_model.addCollisionPair(pin.CollisionPair(link, index))
        self._obstacles.append(name)
        self._refresh()

    def _compute(self, configuration: Configuration) -> np.ndarray:
        pin.updateGeometryPlacements(
            configuration.model, configuration.data, self.geometry_model, self.geometry_data
        )
        pin.computeDistances(self.geometry_model, self.geometry_data)
        return np.fromiter((r.min_distance for r in self._results), float, len(self._results))

    def distances(self, configuration: Configuration) -> dict[tuple[str, str], float]:
        """Signed distance [m] of every checked pair (negative: penetration)."""
        return dict(zip(self._pair_names, self._compute(configuration).tolist(), strict=True))

    def compute_qp_inequalities(
        self, configuration: Configuration, dt: float
    ) -> Constraint | None:
        r"""Rows :math:`-J_d \Delta q \le \xi (d - d_s)` [m], or None if no pair is near.

        Only the pairs closer than :attr:`influence_distance` get a row.
        """
        distance = self._compute(configuration)
        active = np.flatnonzero(distance < self.influence_distance)
        if active.size == 0:
            return None
        count = active.size
        normal = np.empty((count, 3))
        first = np.empty((count, 3))
        second = np.empty((count, 3))
        for row, pair in enumerate(active.tolist()):
            result = self._results[pair]
            normal[row] = result.normal
            first[row] = result.getNearestPoint1()
            second[row] = result.getNearestPoint2()
        jacobians = configuration.joint_jacobians()
        coefficient_second = np.concatenate([normal, np.cross(second, normal)], axis=1)
        coefficient_first = np.concatenate([normal, np.cross(first, normal)], axis=1)
        J = np.einsum("kc,kcv->kv", coefficient_second, jacobians[self._second_joint[active]])
        J -= np.einsum("kc,kcv->kv", coefficient_first, jacobians[self._first_joint[active]])
        h = self.gain * (distance[active] - self.safety_distance)
        return Constraint(-J, h)

    def __repr__(self) -> str:
        return (
            f"CollisionLimit(pairs={len(self._pair_names)}, obstacles={self._obstacles}, "
            f"safety_distance={self.safety_distance}, influence_distance="
            f"{self.influence_distance}, gain={self.gain})"
        )
