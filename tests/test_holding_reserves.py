"""The holding programs against closed forms: two opposed frictional contacts, one of them on a
one-joint link pulled by one tendon, the other on the palm; then the reserves (the joints' dry
friction, the stops a joint reaches under load) and what the real hand's statics take from them.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.holding import (
    STOP_REACH,
    ContactSet,
    Statics,
    direction_masses,
    holding_allocation,
    holding_masses,
)
from cyjplan.grasp.quality import STANDARD_GRAVITY, contact_wrenches
from cyjplan.hand import load_hand
from cyjplan.tendons.held import held_friction

MU, GAP, SCALE = 0.5, 0.02, 0.05  # friction, half the distance between the contacts [m], [m]
ARM, LEVER, LIMIT = 0.008, 0.04, 20.0  # tendon moment arm [m], contact lever [m], limit [N]
DOWN = [(0.0, 0.0, -1.0)]


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def _pinch(friction: float = 0.0, stop: float = 0.0) -> tuple[Statics, ContactSet]:
    """The object squeezed along x between the palm (at +x) and a link (at -x).

    The link turns about one joint: a unit normal force on it loads the joint with
    ``LEVER`` [N m / N]; one tendon of moment arm ``ARM`` and limit ``LIMIT`` pulls it back
    (no spring). ``friction`` [N m]: the joint's dry friction; ``stop``: +1 a stop resisting
    the contact's push, -1 one on the other side (none at 0).
    """
    positions = np.array([[GAP, 0.0, 0.0], [-GAP, 0.0, 0.0]])
    normals = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    contacts = ContactSet(positions, normals, ("palm", "link"))
    W = contact_wrenches(positions, normals, MU, torque_scale=SCALE, soft=True)
    per = len(W) // 2
    s = object.__new__(Statics)
    s.scale, s.mu, s.q, s.normals, s.W = SCALE, MU, np.zeros(1), normals, W.T
    s.hand_load = np.concatenate([np.zeros(per), np.full(per, LEVER)])[None, :]
    s.R = np.array([[-ARM]])  # R^T t = -ARM t: the tendon turns the joint against the push
    s.spring = np.zeros(1)
    s.stops = np.array([[stop]]) if stop else np.zeros((1, 0))
    s.on_stop = np.zeros(s.stops.shape[1], dtype=bool)  # reached under load only
    s.friction = np.array([friction])
    s.t_max, s.t_min = np.array([LIMIT]), np.zeros(1)
    s.n_lambda, s.n_tensions, s.n_stops = len(W), 1, s.stops.shape[1]
    return s, contacts


ONE_JOINT = SimpleNamespace(nv=1)


def _mass(statics: Statics, contacts: ContactSet) -> float:
    return direction_masses(ONE_JOINT, np.zeros(1), pin.SE3.Identity(), contacts, MU, SCALE,
                            DOWN, statics)[0]


def test_two_opposed_contacts_hold_twice_the_friction_of_the_squeeze_the_tendon_gives():
    # the tendon's limit squeezes N = LIMIT ARM / LEVER; each contact's friction carries mu N
    squeeze = LIMIT * ARM / LEVER
    assert _mass(*_pinch()) == pytest.approx(2.0 * MU * squeeze / STANDARD_GRAVITY, rel=1e-6)


def test_dry_friction_adds_its_torque_to_the_tendons():
    friction = 0.03
    squeeze = (LIMIT * ARM + friction) / LEVER
    assert _mass(*_pinch(friction)) == pytest.approx(2.0 * MU * squeeze / STANDARD_GRAVITY,
                                                     rel=1e-6)


def test_a_stop_holds_only_a_push_towards_it():
    assert _mass(*_pinch(stop=1.0)) == pytest.approx(50.0)  # the stop takes any push: LP cap
    assert _mass(*_pinch(stop=-1.0)) == pytest.approx(_mass(*_pinch()), rel=1e-6)


def test_the_tensions_count_on_the_reserves_only_where_the_tendon_cannot_hold():
    friction = 0.03
    s, contacts = _pinch(friction)
    tendon_only = 2.0 * MU * LIMIT * ARM / LEVER / STANDARD_GRAVITY
    for mass in (0.5 * tendon_only, 1.1 * tendon_only):  # reach with friction: 1.19
        allocation = holding_allocation(ONE_JOINT, np.zeros(1), pin.SE3.Identity(), contacts,
                                        MU, SCALE, mass, DOWN, statics=s)
        assert allocation.all_feasible
        squeeze = mass * STANDARD_GRAVITY / (2.0 * MU)  # the least squeeze that holds
        # within the tendon's reach: all of the squeeze on the tendon, none on the friction;
        # beyond it: the friction takes its full share, the tendon the rest
        expected = squeeze * LEVER / ARM if mass < tendon_only else (
            squeeze * LEVER - friction) / ARM
        assert allocation.tensions[0, 0] == pytest.approx(expected, rel=1e-3)
    beyond = 2.0 * MU * (LIMIT * ARM + friction) / LEVER / STANDARD_GRAVITY
    allocation = holding_allocation(ONE_JOINT, np.zeros(1), pin.SE3.Identity(), contacts, MU,
                                    SCALE, 1.01 * beyond, DOWN, statics=s)
    assert not allocation.all_feasible


def test_the_reserves_count_in_a_grasps_masses_only_where_the_tendons_fall_short():
    friction = 0.03
    s, contacts = _pinch(friction)
    own = 2.0 * MU * LIMIT * ARM / LEVER / STANDARD_GRAVITY
    with_reserves = 2.0 * MU * (LIMIT * ARM + friction) / LEVER / STANDARD_GRAVITY
    assert direction_masses(ONE_JOINT, np.zeros(1), pin.SE3.Identity(), contacts, MU, SCALE,
                            DOWN, s, reserves=False)[0] == pytest.approx(own, rel=1e-6)
    for needed, expected in ((0.9 * own, own), (1.1 * own, with_reserves)):
        held = holding_masses(ONE_JOINT, s, needed, DOWN)
        assert held[0] == pytest.approx(expected, rel=1e-6)


def test_palm_contacts_load_no_tendon_and_finger_contacts_do(hand):
    q = hand.neutral()
    pin.framesForwardKinematics(hand.model, hand.data, q)
    tip = hand.data.oMf[hand.frame_id("index_distal")].translation
    palm = hand.data.oMf[hand.frame_id("palm")].translation
    contacts = ContactSet(np.array([palm, tip]), np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]),
                          ("palm", "index_distal"))
    s = Statics(hand, q, pin.SE3.Identity(), contacts, 0.5, SCALE, 0.0)
    per = s.n_lambda // 2
    assert np.all(s.hand_load[:, :per] == 0.0)
    index = [j for j, name in enumerate(hand.q_names) if name.startswith("index_")]
    others = [j for j in range(hand.nv) if j not in index]
    assert np.abs(s.hand_load[index, per:]).max() > 1e-3  # [N m per N]: a lever of mm
    assert np.all(s.hand_load[others, per:] == 0.0)


def test_the_hold_counts_the_simulators_joint_friction(hand):
    from cyjplan.schedule.friction import coordinate_friction
    from cyjplan.sim.settings import SimSettings

    friction = held_friction(hand.actuation)
    assert friction == pytest.approx(coordinate_friction(hand))
    settings = SimSettings()
    E = np.abs(np.asarray(hand.coupling_matrix))
    for j, name in enumerate(hand.q_names):
        joints = [hand.joint_names[i] for i in np.flatnonzero(E[:, j])]
        lateral = name.endswith("_mcp_abd") or name == "thumb_cmc_rot"
        per_joint = settings.lateral_friction if lateral else settings.joint_friction
        assert friction[j] == pytest.approx(per_joint * E[:, j].sum()), joints


def test_a_joint_within_the_reach_of_its_stop_gets_one_resting_on_it_is_marked(hand):
    q = hand.neutral().copy()
    j = hand.q_names.index("thumb_mcp")
    contacts = ContactSet(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), ("palm",))
    for offset, present, resting in ((0.0, True, True), (0.5 * STOP_REACH, True, False),
                                     (1.5 * STOP_REACH, False, False)):
        q[j] = hand.lower[j] + offset
        s = Statics(hand, q, pin.SE3.Identity(), contacts, 0.5, SCALE, 0.0)
        rows = np.flatnonzero(s.stops[j] > 0.0)  # a lower stop pushes towards larger angles
        assert (len(rows) == 1) is present
        if present:
            assert bool(s.on_stop[rows[0]]) is resting
    assert STOP_REACH == pytest.approx(math.radians(1.0))


def test_the_weakest_direction_names_the_joint_and_the_tendon_that_bind_and_the_gain_is_exact(
        hand):
    # the object squeezed between the palm and a flexed index's pad, weight across the squeeze
    q = hand.neutral().copy()
    q[hand.q_names.index("index_mcp")], q[hand.q_names.index("index_pip")] = 1.2, 1.0
    pin.framesForwardKinematics(hand.model, hand.data, q)
    tip = hand.data.oMf[hand.frame_id("index_distal")].translation
    palm = hand.data.oMf[hand.frame_id("palm")].translation
    axis = (tip - palm) / np.linalg.norm(tip - palm)
    pose = pin.SE3(np.eye(3), 0.5 * (tip + palm))
    contacts = ContactSet(np.array([palm, tip]) - pose.translation, np.array([-axis, axis]),
                          ("palm", "index_distal"))
    across = np.cross(axis, [0.0, 1.0, 0.0])
    down = [tuple(across / np.linalg.norm(across))]
    s = Statics(hand, q, pose, contacts, 0.5, SCALE, 0.0)
    mass = direction_masses(hand, q, pose, contacts, 0.5, SCALE, down, s)
    from cyjplan.grasp.holding import weakest_direction

    words = weakest_direction(hand, s, down, mass)
    assert "limited at index_mcp (a torque toward larger angles: " in words
    assert "tension limits binding: index_flex_proximal (" in words
    gain = float(words.split("larger angles: ")[1].split(" kg per N m")[0])
    # a torque of 1 mN m more toward larger index_mcp angles holds gain * 1e-3 kg more
    j = hand.q_names.index("index_mcp")
    s.spring = s.spring.copy()
    s.spring[j] += 1e-3  # the spring term is the torque on the hand (+: toward larger angles)
    more = direction_masses(hand, q, pose, contacts, 0.5, SCALE, down, s)
    assert (more[0] - mass[0]) / 1e-3 == pytest.approx(gain, rel=0.05)
