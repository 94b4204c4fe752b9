"""Mass properties of the spec's links, shared by the URDF and the MJCF writers."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .spec import Box, Capsule, Link

_SHAPELESS_RADIUS = 5e-3  # [m] a small sphere for links without a collision shape


class Inertial(NamedTuple):
    """Centre of mass [m] and inertia about it [kg m^2] in the link frame."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def link_inertial(link: Link) -> Inertial:
    """Uniform-density inertia of a link's shape, scaled to its mass.

    A capsule is treated as a solid cylinder of the capsule's full length (segment + 2 r);
    a shapeless link as a solid sphere of radius 5 mm.
    """
    m = link.mass
    shape = link.shape
    if isinstance(shape, Capsule):
        start, end = np.array(shape.start), np.array(shape.end)
        r, length = shape.radius, shape.length + 2 * shape.radius
        axial = 0.5 * m * r**2
        transverse = m * (3 * r**2 + length**2) / 12.0
        local = np.diag([axial, transverse, transverse])
        direction = (end - start) / max(np.linalg.norm(end - start), 1e-12)
        R = _frame_with_x(direction)
        return Inertial(m, 0.5 * (start + end), R @ local @ R.T)
    if isinstance(shape, Box):
        a, b, c = shape.size
        inertia = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12.0
        return Inertial(m, np.array(shape.center), inertia)
    return Inertial(m, np.zeros(3), np.eye(3) * 0.4 * m * _SHAPELESS_RADIUS**2)


def _frame_with_x(x: np.ndarray) -> np.ndarray:
    """A rotation whose first column is the unit vector ``x``."""
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def segment_rotation(start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """A rotation whose z axis runs from ``start`` to ``end`` (URDF cylinders lie along z)."""
    z = (end - start) / np.linalg.norm(end - start)
    R = _frame_with_x(z)
    return np.column_stack([R[:, 1], R[:, 2], R[:, 0]])
