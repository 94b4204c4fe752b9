"""The words of a weak joint: which contact presses it the wrong way, and by how much."""

from __future__ import annotations

import numpy as np

from cyjplan.grasp.weakness import pressing_links


def test_pressing_links_sums_each_link_s_contacts_and_names_those_against_the_sign():
    # coordinate 0; three contacts of two primitives each (links a, b, a)
    hand_load = np.array([[1.0, 0.5, -2.0, 0.0, 0.25, 0.25],
                          [9.0, 9.0, 9.0, 9.0, 9.0, 9.0]])
    lam = np.array([0.1, 0.2, 0.05, 0.0, 0.4, 0.0])
    # object's torque per contact: -(L lam): a -0.2, b +0.1, a -0.1 -> a -0.3, b +0.1
    assert pressing_links(("a", "b", "a"), hand_load, lam, 0, 1.0) == (
        "pressed the other way by the object at a (0.300 N m)")
    assert pressing_links(("a", "b", "a"), hand_load, lam, 0, -1.0) == (
        "pressed the other way by the object at b (0.100 N m)")
    assert pressing_links(("a", "b", "a"), hand_load, np.zeros(6), 0, 1.0) == ""
    assert pressing_links((), np.zeros((2, 0)), np.zeros(0), 0, 1.0) == ""


def test_a_pad_squeezed_object_s_weakest_joint_is_pressed_by_that_pad():
    """The object between the palm and a flexed index's pad, its weight across the squeeze:
    index_mcp binds (flexors turn it the way asked, so no "no tendon"), and the only link
    that loads it is the index's distal phalanx, pressing it toward extension."""
    import pinocchio as pin

    from cyjplan.grasp.holding import ContactSet, Statics, direction_masses, weakest_direction
    from cyjplan.hand import load_hand

    hand = load_hand()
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
    s = Statics(hand, q, pose, contacts, 0.5, 0.05, 0.0)
    words = weakest_direction(hand, s, down, direction_masses(hand, q, pose, contacts, 0.5,
                                                              0.05, down, s))
    index_mcp = words.split("limited at index_mcp (")[1].split(")")[0]
    assert "no tendon" not in index_mcp and "0 N in the hold" not in index_mcp
    pressed = index_mcp.split("pressed the other way by the object at ")[1]
    assert pressed.startswith("index_distal (") and float(pressed.split("(")[1].split()[0]) > 0
