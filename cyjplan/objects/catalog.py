"""The catalog of real-sized household objects: ``objects/catalog.toml`` and its meshes.

The TOML file is in mm and g (its edge); :func:`catalog_entry` converts every number to m and
kg once. :func:`load` reads the generated mesh ``objects/<name>.obj`` through
:func:`~cyjplan.objects.mesh_import.from_mesh`, so catalog objects are validated like any
user's mesh.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..exceptions import MeshError, ModelError, UnknownName
from ..paths import data_dir
from .grasp_object import GraspObject
from .mesh_import import from_mesh

_REQUIRED = ("description", "size_mm", "mass_g", "friction", "source", "shape")


@dataclass(frozen=True)
class CatalogEntry:
    """One catalog object, in SI units.

    Attributes:
        name: Catalog name, e.g. ``"bottle_550ml"``.
        description: What the object is.
        size: Its real bounding box (x, y, z) in the object frame [m].
        mass: Its real mass [kg].
        friction: Coulomb friction coefficient between a finger pad and its surface.
        source: Where the numbers come from.
        kind: The shape generator (:mod:`cyjplan.objects.shapes`) that makes its mesh.
        parameters: The generator's arguments, lengths in [m].
    """

    name: str
    description: str
    size: tuple[float, float, float]
    mass: float
    friction: float
    source: str
    kind: str
    parameters: Mapping[str, Any]

    @property
    def mesh_path(self) -> Path:
        """The generated mesh file, ``objects/<name>.obj`` (vertices in [m])."""
        return objects_dir() / f"{self.name}.obj"


def objects_dir() -> Path:
    """The ``objects/`` data folder (checkout or installed wheel)."""
    try:
        return data_dir("objects")
    except FileNotFoundError as error:
        raise ModelError(f"the object catalog folder is missing: {error}") from error


def _si(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_si(v) for v in value)
    return float(value) / 1000.0


def _entry(name: str, table: Mapping[str, Any]) -> CatalogEntry:
    missing = [key for key in _REQUIRED if key not in table]
    if missing:
        raise ModelError(f"objects/catalog.toml: [{name}] lacks {', '.join(missing)}")
    shape = dict(table["shape"])
    if "kind" not in shape:
        raise ModelError(f"objects/catalog.toml: [{name}.shape] lacks kind")
    kind = str(shape.pop("kind"))
    parameters = {
        (key.removesuffix("_mm") if key.endswith("_mm") else key): (
            _si(value) if key.endswith("_mm") else value
        )
        for key, value in shape.items()
    }
    size = tuple(float(v) / 1000.0 for v in table["size_mm"])
    if len(size) != 3:
        raise ModelError(f"objects/catalog.toml: [{name}] size_mm needs 3 numbers")
    return CatalogEntry(
        name=name,
        description=str(table["description"]),
        size=(size[0], size[1], size[2]),
        mass=float(table["mass_g"]) / 1000.0,
        friction=float(table["friction"]),
        source=str(table["source"]),
        kind=kind,
        parameters=MappingProxyType(parameters),
    )


@lru_cache(maxsize=1)
def _entries() -> Mapping[str, CatalogEntry]:
    path = objects_dir() / "catalog.toml"
    try:
        tables = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise ModelError(f"cannot read the object catalog {path}: {error}") from error
    return MappingProxyType({name: _entry(name, table) for name, table in tables.items()})


def catalog() -> tuple[str, ...]:
    """Names of the catalog's objects, in catalog order."""
    return tuple(_entries())


def catalog_entry(name: str) -> CatalogEntry:
    """The catalog record of one object (sizes in [m], mass in [kg]).

    Raises:
        UnknownName: ``name`` is not in the catalog (the error lists the valid names).
    """
    entries = _entries()
    if name not in entries:
        raise UnknownName("object", name, entries)
    return entries[name]


@cache
def load(name: str) -> GraspObject:
    """Load a catalog object: its mesh in the object frame, mass, friction, inertia.

    The object is immutable and cached: every call with the same name returns the same one.

    Args:
        name: A name from :func:`catalog`, e.g. ``"bottle_550ml"``.

    Returns:
        The object.

    Raises:
        UnknownName: ``name`` is not in the catalog (the error lists the valid names).
        MeshError: The mesh file is missing or broken (regenerate it with
            ``python -m cyjplan.objects.build``).
    """
    entry = catalog_entry(name)
    if not entry.mesh_path.is_file():
        raise MeshError(
            entry.mesh_path, "catalog mesh missing; run `python -m cyjplan.objects.build`"
        )
    return from_mesh(entry.mesh_path, entry.mass, entry.friction, name=name)
