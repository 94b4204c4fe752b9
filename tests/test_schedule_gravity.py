"""The digits' weight and the SMA tendon's tension law in the compiler's executed path."""

import math

import numpy as np
import pytest

from cyjplan.exceptions import InvalidInput
from cyjplan.motion import Plan
from cyjplan.schedule import compile_schedule, reconstruct
from cyjplan.schedule.gravity import gravity_torques

ROT_X90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _mujoco_bias(hand, q, rotation):
    """MuJoCo's ``qfrc_bias`` at rest on the hand's coordinates [N m] (the sim's scene)."""
    import mujoco

    from cyjplan.grasp.support import support_of
    from cyjplan.objects import load
    from cyjplan.sim.scene_cache import scene_for
    from cyjplan.sim.settings import SimSettings

    obj = load("cylinder_medium")
    scene = scene_for(hand, obj, SimSettings(), 0, None, support_of(obj))
    wrist = np.eye(4)
    wrist[:3, :3] = rotation
    wrist[:3, 3] = [0.0, 0.0, 0.5]  # well above the object: no contact
    data = scene.new_data(q, wrist, np.zeros(len(hand.channels)))
    data.qvel[:] = 0.0
    mujoco.mj_forward(scene.model, data)
    model = scene.model
    bias = [data.qfrc_bias[model.jnt_dofadr[mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_JOINT, name)]] for name in hand.joint_names]
    return np.asarray(hand.coupling_matrix).T @ np.array(bias)


def test_gravity_torques_are_mujocos_weight_on_the_coordinates(hand):
    rng = np.random.default_rng(3)
    q = hand.lower + rng.uniform(0.2, 0.8, hand.nq) * (hand.upper - hand.lower)
    for rotation in (np.eye(3), ROT_X90, ROT_X90.T @ np.diag([1.0, -1.0, -1.0])):
        g = gravity_torques(hand, q, rotation)
        assert np.abs(g).max() > 5e-3  # the abductions carry the digits' weight
        np.testing.assert_allclose(g, _mujoco_bias(hand, q, rotation), atol=1e-6)


def test_gravity_torques_turn_with_the_wrist_and_leave_the_model_alone(hand):
    q = np.clip(hand.neutral() + 0.1, hand.lower, hand.upper)
    gravity = hand.model.gravity.linear.copy()
    # upside down (180 deg about x), the weight pulls every coordinate the other way
    np.testing.assert_allclose(gravity_torques(hand, q, np.diag([1.0, -1.0, -1.0])),
                               -gravity_torques(hand, q), atol=1e-12)
    # linear in the gravity vector: a 4x4 pose's rotation is used, its translation ignored
    pose = np.eye(4)
    pose[:3, :3] = ROT_X90
    pose[:3, 3] = [1.0, 2.0, 3.0]
    half = (np.eye(3) + ROT_X90) / 2.0  # not a rotation: g in the hand's frame averaged
    np.testing.assert_allclose(gravity_torques(hand, q, half),
                               (gravity_torques(hand, q) + gravity_torques(hand, q, pose)) / 2,
                               atol=1e-12)
    np.testing.assert_array_equal(hand.model.gravity.linear, gravity)


def test_gravity_torques_reject_bad_input(hand):
    with pytest.raises(InvalidInput, match="q must be"):
        gravity_torques(hand, np.zeros(3))
    with pytest.raises(InvalidInput, match="rotation"):
        gravity_torques(hand, hand.neutral(), np.eye(2))


def test_an_sma_tendon_holds_the_larger_of_its_stop_and_its_wire(hand):
    """MuJoCo's law: t = max(k (L - l0), min(k (L - l0 + y), F)), never their sum."""
    act = hand.actuation
    solver = act.equilibrium
    k = solver.k
    q = hand.neutral()
    c = [ch.name for ch in hand.channels].index("index_lat_radial")
    j = list(act.sma_index).index(c)
    length = act.table.lengths(q)[c]
    zero = act.zero_length[c]
    over = length - zero
    assert over > 0.0  # the cold module's stop holds the open hand against the spring
    motors = np.zeros(len(act.motor_index))
    for y, force in ((1e-3, 2.0), (1e-3, 0.5 * k * over), (1e-3, 40.0), (2e-5, 40.0)):
        strokes = np.zeros(len(act.sma_index))
        forces = np.zeros(len(act.sma_index))
        strokes[j], forces[j] = y, force
        _, tension = solver.solve(q, q, motors, strokes, forces, bounds=(q, q))
        expected = max(k * over, min(k * (over + y), force))
        assert tension[c] == pytest.approx(expected, rel=1e-9)


def abduction_plan(hand, rotation, height=0.0, degrees=10.0):
    """The index abducting ``degrees`` in 1 s and holding 2 s, the wrist still at
    ``rotation`` (3x3), ``height`` [m] above the world's origin."""
    names = list(hand.q_names)
    q0 = hand.neutral()
    q1 = q0.copy()
    q1[names.index("index_mcp_abd")] += math.radians(degrees)
    wrist = np.eye(4)
    wrist[:3, :3] = rotation
    wrist[2, 3] = height
    return Plan.from_waypoints(hand, [q0, q1, q1], times=[0.0, 1.0, 3.0],
                               wrist=np.array([wrist] * 3))


@pytest.fixture(scope="module")
def abduction(hand):
    """The index abducting 10 deg, with the hand on its side: the weight against it."""
    a = list(hand.q_names).index("index_mcp_abd")
    return a, compile_schedule(hand, abduction_plan(hand, ROT_X90))


def test_the_weight_keeps_a_weakly_pulled_abduction_where_it_was(hand, abduction):
    a, schedule = abduction
    start = schedule.plan.q[0][a]
    light = reconstruct(hand, schedule, collisions=False, friction=True)
    heavy = reconstruct(hand, schedule, collisions=False, friction=True, gravity=True)
    assert math.degrees(light.final[a] - start) > 8.0  # friction alone: it abducts
    assert heavy.final[a] <= start + 1e-6  # with its weight: the wire cannot lift it


def test_sma_stalls_name_the_abduction_its_weight_holds_back(hand, abduction):
    from cyjplan.schedule.stalls import STALL_TOLERANCE, sma_stalls

    a, schedule = abduction
    stalls = {s.coordinate: s for s in sma_stalls(hand, schedule)}
    # the weight holds each listed coordinate back from its plan (on its side, the ring
    # sags too: its return spring is weaker than the finger's weight)
    assert all(s.weight * (s.planned - s.predicted) > 0.0 for s in stalls.values())
    stall = stalls["index_mcp_abd"]
    assert stall.planned == pytest.approx(schedule.plan.q[-1][a])
    assert abs(stall.predicted - stall.planned) > STALL_TOLERANCE
    assert stall.weight > 0.01  # on its side the finger's weight holds it back
    assert [name for name, _ in stall.pulls] == ["index_lat_radial"]
    assert "index_mcp_abd planned 10.0 deg" in str(stall)
    # upside down the weight no longer opposes the abduction: nothing stalls
    upside_down = abduction_plan(hand, np.diag([1.0, -1.0, -1.0]))
    assert sma_stalls(hand, compile_schedule(hand, upside_down)) == ()
    with pytest.raises(InvalidInput, match="tolerance"):
        sma_stalls(hand, schedule, tolerance=0.0)
