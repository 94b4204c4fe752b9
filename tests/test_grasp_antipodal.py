"""Opposition geometry: pinch angles, the antipodal rows' rates, opposed pinches planned."""

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.exceptions import InvalidInput, UnknownName
from cyjplan.grasp import Contact, plan_grasp
from cyjplan.grasp.opposition import (
    OPPOSITION_LIMIT,
    PINCH_MARGIN,
    antipodal_rows,
    grasp_opposition,
    opposed,
    opposition_error,
    pad_link,
    pads_touch,
)
from cyjplan.grasp.robustness import pinch_angles, pinch_margin
from cyjplan.objects import load
from cyjplan.taxonomy import posture


def _on_sphere(angle):
    """Two points of a unit sphere ``angle`` [rad] apart (in the x-y plane), inward normals."""
    points = np.array([[1.0, 0.0, 0.0], [math.cos(angle), math.sin(angle), 0.0]])
    return points, -points


def test_diametrically_opposite_points_of_a_sphere_are_antipodal():
    points, inward = _on_sphere(math.pi)
    assert pinch_angles(points, inward) == pytest.approx((0.0, 0.0), abs=1e-9)


@pytest.mark.parametrize("central", [math.radians(a) for a in (90.0, 120.0, 146.0, 170.0)])
def test_a_chord_meets_each_normal_at_half_the_supplement_of_its_central_angle(central):
    points, inward = _on_sphere(central)
    expected = 0.5 * (math.pi - central)
    assert pinch_angles(points, inward) == pytest.approx((expected, expected), abs=1e-9)


def test_parallel_faces_pinched_across_are_antipodal_and_a_shifted_pad_is_not():
    inward = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, 1.0]])  # the two faces of a card
    across = np.array([[0.0, 0.0, 0.01], [0.0, 0.0, -0.01]])
    assert pinch_angles(across, inward) == pytest.approx((0.0, 0.0), abs=1e-9)
    shifted = across + np.array([[0.0, 0.0, 0.0], [0.02 * math.tan(0.3), 0.0, 0.0]])
    assert pinch_angles(shifted, inward) == pytest.approx((0.3, 0.3), abs=1e-9)


def test_pinch_angles_reject_coincident_points_and_wrong_shapes():
    with pytest.raises(InvalidInput, match="coincide"):
        pinch_angles(np.zeros((2, 3)), np.eye(3)[:2])
    with pytest.raises(InvalidInput, match="2 points"):
        pinch_angles(np.zeros((3, 3)), np.eye(3))


def test_opposition_error_closed_form():
    assert opposition_error([0, 1, 0], [[0, -1, 0]]) == pytest.approx(0.0)
    assert opposition_error([0, -1, 0], [[0, -1, 0]]) == pytest.approx(2.0)
    # two fingers 60 deg either side of the thumb's antipode: |(0, 1, 0) - cos 60 (0, 1, 0)|
    fingers = [[math.sin(a), -math.cos(a), 0.0] for a in (math.pi / 3, -math.pi / 3)]
    assert opposition_error([0, 1, 0], fingers) == pytest.approx(0.5)
    with pytest.raises(InvalidInput):
        opposition_error([0, 1, 0], np.zeros((0, 3)))


def _errors(points, normals):
    u = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
    return np.concatenate([normals[0] + u, normals[1] - u])


def test_antipodal_rows_match_finite_differences(hand):
    rng = np.random.default_rng(3)
    q = pin.randomConfiguration(hand.model) * 0.5
    sites = ("thumb_distal_pad", "index_tip_pad")
    normals = rng.normal(size=(2, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)

    def points(q):
        fk = hand.fk(q)
        return np.array([fk[s].translation for s in sites])

    pin.computeJointJacobians(hand.model, hand.data, q)
    pin.updateFramePlacements(hand.model, hand.data)
    linear = np.array([pin.getFrameJacobian(hand.model, hand.data, hand.frame_id(s),
                                            pin.LOCAL_WORLD_ALIGNED)[:3] for s in sites])
    gain = 0.5
    rows, targets = antipodal_rows(points(q), normals, linear, gain)
    A = np.array(rows)
    assert np.allclose(targets, -gain * _errors(points(q), normals))
    step = 1e-6
    dq = rng.normal(size=hand.nv)
    omega = rng.normal(size=3)
    moved = pin.integrate(hand.model, q, step * dq)
    turned = normals @ pin.exp3(step * omega).T
    numeric = (_errors(points(moved), turned) - _errors(points(q), normals)) / step
    analytic = A @ np.concatenate([dq, np.zeros(3), omega])
    assert np.allclose(analytic, numeric, atol=1e-4 * max(1.0, np.abs(numeric).max()))


def test_pads_touch_needs_a_contact_of_each_digit_at_or_inside_the_surface():
    def grasp(distances):  # pads_touch reads only the contacts
        return SimpleNamespace(contacts=tuple(
            Contact(link, np.zeros(3), np.array([1.0, 0.0, 0.0]), d) for link, d in distances))

    digits = ("thumb", "index")
    assert pads_touch(grasp([("thumb_distal", -1e-4), ("index_distal", 0.0)]), digits)
    assert pads_touch(grasp([("thumb_distal", 3e-4), ("thumb_distal", -1e-4),
                             ("index_distal", -2e-4)]), digits)
    assert not pads_touch(grasp([("thumb_distal", 3e-4), ("index_distal", -2e-4)]), digits)
    assert not pads_touch(grasp([("thumb_distal", -3e-4), ("middle_distal", -2e-4)]), digits)


def test_antipodal_rows_need_two_pads():
    assert antipodal_rows(np.zeros((3, 3)), np.eye(3), np.zeros((3, 3, 4)), 0.5) == ([], [])


def test_pad_link_names_the_link_and_rejects_unknown_sites(hand):
    assert pad_link(hand, "index_tip_pad") == "index_distal"
    assert pad_link(hand, "thumb_distal_pad") == "thumb_distal"
    with pytest.raises(UnknownName):
        pad_link(hand, "nose_pad")


@pytest.mark.slow
@pytest.mark.parametrize("posture_id", ["schlesinger/two-finger-pinch",
                                        "cutkosky/9-thumb-index-finger"])
def test_planned_pinch_is_antipodal_inside_the_friction_cone(hand, posture_id):
    template = posture(posture_id)
    obj = load(template.object)
    grasp = plan_grasp(hand, obj, template, seed=0)
    margin = pinch_margin(grasp, obj.friction)
    assert margin is not None and margin >= PINCH_MARGIN, math.degrees(margin or -1)
    # inside the cone by the margin, the pinch is opposed exactly when both pads touch
    assert opposed(grasp, template, obj.friction) == pads_touch(grasp, template.digits)
    assert grasp_opposition(grasp) is not None


@pytest.mark.slow
def test_the_pens_planned_pinch_touches_with_both_pads(hand):
    """The pen's first verified pinch (start 0) had its thumb pad 0.3 mm clear of the pen
    and was lost in MuJoCo's lift. Over 21 verified pen pinches (seeds 0 and 1) the 4 whose
    pads both touch all held, 7 of the 17 with a pad clear did; the search goes on to one
    whose pads touch."""
    template = posture("schlesinger/two-finger-pinch")
    obj = load(template.object)
    grasp = plan_grasp(hand, obj, template, seed=0)
    assert pads_touch(grasp, template.digits)
    assert opposed(grasp, template, obj.friction)


@pytest.mark.slow
def test_plan_grasp_keeps_searching_for_a_precision_sphere_whose_thumb_opposes(hand):
    """The lemon's first verified precision sphere (start 7) has the thumb off the fingers
    (opposition error 1.24); the search goes on to an opposed one."""
    from cyjplan.objects.real_set import load_real

    grasp = plan_grasp(hand, load_real("lemon"), "cutkosky/13-precision-sphere", seed=0)
    error = grasp_opposition(grasp)
    assert error is not None and error <= OPPOSITION_LIMIT
    assert opposed(grasp, posture("cutkosky/13-precision-sphere"), load_real("lemon").friction)


@pytest.mark.slow
def test_the_marbles_planned_pinch_is_antipodal_well_inside_its_cone(hand):
    """A 15 mm marble pinched 13-14 deg off the pinch line (8.5 deg inside its 21.8 deg
    cone) was pushed 21 deg round on its stand and dropped; both pads within 8 deg of the
    line leave it no sideways squeeze to roll out on."""
    template = posture("cutkosky/9-thumb-index-finger")
    obj = load(template.object)
    grasp = plan_grasp(hand, obj, template, seed=0)
    thumb = [c for c in grasp.contacts if c.link == "thumb_distal"]
    index = [c for c in grasp.contacts if c.link == "index_distal"]
    assert len(thumb) == 1 and len(index) == 1
    points = np.array([thumb[0].position, index[0].position])
    angles = pinch_angles(points, -np.array([thumb[0].normal, index[0].normal]))
    assert max(angles) <= math.radians(8.0), [math.degrees(a) for a in angles]
    margin = pinch_margin(grasp, obj.friction)
    assert margin is not None and margin >= math.atan(obj.friction) - math.radians(8.0)
