"""The grasp checks' fast paths give the same numbers as the plain computations they replace."""

import math

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.evaluation import HOPELESS, _masses_until_hopeless
from cyjplan.grasp.hand_load import hand_load
from cyjplan.grasp.holding import ContactSet, Statics, holding_masses
from cyjplan.grasp.sma_reach import (
    PATH_SAMPLES,
    STALL_TOLERANCE,
    SmaShortfall,
    sma_shortfalls,
    wire_pulls,
)
from cyjplan.grasp.verify import deepest_penetration, penetrations
from cyjplan.objects import load
from cyjplan.tendons.held import held_friction
from cyjplan.tendons.reach import sma_coordinates
from cyjplan.tendons.weight import gravity_torques


def _shortfalls_per_posture(hand, q, wrist, tolerance=STALL_TOLERANCE):
    """sma_shortfalls written as one posture and one coordinate at a time (its definition)."""
    moving = np.flatnonzero(sma_coordinates(hand) & (np.abs(q) > tolerance))
    pulls, friction, out = wire_pulls(hand, q), held_friction(hand.actuation), {}
    for t in np.linspace(0.0, 1.0, PATH_SAMPLES):
        at = t * q
        arms = np.asarray(hand.moment_arms(at))
        spring = hand.coupling_matrix.T @ hand.tendons.spring_torques(hand.joint_angles(at))
        weight = gravity_torques(hand, at, wrist)
        for i in moving:
            side = math.copysign(1.0, q[i])
            on_way = side * (q[i] - at[i]) > tolerance
            if i in out or not (on_way or t == 1.0):
                continue
            wires = pulls * np.maximum(-side * arms[:, i], 0.0)
            torque = float(np.sum(wires)) + side * float(spring[i])
            load = side * float(weight[i])
            if (torque < friction[i] + load) if on_way else (torque + friction[i] < load):
                names = tuple((hand.channels[j].name, float(pulls[j]))
                              for j in np.flatnonzero(wires > 0.0))
                out[int(i)] = SmaShortfall(hand.q_names[i], float(q[i]),
                                           float(at[i]) if on_way else float(q[i]), torque,
                                           float(friction[i]), load, names)
    return tuple(out[i] for i in sorted(out))


def test_sma_shortfalls_equal_the_posture_by_posture_definition_bit_for_bit(hand):
    rng = np.random.default_rng(7)
    found = 0
    for k in range(40):
        q = rng.uniform(hand.lower, hand.upper) * rng.uniform(0.1, 1.0)
        wrist = np.eye(4)
        if k % 2:
            wrist[:3, :3] = pin.rpy.rpyToMatrix(*rng.uniform(-math.pi, math.pi, 3))
        fast, plain = sma_shortfalls(hand, q, wrist), _shortfalls_per_posture(hand, q, wrist)
        assert fast == plain  # dataclass equality: every float equal
        found += len(fast)
    assert found > 10  # the draw exercises stalls and holds, not only empty answers


def _reference_load(hand, pose, positions, links, W, scale):
    """Statics' hand load as it was written: one primitive at a time."""
    per_contact = len(W) // max(len(links), 1)
    out = np.zeros((hand.nv, len(W)))
    for i, link in enumerate(links):
        if link == "palm":
            continue
        joint = hand.model.frames[hand.frame_id(link)].parentJoint
        point = pose.act(positions[i])
        J = pin.getJointJacobian(hand.model, hand.data, joint, pin.LOCAL_WORLD_ALIGNED)
        J_lin = J[:3] - pin.skew(point - hand.data.oMi[joint].translation) @ J[3:]
        for k in range(i * per_contact, (i + 1) * per_contact):
            force = W[k, :3]
            spin = W[k, 3:] * scale - np.cross(positions[i], force)
            out[:, k] = J_lin.T @ (pose.rotation @ force) + J[3:].T @ (pose.rotation @ spin)
    return out


@pytest.fixture
def contact_case(hand):
    rng = np.random.default_rng(3)
    q = rng.uniform(hand.lower, hand.upper) * 0.5
    pose = pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.2, 0.5), np.array([0.01, -0.02, 0.05]))
    links = ("index_distal", "thumb_distal", "palm", "middle_middle")
    positions = rng.normal(scale=0.02, size=(len(links), 3))
    W = rng.normal(size=(len(links) * 10, 6))
    pin.computeJointJacobians(hand.model, hand.data, q)
    pin.updateFramePlacements(hand.model, hand.data)
    return q, pose, positions, links, W


def test_hand_load_equals_the_primitive_by_primitive_loop_bit_for_bit(hand, contact_case):
    q, pose, positions, links, W = contact_case
    fast = hand_load(hand, pose, positions, links, W, 0.05)
    assert np.array_equal(fast, _reference_load(hand, pose, positions, links, W, 0.05))
    assert np.all(fast[:, 20:30] == 0.0)  # the palm's primitives load no joint


def test_hand_load_is_the_virtual_work_of_the_primitive_wrench(hand, contact_case):
    """tau . dq = f . dp + m . dtheta for a contact fixed to its link (finite differences)."""
    q, pose, positions, links, W = contact_case
    scale = 0.05
    loads = hand_load(hand, pose, positions, links, W, scale)
    i, k = 0, 3  # index_distal's fourth primitive
    point = pose.act(positions[i])  # palm frame
    fk = hand.frame_placement(q, links[i])
    local = fk.actInv(point)
    force = pose.rotation @ W[k, :3]
    # the primitive's torque is about the object frame's origin: at the contact, less p x f
    moment = pose.rotation @ (W[k, 3:] * scale - np.cross(positions[i], W[k, :3]))
    h = 1e-6
    for j in range(hand.nv):
        dq = np.zeros(hand.nv)
        dq[j] = h
        ahead, behind = hand.frame_placement(q + dq, links[i]), hand.frame_placement(q - dq,
                                                                                   links[i])
        dp = (ahead.act(local) - behind.act(local)) / (2 * h)
        dtheta = pin.log3(ahead.rotation @ behind.rotation.T) / (2 * h)
        assert loads[j, k] == pytest.approx(force @ dp + moment @ dtheta, abs=1e-6)


@pytest.mark.parametrize("name", ["cylinder_thick", "mug"])
def test_deepest_penetration_is_the_deepest_of_penetrations(hand, name):
    obj = load(name)
    rng = np.random.default_rng(11)
    q = hand.neutral()
    q[:] = np.clip(0.6 * hand.upper, hand.lower, hand.upper)
    fk = hand.fk(q)
    deep = 0
    for _ in range(12):
        center = fk[rng.choice(["index_distal", "thumb_distal", "middle_proximal"])].translation
        pose = pin.SE3(pin.rpy.rpyToMatrix(*rng.uniform(-math.pi, math.pi, 3)),
                       center + rng.normal(scale=0.02, size=3))
        depths = penetrations(hand, q, obj, pose)
        assert deepest_penetration(hand, q, obj, pose) == max(depths.values())
        deep += max(depths.values()) > 1e-3
    assert deep > 2  # the draw has poses that penetrate


def test_masses_stop_at_the_first_hopeless_direction_and_agree_otherwise(hand):
    rng = np.random.default_rng(5)
    q = np.clip(0.5 * hand.upper, hand.lower, hand.upper)
    pose = pin.SE3(np.eye(3), np.array([0.0, -0.03, 0.07]))
    contacts = ContactSet(rng.normal(scale=0.02, size=(3, 3)),
                          np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 0, 1.0]]),
                          ("index_distal", "thumb_distal", "palm"))
    statics = Statics(hand, q, pose, contacts, 0.5, 0.05)
    directions = ((0.0, 0.0, -1.0), (1.0, 0.0, 0.0), (0.0, -1.0, 0.0))
    for mass in (1e-3, 0.05, 5.0):
        every = holding_masses(hand, statics, mass, directions)
        assert _masses_until_hopeless(hand, statics, mass, directions, False) == every
        stopped = _masses_until_hopeless(hand, statics, mass, directions, True)
        hopeless = any(m < HOPELESS * mass for m in every)
        assert (stopped is None) == hopeless
        if not hopeless:
            assert stopped == every
