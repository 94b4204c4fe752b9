"""Which (hand shape, object part) pairs a nearest-part query needs to measure.

An object of several convex parts (:mod:`cyjplan.grasp.object_parts`) gives every hand shape
one coal pair per part, and a shape's distance to the object is the smallest of them. Most
parts are far from a given shape: a part whose bounding sphere lies farther from the shape's
bounding sphere than the shape's distance to some other part cannot be the nearest. So the
pair with the part that was nearest at the last query is measured first (its distance is an
upper bound of the smallest), then only the parts whose sphere bound is not above it. The
nearest pair, its distance and its witnesses are those of measuring every pair: coal's pairs
start from GJK's default guess (:func:`~cyjplan.grasp.contact_geometry._fresh_data`), so a
pair's value does not depend on which others were measured.
"""

from __future__ import annotations

import math
from typing import Any

import coal
import numpy as np
import pinocchio as pin

#: A part is measured when its sphere bound is within this [m] of the upper bound (rounding).
BOUND_TOLERANCE = 1e-9


def bounding_radius(shape: coal.CollisionGeometry) -> float:
    """Radius [m] of a sphere about the shape's origin holding it (inf: an unknown shape)."""
    if isinstance(shape, coal.Capsule):
        return float(shape.halfLength + shape.radius)
    if isinstance(shape, coal.Box):
        return float(np.linalg.norm(shape.halfSide))
    if isinstance(shape, coal.Sphere):
        return float(shape.radius)
    if isinstance(shape, coal.Cylinder):
        return float(math.hypot(shape.radius, shape.halfLength))
    return math.inf


def part_spheres(parts) -> tuple[np.ndarray, np.ndarray]:
    """Centres (object frame) and radii [m] of spheres holding each part.

    A convex part's sphere is about its vertices' box centre; a primitive's about its origin
    (:func:`bounding_radius`; inf for an unknown shape, which is then never left out).
    """
    centres, radii = [], []
    for part in parts:
        if not isinstance(part.shape, coal.ConvexBase):
            centres.append(np.asarray(part.placement.translation, dtype=float))
            radii.append(bounding_radius(part.shape))
            continue
        points = np.asarray(part.shape.points()) @ part.placement.rotation.T \
            + part.placement.translation
        centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
        centres.append(centre)
        radii.append(float(np.linalg.norm(points - centre, axis=1).max()) * (1 + 1e-12) + 1e-12)
    return np.array(centres).reshape(-1, 3), np.array(radii)


class PartCulling:
    """The pairs to measure for a :class:`~cyjplan.grasp.contact_geometry.HandObjectDistances`.

    ``nearest[row]``: the part found nearest to a row (hand shape or pad) at the last query
    (the bounding-sphere nearest before the first).
    """

    def __init__(self, distances: Any):
        model = distances.model
        self._part_ids = np.array(distances._part_ids, dtype=int)
        self._centres, self._radii = part_spheres(distances.parts)
        self._row_radii = np.array([bounding_radius(g.geometry)
                                    for g in model.geometryObjects])
        self._active = np.zeros((len(model.geometryObjects),) * 2, dtype=bool)
        self.nearest = np.full(len(model.geometryObjects), -1, dtype=int)

    def bounds(self, data: pin.GeometryData, object_pose: pin.SE3, rows: list[int]) -> np.ndarray:
        """Lower bounds (rows, parts) [m] of each pair's signed distance (sphere gaps)."""
        centres = np.array([data.oMg[row].translation for row in rows]).reshape(-1, 3)
        parts = self._centres @ object_pose.rotation.T + object_pose.translation
        gaps = np.linalg.norm(centres[:, None, :] - parts[None, :, :], axis=2)
        return gaps - self._row_radii[rows][:, None] - self._radii[None, :]

    def _run(self, distances: Any, rows: np.ndarray, parts: np.ndarray) -> None:
        """Measure the pairs (rows[i], parts[i]) only (the others keep their last results)."""
        self._active[:] = False
        self._active[rows, self._part_ids[parts]] = True
        distances.geometry_data.setActiveCollisionPairs(distances.model, self._active, True)
        pin.computeDistances(distances.model, distances.geometry_data)

    def measure(self, distances: Any, object_pose: pin.SE3, rows: list[int]) -> list[np.ndarray]:
        """Measure what each row's nearest part needs; per row, the parts measured (in order).

        Needs the rows' and parts' placements set in ``distances.geometry_data``.
        """
        if not rows:
            return []
        index = np.array(rows, dtype=int)
        lower = self.bounds(distances.geometry_data, object_pose, rows)
        first = self.nearest[index]
        unknown = first < 0
        first[unknown] = np.argmin(lower[unknown], axis=1)
        self._run(distances, index, first)
        count = len(self._radii)
        results = distances._results
        upper = np.array([results[row * count + part].min_distance
                          for row, part in zip(rows, first.tolist(), strict=True)])
        wanted = lower <= upper[:, None] + BOUND_TOLERANCE
        wanted[np.arange(len(rows)), first] = False
        more_rows, more_parts = np.nonzero(wanted)
        if len(more_rows):
            self._run(distances, index[more_rows], more_parts)
        wanted[np.arange(len(rows)), first] = True
        at, parts = np.nonzero(wanted)  # row-major: each row's parts in order
        return np.split(parts, np.cumsum(np.bincount(at, minlength=len(rows)))[:-1])
