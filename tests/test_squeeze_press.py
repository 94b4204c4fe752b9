"""The squeeze presses each digit's contacts into the object, rather than sliding them.

A pinch's thumb tip sits where its CMC flexion moves it mostly along the pen's surface (about
22 of 94 mm/rad into it), so equal squeeze tensions on the thumb's three tendons turned the
CMC (the proximal tendon stayed at 2-5 N of its 15 N, the pen was dragged on its cup and lost
as its foot left it). The squeeze's tension pattern balances forces along the normals.
"""

import numpy as np
import pytest

from cyjplan.motion.grasp_motion import press_tensions, squeeze
from cyjplan.taxonomy import posture


def _contact_motion(hand, grasp, link, dq):
    """The contact point of ``link`` moved by ``dq`` [m]: along the normal (into the object,
    positive) and across it."""
    contact = next(c for c in grasp.contacts if c.link == link)
    pose = grasp.object_pose.homogeneous
    q = np.array(grasp.q)
    point = pose[:3, :3] @ contact.position + pose[:3, 3]
    normal = pose[:3, :3] @ contact.normal
    J = hand.frame_jacobian(q, link)
    arm = point - hand.frame_placement(q, link).translation
    move = (J[:3] - np.cross(arm, J[3:].T).T) @ dq
    into = -float(normal @ move)
    return into, float(np.linalg.norm(move + into * normal))


def _digit(hand, digit):
    rows = [i for i, c in enumerate(hand.channels)
            if c.kind == "motor" and c.name.startswith(f"{digit}_")]
    return rows


def test_the_press_pattern_balances_normal_forces(hand, plans):
    grasp = plans.grasp("pen", "schlesinger/two-finger-pinch")
    q = np.array(grasp.q)
    R = hand.moment_arms(q)
    rows = _digit(hand, "thumb")
    cols = [j for j, n in enumerate(hand.q_names)
            if n.startswith("thumb_") and np.any(R[rows, j] < -1e-6)]
    press = press_tensions(hand, grasp, "thumb", rows, cols)
    assert press is not None and press.max() == pytest.approx(1.0)
    assert np.all(press >= 0.0)
    torque = -R[np.ix_(rows, cols)].T @ press  # joint torques of the pattern [N m]
    # a unit force into the pen at the thumb tip: the torques it balances, per joint [m]
    dq = np.eye(len(q))[cols]
    normal = np.array([_contact_motion(hand, grasp, "thumb_distal", d)[0] for d in dq])
    assert np.all(normal > 0.0)
    # the three tendons span the three flexions: the balance is exact, up to one scale
    scale = float(normal @ torque / (normal @ normal))
    np.testing.assert_allclose(torque, scale * normal, rtol=1e-6, atol=1e-9)
    ring = _digit(hand, "ring")
    ring_cols = [j for j, n in enumerate(hand.q_names) if n.startswith("ring_")]
    assert press_tensions(hand, grasp, "ring", ring, ring_cols) is None  # it touches nothing


def test_the_pinch_squeeze_presses_the_thumb_into_the_pen(hand, plans):
    pinch = posture("schlesinger/two-finger-pinch")
    grasp = plans.grasp("pen", pinch.id)
    dq = squeeze(hand, grasp, pinch.digits) - np.array(grasp.q)
    into, across = _contact_motion(hand, grasp, "thumb_distal", dq)
    assert into > 0.0
    assert across < 0.8 * into  # 2.6 mm across, 3.9 in; equal tensions: 6.7 across, 5.6 in
    thumb = [j for j, n in enumerate(hand.q_names) if n.startswith("thumb_")]
    assert np.all(dq[thumb] >= 0.0)
