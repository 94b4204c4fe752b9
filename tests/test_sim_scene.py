"""The validation scene: tendons, actuators, object, mount (MuJoCo, no planning)."""

import math

import mujoco
import numpy as np
import pytest

import cyjplan
from cyjplan.exceptions import InvalidInput
from cyjplan.objects import load
from cyjplan.sim import SimSettings, build_scene
from cyjplan.sim.scene import body_pose


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


@pytest.fixture(scope="module")
def scene(hand):
    return build_scene(hand, load("sphere_40mm"))


def test_tendon_lengths_are_the_tendon_model(hand, scene):
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(hand.lower, hand.upper)
        data = scene.new_data(q, np.eye(4))
        assert np.allclose(data.ten_length[scene.tendons], hand.tendon_lengths(q), atol=1e-9)
        assert np.allclose(scene.joint_angles(data), hand.joint_angles(q))


def test_actuators_match_the_hardware(hand, scene):
    model = scene.model
    zero = hand.actuation.zero_length
    assert np.allclose(scene.zero_lengths, zero)
    speed = cyjplan.actuators.MotorParams().speed
    for i, channel in enumerate(hand.channels):
        a = scene.actuators[i]
        assert model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_TENDON
        assert model.actuator_trnid[a, 0] == scene.tendons[i]
        assert model.actuator_dyntype[a] == mujoco.mjtDyn.mjDYN_INTEGRATOR
        # f = k (s - L) - b dL/dt: a position servo on the tendon length, pulling only
        assert model.actuator_gainprm[a, 0] == pytest.approx(hand.actuation.tendon_stiffness)
        assert model.actuator_biasprm[a, 1] == pytest.approx(-hand.actuation.tendon_stiffness)
        assert model.actuator_forcerange[a, 1] == 0.0
        assert model.actuator_forcerange[a, 0] == pytest.approx(-channel.max_tension)
        if channel.kind == "motor":
            assert np.allclose(model.actuator_ctrlrange[a], [-speed, speed])
            assert np.allclose(model.actuator_actrange[a],
                               [zero[i] - channel.stroke, zero[i]])


def test_object_mass_inertia_friction(scene):
    model, obj = scene.model, scene.obj
    body = scene.object_body
    assert model.body_mass[body] == pytest.approx(obj.mass)
    principal = np.sort(np.linalg.eigvalsh(obj.inertia))
    assert np.allclose(np.sort(model.body_inertia[body]), principal, rtol=1e-6)
    for g in scene.object_geoms:
        assert model.geom_friction[g, 0] == pytest.approx(obj.friction)
        assert model.geom_priority[g] > model.geom_priority[scene.hand_geoms].max()


def test_heavier_object_scales_inertia(hand):
    obj = load("sphere_40mm")
    scene = build_scene(hand, obj, object_mass=10 * obj.mass)
    assert scene.model.body_mass[scene.object_body] == pytest.approx(10 * obj.mass)
    assert np.allclose(np.sort(scene.model.body_inertia[scene.object_body]),
                       10 * np.sort(np.linalg.eigvalsh(obj.inertia)), rtol=1e-6)
    with pytest.raises(InvalidInput):
        build_scene(hand, obj, object_mass=-1.0)


def test_object_rests_on_the_table_and_the_mount_holds_the_palm(hand):
    scene = build_scene(hand, load("small_box"))
    wrist = np.eye(4)
    wrist[:3, 3] = [-0.15, 0.0, 0.1]  # away from the ball
    data = scene.new_data(hand.neutral(), wrist)
    start = body_pose(data, scene.object_body)
    mujoco.mj_step(scene.model, data, 200)
    moved = body_pose(data, scene.object_body)
    assert np.linalg.norm(moved[:3, 3] - start[:3, 3]) < 1e-3
    palm = body_pose(data, scene.palm_body)
    assert np.linalg.norm(palm[:3, 3] - wrist[:3, 3]) < 1e-3


def test_unpowered_hand_keeps_its_shape(hand, scene):
    """Joint friction holds the open hand against its own weight, palm in any orientation.

    Only the flexion joints and the thumb's CMC ab/ad: the finger ab/ad joints, held by their
    return springs and a light friction, sag towards their SMA's side by up to ~8 deg.
    """
    for axis in range(3):
        wrist = np.eye(4)
        angle = math.pi / 2
        c, s = math.cos(angle), math.sin(angle)
        rotation = np.eye(3)
        i, j = [(1, 2), (0, 2), (0, 1)][axis]
        rotation[i, i], rotation[i, j], rotation[j, i], rotation[j, j] = c, -s, s, c
        wrist[:3, :3] = rotation
        wrist[:3, 3] = [-0.2, 0.0, 0.15]
        data = scene.new_data(hand.neutral(), wrist)
        mujoco.mj_step(scene.model, data, 1000)  # 3 s
        held = [i for i, n in enumerate(hand.joint_names)
                if not n.endswith("_mcp_abd") and n != "thumb_cmc_rot"]
        assert np.abs(scene.joint_angles(data)[held]).max() < math.radians(1.0)


def test_settings_are_checked():
    with pytest.raises(InvalidInput):
        SimSettings(test_time=0.5)
    with pytest.raises(InvalidInput):
        SimSettings(timestep=-1.0)


@pytest.mark.parametrize(("name", "kind"), [
    ("tennis_ball", "sphere"), ("marble_15mm", "sphere"), ("cylinder_thin", "cylinder"),
    ("small_box", None), ("cd_disk", None), ("credit_card", None), ("bottle_550ml", None),
])
def test_primitive_objects_collide_as_primitives(name, kind):
    from cyjplan.sim.object_body import object_primitive

    obj = load(name)
    found = object_primitive(obj)
    assert (found[0] if found else None) == kind
    if kind == "sphere":
        assert found[1][0] == pytest.approx(obj.extents[0] / 2, rel=1e-3)
    if kind == "cylinder":
        assert found[1] == pytest.approx([obj.extents[0] / 2, obj.extents[2] / 2], rel=1e-3)
