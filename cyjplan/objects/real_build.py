"""Build the real set's meshes ``objects/real/<name>.obj`` from the packages' own files.

Usage: ``python -m cyjplan.objects.real_build SRC_DIR [--check]``, where SRC_DIR holds the
unpacked wheels' ``robosuite/`` and ``pybullet_data/`` folders (``unzip robosuite-1.5.2-*.whl``,
``unzip pybullet-3.2.7-*.whl``). Each source mesh is read without trimesh's processing, welded
(the files split vertices at every texture seam), repaired as ``objects/real/catalog.toml``
says (:data:`cyjplan.objects.real_set.REPAIRS`), rotated, scaled per axis to its real size,
centred on its centre of mass and written as OBJ in [m], rounded to 0.1 um. A repair that does
not give one closed surface is an error, never a silent hull.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import trimesh

from ..exceptions import MeshError
from .real_set import RealObject, real_objects

_DIGITS = 7  # [m] decimals: 0.1 um
MAX_FACES = 4000
"""Most triangles of a hull; a finer one is rebuilt from a coarser sample of its vertices."""


def _weld(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Merge coincident vertices (to 1e-6 of the file's unit) and drop degenerate faces."""
    welded = trimesh.Trimesh(np.asarray(mesh.vertices), np.asarray(mesh.faces), process=True)
    welded.merge_vertices(digits_vertex=6)
    welded.update_faces(welded.nondegenerate_faces())
    welded.update_faces(welded.unique_faces())
    welded.remove_unreferenced_vertices()
    return welded


def _hull(points: np.ndarray) -> trimesh.Trimesh:
    """The convex hull of ``points``, with at most :data:`MAX_FACES` triangles."""
    hull = trimesh.convex.convex_hull(points)
    cells = 64
    while len(hull.faces) > MAX_FACES and cells > 4:
        span = np.ptp(points, axis=0).max()
        keys = np.floor((points - points.min(axis=0)) / (span / cells)).astype(np.int64)
        _, first = np.unique(keys, axis=0, return_index=True)
        hull = trimesh.convex.convex_hull(points[np.sort(first)])
        cells = cells * 3 // 4
    return hull


GROWTH = 0.002
"""Offset of each shell, as a fraction of the object's size, when shells only touch."""


def _union(raw: trimesh.Trimesh, source: Path) -> trimesh.Trimesh:
    """The boolean union of the file's closed shells (manifold3d).

    Shells that only touch face to face (VHACD hulls, glued boxes) stay apart in an exact
    union: then each shell is first offset outwards by :data:`GROWTH` times the object's size
    along its vertex normals (0.2 mm on a 100 mm object), which fuses them.
    """
    shells = [_weld(s) for s in raw.split(only_watertight=False)]
    open_shells = [k for k, s in enumerate(shells) if not s.is_watertight]
    if open_shells:
        raise MeshError(source, f"union needs closed shells; shells {open_shells} of "
                                f"{len(shells)} are open")
    union = trimesh.boolean.union(shells, engine="manifold")
    if len(union.split(only_watertight=False)) == 1:
        return union
    offset = GROWTH * float(raw.extents.max())
    grown = [trimesh.Trimesh(s.vertices + offset * s.vertex_normals, s.faces) for s in shells]
    return trimesh.boolean.union(grown, engine="manifold")


def _load(path: Path, process: bool) -> trimesh.Trimesh:
    """The file's triangles as one mesh."""
    mesh = trimesh.load(path, force="mesh", process=process)
    if not isinstance(mesh, trimesh.Trimesh):
        raise MeshError(path, "holds no triangle mesh")
    return mesh


def repaired(entry: RealObject, src: Path) -> trimesh.Trimesh:
    """The source mesh of ``entry`` made closed, in the source file's frame and units."""
    path = src / entry.mesh
    if not path.is_file():
        raise MeshError(path, f"source mesh of {entry.name} not found: is {src} the folder "
                              "of the unpacked robosuite and pybullet wheels?")
    raw = _load(path, process=False)
    if entry.repair == "hull":
        mesh = _hull(np.asarray(raw.vertices))
    elif entry.repair == "union":
        # Shells are the file's own objects: split before welding merges touching ones.
        mesh = _union(_load(path, process=True), path)
    else:
        mesh = _weld(raw)
    if not mesh.is_watertight or len(mesh.split(only_watertight=False)) != 1:
        raise MeshError(path, f"{entry.repair} of {entry.name} does not give one closed "
                              "surface: change its repair in objects/real/catalog.toml")
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def build(entry: RealObject, src: Path) -> trimesh.Trimesh:
    """The real-set mesh of ``entry``: rotated, at its real size [m], centred on its COM."""
    mesh = repaired(entry, src)
    mesh.apply_transform(trimesh.transformations.euler_matrix(*entry.rotation, axes="sxyz"))
    mesh.apply_translation(-mesh.bounds.mean(axis=0))
    scale = np.asarray(entry.size) / mesh.extents
    mesh.apply_transform(np.diag([*scale, 1.0]))
    mesh.apply_translation(-mesh.center_mass)
    vertices = np.round(mesh.vertices, _DIGITS) + 0.0  # no "-0.0"
    return trimesh.Trimesh(vertices, mesh.faces, process=False)


def uniform_size(entry: RealObject, src: Path) -> np.ndarray:
    """The bounding box [m] of the rotated source mesh scaled uniformly to the entry's height.

    Tells how far the catalogue's per-axis sizes stretch the source shape.
    """
    mesh = repaired(entry, src)
    mesh.apply_transform(trimesh.transformations.euler_matrix(*entry.rotation, axes="sxyz"))
    return np.asarray(mesh.extents) * (entry.size[2] / mesh.extents[2])


def main(argv: list[str] | None = None) -> int:
    """Write (or, with ``--check``, compare) every real-set mesh; returns the exit status."""
    args = list(sys.argv[1:] if argv is None else argv)
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    if len(args) != 1:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    src = Path(args[0])
    stale = []
    for entry in real_objects():
        mesh = build(entry, src)
        text = trimesh.exchange.obj.export_obj(mesh, include_normals=False,
                                               include_texture=False, digits=_DIGITS)
        text = f"# cyjplan real set: {entry.name} from {entry.package} {entry.mesh}\n" + text
        if check:
            if not entry.mesh_path.is_file() or entry.mesh_path.read_text() != text:
                stale.append(entry.name)
            continue
        entry.mesh_path.write_text(text)
        stretch = np.asarray(entry.size) / uniform_size(entry, src)
        print(f"{entry.name:20s} {len(mesh.faces):5d} faces, {len(text) // 1024:4d} KB, "
              f"size {np.round(np.asarray(entry.size) * 1e3, 1)} mm, stretch x/y "
              f"{stretch[0]:.3f} {stretch[1]:.3f}, {entry.repair}")
    if stale:
        print("out of date: " + ", ".join(stale), file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    raise SystemExit(main())
