"""A flat link face (the palm) presses along its own normal on an object's edge or corner."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.contact_model import FACE_BAND, box_face_normal
from cyjplan.grasp.holding import ContactSet, Statics, box_link_normals, direction_masses
from cyjplan.hand import load_hand
from cyjplan.model.spec import Box

HALF = np.array([0.039, 0.037, 0.0115])


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def test_a_point_inside_a_face_gets_that_faces_outward_normal():
    assert box_face_normal(np.array([0.01, -0.02, HALF[2]]), HALF) == pytest.approx([0, 0, 1])
    assert box_face_normal(np.array([0.0, 0.0, -HALF[2] + 4e-4]), HALF) == pytest.approx(
        [0, 0, -1])
    assert box_face_normal(np.array([-HALF[0], 0.01, 0.0]), HALF) == pytest.approx([-1, 0, 0])


def test_a_point_on_an_edge_or_a_corner_has_no_single_normal():
    on_edge = np.array([HALF[0] - 0.5 * FACE_BAND, 0.0, HALF[2]])
    assert box_face_normal(on_edge, HALF) is None
    assert box_face_normal(HALF.copy(), HALF) is None


def test_a_point_off_the_surface_has_no_face():
    assert box_face_normal(np.zeros(3), HALF) is None  # the centre: every face far
    beside = np.array([HALF[0] + 3 * FACE_BAND, 0.0, HALF[2]])  # in the top's plane, outside
    assert box_face_normal(beside, HALF) is None
    just_inside = np.array([HALF[0] - 2 * FACE_BAND, 0.0, HALF[2]])
    assert box_face_normal(just_inside, HALF) == pytest.approx([0, 0, 1])


def _palm_face_point(hand, q):
    """A point in the middle of the palm box's -z face (palm frame) and that face's normal."""
    box = next(link.shape for link in hand.spec.links
               if link.name == "palm" and isinstance(link.shape, Box))
    pin.framesForwardKinematics(hand.model, hand.data, q)
    placement = hand.data.oMf[hand.frame_id("palm")] * pin.SE3(np.eye(3), np.array(box.center))
    half = 0.5 * np.array(box.size)
    return placement.act(np.array([0.0, 0.0, -half[2]])), placement.rotation @ np.array(
        [0.0, 0.0, -1.0])


def test_a_palm_contact_takes_the_palms_face_normal_and_a_finger_keeps_the_objects(hand):
    q = hand.neutral()
    point, face = _palm_face_point(hand, q)
    # object frame turned and moved against the palm frame: normals are compared there
    pose = pin.SE3(pin.exp3(np.array([0.3, -0.2, 0.5])), np.array([0.01, 0.02, -0.05]))
    p_obj = pose.actInv(point)
    side = pose.rotation.T @ np.cross(face, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)  # the object's nearest face is the side of its edge
    finger = np.array([0.0, 1.0, 0.0])
    contacts = ContactSet(np.array([p_obj, p_obj + 0.01]), np.array([side, finger]),
                          ("palm", "index_distal"))
    pin.framesForwardKinematics(hand.model, hand.data, q)
    normals = box_link_normals(hand, pose, contacts)
    assert normals[0] == pytest.approx(-(pose.rotation.T @ face), abs=1e-9)
    assert normals[1] == pytest.approx(finger)
    statics = Statics(hand, q, pose, contacts, 0.6, 0.05, 0.0)
    assert statics.normals == pytest.approx(normals)


def test_a_palm_on_an_edge_cannot_be_an_anvil_sideways(hand):
    """Pressed against an object's edge, the palm pushes along its face's normal only: the
    sideways push the mesh's side face would give is not there to hold a sideways weight."""
    q = hand.neutral()
    point, face = _palm_face_point(hand, q)
    pose = pin.SE3(np.eye(3), point + 0.02 * face)  # the centre of mass on the push's line
    side = np.cross(face, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    contacts = ContactSet(pose.actInv(point)[None, :], side[None, :], ("palm",))
    # frictionless: a weight pulling along the mesh's normal needs a push along -side (what
    # the side face would give); one pulling the object into the palm is held by its face
    statics = Statics(hand, q, pose, contacts, 0.0, 0.05, 0.0)
    held = direction_masses(hand, q, pose, contacts, 0.0, 0.05, [tuple(side)], statics)
    assert held[0] == 0.0
    into_palm = direction_masses(hand, q, pose, contacts, 0.0, 0.05, [tuple(-face)], statics)
    assert into_palm[0] > 1.0
