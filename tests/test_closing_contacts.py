"""The closing's predicted contacts: digits stop on the object, the squeeze's equilibrium."""

import math

import numpy as np
import pinocchio as pin
import pytest

import cyjplan
from cyjplan.grasp import plan_grasp
from cyjplan.grasp.closing_contacts import (
    CLOSING_TRAVEL,
    TOUCH,
    ClosingPrediction,
    close_digits,
    closing_digits,
    closing_margin,
    closing_masses,
    contact_normal,
    flexor_coordinates,
    link_chains,
    predict_closing,
)
from cyjplan.grasp.holding import ContactSet
from cyjplan.grasp.search import context
from cyjplan.grasp.squeeze_equilibrium import (
    CONTACT_STIFFNESS,
    OBJECT_STIFFNESS,
    squeeze_equilibrium,
)
from cyjplan.objects import load
from cyjplan.taxonomy import posture as get_posture

TRIPOD = "cutkosky/14-tripod"


@pytest.fixture(scope="module")
def tripod():
    """A tripod of the tennis ball: the hand, the object, the posture, the grasp, distances."""
    hand = cyjplan.load_hand()
    obj = load("tennis_ball")
    posture = get_posture(TRIPOD)
    grasp = plan_grasp(hand, obj, posture, seed=0)
    distances = context(hand, obj, posture, None, None).scene.distances
    return hand, obj, posture, grasp, distances


def test_a_fingers_flexors_turn_its_mcp_and_pip_only(tripod):
    hand = tripod[0]
    mask = flexor_coordinates(hand, tripod[3].q, ["index"])
    assert [n for n, on in zip(hand.q_names, mask, strict=True) if on] == ["index_mcp",
                                                                           "index_pip"]


def test_a_distal_link_moves_with_every_joint_of_its_finger(tripod):
    hand = tripod[0]
    chain = link_chains(hand, tripod[3].q, ["index_distal", "index_proximal"])
    names = lambda mask: {n for n, on in zip(hand.q_names, mask, strict=True) if on}  # noqa: E731
    assert names(chain["index_distal"]) == {"index_mcp_abd", "index_mcp", "index_pip"}
    assert names(chain["index_proximal"]) == {"index_mcp_abd", "index_mcp"}


def test_an_opened_finger_closes_back_until_a_link_touches(tripod):
    hand, obj, _, grasp, distances = tripod
    opened = np.array(grasp.q)
    for name in ("index_mcp", "index_pip"):
        opened[hand.q_names.index(name)] -= math.radians(8.0)
    q, stopped = close_digits(hand, distances, opened, grasp.object_pose, ["index"])
    assert "index" in stopped
    gaps = {p.name: p.distance for p in distances.links(q, grasp.object_pose)}
    for link in stopped["index"]:
        # it stopped on contact: within TOUCH, and a step overshoots by well under a mm
        assert -5e-4 < gaps[link] <= TOUCH
    moved = q - opened
    assert np.all(moved >= -1e-12) and np.all(moved <= CLOSING_TRAVEL + 1e-9)
    others = [j for j, n in enumerate(hand.q_names) if not n.startswith("index_")]
    assert np.all(moved[others] == 0.0)


def test_a_digit_clear_of_the_object_closes_through_its_travel_or_range(tripod):
    hand, _, _, grasp, distances = tripod
    little = [j for j, n in enumerate(hand.q_names) if n in ("little_mcp", "little_pip")]
    q, stopped = close_digits(hand, distances, grasp.q, grasp.object_pose, ["little"])
    if "little" not in stopped:
        moved = q[little] - np.asarray(grasp.q)[little]
        reached = np.isclose(moved, CLOSING_TRAVEL) | np.isclose(q[little],
                                                                 hand.upper[little])
        assert reached.all()


def test_the_squeeze_equilibrium_balances_the_object(tripod):
    """At the QP's optimum the contact forces on the object balance what holds it back."""
    hand, _, posture, grasp, distances = tripod
    digits = closing_digits(posture, grasp.contact_links)
    moving = flexor_coordinates(hand, grasp.q, digits)
    pose = grasp.object_pose
    result = squeeze_equilibrium(hand, distances, grasp.q, pose, moving)
    assert result.pressing, "a tripod presses with some link"
    near = {p.name: p for p in distances.links(grasp.q, pose)}
    total = np.zeros(3)
    for name, force in result.forces.items():
        total += -force * np.asarray(near[name].normal)  # pushes along -normal (into it)
    shift = result.object_pose.translation - pose.translation
    if np.all(np.abs(shift) < 3e-3 - 1e-6):  # off the bounds: the balance holds exactly
        np.testing.assert_allclose(total, OBJECT_STIFFNESS * shift, atol=0.05)
    forces = np.array(list(result.forces.values()))
    assert np.all(forces >= -1e-6) and np.all(forces <= CONTACT_STIFFNESS * 1.0 + 1e-6)


def test_the_predicted_contacts_are_the_pressing_links_and_hold(tripod):
    hand, obj, posture, grasp, distances = tripod
    digits = closing_digits(posture, grasp.contact_links)
    prediction = predict_closing(hand, obj, distances, grasp.q, grasp.object_pose, digits)
    assert set(prediction.links) <= {"thumb_distal", "index_distal", "middle_distal",
                                     "index_middle", "middle_middle", "palm"}
    masses = closing_masses(hand, obj, prediction)
    assert len(masses) == 6 and all(m >= 0.0 for m in masses)
    # the tennis ball's tripod holds in MuJoCo; its predicted contacts hold the ball too
    assert closing_margin(hand, obj, distances, grasp, posture) >= 1.0


def test_on_a_ball_the_contact_normals_are_radial(tripod):
    hand, obj, posture, grasp, distances = tripod
    digits = closing_digits(posture, grasp.contact_links)
    for equilibrium in (False, True):
        contacts = predict_closing(hand, obj, distances, grasp.q, grasp.object_pose, digits,
                                   equilibrium=equilibrium).contacts
        assert contacts.links
        radial = contacts.positions / np.linalg.norm(contacts.positions, axis=1)[:, None]
        np.testing.assert_allclose(np.linalg.norm(contacts.normals, axis=1), 1.0, atol=1e-9)
        angles = np.degrees(np.arccos(np.clip(np.sum(radial * contacts.normals, axis=1), -1, 1)))
        assert angles.max() < 3.0  # a smooth ball (its facets) has no edge to turn them


def test_no_contact_holds_nothing(tripod):
    hand, obj = tripod[0], tripod[1]
    empty = ClosingPrediction(np.zeros(hand.nq), ContactSet(np.zeros((0, 3)), np.zeros((0, 3)),
                                                            ()), {}, np.zeros(hand.nq),
                              pin.SE3.Identity())
    assert closing_masses(hand, obj, empty) == [0.0] * 6


def test_a_link_on_a_box_edge_pushes_from_the_edge_towards_its_axis():
    box = load("small_box")  # 90 x 65 x 20 mm
    r = 8e-3
    centre = np.array([0.045 + r * 0.6, 0.0, 0.01 + r * 0.8])  # over the +x/+z edge
    surface = box.closest_points(centre)
    assert np.allclose(surface.points, [0.045, 0.0, 0.01], atol=1e-6)
    normal = contact_normal(surface.points, surface.normals, centre=centre)
    assert np.allclose(normal, [0.6, 0.0, 0.8], atol=1e-6)
    # on a face the sphere's push is the face's normal
    over = np.array([0.0, 0.0, 0.01 + r])
    face = box.closest_points(over)
    assert np.allclose(contact_normal(face.points, face.normals, centre=over), [0, 0, 1],
                       atol=1e-9)


def test_a_contact_normal_into_the_object_falls_back_to_the_face():
    face = np.array([0.0, 0.0, 1.0])
    point = np.zeros(3)
    inside = np.array([0.0, 0.001, -0.002])  # a centre sunk below the face
    assert np.allclose(contact_normal(point, face, centre=inside), face)
    assert np.allclose(contact_normal(point, face, witness=np.array([0.0, 0.6, 0.8])),
                       [0.0, 0.6, 0.8])
    assert np.allclose(contact_normal(point, face, witness=np.array([0.0, 0.0, -1.0])), face)
    assert np.allclose(contact_normal(point, face), face)
