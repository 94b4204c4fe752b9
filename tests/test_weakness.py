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
    """The object between the palm and a flexed middle finger's pad, its weight across the
    squeeze: middle_mcp binds (flexors turn it the way asked, so no "no tendon"), and the
    only link that loads it is the middle's distal phalanx, pressing it toward extension."""
    from cyjplan.grasp.holding import ContactSet, Statics, direction_masses, weakest_direction
    from cyjplan.hand import load_hand

    hand = load_hand()
    q = hand.q_from_joints({"middle_mcp": 1.1, "middle_pip": 1.0})
    fk = hand.fk(q)
    ends = np.array([fk[name].translation for name in ("palm", "middle_distal")])
    axis = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
    centre = ends.mean(axis=0)
    pose = type(fk["palm"])(np.eye(3), centre)
    contacts = ContactSet(ends - centre, np.array([-axis, axis]), ("palm", "middle_distal"))
    across = np.cross(axis, [0.0, 1.0, 0.0])
    down = [tuple(across / np.linalg.norm(across))]
    s = Statics(hand, q, pose, contacts, 0.5, 0.05, 0.0)
    masses = direction_masses(hand, q, pose, contacts, 0.5, 0.05, down, s)
    middle_mcp = weakest_direction(hand, s, down, masses).split("limited at middle_mcp (")[1]
    middle_mcp = middle_mcp.split(")")[0]
    assert "no tendon" not in middle_mcp and "0 N in the hold" not in middle_mcp
    pressed = middle_mcp.split("pressed the other way by the object at ")[1]
    assert pressed.startswith("middle_distal (") and float(pressed.split("(")[1].split()[0]) > 0
