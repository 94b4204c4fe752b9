"""Whether an object stands on the table as given, and the resting pose it would fall into.

An object put on a flat table with its mesh's +z up rests on the lowest part of its convex
hull. It stands only if its centre of mass projects strictly inside that support (a face of
the hull); on an edge or a point, or with the centre of mass outside, it topples while the
scene settles. :func:`standing_margin` measures this, :func:`resting_pose` finds the pose a
dropped object most probably ends in (the quasi-static toppling of
:func:`trimesh.poses.compute_stable_poses`: each hull face draws the directions of gravity
that point through it, an unstable face hands them on to the face it tips onto).

>>> import trimesh
>>> box = trimesh.creation.box([0.2, 0.1, 0.04])   # on its 0.2 x 0.1 face
>>> round(standing_margin(box), 6)   # its centre 5 cm inside the long edges: it stands
0.05
>>> box.apply_transform(trimesh.transformations.rotation_matrix(0.785398, [1, 0, 0]))
<trimesh.Trimesh(vertices.shape=(8, 3), faces.shape=(12, 3))>
>>> standing_margin(box) < 0.0   # turned 45 deg, on an edge: it falls
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial import ConvexHull, QhullError

#: Height [fraction of the object's size] above the lowest hull point still counted as support.
SUPPORT_TOLERANCE = 1e-3
_ZERO = 1e-9  # [m]: a margin this small is a balance on an edge, up to rounding
_TIE = 1e-6  # probabilities this close are equal (the faces of a symmetric object)


@dataclass(frozen=True)
class RestingPose:
    """The stable pose a dropped object most probably rests in.

    Attributes:
        rotation: (3, 3) rotation that turns the object onto it (the support face's outward
            normal to -z; the smallest such turn, so a standing object keeps its yaw).
        probability: Quasi-static probability of landing in it (0-1).
        angle: The rotation's angle [rad].
        axis: The rotation's unit axis (any unit vector for a zero angle).
    """

    rotation: np.ndarray
    probability: float
    angle: float
    axis: np.ndarray

    def describe(self) -> str:
        """The rotation in words: ``"rotated 45.0 deg about (1.00, 0.00, 0.00)"``."""
        if self.angle < 1e-9:
            return "already in it (no rotation)"
        axis = ", ".join(f"{a:.2f}" for a in self.axis)
        return f"rotated {np.degrees(self.angle):.1f} deg about ({axis})"


def stands(mesh: trimesh.Trimesh) -> bool:
    """Whether the object stands, +z up: :func:`standing_margin` above rounding (1e-9 m)."""
    return standing_margin(mesh) > _ZERO


def standing_margin(mesh: trimesh.Trimesh, center: np.ndarray | None = None) -> float:
    """How far inside its support the centre of mass projects, with +z up [m].

    Args:
        mesh: The object's closed mesh, +z up.
        center: Its centre of mass [m]; the mesh's (uniform density) if None.

    Returns:
        The distance from the centre of mass's projection to the support polygon's nearest
        edge: positive inside (the object stands), zero or negative if it rests on an edge or
        a point or the centre of mass lies outside (it topples).
    """
    vertices = np.asarray(mesh.convex_hull.vertices, dtype=float)
    com = np.asarray(mesh.center_mass if center is None else center, dtype=float)[:2]
    size = float(np.ptp(vertices, axis=0).max())
    low = vertices[:, 2] <= vertices[:, 2].min() + SUPPORT_TOLERANCE * size
    support = vertices[low, :2]
    try:
        polygon = ConvexHull(support)
    except (QhullError, ValueError):  # fewer than 3 points, or all on a line: an edge or point
        return -_distance_to_points(com, support)
    if polygon.volume < (SUPPORT_TOLERANCE * size) ** 2:
        return -_distance_to_points(com, support)
    # equations: n . p + d <= 0 inside, n a unit normal
    return float(-(polygon.equations[:, :2] @ com + polygon.equations[:, 2]).max())


def is_round(mesh: trimesh.Trimesh) -> bool:
    """A ball: its hull's vertices and face centres within 3 % of one distance from its centre.

    (A cylinder's vertices alone all are.) It has no pose to stand in (any is as good, it
    rolls), so it is not warned about.
    """
    hull = mesh.convex_hull
    points = np.vstack([hull.vertices, hull.triangles_center])
    radius = np.linalg.norm(points - mesh.center_mass, axis=1)
    return bool(len(hull.vertices) >= 24 and np.ptp(radius) < 0.03 * radius.max())


def _distance_to_points(point: np.ndarray, support: np.ndarray) -> float:
    """Distance [m] from ``point`` to the segment spanned by ``support``'s extreme points."""
    if len(support) == 1:
        return float(np.linalg.norm(point - support[0]))
    spread = support - support.mean(axis=0)
    direction = np.linalg.svd(spread, full_matrices=False)[2][0]
    along = spread @ direction
    a, b = support[np.argmin(along)], support[np.argmax(along)]
    t = float(np.clip((point - a) @ (b - a) / max(float((b - a) @ (b - a)), 1e-300), 0.0, 1.0))
    return float(np.linalg.norm(point - (a + t * (b - a))))


def resting_pose(mesh: trimesh.Trimesh) -> RestingPose:
    """The stable pose the object most probably rests in when dropped on the table.

    Args:
        mesh: The object's closed mesh (uniform density).

    Returns:
        The pose: the smallest rotation that puts the most probable stable face of the convex
        hull down (of equally probable ones, the one nearest to the given pose), and its
        probability. Each flat hull face is one pose: a round side is many narrow faces, each
        a pose of its own. Deterministic (the centre of mass is not sampled).
    """
    transforms, probabilities = trimesh.poses.compute_stable_poses(mesh, sigma=0.0, n_samples=1)
    poses = []
    for transform, probability in zip(transforms, probabilities, strict=True):
        if probability < probabilities[0] - _TIE:
            break
        down = np.asarray(transform[:3, :3], dtype=float).T @ np.array([0.0, 0.0, -1.0])
        poses.append(RestingPose(*_turn_onto(down, np.array([0.0, 0.0, -1.0]), probability)))
    return min(poses, key=lambda pose: pose.angle)  # of equally probable faces, the nearest


def _turn_onto(a: np.ndarray, b: np.ndarray, probability: float
               ) -> tuple[np.ndarray, float, float, np.ndarray]:
    """The smallest rotation taking ``a`` to unit vector ``b``, ``probability``, angle, axis."""
    a = a / np.linalg.norm(a)
    cross = np.cross(a, b)
    sine, cosine = float(np.linalg.norm(cross)), float(a @ b)
    angle = float(np.arctan2(sine, cosine))
    if sine > 1e-12:
        axis = cross / sine
    else:  # parallel (no turn) or opposite (half a turn about any perpendicular axis)
        axis = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        axis /= np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    rotation = np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)
    return rotation, float(probability), angle, axis
