"""Reading a user's mesh file: units, up axis, repair, and the checks that catch a unit slip.

>>> can = from_mesh("can.stl", mass=0.35, up="+y")  # doctest: +SKIP
>>> can.repairs  # doctest: +SKIP
('rebuilt as a watertight surface: the mesh has 72 open edges ...',)

:func:`from_mesh` scales the file's coordinates to [m], turns the given ``up`` axis to +z,
refuses a size no hand holds (naming the ``scale=`` that fixes it), closes the mesh
(:func:`cyjplan.objects.mesh_repair.close_mesh`: welding, hole filling, joining shells, or a
watertight rebuild), warns with a :class:`~cyjplan.exceptions.MeshWarning` for each repair and
for an unusual density, and records the repairs on the object (:attr:`GraspObject.repairs`).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import trimesh

from ..exceptions import InvalidInput, MeshError, MeshWarning
from .decomposition import coacd_hulls
from .grasp_object import GraspObject, _positive
from .mesh_checks import check_density, check_size
from .mesh_repair import close_mesh

MESH_FORMATS = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
_QUARTER = np.array([[0.0, -1.0], [1.0, 0.0]])  # +90 deg in the plane of the other two axes


def up_rotation(up: str) -> np.ndarray:
    """The rotation (3, 3) that turns the mesh's ``up`` axis to +z (a quarter or half turn).

    Args:
        up: ``"+z"`` (no turn), ``"-z"``, ``"+y"``, ``"-y"``, ``"+x"`` or ``"-x"``.

    Raises:
        InvalidInput: Another value.
    """
    choices = ("+z", "-z", "+y", "-y", "+x", "-x")
    if up not in choices:
        raise InvalidInput(f"up must be one of {', '.join(choices)} (the mesh's axis that"
                           f" points up), got {up!r}")
    R = np.eye(3)
    if up == "-z":
        R = np.diag([1.0, -1.0, -1.0])  # half a turn about x
    elif up in ("+y", "-y"):
        R[1:, 1:] = _QUARTER if up == "+y" else -_QUARTER  # about x: +y -> +z (or -y -> +z)
    elif up in ("+x", "-x"):
        R[np.ix_([2, 0], [2, 0])] = -_QUARTER if up == "+x" else _QUARTER  # about y: +x -> +z
    return R


def _read(path: Path) -> trimesh.Trimesh:
    if not path.is_file():
        raise MeshError(path, "file not found")
    if path.suffix.lower() not in MESH_FORMATS:
        raise MeshError(
            path, f"unsupported mesh format {path.suffix!r}; use one of {', '.join(MESH_FORMATS)}"
        )
    try:
        loaded = trimesh.load(path, force="mesh", process=True)
    except Exception as error:  # trimesh raises many kinds on a bad file
        raise MeshError(path, f"cannot be read as a mesh ({error})") from error
    if not isinstance(loaded, trimesh.Trimesh):
        raise MeshError(path, "holds no triangle mesh")
    if len(loaded.faces) == 0 or len(loaded.vertices) == 0:
        raise MeshError(path, "has no triangles (an empty or unreadable mesh)")
    if not np.isfinite(np.asarray(loaded.vertices)).all():
        raise MeshError(path, "has NaN or infinite vertex coordinates")
    return trimesh.Trimesh(np.asarray(loaded.vertices, dtype=float), np.asarray(loaded.faces),
                           process=False)


def from_mesh(
    path: str | Path,
    mass: float,
    friction: float = 0.5,
    name: str | None = None,
    scale: float = 1.0,
    up: str = "+z",
    decomposition: str | None = None,
) -> GraspObject:
    """Read an object from a mesh file (OBJ, STL, PLY, OFF, glTF), repairing it if needed.

    Args:
        path: The mesh file. Its coordinates times ``scale`` must be in [m].
        mass: Mass of the object [kg].
        friction: Coulomb friction coefficient between a finger pad and the surface.
        name: Object name; the file's stem if None.
        scale: Factor from the file's units to [m] (0.001 for a file in mm).
        up: The file's axis that points up (``"+z"``, ``"+y"``, ``"-y"``, ``"+x"``, ...): the
            mesh is turned so that it becomes +z (a quarter or half turn, :func:`up_rotation`).
        decomposition: ``"coacd"``: cut a concave mesh into convex parts with CoACD
            (:func:`~cyjplan.objects.decomposition.coacd_hulls`, cached on disk) and keep them
            as :attr:`GraspObject.hulls`, the parts the grasp optimiser uses; None: a hull
            set's own hulls, else the optimiser's default (slabs).

    Returns:
        The object, moved so that its origin is the centre of mass (axes kept after the
        ``up`` turn). :attr:`GraspObject.repairs` says what was done to close the mesh (also
        warned), :attr:`GraspObject.hulls` holds the hulls of a VHACD hull set.

    Raises:
        MissingExtra: ``decomposition="coacd"`` without CoACD installed.
        MeshError: The file is missing or unreadable, or the mesh is empty, non-finite, encloses
            no volume, or is implausibly large or small (the message names the ``scale=``).
        InvalidInput: Mass, friction, scale or up are invalid, or the density is impossible
            (grams given as kg, or a unit slip: the message names the ``scale=``).

    Warns:
        MeshWarning: For each repair, and for a density outside 50-5000 kg/m^3.
    """
    path = Path(path)
    factor = _positive("scale", scale)
    mass = _positive("mass [kg]", mass)
    R = up_rotation(up)
    if decomposition not in (None, "coacd"):
        raise InvalidInput(f"decomposition must be None or 'coacd', got {decomposition!r}")
    mesh = _read(path)
    mesh.apply_transform(np.block([[factor * R, np.zeros((3, 1))], [np.zeros((1, 3)), 1.0]]))
    size = float(mesh.extents.max())
    check_size(str(path), size, abs(float(mesh.volume)), scale=factor, mass=mass)
    closed = close_mesh(mesh, str(path))
    for repair in closed.repairs:
        warnings.warn(f"mesh {path}: {repair}", MeshWarning, stacklevel=2)
    volume = float(closed.mesh.volume)
    check_density(str(path), mass, volume, size, scale=factor)
    hulls = tuple(np.asarray(h.vertices, dtype=float) for h in closed.hulls)
    if decomposition == "coacd" and not hulls:
        hulls = coacd_hulls(closed.mesh)
    return GraspObject(name or path.stem, closed.mesh, mass, friction, source=str(path),
                       repairs=closed.repairs, hulls=hulls)
