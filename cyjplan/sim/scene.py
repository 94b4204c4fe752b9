r"""The MuJoCo scene of a validation run: the hand on a moving mount, a support, the object.

:func:`build_scene` starts from the hand's generated MJCF (``hand.mjcf_path``, never edited
here) with lights and a backdrop (:func:`cyjplan.render.scene_spec`, for pictures) and adds,
through ``mujoco.MjSpec``:

- **the mount**: a *mocap* body, the stand-in for the UR10 flange, whose pose the simulation
  sets every physics step from the trajectory's wrist path; the palm hangs on it by a stiff
  weld (the palm gets a free joint). A palm that were itself the mocap body would move by
  teleporting with zero velocity, and MuJoCo's friction, a velocity constraint, would then not
  carry the object along (checked: a bottle gripped with 80 N stayed on the table while the
  hand slid up it); welded, the palm has real velocities. The hand's 21 joints, the DIP-PIP
  equality constraints and the 52 tendons are simulated;
- **the actuators**, one per channel on its tendon (:mod:`cyjplan.sim.tendon_actuators`);
- **the object**, a free body (:mod:`cyjplan.sim.object_body`);
- **its support**, the planner's (:mod:`cyjplan.sim.support_geoms`), or for an object put
  on the palm the equality ``object_hold`` until the hand is under it (:func:`release`);
- **the floor**, a plane a post's height below the support's top, under every support: an
  object dropped or knocked off lands there and is reported as dropped.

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

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..exceptions import ModelError
from ..grasp.support import Support, support_of
from ..hand import Hand
from ..objects import GraspObject
from .object_body import add_object, add_object_hold, noisy_pose, object_friction
from .pose import body_pose, pose_to_pos_quat
from .settings import STANDARD_GRAVITY, SimSettings
from .support_geoms import add_floor, add_support
from .tendon_actuators import add_tendon_actuators

__all__ = ["Scene", "SimSettings", "body_pose", "build_scene", "pose_to_pos_quat", "release",
           "set_mocap"]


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
        floor_geom: Geom id of the floor (under every support).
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
    floor_geom: int = -1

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


def set_mocap(scene: Scene, data: Any, wrist: np.ndarray) -> None:
    """Put the mount (the palm) at the wrist pose ``wrist`` (4x4, world) [m]."""
    position, quaternion = pose_to_pos_quat(wrist)
    data.mocap_pos[scene.palm_mocap] = position
    data.mocap_quat[scene.palm_mocap] = quaternion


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
        InvalidInput: ``object_mass`` is not finite and > 0.
        ModelError: MuJoCo cannot compile the scene (the message says why).
    """
    from ..render import scene_spec

    settings = settings or SimSettings()
    spec = scene_spec(hand)
    _set_options(spec, settings)
    _add_mount(spec, settings)
    object_pose = noisy_pose(settings, seed)
    add_object(spec, obj, object_pose, settings, object_mass)
    support = support or support_of(obj)
    has_table = settings.table and support.kind != "hand"
    if has_table:
        add_support(spec, support, object_friction(obj))
    if support.kind == "hand":
        # placed onto the palm: held where it starts until the hand is under it
        add_object_hold(spec)
    add_floor(spec, support, object_friction(obj))
    _set_joint_friction(spec, hand, settings)
    zero = add_tendon_actuators(spec, hand, settings)
    try:
        model = spec.compile()
    except ValueError as e:
        raise ModelError(f"MuJoCo cannot compile the validation scene: {e}") from e
    return _indexed(model, hand, obj, settings, object_pose, zero, has_table)


def _set_options(spec: Any, settings: SimSettings) -> None:
    """Integrator, contact cones, solver, gravity [m/s^2] and the offscreen buffer."""
    import mujoco

    spec.option.timestep = settings.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = settings.impratio
    spec.option.noslip_iterations = settings.noslip_iterations
    spec.option.iterations = settings.solver_iterations
    spec.option.gravity = [0.0, 0.0, -STANDARD_GRAVITY]
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960


def _add_mount(spec: Any, settings: SimSettings) -> None:
    """The mocap body ``mount`` and the weld ``mount_weld`` that hangs the free palm on it."""
    import mujoco

    palm = spec.body("palm")
    palm.add_freejoint(name="palm_free")
    spec.worldbody.add_body(name="mount", mocap=True)
    weld = spec.add_equality(name="mount_weld", type=mujoco.mjtEq.mjEQ_WELD,
                             objtype=mujoco.mjtObj.mjOBJ_BODY, name1="mount", name2="palm")
    weld.data = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    weld.solref = [max(0.004, 2 * settings.timestep), 1.0]
    weld.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]


def _set_joint_friction(spec: Any, hand: Hand, settings: SimSettings) -> None:
    """Dry friction [N m] of the hand's joints (module docstring)."""
    for joint in spec.joints:
        if joint.name in hand.joint_names:
            lateral = joint.name.endswith("_mcp_abd") or joint.name == "thumb_cmc_rot"
            joint.frictionloss = settings.lateral_friction if lateral else settings.joint_friction
            # MuJoCo's dry friction is a soft constraint that creeps under a steady load (with
            # its default impedance 0.9: 5 deg in 3 s at the thumb's CMC); impedance 0.999
            # and a two-step time constant bring the creep to about 0.02 deg/s
            joint.solref_friction = [2 * settings.timestep, 1.0]
            joint.solimp_friction = [0.999, 0.999, 0.001, 0.5, 2.0]


def _indexed(model: Any, hand: Hand, obj: GraspObject, settings: SimSettings,
             object_pose: np.ndarray, zero: np.ndarray, has_table: bool) -> Scene:
    """The :class:`Scene` of a compiled model: the ids and addresses a run needs."""
    names = hand.joint_names
    joint_ids = [model.joint(name).id for name in names]
    actuators = np.array([model.actuator(c.name).id for c in hand.channels])
    tendons = np.array([model.tendon(c.name).id for c in hand.channels])
    motor = np.array([c.kind == "motor" for c in hand.channels])
    object_body = model.body("object").id
    geom_body = np.asarray(model.geom_bodyid)
    object_geoms = np.flatnonzero(geom_body == object_body)
    world = 0
    hand_geoms = np.flatnonzero((geom_body != object_body) & (geom_body != world))
    limits = np.array([c.max_tension for c in hand.channels])
    for array in (object_pose, actuators, tendons, motor, hand_geoms, object_geoms, zero,
                  limits):
        array.flags.writeable = False
    return Scene(
        model=model, hand=hand, obj=obj, settings=settings, object_pose=object_pose,
        joint_qpos=np.array(model.jnt_qposadr[joint_ids]),
        joint_dof=np.array(model.jnt_dofadr[joint_ids]),
        object_qpos=int(model.jnt_qposadr[model.joint("object_free").id]),
        object_body=object_body,
        palm_body=model.body("palm").id,
        palm_mocap=int(model.body_mocapid[model.body("mount").id]),
        palm_qpos=int(model.jnt_qposadr[model.joint("palm_free").id]),
        actuators=actuators, tendons=tendons, motor=motor, zero_lengths=zero, limits=limits,
        hand_geoms=hand_geoms, object_geoms=object_geoms,
        table_geom=model.geom("table").id if has_table else -1,
        floor_geom=model.geom("floor").id,
    )
