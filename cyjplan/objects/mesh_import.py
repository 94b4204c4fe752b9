"""Reading a user's mesh file: units, up axis, repair, and the checks that catch a unit slip.

>>> can = from_mesh("can.stl", mass=0.35, up="+y")  # doctest: +SKIP
>>> can.repairs  # doctest: +SKIP
('rebuilt as a watertight surface: the mesh has 72 open edges ...',)

:func:`from_mesh` scales the file's coordinates to [m], turns the given ``up`` axis to +z
(or, ``up="auto"``, the object onto its most probable stable pose: :mod:`.stability`),
refuses a size no hand holds (naming the ``scale=`` that fixes it), closes the mesh
(:func:`cyjplan.objects.mesh_repair.close_mesh`: welding, hole filling, joining shells, or a
watertight rebuild), warns with a :class:`~cyjplan.exceptions.MeshWarning` for each repair and
for an unusual density and for an object that would not stand on the table as given, and
records the repairs on the object (:attr:`GraspObject.repairs`).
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
from .stability import is_round, resting_pose, standing_margin, stands

MESH_FORMATS = (".obj", ".stl", ".ply", ".off", ".glb", ".gltf")
#: The values of ``from_mesh(up=...)``: the file's axis that points up, or "auto".
UP_CHOICES = ("+z", "-z", "+y", "-y", "+x", "-x", "auto")
_QUARTER = np.array([[0.0, -1.0], [1.0, 0.0]])  # +90 deg in the plane of the other two axes


def up_rotation(up: str) -> np.ndarray:
    """The rotation (3, 3) that turns the mesh's ``up`` axis to +z (a quarter or half turn).

    Args:
        up: ``"+z"`` (no turn), ``"-z"``, ``"+y"``, ``"-y"``, ``"+x"`` or ``"-x"``.

    Raises:
        InvalidInput: Another value.
    """
    if up not in UP_CHOICES[:-1]:
        raise InvalidInput(f"up must be one of {', '.join(UP_CHOICES)} (the mesh's axis that"
                           f" points up, or 'auto': its most probable resting pose), got {up!r}")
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
            ``"auto"``: turned onto its most probable stable resting pose on the table
            (:func:`~cyjplan.objects.stability.resting_pose`; the rotation is warned and
            recorded in :attr:`GraspObject.repairs`).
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
        MeshWarning: For each repair, for a density outside 50-5000 kg/m^3, and when the object
            as given (after the ``up`` turn) would not stand on the table: its centre of mass
            does not project inside the hull face it rests on, so it moves while a simulation
            settles (``up="auto"`` turns it onto a stable pose); not for a ball, which rolls.
    """
    path = Path(path)
    factor = _positive("scale", scale)
    mass = _positive("mass [kg]", mass)
    R = np.eye(3) if up == "auto" else up_rotation(up)
    if decomposition not in (None, "coacd"):
        raise InvalidInput(f"decomposition must be None or 'coacd', got {decomposition!r}")
    mesh = _read(path)
    mesh.apply_transform(np.block([[factor * R, np.zeros((3, 1))], [np.zeros((1, 3)), 1.0]]))
    size = float(mesh.extents.max())
    check_size(str(path), size, abs(float(mesh.volume)), scale=factor, mass=mass)
    closed = close_mesh(mesh, str(path))
    repairs = closed.repairs
    volume = float(closed.mesh.volume)
    check_density(str(path), mass, volume, size, scale=factor)
    hulls = tuple(np.asarray(h.vertices, dtype=float) for h in closed.hulls)
    if up == "auto":
        rotation, turned = _rest(closed.mesh)
        repairs += (turned,)
        hulls = tuple(h @ rotation.T for h in hulls)
    for repair in repairs:
        warnings.warn(f"mesh {path}: {repair}", MeshWarning, stacklevel=2)
    _warn_if_toppling(path, closed.mesh, up)
    if decomposition == "coacd" and not hulls:
        hulls = coacd_hulls(closed.mesh)
    return GraspObject(name or path.stem, closed.mesh, mass, friction, source=str(path),
                       repairs=repairs, hulls=hulls, up=up, decomposition=decomposition)


def _rest(mesh: trimesh.Trimesh) -> tuple[np.ndarray, str]:
    """Turn ``mesh`` (in place) onto its most probable resting pose: the rotation, in words."""
    stood = stands(mesh)
    pose = resting_pose(mesh)
    mesh.apply_transform(np.block([[pose.rotation, np.zeros((3, 1))],
                                   [np.zeros((1, 3)), 1.0]]))
    given = ("it stood as given" if stood else
             "as given it would not stand on the table")
    return pose.rotation, (f"turned onto its most probable stable resting pose (up='auto';"
                           f" quasi-static probability {pose.probability:.2f}; {given}):"
                           f" {pose.describe()}")


def _warn_if_toppling(path: Path, mesh: trimesh.Trimesh, up: str) -> None:
    """Warn if ``mesh`` (+z up) does not stand: its centre of mass is not over its support."""
    if stands(mesh) or is_round(mesh):
        return
    margin = standing_margin(mesh)
    where = (f"its centre of mass projects {-margin * 1e3:.1f} mm outside the hull face"
             " it rests on" if margin < -1e-9 else "it balances on an edge or a point")
    hint = ("" if up == "auto" else
            "; pass up='auto' to turn it onto its most probable stable pose (or give the up"
            " axis it stands on)")
    warnings.warn(f"mesh {path}: with up={up!r} it would not stand on the table ({where}), so"
                  f" it tips while a simulation settles and its grasps miss{hint}",
                  MeshWarning, stacklevel=3)
