r"""The MuJoCo scene of a validation run: the hand on a moving mount, a table, the object.

:func:`build_scene` starts from the hand's generated MJCF (``hand.mjcf_path``, never edited
here) and adds, through ``mujoco.MjSpec``:

- **the mount**: a *mocap* body, the stand-in for the UR10 flange, whose pose the simulation
  sets every physics step from the trajectory's wrist path; the palm hangs on it by a stiff
  weld (the palm gets a free joint). A palm that were itself the mocap body would move by
  teleporting with zero velocity, and MuJoCo's friction, a velocity constraint, would then not
  carry the object along (checked: a bottle gripped with 80 N stayed on the table while the
  hand slid up it); welded, the palm has real velocities. The hand's 21 joints, the DIP-PIP
  equality constraints and the 52 tendons are simulated;
- **the actuators** (one per channel, named as the channel, acting on the channel's spatial
  tendon; tendons only pull, so every force range is :math:`[-T_{max}, 0]`, MuJoCo's sign for
  a tension pulling the tendon shorter):

  - a *motor* channel is a ``general`` actuator with ``dyntype="integrator"``: its activation
    :math:`s` is the length setpoint of the tendon at the lead-screw nut, integrating the
    control :math:`\dot s = u` with :math:`u \in \{-v, 0, +v\}` (forward shortens the tendon,
    :math:`v` = 1.17 mm/s), clamped to the 20 mm stroke; the affine servo
    :math:`f = k_m (s - L) - b \dot L` clipped to :math:`[-T_{max}, 0]` is the stiffness of the
    tendon and the nut (a stopped motor is self-locking: :math:`u = 0` holds :math:`s`);
  - an *SMA* channel is a ``general`` actuator without dynamics whose control is the natural
    length :math:`\ell` of the module's tendon, set every control step from the thermal model
    (:mod:`cyjplan.actuators.sma`, :mod:`cyjplan.sim.actuation`): the same affine law, with
    :math:`T_{max} = F_{max} (1 - \xi)` written into the model's force range each step, so a
    cold module (martensite, :math:`\xi = 1`) pulls with nothing: slack;
- **the object**: a free body with the catalog mass, inertia (about its centre of mass, its
  frame's origin) and friction; its collision geometry is a sphere or a cylinder when the
  mesh is one (:func:`object_primitive`: exact, and several times faster), else the planner's
  convex parts (:func:`cyjplan.grasp.object_parts.convex_parts`: MuJoCo collides meshes as
  their convex hulls, so a mug handle or a disc's hole needs the parts); the object's geoms
  have contact priority, so a hand-object contact uses the object's friction (the hand's MJCF
  default is 1.0); soft-finger contacts (``condim=4``, torsional friction) in elliptic cones;
- **its support**, the planner's (:func:`cyjplan.grasp.support.support_of`): a table (a box
  whose top is the object's lowest point), a post (with three studs for a ball), a pen cup
  (smooth walls, friction :data:`HOLDER_FRICTION`, whatever the object's), or nothing for an
  object put on the palm (held by the equality ``object_hold`` until the hand is under it,
  :func:`release`);
- lights and a backdrop (:func:`cyjplan.render.scene_spec`), for pictures.

Tendon lengths in MuJoCo equal ``hand.tendon_lengths(q)`` (the tendon model's tests), so the
setpoints below are computed with the tendon model.

**Zero lengths and tendon stiffness** are the schedule compiler's
(:class:`cyjplan.tendons.actuation.Actuation`, one source): a motor's setpoint starts at the
tendon's length at the open hand (the nut fully paid out, motor position 0); an SMA module's
tendon may be at most :math:`\ell_0 - \max(y, 0)` long, :math:`y` the thermal model's stroke
(contraction positive) and :math:`\ell_0` its zero length (the longest length over the joint
ranges for an extensor or a pair, so that a cold module never holds its antagonist back; for a
module working against a return spring, the open hand's length less the spring's stretch, so
that the cold module's end stop holds the open hand). Every actuated tendon stretches as
``hand.actuation.tendon_stiffness`` (35 kN/m).

**Joint friction** [design]: the flexion joints and the thumb's CMC ab/ad (held by two SMA
modules that are both slack when cold) have a dry friction of
:attr:`SimSettings.joint_friction` (0.03 N m), standing for the routing friction the paper
reports (greased holes and tubes) but does not quantify. It is larger than the open hand's own
weight on any of these joints in any orientation (at most 0.023 N m, at the thumb's CMC
ab/ad), so an unpowered hand keeps its shape as the real one does, and much smaller than what
a tendon applies (60 N on a 5-10 mm moment arm: 0.3-0.6 N m). The joints a return spring
holds against an SMA's end stop (the fingers' ab/ad, the thumb's CMC rotation) get only
:attr:`SimSettings.lateral_friction` (0.005 N m): an SMA contracted by a millimetre is only a
few percent austenite and pulls a few newtons, which 0.03 N m on a 5 mm moment arm (6 N)
would block.

Units: [m], [kg], [s], [N]; MuJoCo's quaternions are (w, x, y, z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..actuators.motor import MotorParams
from ..exceptions import InvalidInput, ModelError
from ..grasp.support import HOLDER_WALL, STAND_HEIGHT, STUD_RADIUS, Support, support_of
from ..hand import Hand
from ..objects import GraspObject
from ..tendons.actuation import Actuation
from ..tendons.channels import tendon_stiffness
from ..units import STANDARD_GRAVITY

TABLE_SIZE = (0.6, 0.6, 0.02)
"""Table box size (x, y, thickness) in [m]."""
HOLDER_STAVES = 16  # boxes around a holder's tube
HOLDER_FRICTION = 0.3  # a smooth plastic pen cup: its walls' friction overrides the object's


@dataclass(frozen=True)
class SimSettings:
    """Numbers of a validation run (physics, actuation, test), all SI.

    Attributes:
        timestep: Physics step in [s]. 3 ms: contacts stay within about 0.5 mm (at 4 ms,
            with MuJoCo's contact time constant held at two steps, a bottle's grip sank
            2.4 mm into it; 2 ms costs 1.4x the time for 0.3 mm).
        control_period: Period of the actuation update (SMA thermal step, recording) in [s].
        tendon_stiffness: Axial stiffness of an actuated tendon in [N/m] (the compiler's).
        tendon_damping: Damping of a taut actuated tendon in [N s/m].
        joint_friction: Dry friction of the flexion joints and the thumb's CMC ab/ad in [N m]
            (module docstring).
        lateral_friction: Dry friction of the joints a return spring holds against an SMA
            (the fingers' ab/ad, the thumb's CMC rotation) in [N m].
        impratio: MuJoCo's frictional-to-normal impedance ratio (elliptic cones).
        solver_iterations: Constraint solver iterations per step.
        noslip_iterations: Iterations of MuJoCo's noslip post-solver (0: off). MuJoCo's soft
            contacts let an object held inside its friction cones creep under a steady load
            (a few mm/s: the 40 mm ball slid out of its three-finger pinch in 4 s); the
            noslip pass removes that creep, as Coulomb friction has none.
        table: Whether to put a table under the object.
        settle_time: Time the object rests on the table before the schedule starts, in [s].
        hold_time: Time the lifted object is held (gravity down) before the test, in [s].
        test_time: Time of each of the six gravity directions of the test, in [s] (>= 1).
        max_displacement: Largest object displacement relative to the hand that passes, [m].
        max_rotation: Largest object rotation relative to the hand that passes, in [rad].
        min_lift: Smallest rise of the object with the hand's lift that counts as lifted, [m].
        placement_noise: Standard deviations of the object's starting pose (translation [m],
            rotation [rad]): a real setup never places the object exactly; drawn from
            ``seed``.
        burn_motors: Latch a motor as burned (it stops and holds for good, as the paper's
            motor did) when it is driven while its tension is at the overload limit.
    """

    timestep: float = 0.003
    control_period: float = 0.021
    tendon_stiffness: float = field(default_factory=tendon_stiffness)
    tendon_damping: float = 5.0
    joint_friction: float = 0.03
    lateral_friction: float = 0.005
    impratio: float = 10.0
    solver_iterations: int = 50
    noslip_iterations: int = 10
    table: bool = True
    settle_time: float = 0.3
    hold_time: float = 1.0
    test_time: float = 1.0
    max_displacement: float = 0.02
    max_rotation: float = math.radians(15.0)
    min_lift: float = 0.08
    placement_noise: tuple[float, float] = (0.001, math.radians(1.0))
    burn_motors: bool = True

    def __post_init__(self) -> None:
        positive = ("timestep", "control_period", "tendon_stiffness", "impratio",
                    "max_displacement", "max_rotation")
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise InvalidInput(f"SimSettings.{name} must be finite and > 0, got {value!r}")
        for name in ("tendon_damping", "joint_friction", "lateral_friction", "settle_time",
                     "hold_time", "min_lift"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise InvalidInput(f"SimSettings.{name} must be finite and >= 0, got {value!r}")
        if self.test_time < 1.0:
            raise InvalidInput(
                f"SimSettings.test_time must be >= 1 s (DexGraspNet's test), got {self.test_time}"
            )
        if self.control_period < self.timestep:
            raise InvalidInput("SimSettings.control_period must be >= timestep")
        if self.solver_iterations < 1:
            raise InvalidInput("SimSettings.solver_iterations must be >= 1")
        if len(self.placement_noise) != 2 or min(self.placement_noise) < 0.0:
            raise InvalidInput("SimSettings.placement_noise is (translation [m], rotation [rad])"
                               " with both >= 0")

    @property
    def steps_per_control(self) -> int:
        """Physics steps per control period."""
        return max(1, round(self.control_period / self.timestep))


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled scene and the indices a run needs.

    Attributes:
        model: The ``mujoco.MjModel``.
        hand: The hand.
        obj: The object.
        settings: The settings it was built with.
        object_pose: The object's starting pose in the world (4x4) [m].
        joint_qpos: ``qpos`` address of each of the 21 joints, in ``hand.joint_names`` order.
        joint_dof: ``qvel`` address of each of the 21 joints.
        object_qpos: ``qpos`` address of the object's free joint (position, then quaternion).
        object_body: Body id of the object.
        palm_body: Body id of the palm.
        palm_mocap: Mocap index of the mount the palm is welded to.
        palm_qpos: ``qpos`` address of the palm's free joint.
        actuators: Actuator id of each channel, in ``hand.channels`` order.
        tendons: Tendon id of each channel, in ``hand.channels`` order.
        motor: Whether each channel is a motor channel.
        zero_lengths: Per channel, the tendon length at actuator position 0 [m] (motor
            paid out, SMA cold: the compiler's zero lengths).
        limits: Per channel, the largest tension in [N] (the channel's ``max_tension``).
        hand_geoms: Geom ids of the hand.
        object_geoms: Geom ids of the object.
        table_geom: Geom id of the table top, or -1.
    """

    model: Any
    hand: Hand
    obj: GraspObject
    settings: SimSettings
    object_pose: np.ndarray
    joint_qpos: np.ndarray
    joint_dof: np.ndarray
    object_qpos: int
    object_body: int
    palm_body: int
    palm_mocap: int
    palm_qpos: int
    actuators: np.ndarray
    tendons: np.ndarray
    motor: np.ndarray
    zero_lengths: np.ndarray
    limits: np.ndarray
    hand_geoms: np.ndarray = field(repr=False)
    object_geoms: np.ndarray = field(repr=False)
    table_geom: int = -1

    def new_data(self, q: np.ndarray, wrist: np.ndarray,
                 motor_positions: np.ndarray | None = None) -> Any:
        """A fresh ``mujoco.MjData``: hand at ``q`` [rad], palm at ``wrist`` (4x4), object at rest.

        Actuator setpoints start at their zero lengths less ``motor_positions`` [m] (per
        channel; default 0, the nuts paid out); the SMA modules are cold.
        """
        import mujoco

        data = mujoco.MjData(self.model)
        angles = self.hand.joint_angles(q)
        data.qpos[self.joint_qpos] = angles
        position, quaternion = pose_to_pos_quat(self.object_pose)
        data.qpos[self.object_qpos : self.object_qpos + 3] = position
        data.qpos[self.object_qpos + 3 : self.object_qpos + 7] = quaternion
        set_mocap(self, data, wrist)
        position, quaternion = pose_to_pos_quat(wrist)
        data.qpos[self.palm_qpos : self.palm_qpos + 3] = position
        data.qpos[self.palm_qpos + 3 : self.palm_qpos + 7] = quaternion
        setpoints = np.array(self.zero_lengths)
        if motor_positions is not None:
            setpoints[self.motor] -= np.asarray(motor_positions, dtype=float)[self.motor]
        data.act[self.model.actuator_actadr[self.actuators]] = setpoints
        mujoco.mj_forward(self.model, data)
        return data

    def joint_angles(self, data: Any) -> np.ndarray:
        """The 21 simulated joint angles [rad], ``hand.joint_names`` order."""
        return np.array(data.qpos[self.joint_qpos])

    def tensions(self, data: Any) -> np.ndarray:
        """Tendon tension of every channel [N] (>= 0), ``hand.channels`` order."""
        return -np.array(data.actuator_force[self.actuators])

    def object_in_palm(self, data: Any) -> np.ndarray:
        """The object's pose in the palm frame (4x4) [m]."""
        return np.linalg.inv(body_pose(data, self.palm_body)) @ body_pose(data, self.object_body)


def pose_to_pos_quat(pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and MuJoCo quaternion (w, x, y, z) of a 4x4 pose."""
    import mujoco

    pose = np.asarray(pose, dtype=float)
    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, np.ascontiguousarray(pose[:3, :3]).ravel())
    return pose[:3, 3].copy(), quaternion


def body_pose(data: Any, body: int) -> np.ndarray:
    """A body's pose in the world (4x4) [m]."""
    pose = np.eye(4)
    pose[:3, :3] = np.asarray(data.xmat[body]).reshape(3, 3)
    pose[:3, 3] = data.xpos[body]
    return pose


def set_mocap(scene: Scene, data: Any, wrist: np.ndarray) -> None:
    """Put the mount (the palm) at the wrist pose ``wrist`` (4x4, world) [m]."""
    position, quaternion = pose_to_pos_quat(wrist)
    data.mocap_pos[scene.palm_mocap] = position
    data.mocap_quat[scene.palm_mocap] = quaternion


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


def _noisy_pose(settings: SimSettings, seed: int) -> np.ndarray:
    """The object's starting pose: identity, perturbed by the placement noise."""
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


def _add_support(spec: Any, support: Support, friction: list[float]) -> None:
    """The table, the post (with studs for round objects) or the pen cup: world geoms table*."""
    import mujoco

    color = [0.55, 0.45, 0.35, 1.0]
    if support.kind == "table":
        size = np.array(TABLE_SIZE) / 2
        spec.worldbody.add_geom(
            name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=size.tolist(),
            pos=[0.0, 0.0, support.top - size[2]], friction=friction, condim=3, rgba=color)
        return
    if support.kind == "holder":
        ring = support.radius + 0.5 * HOLDER_WALL
        half = 0.5 * support.height
        spec.worldbody.add_geom(
            name="table", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[support.radius + HOLDER_WALL, 0.005, 0], pos=[0.0, 0.0, support.top - 0.005],
            friction=[HOLDER_FRICTION, 0.0, 0.0], condim=3, rgba=color, priority=2)
        for k in range(HOLDER_STAVES):
            angle = 2 * math.pi * k / HOLDER_STAVES
            spec.worldbody.add_geom(
                name=f"table_stave_{k}", type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.5 * HOLDER_WALL, 1.1 * math.pi * ring / HOLDER_STAVES, half],
                pos=[ring * math.cos(angle), ring * math.sin(angle), support.top + half],
                quat=[math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)],
                friction=[HOLDER_FRICTION, 0.0, 0.0], condim=3, rgba=color, priority=2)
        return
    top = support.top
    if support.studs:
        # stud centres where a ball of the object's radius touches them
        for k in range(3):
            angle = 2 * math.pi * k / 3
            spec.worldbody.add_geom(
                name=f"table_stud_{k}", type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[STUD_RADIUS, 0, 0], friction=friction, condim=3, rgba=color,
                pos=[support.radius * math.cos(angle), support.radius * math.sin(angle),
                     top - STUD_RADIUS])
        top -= STUD_RADIUS
    half = 0.5 * STAND_HEIGHT
    spec.worldbody.add_geom(
        name="table", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[support.radius, half, 0],
        pos=[0.0, 0.0, top - half], friction=friction, condim=3, rgba=color)


def release(scene: Scene, data: Any) -> None:
    """Let go of an object placed onto the hand (no-op for other supports)."""
    import mujoco

    hold = mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_EQUALITY, "object_hold")
    if hold >= 0:
        data.eq_active[hold] = 0


def build_scene(
    hand: Hand,
    obj: GraspObject,
    settings: SimSettings | None = None,
    seed: int = 0,
    object_mass: float | None = None,
    support: Support | None = None,
) -> Scene:
    """Build the scene (module docstring) with the object at the world origin (its frame).

    Args:
        hand: The hand (coupled model).
        obj: The object; its frame at the world origin, perturbed by
            ``settings.placement_noise`` drawn from ``seed`` (the object frame is the frame of
            the motion's wrist path: z up).
        settings: Physics and actuation numbers.
        seed: Seed of the placement noise.
        object_mass: Simulate the object with this mass [kg] instead of ``obj.mass`` (its
            inertia scaled alike: the same shape, denser), e.g. to test a grasp's load limit.
        support: What the object rests on (default :func:`cyjplan.grasp.support.support_of`
            the object: a table, or a post for thin objects); ``"hand"`` holds the object
            where it starts (equality ``object_hold``) until :func:`release` lets it go.

    Returns:
        The compiled :class:`Scene`.

    Raises:
        ModelError: MuJoCo cannot compile the scene (the message says why).
    """
    import mujoco

    from ..render import scene_spec

    settings = settings or SimSettings()
    spec = scene_spec(hand)
    spec.option.timestep = settings.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = settings.impratio
    spec.option.noslip_iterations = settings.noslip_iterations
    spec.option.iterations = settings.solver_iterations
    spec.option.gravity = [0.0, 0.0, -STANDARD_GRAVITY]
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960

    palm = spec.body("palm")
    palm.add_freejoint(name="palm_free")
    spec.worldbody.add_body(name="mount", mocap=True)
    weld = spec.add_equality(name="mount_weld", type=mujoco.mjtEq.mjEQ_WELD,
                             objtype=mujoco.mjtObj.mjOBJ_BODY, name1="mount", name2="palm")
    weld.data = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    weld.solref = [max(0.004, 2 * settings.timestep), 1.0]
    weld.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]

    object_pose = _noisy_pose(settings, seed)
    position, quaternion = pose_to_pos_quat(object_pose)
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
    friction = [obj.friction, 0.002, 0.0001]
    contact = {
        "density": 0.0, "friction": friction, "condim": 4, "priority": 1,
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
    else:
        for index, points in enumerate(object_collision_parts(obj)):
            spec.add_mesh(name=f"object_part_{index}", uservert=points.ravel().tolist())
            body.add_geom(name=f"object_part_{index}", type=mujoco.mjtGeom.mjGEOM_MESH,
                          meshname=f"object_part_{index}", **contact)
    support = support or support_of(obj)
    has_table = settings.table and support.kind != "hand"
    if has_table:
        _add_support(spec, support, friction)
    if support.kind == "hand":
        # placed onto the palm: held where it starts until the hand is under it
        hold = spec.add_equality(name="object_hold", type=mujoco.mjtEq.mjEQ_WELD,
                                 objtype=mujoco.mjtObj.mjOBJ_BODY, name1="object")
        hold.data = np.zeros(12)  # relative pose all zeros: the one at the start (qpos0)
        hold.data[10] = 1.0  # torque scale

    for joint in spec.joints:
        if joint.name in hand.joint_names:
            lateral = joint.name.endswith("_mcp_abd") or joint.name == "thumb_cmc_rot"
            joint.frictionloss = settings.lateral_friction if lateral else settings.joint_friction
            # MuJoCo's dry friction is a soft constraint that creeps under a steady load (with
            # its default impedance 0.9: 5 deg in 3 s at the thumb's CMC); impedance 0.999
            # and a two-step time constant bring the creep to about 0.02 deg/s
            joint.solref_friction = [2 * settings.timestep, 1.0]
            joint.solimp_friction = [0.999, 0.999, 0.001, 0.5, 2.0]

    motor_params = MotorParams()
    zero = np.array(Actuation(hand, tendon_stiffness=settings.tendon_stiffness).zero_length)
    k, kv = settings.tendon_stiffness, settings.tendon_damping
    for index, channel in enumerate(hand.channels):
        actuator = spec.add_actuator(name=channel.name, target=channel.name)
        actuator.trntype = mujoco.mjtTrn.mjTRN_TENDON
        actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        actuator.forcerange = [-channel.max_tension, 0.0]
        if channel.kind == "motor":
            actuator.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
            actuator.actlimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.actrange = [zero[index] - channel.stroke, zero[index]]
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            actuator.ctrlrange = [-motor_params.speed, motor_params.speed]
        else:
            actuator.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
            # the actuation writes -F_max (1 - xi) into the lower bound every control step
        gain = np.zeros(10)
        gain[0] = k
        bias = np.zeros(10)
        bias[1], bias[2] = -k, -kv
        actuator.gainprm = gain
        actuator.biasprm = bias
    try:
        model = spec.compile()
    except ValueError as e:
        raise ModelError(f"MuJoCo cannot compile the validation scene: {e}") from e

    names = hand.joint_names
    joint_ids = [model.joint(name).id for name in names]
    actuators = np.array([model.actuator(c.name).id for c in hand.channels])
    tendons = np.array([model.tendon(c.name).id for c in hand.channels])
    motor = np.array([c.kind == "motor" for c in hand.channels])
    object_body = model.body("object").id
    palm_body = model.body("palm").id
    geom_body = np.asarray(model.geom_bodyid)
    object_geoms = np.flatnonzero(geom_body == object_body)
    world = 0
    hand_geoms = np.flatnonzero((geom_body != object_body) & (geom_body != world))
    table = model.geom("table").id if has_table else -1
    mount = model.body("mount").id
    for array in (object_pose, actuators, tendons, motor, hand_geoms, object_geoms):
        array.flags.writeable = False
    limits = np.array([c.max_tension for c in hand.channels])
    zero.flags.writeable = False
    limits.flags.writeable = False
    return Scene(
        model=model,
        hand=hand,
        obj=obj,
        settings=settings,
        object_pose=object_pose,
        joint_qpos=np.array(model.jnt_qposadr[joint_ids]),
        joint_dof=np.array(model.jnt_dofadr[joint_ids]),
        object_qpos=int(model.jnt_qposadr[model.joint("object_free").id]),
        object_body=object_body,
        palm_body=palm_body,
        palm_mocap=int(model.body_mocapid[mount]),
        palm_qpos=int(model.jnt_qposadr[model.joint("palm_free").id]),
        actuators=actuators,
        tendons=tendons,
        motor=motor,
        zero_lengths=zero,
        limits=limits,
        hand_geoms=hand_geoms,
        object_geoms=object_geoms,
        table_geom=table,
    )
