"""Convex parts of an object, for the optimiser's signed distances (coal GJK/EPA).

A convex mesh is its own hull; a hull set (a VHACD file, :attr:`GraspObject.hulls`) is its
hulls. Any other mesh is cut into slabs across its longest axis; each connected piece of a slab
is replaced by its hull (or, on request, cut by CoACD: :mod:`cyjplan.objects.decomposition`).
The slab parts cover the object (conservative: never smaller), keep holes and handle loops
open, and are exact for convex slabs. The final check of a grasp does not use them:
:mod:`cyjplan.grasp.verify` tests the real mesh.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import trimesh

from ..exceptions import InvalidInput
from ..objects import GraspObject
from ..objects.decomposition import coacd_hulls
from .contact_geometry import ObjectPart
from .holding import NORMAL_ERROR
from .placement import HANDLES

CONVEX_TOLERANCE = 1.005  # hull volume / mesh volume under which a mesh counts as convex
SLABS = 16
METHODS = ("auto", "slabs", "coacd")

_CACHE: dict[tuple[int, int | None, str], tuple[GraspObject, tuple[ObjectPart, ...]]] = {}
_POINTS: dict[tuple[int, int, int, str], tuple[GraspObject, tuple[np.ndarray, ...]]] = {}


def _convex(points: np.ndarray) -> coal.ConvexBase:
    vertices = coal.StdVec_Vec3s()
    for point in np.asarray(points, dtype=float):
        vertices.append(point)
    return coal.Convex.convexHull(vertices, False, None)


def _slab_hulls(mesh: trimesh.Trimesh, slabs: int, axis: int) -> list[np.ndarray]:
    normal = np.zeros(3)
    normal[axis] = 1.0
    edges = np.linspace(mesh.bounds[0, axis], mesh.bounds[1, axis], slabs + 1)
    pieces = []
    for low, high in zip(edges[:-1], edges[1:], strict=True):
        slab = trimesh.intersections.slice_mesh_plane(mesh, normal, normal * low)
        slab = trimesh.intersections.slice_mesh_plane(slab, -normal, normal * high)
        slab.merge_vertices()
        for faces in trimesh.graph.connected_components(slab.face_adjacency, min_len=1):
            points = np.unique(slab.vertices[slab.faces[faces]].reshape(-1, 3), axis=0)
            if len(points) < 4 or np.ptp(points, axis=0).min() < 1e-5:
                continue  # a sliver of a slab: the neighbouring parts cover it
            try:
                hull = trimesh.convex.convex_hull(points)
            except Exception:  # qhull on a degenerate piece
                continue
            if hull.volume > 1e-10:
                pieces.append(np.asarray(hull.vertices))
    return pieces


def part_points(
    obj: GraspObject, slabs: int = SLABS, axis: int | None = None, method: str = "auto"
) -> tuple[np.ndarray, ...]:
    """Vertices (object frame, [m]) of the object's convex parts, one (k, 3) array per part.

    Computed once per object and arguments; the arrays are read-only.

    Args:
        obj: The object.
        slabs: Number of slabs for a non-convex mesh (``method="slabs"``).
        axis: Object axis (0, 1, 2) the slabs are cut across; None: across the bar of the
            object's catalog handle (:data:`~cyjplan.grasp.placement.HANDLES`), so that the
            bar's parts are exact and the loop stays open, else the longest.
        method: How a concave mesh is cut: ``"slabs"``, ``"coacd"``
            (:func:`cyjplan.objects.decomposition.coacd_hulls`, cached on disk) or ``"auto"``
            (the slabs). Whatever the method, an object's own parts
            (:attr:`GraspObject.hulls`: a hull set's hulls, or a decomposition asked for at
            import) are its parts, and a convex mesh is its own hull.

    Raises:
        InvalidInput: An unknown method.
        MissingExtra: ``method="coacd"`` without CoACD installed.
    """
    if method not in METHODS:
        raise InvalidInput(f"unknown convex decomposition method {method!r}; valid: "
                           + ", ".join(METHODS))
    if obj.hulls:
        return tuple(obj.hulls)
    if axis is None:
        handle = HANDLES.get(obj.name)
        axis = int(np.argmax(np.abs(handle.axis) if handle is not None else obj.mesh.extents))
    key = (id(obj), slabs, axis, method)
    cached = _POINTS.get(key)
    if cached is not None and cached[0] is obj:
        return cached[1]
    points = _cut(obj.mesh, slabs, axis, method)
    for vertices in points:
        vertices.flags.writeable = False  # shared by every caller
    _POINTS[key] = (obj, points)
    return points


def _cut(mesh: trimesh.Trimesh, slabs: int, axis: int, method: str) -> tuple[np.ndarray, ...]:
    """:func:`part_points` of a mesh without hulls of its own (computed, not cached)."""
    hull = mesh.convex_hull
    if hull.volume <= CONVEX_TOLERANCE * mesh.volume:
        return (np.asarray(hull.vertices),)
    if method == "coacd":
        return coacd_hulls(mesh)
    return tuple(_slab_hulls(mesh, slabs, axis))


def convex_parts(
    obj: GraspObject, slabs: int = SLABS, axis: int | None = None, method: str = "auto"
) -> tuple[ObjectPart, ...]:
    """The object's convex parts in the object frame (computed once per object, axis, method).

    Args:
        obj: The object.
        slabs: Number of slabs for a non-convex mesh.
        axis: Object axis (0, 1, 2) the slabs are cut across (:func:`part_points`).
        method: ``"slabs"``, ``"coacd"`` or ``"auto"`` (:func:`part_points`).
    """
    cached = _CACHE.get((id(obj), axis, method))
    if cached is not None and cached[0] is obj:
        return cached[1]
    points = part_points(obj, slabs, axis, method)
    parts = tuple(ObjectPart(_convex(p), pin.SE3.Identity()) for p in points)
    _CACHE[(id(obj), axis, method)] = (obj, parts)
    return parts


NORMAL_SAMPLES = 1500  # surface faces sampled (by area) to compare the normals
NORMAL_QUANTILE = 0.9

_ERRORS: dict[int, tuple[GraspObject, float]] = {}


def collided_normal_error(obj: GraspObject, cap: float = NORMAL_ERROR) -> float:
    """How far [rad] the convex parts' normals stray from the mesh's, at most ``cap``.

    The parts (:func:`convex_parts`) are what the synthesis's distances and the simulator
    collide; the mesh is the object itself. At surface points drawn by area (a fixed draw),
    each mesh face normal is compared with the normal of the nearest part's supporting hull
    face there (the face plane the point is farthest out of, or least inside);
    the result is the :data:`NORMAL_QUANTILE` of those angles (0 for a convex mesh, its own
    hull). A contact force inside the friction cone narrowed by it about the mesh normal is
    inside the cones of both surfaces at most such points (:func:`~cyjplan.grasp.holding.
    holding_friction`). Computed once per object.
    """
    cached = _ERRORS.get(id(obj))
    if cached is not None and cached[0] is obj:
        return min(cached[1], cap)
    points = part_points(obj)
    mesh = obj.mesh
    if len(points) == 1 and not obj.hulls:
        error = 0.0  # a convex mesh is its own part
    else:
        rng = np.random.default_rng(0)
        area = mesh.area_faces / mesh.area_faces.sum()
        faces = rng.choice(len(area), size=NORMAL_SAMPLES, p=area)  # by area, with repeats
        centres, normals = mesh.triangles_center[faces], mesh.face_normals[faces]
        best = np.full(len(faces), np.inf)
        part_normals = np.zeros_like(normals)
        for vertices in points:
            hull = trimesh.convex.convex_hull(vertices)
            planes = hull.face_normals
            offsets = np.einsum("ij,ij->i", planes, hull.triangles[:, 0])
            signed = centres @ planes.T - offsets  # per face plane, > 0 outside it
            face = np.argmax(signed, axis=1)  # the supporting face: the hull's normal there
            distance = np.abs(signed[np.arange(len(face)), face])
            closer = distance < best
            best[closer] = distance[closer]
            part_normals[closer] = planes[face[closer]]
        cosine = np.clip(np.einsum("ij,ij->i", normals, part_normals), -1.0, 1.0)
        error = float(np.quantile(np.arccos(cosine), NORMAL_QUANTILE))
    _ERRORS[id(obj)] = (obj, error)
    return min(error, cap)
