r"""A watertight surface rebuilt from a broken mesh: the generalised winding number's level set.

For a triangle soup, the generalised winding number (Jacobson, Kavan and Sorkine-Hornung,
"Robust inside-outside segmentation using generalized winding numbers", SIGGRAPH 2013)

.. math:: w(p) = \frac{1}{4\pi} \sum_t \Omega_t(p)

sums the solid angles :math:`\Omega_t` the triangles subtend at :math:`p` (Van Oosterom and
Strackee's formula). It is 1 inside and 0 outside a closed surface and degrades gracefully on
holes, gaps, overlaps and non-manifold edges, so :math:`w > 1/2` is a robust inside test. The
solid :math:`\{w > 1/2\}` is sampled on a grid, signed with the unsigned distance to the
triangles (exact, so the interpolated surface lies within a fraction of a cell of the given
one), and its zero set triangulated by manifold3d's marching tetrahedra, which always gives a
closed 2-manifold.

Only grid nodes near the surface need :math:`w` node by node; each connected region of nodes
away from it gets the value of a few samples (all of a region's nodes if they disagree, as
they do where a large hole lets the inside and outside meet).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import trimesh
from scipy import ndimage
from scipy.spatial import cKDTree

from ..exceptions import MeshError
from .proximity import TriangleSurface

#: Grid cells across the mesh's largest extent.
RESOLUTION = 56
_SAMPLES = 12  # winding-number samples per region of nodes away from the surface
_PAIRS = 2_000_000  # (point, triangle) pairs per chunk of the winding-number sum


def winding_numbers(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Generalised winding number of a triangle soup at each point.

    Args:
        points: Query points, shape (n, 3) [m].
        triangles: Triangle corners, shape (t, 3, 3) [m], counter-clockwise seen from outside.

    Returns:
        (n,): about 1 inside, 0 outside, fractional near holes.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    corners = np.asarray(triangles, dtype=float)
    out = np.empty(len(points))
    step = max(1, _PAIRS // max(1, len(corners)))
    for start in range(0, len(points), step):
        p = points[start:start + step, None, :]
        ax, ay, az = (corners[None, :, 0, k] - p[..., k] for k in range(3))
        bx, by, bz = (corners[None, :, 1, k] - p[..., k] for k in range(3))
        cx, cy, cz = (corners[None, :, 2, k] - p[..., k] for k in range(3))
        la = np.sqrt(ax * ax + ay * ay + az * az)
        lb = np.sqrt(bx * bx + by * by + bz * bz)
        lc = np.sqrt(cx * cx + cy * cy + cz * cz)
        det = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)
        den = (la * lb * lc + (ax * bx + ay * by + az * bz) * lc
               + (ax * cx + ay * cy + az * cz) * lb + (bx * cx + by * cy + bz * cz) * la)
        out[start:start + step] = np.arctan2(det, den).sum(axis=1) / (2.0 * np.pi)
    return out


def _inside(nodes: np.ndarray, distance: np.ndarray, band: float, shape: tuple[int, ...],
            triangles: np.ndarray) -> np.ndarray:
    """Whether each grid node is inside (``w > 1/2``), with few winding-number sums."""
    inside = np.zeros(len(nodes), dtype=bool)
    near = distance < band
    inside[near] = winding_numbers(nodes[near], triangles) > 0.5
    labels, count = ndimage.label((~near).reshape(shape))
    labels = labels.reshape(-1)
    rng = np.random.default_rng(0)
    for region in range(1, count + 1):
        members = np.flatnonzero(labels == region)
        sample = rng.choice(members, size=min(_SAMPLES, len(members)), replace=False)
        votes = winding_numbers(nodes[sample], triangles) > 0.5
        if votes.all() or not votes.any():
            inside[members] = votes[0]
        else:
            inside[members] = winding_numbers(nodes[members], triangles) > 0.5
    return inside


def rebuild(mesh: trimesh.Trimesh, source: str,
            resolution: int = RESOLUTION) -> tuple[trimesh.Trimesh, str]:
    """A closed surface of ``{w > 1/2}`` for a mesh that cannot be closed otherwise.

    Args:
        mesh: The welded triangles [m] (open, overlapping or non-manifold).
        source: The file, for messages.
        resolution: Grid cells across the largest extent; the rebuilt surface is within about
            a tenth of a cell of smooth parts of the given one and rounds edges by about a cell.

    Returns:
        The closed mesh and a sentence saying how it was made.

    Raises:
        MeshError: The triangles enclose nothing (a flat sheet or stray triangles).
    """
    vertices = np.asarray(mesh.vertices, dtype=float)
    triangles = vertices[np.asarray(mesh.faces)]
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    cell = float((high - low).max()) / resolution
    axes = [np.arange(lo - 2 * cell, hi + 2.5 * cell, cell)
            for lo, hi in zip(low, high, strict=True)]
    shape = tuple(len(a) for a in axes)
    nodes = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    distance = _clamped_distance(mesh, nodes, 1.5 * cell)
    inside = _inside(nodes, distance, 0.6 * cell, shape, triangles)
    refusal = MeshError(source, "encloses no volume a watertight surface can be rebuilt around"
                        " (an open sheet, not a solid?): close it in a mesh editor, or export"
                        " the solid body")
    if not inside.any():
        raise refusal
    field = np.where(inside, distance, -distance).reshape(shape)
    rebuilt = _level_set(field, axes, cell)
    if not (len(rebuilt.faces) and rebuilt.is_watertight and rebuilt.volume > 8 * cell**3):
        raise refusal
    said = (f"{resolution} cells across ({cell * 1e3:.3g} mm each), {rebuilt.volume * 1e6:.4g} cm^3"
            f" (the given triangles' signed volume: {mesh.volume * 1e6:.4g} cm^3)")
    return rebuilt, said


def _clamped_distance(mesh: trimesh.Trimesh, nodes: np.ndarray, clamp: float) -> np.ndarray:
    """Unsigned distance [m] from each node to the triangles, exact below ``clamp``."""
    spacing = 0.5 * clamp
    samples = _surface_samples(np.asarray(mesh.vertices)[np.asarray(mesh.faces)], spacing)
    near = cKDTree(samples).query(nodes, distance_upper_bound=clamp + spacing)[0] < np.inf
    distance = np.full(len(nodes), clamp)
    surface = TriangleSurface(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    distance[near] = np.minimum(np.abs(surface.closest(nodes[near]).distances), clamp)
    return distance


def _surface_samples(triangles: np.ndarray, spacing: float) -> np.ndarray:
    """Points on every triangle, none farther than ``spacing`` [m] from a triangle point."""
    edges = np.linalg.norm(triangles - np.roll(triangles, 1, axis=1), axis=2).max(axis=1)
    steps = np.maximum(1, np.ceil(edges / spacing)).astype(int)
    samples = [triangles.reshape(-1, 3)]
    for n in np.unique(steps[steps > 1]):
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        keep = i + j <= n
        u, v = i[keep] / n, j[keep] / n
        corners = triangles[steps == n]
        a, ab, ac = corners[:, 0], corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        points = a[:, None] + u[None, :, None] * ab[:, None] + v[None, :, None] * ac[:, None]
        samples.append(points.reshape(-1, 3))
    return np.vstack(samples)


def _level_set(field: np.ndarray, axes: list[np.ndarray], cell: float) -> trimesh.Trimesh:
    """Marching tetrahedra (manifold3d) on the trilinear interpolation of a node field."""
    import manifold3d

    ox, oy, oz = (float(a[0]) for a in axes)
    nx, ny, nz = (n - 2 for n in field.shape)
    values = field.tolist()
    outside = float(field.min())

    def sdf(x: float, y: float, z: float) -> float:
        u, v, w = (x - ox) / cell, (y - oy) / cell, (z - oz) / cell
        a, b, c = math.floor(u), math.floor(v), math.floor(w)
        if not (0 <= a <= nx and 0 <= b <= ny and 0 <= c <= nz):
            return outside
        fx, fy, fz = u - a, v - b, w - c
        p0, p1 = values[a], values[a + 1]
        r00, r01, r10, r11 = p0[b], p0[b + 1], p1[b], p1[b + 1]
        gz = 1.0 - fz
        return ((1.0 - fx) * ((1.0 - fy) * (gz * r00[c] + fz * r00[c + 1])
                              + fy * (gz * r01[c] + fz * r01[c + 1]))
                + fx * ((1.0 - fy) * (gz * r10[c] + fz * r10[c + 1])
                        + fy * (gz * r11[c] + fz * r11[c + 1])))

    bounds = [float(a[0]) for a in axes] + [float(a[-1]) for a in axes]
    return to_trimesh(manifold3d.Manifold.level_set(sdf, bounds, cell, 0.0), 0.2 * cell)


def to_trimesh(solid: Any, tolerance: float) -> trimesh.Trimesh:
    """A manifold3d solid as a trimesh, simplified where that moves the surface < ``tolerance``.

    The result is closed as it is; do not weld it (booleans leave edges of 1e-10 m that
    welding at trimesh's precision would pinch into non-manifold edges).
    """
    result = (solid.simplify(tolerance) if tolerance > 0.0 else solid).to_mesh64()
    return trimesh.Trimesh(np.asarray(result.vert_properties)[:, :3],
                           np.asarray(result.tri_verts, dtype=np.int64), process=False)
