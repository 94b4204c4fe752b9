"""Closing a user's mesh: welding, filling holes, joining shells, and saying what was done.

Real meshes are rarely one closed surface. :func:`close_mesh` turns what a file holds into one
closed, outward-oriented triangle mesh of the solid it describes, trying in turn:

1. weld the triangle soup (an STL shares no corners) and drop degenerate and repeated triangles;
2. a closed mesh of several bodies (shells): the solid is the union of the outward shells minus
   the inward ones (cavities), computed by manifold3d, so overlapping shells count once, not
   summed; a set of convex shells (a VHACD hull set) keeps its shells as the convex parts;
3. an open mesh: each hole (a loop of edges used by one triangle) is closed by a fan around its
   centroid, exact for the planar rims of caps and lids, then the pieces are joined as in 2;
4. if that does not give a closed manifold: a watertight rebuild
   (:func:`cyjplan.objects.mesh_rebuild.rebuild`) from the generalised winding number.

Every step that changes the solid is said in :attr:`ClosedMesh.repairs`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import trimesh
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..exceptions import MeshError
from .mesh_rebuild import rebuild, to_trimesh

#: Hull volume over volume under which a shell counts as convex.
CONVEX_TOLERANCE = 1.01
#: Shells enclosing less than this fraction of the largest are slivers (a flat cap's double).
SLIVER_FRACTION = 1e-6


class ClosedMesh(NamedTuple):
    """A closed mesh made from a file's triangles.

    Attributes:
        mesh: Closed, outward-oriented triangle mesh [m].
        hulls: The convex shells the mesh is the union of (a hull set), else ``()``.
        repairs: What was done to close it, in words (empty if it was closed already).
    """

    mesh: trimesh.Trimesh
    hulls: tuple[trimesh.Trimesh, ...]
    repairs: tuple[str, ...]


def weld(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A copy with shared corners merged and degenerate or repeated triangles dropped."""
    copy = trimesh.Trimesh(vertices=np.asarray(mesh.vertices, dtype=float).copy(),
                           faces=np.asarray(mesh.faces).copy(), process=False)
    copy.merge_vertices()
    faces = np.asarray(copy.faces)
    keep = (faces[:, [0, 1, 2]] != faces[:, [1, 2, 0]]).all(axis=1) & (copy.area_faces > 0.0)
    _, first = np.unique(np.sort(faces, axis=1), axis=0, return_index=True)
    unique = np.zeros(len(faces), dtype=bool)
    unique[first] = True
    copy.update_faces(keep & unique)
    copy.remove_unreferenced_vertices()
    return copy


def close_mesh(mesh: trimesh.Trimesh, source: str) -> ClosedMesh:
    """The closed solid a file's triangles describe (steps in the module docstring).

    Args:
        mesh: The triangles as read [m].
        source: The file, for messages.

    Raises:
        MeshError: Nothing closed can be made of it (a flat sheet, a few stray triangles).
    """
    welded = weld(mesh)
    if len(welded.faces) == 0:
        raise MeshError(source, "has no triangles (an empty or unreadable mesh)")
    if welded.is_watertight:
        bodies = welded.split(only_watertight=False, repair=False)
        if len(bodies) == 1:
            return ClosedMesh(_oriented(welded, source), (), ())
        if sum(float(b.volume) for b in bodies) < 0.0:
            bodies = [_inverted(b) for b in bodies]  # the whole file is inside out
        return _joined(bodies, source, ())
    pieces, holes = _filled_pieces(welded)
    if pieces:
        try:
            oriented = [b if b.volume > 0 else _inverted(b) for b in pieces]
            said = (f"closed {holes} hole(s) with flat fans (the mesh had"
                    f" {_open_edges(welded)} open edges and {_non_manifold_edges(welded)} edges"
                    " shared by more than two triangles)")
            return _joined(oriented, source, (said,) if holes else ())
        except MeshError:
            pass  # the filled pieces are no manifold: rebuild below
    rebuilt, why = rebuild(welded, source)
    reason = (f"rebuilt as a watertight surface: the mesh has {_open_edges(welded)} open edges"
              f" and {_non_manifold_edges(welded)} edges shared by more than two triangles, which"
              f" no hole filling closes; {why}")
    return ClosedMesh(rebuilt, (), (reason,))


def _open_edges(mesh: trimesh.Trimesh) -> int:
    return len(trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1))


def _non_manifold_edges(mesh: trimesh.Trimesh) -> int:
    _, counts = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
    return int(np.count_nonzero(counts > 2))


def _inverted(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    copy = mesh.copy()
    copy.invert()
    return copy


def _oriented(mesh: trimesh.Trimesh, source: str) -> trimesh.Trimesh:
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
        if not mesh.is_winding_consistent:
            raise MeshError(source, "has inconsistently oriented triangles (not a manifold?)")
    return _inverted(mesh) if mesh.volume < 0.0 else mesh


def _filled_pieces(mesh: trimesh.Trimesh) -> tuple[list[trimesh.Trimesh], int]:
    """Each connected piece with its holes fanned shut, or ``[]`` if one stays open."""
    pieces, holes = [], 0
    for piece in mesh.split(only_watertight=False, repair=False):
        if not piece.is_winding_consistent:
            trimesh.repair.fix_winding(piece)
        closed, count = _fan_fill(piece)
        if not (closed.is_watertight and closed.is_winding_consistent):
            return [], 0
        pieces.append(closed)
        holes += count
    with np.errstate(divide="ignore", invalid="ignore"):  # a flat piece's centre of mass
        volumes = [abs(float(p.volume)) for p in pieces]
    return [p for p, v in zip(pieces, volumes, strict=True)
            if v > SLIVER_FRACTION * max(volumes)], holes


def _fan_fill(mesh: trimesh.Trimesh) -> tuple[trimesh.Trimesh, int]:
    """Close every loop of open edges by a fan of triangles around the loop's centroid.

    A directed open edge ``a -> b`` of a consistently wound mesh gets the triangle
    ``(b, a, centroid)``, so the fan is wound like the mesh and each spoke is used twice.
    """
    faces = np.asarray(mesh.faces)
    directed = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    groups = trimesh.grouping.group_rows(np.sort(directed, axis=1), require_count=1)
    if len(groups) == 0:
        return mesh, 0
    boundary = directed[np.asarray(groups).reshape(-1)]
    n = len(mesh.vertices)
    graph = coo_matrix((np.ones(len(boundary)), (boundary[:, 0], boundary[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    loops = np.unique(label[boundary[:, 0]])
    vertices = [np.asarray(mesh.vertices)]
    new_faces = [faces]
    for index, loop in enumerate(loops):
        edges = boundary[label[boundary[:, 0]] == loop]
        center = n + index
        vertices.append(np.asarray(mesh.vertices)[np.unique(edges)].mean(axis=0, keepdims=True))
        new_faces.append(np.column_stack([edges[:, 1], edges[:, 0], np.full(len(edges), center)]))
    filled = trimesh.Trimesh(np.vstack(vertices), np.vstack(new_faces), process=False)
    return filled, len(loops)


def _manifold(mesh: trimesh.Trimesh, source: str):  # noqa: ANN202 (manifold3d is optional-typed)
    import manifold3d

    try:
        return manifold3d.Manifold(manifold3d.Mesh64(
            vert_properties=np.ascontiguousarray(mesh.vertices, dtype=np.float64),
            tri_verts=np.ascontiguousarray(mesh.faces, dtype=np.uint64)))
    except Exception as error:  # manifold3d.ManifoldError: not an oriented 2-manifold
        raise MeshError(source, f"a shell is not an oriented 2-manifold ({error})") from error


def _joined(bodies: list[trimesh.Trimesh], source: str, repairs: tuple[str, ...]) -> ClosedMesh:
    """One solid from closed shells: outward ones united, inward ones (cavities) cut out."""
    import manifold3d

    solids = [b for b in bodies if b.volume > 0.0]
    cavities = [b for b in bodies if b.volume < 0.0]
    if not solids:
        raise MeshError(source, "encloses no volume")
    union = manifold3d.Manifold.batch_boolean([_manifold(b, source) for b in solids],
                                              manifold3d.OpType.Add)
    for cavity in cavities:
        union = union - _manifold(_inverted(cavity), source)
    mesh = to_trimesh(union, 0.0)
    if not mesh.is_watertight or mesh.volume <= 0.0:
        raise MeshError(source, "its shells do not join into a closed solid")
    summed = sum(float(b.volume) for b in solids)
    hulls = all(b.convex_hull.volume <= CONVEX_TOLERANCE * b.volume for b in solids)
    if len(solids) == 1 and not cavities:
        return ClosedMesh(mesh, (), repairs)
    what = (f"{len(solids)} convex hulls (a VHACD-like hull set; they are its convex parts)"
            if hulls and not cavities else f"{len(solids)} shells")
    cut = f" minus {len(cavities)} cavities" if cavities else ""
    said = (f"joined {what}{cut} into one solid: {mesh.volume * 1e6:.5g} cm^3 as their union"
            f" (their summed volume: {summed * 1e6:.5g} cm^3)")
    return ClosedMesh(mesh, tuple(solids) if hulls and not cavities else (), (*repairs, said))
