"""A box link (the palm) presses along its normal cone: a face's normal, an edge's projection."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.contact_model import FACE_BAND, box_contact_normal, box_face_normal
from cyjplan.grasp.holding import ContactSet, box_link_normals
from cyjplan.hand import load_hand
from cyjplan.model.spec import Box

HALF = np.array([0.039, 0.037, 0.0115])  # the palm box's half size [m]
EDGE = np.array([HALF[0], 0.01, -HALF[2]])  # on the edge of the +x side and the -z front


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def test_on_a_face_the_faces_normal_whatever_the_object_implies():
    point = np.array([0.01, -0.02, HALF[2]])
    assert box_contact_normal(point, HALF, _unit([1, 1, 0.2])) == pytest.approx(
        box_face_normal(point, HALF))


def test_on_an_edge_a_direction_inside_the_cone_is_kept():
    implied = _unit([0.6, 0.0, -0.8])  # between the +x and -z faces' normals
    assert box_contact_normal(EDGE, HALF, implied) == pytest.approx(implied)


def test_on_an_edge_a_direction_outside_the_cone_goes_to_the_nearest_direction_in_it():
    # a rim whose outward normal points away from the +x side: the front face presses
    implied = _unit([-1.0, 0.0, -0.3])
    assert box_contact_normal(EDGE, HALF, implied) == pytest.approx([0, 0, -1])
    # a component along the edge is dropped: the cone has no direction along it
    implied = _unit([0.5, 0.7, -0.5])
    assert box_contact_normal(EDGE, HALF, implied) == pytest.approx(_unit([0.5, 0, -0.5]))
    # it is the closest unit vector of the cone: no cone direction has a larger cosine
    angles = np.linspace(0.0, np.pi / 2, 91)
    cone = np.stack([np.sin(angles), np.zeros_like(angles), -np.cos(angles)], axis=1)
    best = box_contact_normal(EDGE, HALF, implied)
    assert best @ implied >= np.max(cone @ implied) - 1e-9


def test_pointing_away_from_the_whole_cone_takes_the_face_it_leans_towards():
    implied = _unit([-0.9, 0.0, 0.2])  # both components point back into the box
    assert box_contact_normal(EDGE, HALF, implied) == pytest.approx([0, 0, -1])


def test_at_a_corner_the_cone_of_three_faces():
    corner = np.array([HALF[0], -HALF[1], HALF[2]])
    implied = _unit([1.0, -2.0, -0.5])  # the +z component points into the box
    assert box_contact_normal(corner, HALF, implied) == pytest.approx(_unit([1, -2, 0]))


def test_off_the_surface_none():
    assert box_contact_normal(np.zeros(3), HALF, _unit([1, 0, 0])) is None
    beside = np.array([HALF[0] + 3 * FACE_BAND, 0.0, HALF[2]])
    assert box_contact_normal(beside, HALF, _unit([0, 0, 1])) is None


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def test_the_real_palms_edge_on_a_rim_presses_along_its_front_face(hand):
    """On the real hand: a palm contact at the palm box's edge, the object's rim normal
    pointing away from the side face, gets the front face's normal (the holding programs'
    normal); a rim normal inside the edge's cone stays."""
    q = hand.neutral()
    box = next(link.shape for link in hand.spec.links
               if link.name == "palm" and isinstance(link.shape, Box))
    pin.framesForwardKinematics(hand.model, hand.data, q)
    placement = hand.data.oMf[hand.frame_id("palm")] * pin.SE3(np.eye(3), np.array(box.center))
    half = 0.5 * np.array(box.size)
    local = np.array([half[0], 0.0, -half[2]])
    pose = pin.SE3(pin.exp3(np.array([0.2, -0.4, 0.3])), np.array([0.02, -0.01, -0.06]))
    point = pose.actInv(placement.act(local))

    def object_normal(box_outward):  # the object's outward normal for a box-frame push
        return -(pose.rotation.T @ (placement.rotation @ _unit(box_outward)))

    rim, inside = object_normal([-1.0, 0.0, -0.3]), object_normal([0.6, 0.0, -0.8])
    contacts = ContactSet(np.array([point, point]), np.array([rim, inside]), ("palm", "palm"))
    normals = box_link_normals(hand, pose, contacts)
    assert normals[0] == pytest.approx(object_normal([0.0, 0.0, -1.0]), abs=1e-9)
    assert normals[1] == pytest.approx(inside, abs=1e-9)


@pytest.mark.slow
def test_a_real_grasps_palm_normals_lie_in_the_palms_normal_cone(hand):
    """On a real object (the bread roll's spherical grasp, whose first grasp had the palm's
    edge on the rim): every normal the holding programs give a palm contact is one the palm
    box can push along there, and the grasp still holds its weight in the lift."""
    from cyjplan.grasp import plan_grasp
    from cyjplan.grasp.holding import Statics
    from cyjplan.grasp.object_parts import collided_normal_error
    from cyjplan.objects.real_set import load_real
    from cyjplan.taxonomy import posture

    obj = load_real("bread_roll")
    grasp = plan_grasp(hand, obj, posture("schlesinger/spherical"), seed=0)
    q, pose = np.array(grasp.q), pin.SE3(np.linalg.inv(np.asarray(grasp.wrist)))
    contacts = ContactSet(np.array([c.position for c in grasp.contacts]),
                          np.array([c.normal for c in grasp.contacts]),
                          tuple(c.link for c in grasp.contacts))
    statics = Statics(hand, q, pose, contacts, obj.friction, obj.characteristic_length,
                      collided_normal_error(obj))
    box = next(link.shape for link in hand.spec.links
               if link.name == "palm" and isinstance(link.shape, Box))
    placement = hand.data.oMf[hand.frame_id("palm")] * pin.SE3(np.eye(3), np.array(box.center))
    half = 0.5 * np.array(box.size)
    assert "palm" in contacts.links
    for i, link in enumerate(contacts.links):
        if link != "palm":
            continue
        local = placement.actInv(pose.act(contacts.positions[i]))
        active = np.abs(half - np.abs(local)) < FACE_BAND
        outward = -(placement.rotation.T @ (pose.rotation @ statics.normals[i]))
        signs = np.where(local >= 0.0, 1.0, -1.0)
        assert np.all(np.abs(outward[~active]) < 1e-9)  # no component off the cone
        assert np.all(signs[active] * outward[active] >= -1e-9)
    lift = grasp.allocation.directions.index((0.0, 0.0, -1.0))
    assert grasp.allocation.feasible[lift]
