"""The object of a validation scene: a free body with the catalog's mass, inertia, friction.

The object is a free body with the catalog mass, inertia (about its centre of mass, its
frame's origin) and friction; its collision geometry is a sphere or a cylinder when the mesh
is one (:func:`object_primitive`: exact, and several times faster), else the planner's convex
parts (:func:`cyjplan.grasp.object_parts.convex_parts`: MuJoCo collides meshes as their convex
hulls, so a mug handle or a disc's hole needs the parts). Its geoms have contact priority, so
a hand-object contact uses the object's friction (the hand's MJCF default is 1.0);
soft-finger contacts (``condim=4``, torsional friction) in elliptic cones. An object put on
the palm is held where it starts by the equality ``object_hold`` (:func:`add_object_hold`)
until :func:`cyjplan.sim.scene.release` lets it go.

Units: [m], [kg], [rad]; MuJoCo's quaternions are (w, x, y, z).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..exceptions import InvalidInput
from ..objects import GraspObject
from .pose import pose_to_pos_quat
from .settings import SimSettings

PRIMITIVE_TOLERANCE = 1e-3
"""A mesh whose vertices all lie within this fraction of its size of a sphere's (a z
cylinder's) surface collides as that primitive."""


def object_primitive(obj: GraspObject) -> tuple[str, list[float]] | None:
    """The sphere or z cylinder the object's mesh is, if it is one; sizes in [m].

    Returns ``("sphere", [radius])``, ``("cylinder", [radius, half height])`` (centred, axis
    z) or None. MuJoCo collides primitives exactly and several times faster than meshes.
    """
    vertices = np.asarray(obj.mesh.vertices, dtype=float)
    extents = np.ptp(vertices, axis=0)
    tolerance = PRIMITIVE_TOLERANCE * float(extents.max())
    if len(vertices) < 24:
        return None  # a box or another polyhedron
    radius = np.linalg.norm(vertices, axis=1)
    if np.ptp(radius) < tolerance and np.ptp(extents) < 2 * tolerance:
        return "sphere", [float(radius.max())]
    radial = np.linalg.norm(vertices[:, :2], axis=1)
    z = vertices[:, 2]
    outer = float(radial.max())
    on_rim = np.abs(radial - outer) < tolerance
    on_axis = radial < tolerance
    on_caps = (np.abs(z - z.max()) < tolerance) | (np.abs(z - z.min()) < tolerance)
    round_ = abs(extents[0] - extents[1]) < 2 * tolerance and abs(extents[0] - 2 * outer) < \
        2 * tolerance
    centred = abs(z.max() + z.min()) < tolerance
    if round_ and centred and np.all(on_rim | (on_axis & on_caps)) and np.sum(on_rim) >= 24:
        return "cylinder", [outer, float(z.max())]
    return None


def object_collision_parts(obj: GraspObject) -> list[np.ndarray]:
    """Vertex sets [m] (object frame) of the object's convex parts, one per MuJoCo mesh."""
    from ..grasp.object_parts import convex_parts

    parts = []
    for part in convex_parts(obj):
        points = np.asarray(part.shape.points(), dtype=float)
        rotation, translation = part.placement.rotation, part.placement.translation
        parts.append(points @ np.asarray(rotation).T + np.asarray(translation))
    return parts


def object_friction(obj: GraspObject) -> list[float]:
    """MuJoCo's friction triple of the object: sliding, torsional [m], rolling [m]."""
    return [obj.friction, 0.002, 0.0001]


def noisy_pose(settings: SimSettings, seed: int) -> np.ndarray:
    """The object's starting pose: identity, perturbed by the placement noise (4x4) [m]."""
    rng = np.random.default_rng(seed)
    sigma_position, sigma_angle = settings.placement_noise
    pose = np.eye(4)
    offset = rng.normal(0.0, sigma_position, 3)
    offset[2] = 0.0  # it stands on the table
    angle = rng.normal(0.0, sigma_angle)
    c, s = math.cos(angle), math.sin(angle)
    # a turn about the vertical keeps it standing; tilts are not a placement error
    pose[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    pose[:3, 3] = offset
    return pose


def add_object(spec: Any, obj: GraspObject, pose: np.ndarray, settings: SimSettings,
               object_mass: float | None = None) -> None:
    """Add the object's free body ``object`` at ``pose`` (4x4) [m] and its collision geoms.

    Args:
        spec: The ``mujoco.MjSpec`` of the scene.
        obj: The object.
        pose: Its starting pose in the world.
        settings: The run's settings (the contact time constant follows the timestep).
        object_mass: Its mass [kg] instead of ``obj.mass`` (the inertia scaled alike).

    Raises:
        InvalidInput: ``object_mass`` is not finite and > 0.
    """
    position, quaternion = pose_to_pos_quat(pose)
    body = spec.worldbody.add_body(name="object", pos=position.tolist(),
                                   quat=quaternion.tolist())
    body.add_freejoint(name="object_free")
    body.explicitinertial = True
    mass = obj.mass if object_mass is None else float(object_mass)
    if not (math.isfinite(mass) and mass > 0.0):
        raise InvalidInput(f"object_mass must be finite and > 0 [kg], got {object_mass!r}")
    body.mass = mass
    body.ipos = [0.0, 0.0, 0.0]
    inertia = np.asarray(obj.inertia) * (mass / obj.mass)
    body.fullinertia = [inertia[0, 0], inertia[1, 1], inertia[2, 2],
                        inertia[0, 1], inertia[0, 2], inertia[1, 2]]
    _add_geoms(spec, body, obj, settings)


def _add_geoms(spec: Any, body: Any, obj: GraspObject, settings: SimSettings) -> None:
    """The object's collision geoms: its primitive, else one mesh per convex part."""
    import mujoco

    contact = {
        "density": 0.0, "friction": object_friction(obj), "condim": 4, "priority": 1,
        "solref": [max(0.004, 2 * settings.timestep), 1.0],
        "solimp": [0.95, 0.99, 0.001, 0.5, 2.0], "rgba": [0.25, 0.45, 0.85, 1.0],
    }
    primitive = object_primitive(obj)
    if primitive is not None:
        kind, dimensions = primitive
        geom_type = mujoco.mjtGeom.mjGEOM_SPHERE if kind == "sphere" else \
            mujoco.mjtGeom.mjGEOM_CYLINDER
        body.add_geom(name="object_part_0", type=geom_type, size=dimensions + [0.0] * (
            3 - len(dimensions)), **contact)
        return
    for index, points in enumerate(object_collision_parts(obj)):
        spec.add_mesh(name=f"object_part_{index}", uservert=points.ravel().tolist())
        body.add_geom(name=f"object_part_{index}", type=mujoco.mjtGeom.mjGEOM_MESH,
                      meshname=f"object_part_{index}", **contact)


def add_object_hold(spec: Any) -> None:
    """Weld the object where it starts (equality ``object_hold``): placed onto the palm."""
    import mujoco

    hold = spec.add_equality(name="object_hold", type=mujoco.mjtEq.mjEQ_WELD,
                             objtype=mujoco.mjtObj.mjOBJ_BODY, name1="object")
    hold.data = np.zeros(12)  # relative pose all zeros: the one at the start (qpos0)
    hold.data[10] = 1.0  # torque scale
