"""The pieces of the grasp files: the object a grasp refers to, fields read with their names.

:class:`ObjectReference` says which object a saved grasp (or grasp set) holds, so that the file
can be read back without the caller remembering it: a catalogue name, or a mesh file with the
scale that turns its coordinates into metres, plus the mass and friction it was planned with.
:func:`motion_states` picks the pre-grasp, grasp and squeeze states from a planned motion.
The readers (:func:`field`, :func:`number`, :func:`array`) raise :class:`GraspFormatError`
naming the field that is wrong. The formats themselves: ``docs/viewer.md``.

Units: [m], [rad], [kg].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InvalidInput
from ..objects import GraspObject, catalog, catalog_entry, from_mesh, load

#: The units every grasp file states and uses.
UNITS = {"length": "m", "angle": "rad", "mass": "kg", "force": "N", "time": "s"}

#: The motion states a grasp file may carry, in motion order.
STATES = ("pregrasp", "grasp", "squeeze")


class GraspFormatError(InvalidInput):
    """A grasp or grasp-set file is not in its format.

    Attributes:
        where: The field that is wrong (``"contacts.points"``), or ``""`` for the whole file.
        problem: What is wrong there.
    """

    def __init__(self, where: str, problem: str):
        self.where = where
        self.problem = problem
        location = f"{where}: " if where else ""
        super().__init__(f"not a cyjplan grasp file: {location}{problem} (docs/viewer.md)")


# ---- reading fields ---------------------------------------------------------------------


def field(document: Any, key: str, where: str = "") -> Any:
    """``document[key]``, or :class:`GraspFormatError` naming ``where.key``."""
    name = f"{where}.{key}" if where else key
    if not isinstance(document, Mapping):
        raise GraspFormatError(where, f"expected an object, got {type(document).__name__}")
    if key not in document:
        raise GraspFormatError(name, "missing")
    return document[key]


def typed(document: Any, key: str, where: str, kind: type | tuple[type, ...], expected: str
          ) -> Any:
    """``document[key]`` if it is of ``kind``, else :class:`GraspFormatError` saying ``expected``.

    Args:
        document: The JSON object.
        key: The field.
        where: The path of ``document`` in the file (``""`` at the top).
        kind: The Python type(s) the value must have.
        expected: What the format expects there, in words (``"true or false"``).
    """
    value = field(document, key, where)
    if not isinstance(value, kind):
        raise GraspFormatError(f"{where}.{key}" if where else key,
                               f"expected {expected}, got {value!r}")
    return value


def encode(value: float) -> float | str:
    """A float as JSON: itself when finite, ``"nan"``, ``"inf"`` or ``"-inf"`` otherwise."""
    value = float(value)
    return value if math.isfinite(value) else str(value)


def number(value: Any, where: str) -> float:
    """A float read back from :func:`encode`'s output."""
    if isinstance(value, str) and value in ("nan", "inf", "-inf"):
        return float(value)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise GraspFormatError(where, f"expected a number, got {value!r}")
    return float(value)


def encode_array(values: Any) -> Any:
    """A float array as nested JSON lists (non-finite entries as :func:`encode` writes them)."""
    array = np.asarray(values, dtype=float)
    if array.ndim == 0:
        return encode(float(array))
    return [encode_array(row) for row in array]


def array(value: Any, where: str, shape: Sequence[int | None]) -> np.ndarray:
    """A read-only float array of ``shape`` (None: any length) from nested lists."""
    def unpack(item: Any, depth: int, path: str) -> Any:
        if depth == len(shape):
            return number(item, path)
        if not isinstance(item, list):
            raise GraspFormatError(path, f"expected a list, got {type(item).__name__}")
        return [unpack(x, depth + 1, f"{path}[{i}]") for i, x in enumerate(item)]

    out = np.array(unpack(value, 0, where), dtype=float)
    if out.size == 0 and None in shape:
        out = out.reshape([0 if n is None else n for n in shape])
    if out.ndim != len(shape) or any(n not in (None, m) for n, m in zip(shape, out.shape,
                                                                       strict=True)):
        raise GraspFormatError(where, f"expected shape {tuple(shape)}, got {out.shape}")
    out.flags.writeable = False
    return out


def check_header(document: Any, expected: str, version: int) -> None:
    """Check a document's ``format`` and ``version`` fields."""
    name = field(document, "format")
    if name != expected:
        raise GraspFormatError("format", f"expected {expected!r}, got {name!r}")
    found = field(document, "version")
    if found != version or isinstance(found, bool):
        raise GraspFormatError("version", f"this cyjplan reads version {version}, got {found!r}")


# ---- the object ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ObjectReference:
    """Which object a saved grasp holds, and how to load it again.

    Attributes:
        name: The object's name.
        catalog: Whether ``name`` is a catalogue object (:func:`cyjplan.objects.load`).
        mesh: The mesh file (the catalogue's own for catalogue objects), or ``""``.
        scale: Factor from the mesh file's units to [m] (0.001 for a file in mm).
        mass: Mass the grasp was planned for [kg].
        friction: Coulomb friction coefficient used.
        frame_offset: Translation [m] from the scaled mesh file's coordinates to the object
            frame (origin at the centre of mass): ``p_object = scale * p_file + frame_offset``
            (after the ``up`` turn).
        up: The ``up`` the mesh file was read with (:func:`cyjplan.objects.from_mesh`):
            ``"+z"``, another axis or ``"auto"``; ``"+z"`` in files that predate it.
        decomposition: The ``decomposition`` it was read with (``"coacd"`` or None).
    """

    name: str
    catalog: bool
    mesh: str
    scale: float = 1.0
    mass: float = 0.0
    friction: float = 0.5
    frame_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    up: str = "+z"
    decomposition: str | None = None

    @classmethod
    def of(cls, obj: GraspObject | str, scale: float | None = None) -> ObjectReference:
        """The reference of an object (or of a catalogue name).

        Args:
            obj: The object, or a catalogue name.
            scale: The scale ``obj`` was read with (:func:`cyjplan.objects.from_mesh`); if
                None, the ratio of its size to its mesh file's (to 12 digits; 1 for catalogue
                objects and unreadable files).
        """
        obj = load(obj) if isinstance(obj, str) else obj
        in_catalog = obj.name in catalog() and (
            Path(obj.source).resolve() == catalog_entry(obj.name).mesh_path.resolve())
        if scale is None:
            scale = 1.0 if in_catalog else _file_scale(obj)
        offset = tuple(float(v) for v in obj.frame_offset)
        return cls(obj.name, in_catalog, str(obj.source), float(scale), float(obj.mass),
                   float(obj.friction), (offset[0], offset[1], offset[2]), obj.up,
                   obj.decomposition)

    def load(self) -> GraspObject:
        """The object (from the catalogue, or from its mesh file with its scale and mass)."""
        if self.catalog:
            return load(self.name)
        return from_mesh(self.mesh, self.mass, self.friction, name=self.name, scale=self.scale,
                         up=self.up, decomposition=self.decomposition)

    def to_dict(self) -> dict[str, Any]:
        """The reference as JSON values."""
        return {"name": self.name, "catalog": self.catalog, "mesh": self.mesh,
                "scale": self.scale, "mass": self.mass, "friction": self.friction,
                "frame_offset": list(self.frame_offset), "up": self.up,
                "decomposition": self.decomposition}

    @classmethod
    def from_dict(cls, value: Any, where: str = "object") -> ObjectReference:
        """Read :meth:`to_dict`'s output back."""
        name = typed(value, "name", where, str, "a string")
        mesh = typed(value, "mesh", where, str, "a string")
        in_catalog = typed(value, "catalog", where, bool, "true or false")
        offset = array(field(value, "frame_offset", where), f"{where}.frame_offset", (3,))
        scale, mass, friction = (number(field(value, k, where), f"{where}.{k}")
                                 for k in ("scale", "mass", "friction"))
        up = typed(value, "up", where, str, "an up axis") if "up" in value else "+z"
        decomposition = value.get("decomposition")
        if decomposition is not None and not isinstance(decomposition, str):
            raise GraspFormatError(f"{where}.decomposition",
                                   f"expected a string or null, got {decomposition!r}")
        return cls(name, in_catalog, mesh, scale, mass, friction,
                   (float(offset[0]), float(offset[1]), float(offset[2])), up, decomposition)


def _file_scale(obj: GraspObject) -> float:
    """The factor from ``obj``'s mesh file's units to its size [m] (1 if unreadable).

    The ratio of the convex hulls' radii (about their vertices' mean), which a turn of the
    object (``up``) does not change.
    """
    import trimesh

    def radius(mesh: Any) -> float:
        hull = np.asarray(mesh.convex_hull.vertices, dtype=float)
        return float(np.linalg.norm(hull - hull.mean(axis=0), axis=1).max())

    try:
        raw = trimesh.load(obj.source, force="mesh", process=True)
        ratio = radius(obj.mesh) / radius(raw)
    except Exception:  # trimesh raises many kinds on a bad file; the caller gave no scale
        return 1.0
    return float(f"{ratio:.12g}") if math.isfinite(ratio) and ratio > 0 else 1.0


# ---- states of a motion ----------------------------------------------------------------------


def motion_states(motion: Any) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The pre-grasp, grasp and squeeze states ``(q [rad], wrist 4x4 [m])`` of a motion.

    Args:
        motion: What :func:`cyjplan.plan_motion` returns (a :class:`cyjplan.Plan` with wrist
            poses); its :meth:`~cyjplan.Plan.grasp_states` picks them.

    Raises:
        InvalidInput: Not a plan, or it has no wrist poses or lacks closing or squeeze phases.
    """
    states = getattr(motion, "grasp_states", None)
    if states is None:
        raise InvalidInput(f"a grasp's motion must be a cyjplan.Plan (what plan_motion "
                           f"returns), got {type(motion).__name__}")
    return {name: (np.array(q, dtype=float), np.array(w, dtype=float))
            for name, (q, w) in states().items()}
