"""The real-object benchmark set: household objects from public meshes, at their real size.

``objects/real/catalog.toml`` lists each object: the package and path its mesh comes from, its
licence, its real size, mass and friction, how the mesh was repaired and the postures a person
uses on it. The meshes ``objects/real/<name>.obj`` (vertices in [m], centred, closed) are made
by ``python -m cyjplan.objects.real_build SRC_DIR``; :func:`load_real` reads one through
:func:`~cyjplan.objects.grasp_object.from_mesh`, like any user's mesh.

>>> from cyjplan.objects.real_set import load_real, real_objects
>>> [o.name for o in real_objects()][:3]
['can', 'bottle', 'bread_roll']
>>> can = load_real("can")                      # GraspObject, mass 0.35 kg
"""

from __future__ import annotations

import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..exceptions import MeshError, MeshWarning, ModelError, UnknownName
from .catalog import objects_dir
from .grasp_object import GraspObject
from .mesh_import import from_mesh

REPAIRS = ("weld", "union", "hull")
"""How a source mesh is made closed: weld its split vertices, union its closed shells, hull."""

_REQUIRED = ("description", "package", "license", "mesh", "rotate_deg", "size_mm", "mass_g",
             "friction", "repair", "repair_reason", "postures")


@dataclass(frozen=True)
class RealObject:
    """One object of the real set, in SI units.

    Attributes:
        name: Its name in the set, e.g. ``"can"``.
        description: What it is.
        package: The package (and version) whose wheel ships the source mesh.
        license: The package's licence (SPDX id).
        mesh: The source mesh's path inside the unpacked wheels' folder.
        rotation: Rotation applied to the source mesh first, x, y, z extrinsic [rad].
        size: Its real bounding box (x, y, z) in the object frame [m].
        mass: Its real mass [kg].
        friction: Coulomb friction coefficient between a finger pad and its surface.
        repair: How the source mesh was made closed (one of :data:`REPAIRS`).
        repair_reason: Why.
        postures: The natural postures' ids (:func:`cyjplan.taxonomy.posture`).
        up: ``from_mesh``'s ``up`` on load: ``"+z"`` (the file stands as it is) or
            ``"auto"`` (it would topple: turned onto its most probable resting pose).
    """

    name: str
    description: str
    package: str
    license: str
    mesh: str
    rotation: tuple[float, float, float]
    size: tuple[float, float, float]
    mass: float
    friction: float
    repair: str
    repair_reason: str
    postures: tuple[str, ...]
    up: str = "+z"

    @property
    def mesh_path(self) -> Path:
        """The committed mesh ``objects/real/<name>.obj`` (vertices in [m])."""
        return real_dir() / f"{self.name}.obj"


def real_dir() -> Path:
    """The folder of the real set: ``objects/real``."""
    return objects_dir() / "real"


def _triple(name: str, key: str, value: Any, factor: float) -> tuple[float, float, float]:
    if not (isinstance(value, list) and len(value) == 3):
        raise ModelError(f"objects/real/catalog.toml: [{name}] {key} needs 3 numbers")
    x, y, z = (float(v) * factor for v in value)
    return x, y, z


def _entry(name: str, table: Mapping[str, Any]) -> RealObject:
    import math

    missing = [key for key in _REQUIRED if key not in table]
    if missing:
        raise ModelError(f"objects/real/catalog.toml: [{name}] lacks {', '.join(missing)}")
    if table["repair"] not in REPAIRS:
        raise ModelError(f"objects/real/catalog.toml: [{name}] repair {table['repair']!r} is "
                         f"not one of {', '.join(REPAIRS)}")
    return RealObject(
        name=name, description=str(table["description"]), package=str(table["package"]),
        license=str(table["license"]), mesh=str(table["mesh"]),
        rotation=_triple(name, "rotate_deg", table["rotate_deg"], math.pi / 180.0),
        size=_triple(name, "size_mm", table["size_mm"], 1e-3),
        mass=float(table["mass_g"]) / 1000.0, friction=float(table["friction"]),
        repair=str(table["repair"]), repair_reason=str(table["repair_reason"]),
        postures=tuple(str(p) for p in table["postures"]),
        up=_up(name, table.get("up", "+z")),
    )


def _up(name: str, value: Any) -> str:
    if value not in ("+z", "auto"):
        raise ModelError(f"objects/real/catalog.toml: [{name}] up {value!r} is not one of +z, "
                         "auto")
    return str(value)


@lru_cache(maxsize=1)
def _entries() -> Mapping[str, RealObject]:
    path = real_dir() / "catalog.toml"
    try:
        tables = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise ModelError(f"cannot read the real-object catalogue {path}: {error}") from error
    return MappingProxyType({name: _entry(name, table) for name, table in tables.items()})


def real_objects() -> tuple[RealObject, ...]:
    """The real set's objects, in catalogue order."""
    return tuple(_entries().values())


def real_object(name: str) -> RealObject:
    """One object of the real set.

    Raises:
        UnknownName: ``name`` is not in the set (the error lists the valid names).
    """
    entries = _entries()
    if name not in entries:
        raise UnknownName("real-set object", name, entries)
    return entries[name]


@cache
def load_real(name: str) -> GraspObject:
    """Load a real-set object through :func:`~cyjplan.objects.grasp_object.from_mesh`.

    Args:
        name: A name of :func:`real_objects`, e.g. ``"lemon"``.

    Returns:
        The object (mesh in [m], origin at its centre of mass, real mass and friction); the
        same one for every call with the same name.

    Raises:
        UnknownName: ``name`` is not in the set.
        MeshError: Its mesh file is missing (rebuild it with
            ``python -m cyjplan.objects.real_build SRC_DIR``) or broken.
    """
    entry = real_object(name)
    if not entry.mesh_path.is_file():
        raise MeshError(entry.mesh_path, "real-set mesh missing; run `python -m "
                                         "cyjplan.objects.real_build SRC_DIR`")
    with warnings.catch_warnings():  # the turn is the catalogue's choice, not news
        warnings.simplefilter("ignore", MeshWarning)
        return from_mesh(entry.mesh_path, entry.mass, entry.friction, name=name, up=entry.up)
