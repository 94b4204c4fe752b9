r"""The largest origin-centred ball inside the convex hull of points: epsilon of a hull.

For points :math:`P` (wrenches, :mod:`cyjplan.grasp.wrench_space`), epsilon is the distance
from the origin to the nearest facet of :math:`\operatorname{conv}(P)`, 0 unless the origin
is strictly inside. Qhull builds hulls; in 6-D a grasp's 200-260 primitives have 18-25k
facets, so :func:`hull_epsilon` builds the hull of a subset that grows until its nearest
facet is certified against every point, and :func:`full_hull_epsilon` is the whole hull's
value (the reference).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

#: Epsilon (in scaled wrench units, per newton of normal force) below which the origin is
#: taken to lie on the boundary of the wrench space: no force closure.
CLOSURE_TOLERANCE = 1e-9
_RANK_TOLERANCE = 1e-9
#: How far [scaled wrench units] a point may lie beyond a subset hull's nearest facet and
#: still count as on it (:func:`hull_epsilon`); Qhull's own facets are that exact.
CERTIFY_TOLERANCE = 1e-12


def span_basis(points: np.ndarray) -> tuple[int, np.ndarray]:
    """Rank of the points' linear span and an orthonormal basis of it (rows)."""
    if len(points) == 0:
        return 0, np.zeros((0, points.shape[1]))
    _, sv, vt = np.linalg.svd(points, full_matrices=False)
    rank = int((sv > _RANK_TOLERANCE * max(1.0, sv[0])).sum())
    return rank, vt[:rank]


def hull_epsilon(points: np.ndarray) -> float:
    r"""Distance from the origin to the boundary of ``conv(points)``, 0 if not strictly inside.

    Built from a subset :math:`S` of the points (the supporting points of the coordinate
    directions first). :math:`\operatorname{conv}(S) \subseteq \operatorname{conv}(P)`, so
    the nearest facet of the subset's hull, :math:`u \cdot x \le d`, is at most epsilon
    away; when no point of :math:`P` lies beyond it (by more than :data:`CERTIFY_TOLERANCE`)
    it is a supporting plane of the whole hull as well, so epsilon is at most ``d`` too and
    equals it. Otherwise the point farthest beyond it joins :math:`S` (added to Qhull's
    hull incrementally; rebuilt where that fails). Typically 15-20 % of a grasp's primitives
    are used; the value is the whole set's hull's (:func:`full_hull_epsilon`) within the
    tolerance and Qhull's rounding.

    Args:
        points: Wrenches, shape (m, 6) (any dimension d works).

    Returns:
        The radius of the largest origin-centred ball inside the hull; 0 for fewer than d + 1
        points, a hull that does not span the space, or an origin outside or on it.
    """
    points = np.asarray(points, dtype=float)
    dim = points.shape[1] if points.ndim == 2 else 0
    if dim == 0 or len(points) <= dim or span_basis(points)[0] < dim:
        return 0.0
    chosen = _spanning_start(points)
    for incremental in (True, False):
        try:
            distance = _certified(points, chosen.copy(), incremental)
        except (QhullError, ValueError):
            continue
        if distance is not None:
            return distance if distance > CLOSURE_TOLERANCE else 0.0
    return full_hull_epsilon(points)


def _spanning_start(points: np.ndarray) -> np.ndarray:
    """The first subset (a mask): the supporting points of +-each axis, grown until it spans."""
    dim = points.shape[1]
    chosen = np.zeros(len(points), dtype=bool)
    chosen[np.argmax(points @ np.vstack([np.eye(dim), -np.eye(dim)]).T, axis=0)] = True
    while True:
        rank, basis = span_basis(points[chosen])
        if rank == dim and chosen.sum() > dim:
            return chosen
        residual = np.linalg.norm(points - (points @ basis.T) @ basis, axis=1)
        chosen[int(np.argmax(np.where(chosen, -1.0, residual)))] = True


def _certified(points: np.ndarray, chosen: np.ndarray, incremental: bool) -> float | None:
    """The nearest facet's distance of the grown subset's hull (:func:`hull_epsilon`).

    ``incremental``: one Qhull hull that takes each new point (``Q0``, may raise); else the
    hull is rebuilt (:func:`_hull`) each time. None when Qhull gives no hull.
    """
    hull = (ConvexHull(points[chosen], incremental=True, qhull_options="Q0") if incremental
            else qhull(points[chosen]))
    try:
        while hull is not None:
            nearest = int(np.argmin(-hull.equations[:, -1]))
            normal, distance = hull.equations[nearest, :-1], float(-hull.equations[nearest, -1])
            beyond = np.where(chosen, -np.inf, points @ normal - distance)
            farthest = int(np.argmax(beyond))
            if beyond[farthest] <= CERTIFY_TOLERANCE:
                return distance
            chosen[farthest] = True
            if incremental:
                hull.add_points(points[farthest:farthest + 1])
            else:
                hull = qhull(points[chosen])
    finally:
        if incremental and hull is not None:
            hull.close()
    return None


def full_hull_epsilon(points: np.ndarray) -> float:
    """:func:`hull_epsilon` from Qhull's hull of all the points (the reference; slower)."""
    return hull_facets(np.asarray(points, dtype=float))[0]


def hull_facets(points: np.ndarray) -> tuple[float, np.ndarray]:
    """Epsilon of conv(points) and the hull's facet normals (none when epsilon is 0)."""
    dim = points.shape[1] if points.ndim == 2 else 0
    none = np.zeros((0, dim))
    if dim == 0 or len(points) <= dim or span_basis(points)[0] < dim:
        return 0.0, none
    hull = qhull(points)
    if hull is None:
        return 0.0, none
    distance = float(np.min(-hull.equations[:, -1]))
    if distance <= CLOSURE_TOLERANCE:
        return 0.0, none
    return distance, hull.equations[:, :-1]


def qhull(points: np.ndarray) -> ConvexHull | None:
    """Qhull's hull of full-dimensional points.

    First without merging facets ("Q0": about twice as fast in 6-D; where it succeeds its
    facets and so epsilon are the merged run's to rounding), then Qhull's default (exact
    pre-merges), then joggled ("QJ").
    """
    for options in ("Q0", None, "QJ"):
        try:
            return ConvexHull(points, qhull_options=options)
        except (QhullError, ValueError):
            continue
    return None
