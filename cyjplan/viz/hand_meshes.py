"""Triangle meshes of the hand's collision shapes (capsules and the palm box), and where they are.

Pinocchio's own viewers cannot draw ``coal.Capsule``; here each shape of
``hand.collision_model`` becomes a ``trimesh`` mesh in its own frame, and :func:`link_poses`
places them for a configuration and a wrist pose. Units: [m].
"""

from __future__ import annotations

from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin
import trimesh

from ..exceptions import ModelError
from ..hand import Hand


class LinkMesh(NamedTuple):
    """One collision shape of the hand as a mesh.

    Attributes:
        name: The link's name (``"palm"``, ``"index_proximal"``, ...).
        vertices: (n, 3) vertices in the shape's own frame [m].
        faces: (m, 3) triangles.
    """

    name: str
    vertices: np.ndarray
    faces: np.ndarray


def shape_mesh(shape: object) -> trimesh.Trimesh:
    """A coal capsule, box, cylinder or sphere as a mesh in the shape's frame [m]."""
    if isinstance(shape, coal.Capsule):
        return trimesh.creation.capsule(height=2.0 * shape.halfLength, radius=shape.radius,
                                        count=[16, 16])
    if isinstance(shape, coal.Box):
        return trimesh.creation.box(extents=2.0 * np.asarray(shape.halfSide))
    if isinstance(shape, coal.Cylinder):
        return trimesh.creation.cylinder(radius=shape.radius, height=2.0 * shape.halfLength,
                                         sections=48)
    if isinstance(shape, coal.Sphere):
        return trimesh.creation.icosphere(subdivisions=2, radius=shape.radius)
    raise ModelError(f"cannot draw a {type(shape).__name__}")


def link_meshes(hand: Hand) -> tuple[LinkMesh, ...]:
    """The meshes of every shape of ``hand.collision_model``, in its order."""
    out = []
    for geometry in hand.collision_model.geometryObjects:
        mesh = shape_mesh(geometry.geometry)
        out.append(LinkMesh(geometry.name.removesuffix("_collision"),
                            np.asarray(mesh.vertices, dtype=np.float32),
                            np.asarray(mesh.faces, dtype=np.uint32)))
    return tuple(out)


def link_poses(hand: Hand, q: np.ndarray, wrist: np.ndarray) -> np.ndarray:
    """Placements (n, 4, 4) of the shapes in the object frame [m].

    Args:
        hand: The hand.
        q: Configuration [rad].
        wrist: The palm frame in the object frame, 4x4 [m].
    """
    data = hand.collision_model.createData()
    model_data = hand.model.createData()
    pin.framesForwardKinematics(hand.model, model_data, np.asarray(q, dtype=float))
    pin.updateGeometryPlacements(hand.model, model_data, hand.collision_model, data)
    base = np.asarray(wrist, dtype=float)
    return np.array([base @ placement.homogeneous for placement in data.oMg])


def wxyz(pose: np.ndarray) -> np.ndarray:
    """The quaternion (w, x, y, z) of a 4x4 pose's rotation."""
    x, y, z, w = pin.Quaternion(np.asarray(pose)[:3, :3]).coeffs()
    return np.array([w, x, y, z])
