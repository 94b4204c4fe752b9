"""Convex parts of an object, for the optimiser's signed distances (coal GJK/EPA).

A convex mesh is its own hull. Any other mesh is cut into slabs across its longest axis; each
connected piece of a slab is replaced by its hull. The parts cover the object (conservative:
never smaller), keep holes and handle loops open, and are exact for convex slabs. The final
check of a grasp does not use them: :mod:`cyjplan.grasp.verify` tests the real mesh.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import trimesh

from ..objects import GraspObject
from .contact_geometry import ObjectPart
from .placement import HANDLES

CONVEX_TOLERANCE = 1.005  # hull volume / mesh volume under which a mesh counts as convex
SLABS = 16

_CACHE: dict[tuple[int, int | None], tuple[GraspObject, tuple[ObjectPart, ...]]] = {}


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


def convex_parts(
    obj: GraspObject, slabs: int = SLABS, axis: int | None = None
) -> tuple[ObjectPart, ...]:
    """The object's convex parts in the object frame (computed once per object and axis).

    Args:
        obj: The object.
        slabs: Number of slabs for a non-convex mesh.
        axis: Object axis (0, 1, 2) the slabs are cut across; None: across the bar of the
            object's catalog handle (:data:`~cyjplan.grasp.placement.HANDLES`), so that the
            bar's parts are exact and the loop stays open, else the longest.
    """
    cached = _CACHE.get((id(obj), axis))
    if cached is not None and cached[0] is obj:
        return cached[1]
    mesh = obj.mesh
    hull = mesh.convex_hull
    if hull.volume <= CONVEX_TOLERANCE * mesh.volume:
        point_sets = [np.asarray(hull.vertices)]
    else:
        handle = HANDLES.get(obj.name)
        across = axis if axis is not None else int(np.argmax(
            np.abs(handle.axis) if handle is not None else mesh.extents))
        point_sets = _slab_hulls(mesh, slabs, across)
    parts = tuple(ObjectPart(_convex(points), pin.SE3.Identity()) for points in point_sets)
    _CACHE[(id(obj), axis)] = (obj, parts)
    return parts
