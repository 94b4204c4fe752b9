r"""Closest points on a closed triangle mesh, with signed distance and outward normals.

The closest point on each candidate triangle follows Ericson, *Real-Time Collision Detection*
(2005), Sec. 5.1.5. The sign comes from the angle-weighted pseudo-normal of the closest feature
(face, edge or vertex; Baerentzen and Aanaes, IEEE TVCG 11(3), 2005): for a closed, consistently
oriented mesh, :math:`\operatorname{sign}((p - c) \cdot n_{pseudo})` is negative exactly when
``p`` is inside. No ray casting (and so no rtree/embree) is needed.

Candidate triangles come from a k-d tree over the triangle centroids: a triangle whose centroid
is farther than ``upper_bound + max_triangle_radius`` from the query point cannot hold the
closest point, so the search is exact.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

# Feature codes of the closest point on a triangle (a, b, c).
_FACE, _VA, _VB, _VC, _EAB, _EBC, _ECA = range(7)
_BRUTE_FORCE_FACES = 64
_ON_SURFACE = 1e-12  # [m]: below this distance the normal is the feature's pseudo-normal


class SurfacePoints(NamedTuple):
    """Closest points on an object's surface (unpacks as ``points, distances, normals``).

    Attributes:
        points: Closest surface points, shape (n, 3), in [m], object frame.
        distances: Signed distances from the query points, shape (n,), in [m]; negative inside.
        normals: Outward unit surface normals at the closest points, shape (n, 3). Off the
            surface this is the signed-distance gradient ``sign * (p - c) / |p - c|``; on it,
            the normalised pseudo-normal of the closest face, edge or vertex.
    """

    points: np.ndarray
    distances: np.ndarray
    normals: np.ndarray


def _unit(vectors: np.ndarray) -> np.ndarray:
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return vectors / np.where(norms > 0.0, norms, 1.0)


class TriangleSurface:
    """Read-only triangle soup of a closed mesh, prepared for closest-point queries.

    Args:
        vertices: Vertex positions, shape (v, 3), in [m].
        faces: Vertex indices of each triangle, shape (f, 3), counter-clockwise seen from
            outside (outward normals). The mesh must be closed (watertight).
    """

    def __init__(self, vertices: np.ndarray, faces: np.ndarray):
        self.vertices = np.array(vertices, dtype=float)
        self.faces = np.array(faces, dtype=np.int64)
        tri = self.vertices[self.faces]  # (f, 3, 3)
        self.a, self.b, self.c = tri[:, 0], tri[:, 1], tri[:, 2]
        self.face_normals = _unit(np.cross(self.b - self.a, self.c - self.a))

        # Edge pseudo-normals: sum of the two adjacent face normals.
        local = np.array([[0, 1], [1, 2], [2, 0]])
        edges = np.sort(self.faces[:, local], axis=2).reshape(-1, 2)  # (3f, 2): ab, bc, ca
        _, inverse = np.unique(edges, axis=0, return_inverse=True)
        inverse = inverse.reshape(-1)
        summed = np.zeros((inverse.max() + 1, 3))
        np.add.at(summed, inverse, np.repeat(self.face_normals, 3, axis=0))
        self.edge_normals = _unit(summed[inverse].reshape(-1, 3, 3))  # (f, edge, 3)

        # Vertex pseudo-normals: face normals weighted by the face's angle at the vertex.
        vertex_sum = np.zeros_like(self.vertices)
        for corner in range(3):
            e1 = tri[:, (corner + 1) % 3] - tri[:, corner]
            e2 = tri[:, (corner + 2) % 3] - tri[:, corner]
            cosine = np.einsum("ij,ij->i", _unit(e1), _unit(e2))
            angle = np.arccos(np.clip(cosine, -1.0, 1.0))
            np.add.at(vertex_sum, self.faces[:, corner], angle[:, None] * self.face_normals)
        self.vertex_normals = _unit(vertex_sum)

        self.centroids = tri.mean(axis=1)
        self.radii = np.linalg.norm(tri - self.centroids[:, None, :], axis=2).max(axis=1)
        self.tree = cKDTree(self.centroids)
        # Triangles grouped by size (radius within a factor 2), each group with its own tree:
        # a query ball only has to grow by its own group's largest radius.
        group = np.floor(np.log2(np.maximum(self.radii, 1e-9))).astype(int)
        self.groups = []
        for g in np.unique(group):
            members = np.flatnonzero(group == g)
            self.groups.append(
                (members, float(self.radii[members].max()), cKDTree(self.centroids[members]))
            )
        for array in (
            self.vertices, self.faces, self.a, self.b, self.c, self.face_normals,
            self.edge_normals, self.vertex_normals, self.centroids, self.radii,
        ):
            array.flags.writeable = False

    def closest(self, points: np.ndarray) -> SurfacePoints:
        """Closest surface points, signed distances and outward normals.

        Args:
            points: Query points, shape (n, 3), in [m].

        Returns:
            The closest points, signed distances [m] and outward normals.
        """
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        n = len(points)
        if n == 0:
            empty = np.zeros((0, 3))
            return SurfacePoints(empty, np.zeros(0), empty.copy())
        point_idx, face_idx = self._candidates(points)
        closest, feature = _closest_on_triangles(
            points[point_idx], self.a[face_idx], self.b[face_idx], self.c[face_idx]
        )
        dist2 = np.einsum("ij,ij->i", points[point_idx] - closest, points[point_idx] - closest)
        # Per query point, keep the candidate with the smallest distance.
        order = np.lexsort((dist2, point_idx))
        first = np.ones(len(order), dtype=bool)
        first[1:] = point_idx[order][1:] != point_idx[order][:-1]
        best = order[first]  # one per query point, in point order
        best_face = face_idx[best]
        best_point = closest[best]
        best_feature = feature[best]
        pseudo = self._pseudo_normals(best_face, best_feature)
        offset = points - best_point
        distance = np.linalg.norm(offset, axis=1)
        side = np.einsum("ij,ij->i", offset, pseudo)
        sign = np.where(side < 0.0, -1.0, 1.0)
        normals = np.where(
            (distance > _ON_SURFACE)[:, None],
            sign[:, None] * offset / np.maximum(distance, _ON_SURFACE)[:, None],
            pseudo,
        )
        return SurfacePoints(best_point, sign * distance, normals)

    def _candidates(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(point index, face index) pairs that may hold each point's closest point."""
        n_faces = len(self.faces)
        n = len(points)
        if n_faces <= _BRUTE_FORCE_FACES:
            return np.repeat(np.arange(n), n_faces), np.tile(np.arange(n_faces), n)
        k = min(8, n_faces)
        _, near = self.tree.query(points, k=k)
        p_idx = np.repeat(np.arange(n), k)
        f_idx = near.reshape(-1)
        closest, _ = _closest_on_triangles(
            points[p_idx], self.a[f_idx], self.b[f_idx], self.c[f_idx]
        )
        upper = np.linalg.norm(points[p_idx] - closest, axis=1).reshape(n, k).min(axis=1)
        p_parts, f_parts = [], []
        for members, radius, tree in self.groups:
            balls = tree.query_ball_point(points, upper + radius + 1e-12)
            counts = np.array([len(ball) for ball in balls])
            if counts.sum() == 0:
                continue
            p_parts.append(np.repeat(np.arange(n), counts))
            f_parts.append(members[np.concatenate([np.asarray(b, dtype=np.int64) for b in balls])])
        p_idx, f_idx = np.concatenate(p_parts), np.concatenate(f_parts)
        lower = np.linalg.norm(points[p_idx] - self.centroids[f_idx], axis=1) - self.radii[f_idx]
        keep = lower <= upper[p_idx] + 1e-12
        return p_idx[keep], f_idx[keep]

    def _pseudo_normals(self, face: np.ndarray, feature: np.ndarray) -> np.ndarray:
        normals = self.face_normals[face].copy()
        for code, corner in ((_VA, 0), (_VB, 1), (_VC, 2)):
            mask = feature == code
            normals[mask] = self.vertex_normals[self.faces[face[mask], corner]]
        for code, edge in ((_EAB, 0), (_EBC, 1), (_ECA, 2)):
            mask = feature == code
            normals[mask] = self.edge_normals[face[mask], edge]
        return normals


def _closest_on_triangles(
    p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Closest point on triangle (a, b, c) to p, row by row, and its feature code.

    Ericson (2005), Sec. 5.1.5, vectorised: the Voronoi regions are tested in his order and the
    first that holds wins.
    """

    def dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.einsum("ij,ij->i", u, v)

    ab, ac = b - a, c - a
    ap, bp, cp = p - a, p - b, p - c
    d1, d2 = dot(ab, ap), dot(ac, ap)
    d3, d4 = dot(ab, bp), dot(ac, bp)
    d5, d6 = dot(ab, cp), dot(ac, cp)
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4

    in_a = (d1 <= 0) & (d2 <= 0)
    in_b = (d3 >= 0) & (d4 <= d3)
    in_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    in_c = (d6 >= 0) & (d5 <= d6)
    in_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    in_bc = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)

    with np.errstate(divide="ignore", invalid="ignore"):
        t_ab = np.nan_to_num(d1 / (d1 - d3))
        t_ac = np.nan_to_num(d2 / (d2 - d6))
        t_bc = np.nan_to_num((d4 - d3) / ((d4 - d3) + (d5 - d6)))
        denom = va + vb + vc
        safe = np.where(denom != 0.0, denom, 1.0)
        v = vb / safe
        w = vc / safe

    face_point = a + ab * v[:, None] + ac * w[:, None]
    candidates = [
        (in_a, a, _VA),
        (in_b, b, _VB),
        (in_ab, a + ab * t_ab[:, None], _EAB),
        (in_c, c, _VC),
        (in_ac, a + ac * t_ac[:, None], _ECA),
        (in_bc, b + (c - b) * t_bc[:, None], _EBC),
    ]
    point = face_point
    feature = np.full(len(p), _FACE)
    decided = np.zeros(len(p), dtype=bool)
    for mask, where, code in candidates:
        take = mask & ~decided
        point = np.where(take[:, None], where, point)
        feature = np.where(take, code, feature)
        decided |= take
    return point, feature
