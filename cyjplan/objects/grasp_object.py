"""The object to grasp: its mesh, mass, friction and mass properties, and surface queries.

:class:`GraspObject` validates its mesh once (closed, finite, of a hand-sized scale), moves it to
the object frame (origin at the centre of mass, axes kept) and answers closest-point queries
against that mesh. :func:`~cyjplan.objects.from_mesh` reads (and repairs) any OBJ / STL / PLY
file a user brings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import trimesh

from ..exceptions import InvalidInput, MeshError
from .mesh_checks import MIN_SIZE, check_density, check_size
from .proximity import SurfacePoints, TriangleSurface


@dataclass(frozen=True, eq=False)
class GraspObject:
    """A rigid object of uniform density, in its own frame.

    The constructor validates the mesh, copies it and translates the copy so that the object
    frame's origin is the centre of mass (the axes are kept). Every length is in [m].

    Attributes:
        name: Object name.
        mesh: Closed triangle mesh, vertices in [m], object frame. Do not mutate it: queries
            use a read-only copy of its triangles made at construction.
        mass: Mass [kg].
        friction: Coulomb friction coefficient between a finger pad and the surface.
        source: Where the mesh came from (catalog name or file path).
        repairs: What was done to the file's triangles to make this closed mesh, in words
            (:func:`~cyjplan.objects.from_mesh` fills it; empty if nothing was needed).
        hulls: Vertices (object frame, [m]) of the object's convex parts for the grasp
            optimiser: the hulls of a hull set (VHACD) the mesh is the union of, or a convex
            decomposition asked for (``from_mesh(..., decomposition="coacd")``); else ``()``.
        up: The ``up`` the mesh file was read with (:func:`~cyjplan.objects.from_mesh`):
            ``"+z"`` (as given), another axis, or ``"auto"``; kept so a saved grasp reloads it.
        decomposition: The ``decomposition`` it was read with (``"coacd"`` or None).
        inertia: Inertia tensor about the centre of mass, object frame [kg m^2] (uniform
            density, from the mesh), read-only (3, 3).
        characteristic_length: Largest distance from the centre of mass to the surface [m]
            (the farthest vertex): the torque scale of grasp quality, so that a torque divided
            by it is a force-like quantity.
        extents: Size of the axis-aligned bounding box in the object frame [m], read-only (3,).
        volume: Enclosed volume [m^3].
        frame_offset: Translation [m] from the given mesh's coordinates to the object frame:
            ``p_object = p_mesh + frame_offset`` (minus the given mesh's centre of mass).
    """

    name: str
    mesh: trimesh.Trimesh = field(repr=False)
    mass: float
    friction: float = 0.5
    source: str = ""
    repairs: tuple[str, ...] = ()
    hulls: tuple[np.ndarray, ...] = field(default=(), repr=False)
    up: str = "+z"
    decomposition: str | None = None
    inertia: np.ndarray = field(init=False, repr=False)
    characteristic_length: float = field(init=False)
    extents: np.ndarray = field(init=False, repr=False)
    volume: float = field(init=False, repr=False)
    frame_offset: np.ndarray = field(init=False, repr=False)
    _surface: TriangleSurface = field(init=False, repr=False)
    _cache: dict[str, Any] = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        source = self.source or self.name
        mass = _positive("mass [kg]", self.mass)
        friction = float(self.friction)
        if not (math.isfinite(friction) and friction >= 0.0):
            raise InvalidInput(f"friction coefficient must be finite and >= 0, got {friction!r}")
        mesh = _closed_mesh(self.mesh, source)
        volume = float(mesh.volume)
        density = mass / volume
        check_density(self.name, mass, volume, float(mesh.extents.max()), warn=False)
        offset = -np.asarray(mesh.center_mass, dtype=float)
        hulls = tuple(np.asarray(h, dtype=float) + offset for h in self.hulls)
        for hull in hulls:
            hull.flags.writeable = False
        mesh.apply_translation(offset)
        vertices = np.asarray(mesh.vertices, dtype=float)
        inertia = np.asarray(mesh.moment_inertia, dtype=float) * density  # trimesh: density 1
        inertia = 0.5 * (inertia + inertia.T)
        extents = np.asarray(mesh.extents, dtype=float).copy()
        for array in (inertia, extents, offset):
            array.flags.writeable = False
        values = {
            "mesh": mesh,
            "mass": mass,
            "friction": friction,
            "source": source,
            "repairs": tuple(str(r) for r in self.repairs),
            "hulls": hulls,
            "inertia": inertia,
            "characteristic_length": float(np.linalg.norm(vertices, axis=1).max()),
            "extents": extents,
            "volume": volume,
            "frame_offset": offset,
            "_surface": TriangleSurface(vertices, np.asarray(mesh.faces)),
        }
        for key, value in values.items():
            object.__setattr__(self, key, value)

    def __repr__(self) -> str:
        size = " x ".join(f"{e * 1e3:.1f}" for e in self.extents)
        return (
            f"GraspObject({self.name!r}, {size} mm, {self.mass:.4g} kg, "
            f"friction {self.friction:g}, {len(self.mesh.faces)} triangles)"
        )

    @property
    def density(self) -> float:
        """Uniform density [kg/m^3]: mass over the mesh's volume."""
        return self.mass / self.volume

    @property
    def bounds(self) -> np.ndarray:
        """Axis-aligned bounding box ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` [m]."""
        return np.array(self.mesh.bounds, dtype=float)

    def closest_points(self, points: np.ndarray) -> SurfacePoints:
        """Closest surface points, signed distances and outward normals.

        Args:
            points: Query points in the object frame [m], shape (n, 3) or (3,).

        Returns:
            ``SurfacePoints(points, distances, normals)``: closest points (n, 3) [m], signed
            distances (n,) [m] (negative inside the object) and outward unit normals (n, 3),
            all in the object frame. A (3,) query gives (3,), scalar and (3,).
        """
        query = np.asarray(points, dtype=float)
        single = query.shape == (3,)
        if not (single or (query.ndim == 2 and query.shape[1] == 3)):
            raise InvalidInput(f"points must have shape (n, 3) or (3,), got {query.shape}")
        if not np.isfinite(query).all():
            raise InvalidInput("points contain NaN or infinite coordinates")
        result = self._surface.closest(query.reshape(-1, 3))
        if single:
            return SurfacePoints(result.points[0], result.distances[0], result.normals[0])
        return result

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance [m] from each point (object frame, [m]) to the surface; < 0 inside."""
        return np.asarray(self.closest_points(points).distances)

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Whether each point (object frame, [m]) lies strictly inside the object."""
        return np.asarray(self.signed_distance(points) < 0.0)

    def fcl_geometry(self) -> Any:
        """The mesh as a python-fcl ``BVHModel`` (built once, shared; object frame, [m])."""
        if "fcl" not in self._cache:
            import fcl

            model = fcl.BVHModel()
            surface = self._surface
            model.beginModel(len(surface.vertices), len(surface.faces))
            model.addSubModel(np.array(surface.vertices), np.array(surface.faces, dtype=np.int32))
            model.endModel()
            self._cache["fcl"] = model
        return self._cache["fcl"]

    def fcl_object(self, pose: np.ndarray | None = None) -> Any:
        """A new python-fcl ``CollisionObject`` of :meth:`fcl_geometry`.

        Args:
            pose: 4x4 homogeneous transform of the object frame in the query frame
                (translation in [m]); identity if None.

        Returns:
            The collision object (its own transform, the shared geometry).
        """
        import fcl

        if pose is None:
            return fcl.CollisionObject(self.fcl_geometry(), fcl.Transform())
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (4, 4) or not np.isfinite(pose).all():
            raise InvalidInput(f"pose must be a finite 4x4 transform, got shape {pose.shape}")
        transform = fcl.Transform(pose[:3, :3], pose[:3, 3])
        return fcl.CollisionObject(self.fcl_geometry(), transform)

    def coal_geometry(self) -> Any:
        """The mesh as a coal ``BVHModelOBBRSS`` (built once, shared; object frame, [m]).

        The same vertices and triangles as :meth:`fcl_geometry` and :attr:`mesh`.
        """
        if "coal" not in self._cache:
            import coal

            model = coal.BVHModelOBBRSS()
            surface = self._surface
            model.beginModel(len(surface.faces), len(surface.vertices))
            model.addVertices(np.array(surface.vertices))
            model.addTriangles(np.array(surface.faces, dtype=np.int64))
            model.endModel()
            self._cache["coal"] = model
        return self._cache["coal"]


def _positive(what: str, value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{what} must be a number, got {value!r}") from None
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidInput(f"{what} must be a positive finite number, got {value!r}")
    return number


def _closed_mesh(mesh: object, source: str) -> trimesh.Trimesh:
    """A validated, outward-oriented copy of ``mesh``; raises :class:`MeshError`."""
    if not isinstance(mesh, trimesh.Trimesh):
        raise MeshError(source, f"expected a trimesh.Trimesh, got {type(mesh).__name__}")
    if len(mesh.faces) == 0 or len(mesh.vertices) == 0:
        raise MeshError(source, "has no triangles (an empty or unreadable mesh)")
    vertices = np.asarray(mesh.vertices, dtype=float)
    if not np.isfinite(vertices).all():
        raise MeshError(source, "has NaN or infinite vertex coordinates")
    check_size(source, float((vertices.max(axis=0) - vertices.min(axis=0)).max()), 0.0)
    copy = trimesh.Trimesh(
        vertices=vertices.copy(), faces=np.asarray(mesh.faces).copy(), process=False
    )
    if not copy.is_watertight:
        copy.merge_vertices()  # a triangle soup (e.g. from STL) shares its corners
    if not copy.is_watertight:
        open_edges = len(trimesh.grouping.group_rows(copy.edges_sorted, require_count=1))
        shared = int((np.unique(copy.edges_sorted, axis=0, return_counts=True)[1] > 2).sum())
        raise MeshError(
            source,
            f"is not watertight ({open_edges} open edges, {shared} edges shared by more than two"
            " triangles): a volume, mass properties and"
            " inside/outside need a closed surface; read the file with"
            " cyjplan.objects.from_mesh, which repairs it, or close its holes in a mesh editor",
        )
    if not copy.is_winding_consistent:
        trimesh.repair.fix_winding(copy)
        if not copy.is_winding_consistent:
            raise MeshError(source, "has inconsistently oriented triangles (not a manifold?)")
    if copy.volume < 0.0:
        copy.invert()
    if not copy.volume > (MIN_SIZE**3) * 1e-3:
        raise MeshError(source, f"encloses no volume ({copy.volume:.3g} m^3)")
    return copy
