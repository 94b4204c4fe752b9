"""A wrap of an elongated object keeps its contacts on the side, off the rims and end faces.

The rule (:func:`cyjplan.grasp.lateral.tilted`, through ``GraspSynthesis._tilts``) reads the
object's surface normal under a pad: one tilted more than ``LATERAL_TILT`` along the axis is
on a rim, an end face or a roof, and its rate row slides the pad along the axis towards the
side. Checked here on the real mesh
normals of a cylinder and of a box, and on the row's sign; then end to end on the real set's
can, whose thumb ended on the top rim before.
"""

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.contact_geometry import Proximity, rate_rows
from cyjplan.grasp.lateral import LATERAL_TILT
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.grasp.placement import WRAP_CROSSINGS, nominal_placements
from cyjplan.grasp.side_starts import SIDE_CROSSINGS
from cyjplan.grasp.synthesis import GraspSynthesis
from cyjplan.grasp.synthesis_settings import default_settings
from cyjplan.objects import GraspObject
from cyjplan.objects.shapes import box, cylinder, sphere
from cyjplan.taxonomy import posture

WRAP = posture("schlesinger/cylindrical")


def _synthesis(hand, obj):
    return GraspSynthesis(hand, convex_parts(obj), WRAP, default_settings(WRAP)[0])


def _proximity(obj, point, name="thumb_distal_pad"):
    """A pad 0.5 mm off the mesh at the surface point closest to ``point`` (object frame)."""
    surface = obj.closest_points(np.array([point]))
    normal = np.asarray(surface.normals[0])
    on = np.asarray(surface.points[0])
    return Proximity(name, 5e-4, on + 5e-4 * normal, on, normal, 0)


@pytest.fixture(scope="module")
def can():
    return GraspObject("can66", cylinder(0.066, 0.115), mass=0.35, friction=0.4)


@pytest.fixture(scope="module")
def carton():
    return GraspObject("carton", box((0.044, 0.044, 0.16)), mass=0.25)


def test_a_rim_contact_is_flagged_and_a_side_contact_is_not(hand, can):
    synthesis = _synthesis(hand, can)
    side = _proximity(can, (0.05, 0.0, 0.02))
    rim = _proximity(can, (0.045, 0.0, 0.07))  # beyond the top edge, outwards and up
    top = _proximity(can, (0.01, 0.0, 0.09))
    bottom = _proximity(can, (0.0, 0.01, -0.09), "index_distal_pad")
    assert abs(side.normal[2]) < 1e-6 and 0.3 < rim.normal[2] < 0.95  # the mesh's normals
    flagged = synthesis._tilts(pin.SE3.Identity(), [side, rim, top, bottom])
    assert [pad.point_object is given.point_object
            for (pad, _), given in zip(flagged, (rim, top, bottom), strict=True)] == [True] * 3
    for (pad, excess), given in zip(flagged, (rim, top, bottom), strict=True):
        assert excess == pytest.approx(abs(given.normal[2]) - LATERAL_TILT, abs=1e-9)
        # the slide points from the end face towards the side: down at the top, up below
        assert np.allclose(pad.normal, [0, 0, -np.sign(given.point_object[2])])
    assert flagged[1][1] == pytest.approx(1.0 - LATERAL_TILT, abs=1e-6)  # the flat top


def test_the_box_edges_are_sides_and_its_ends_are_not(hand, carton):
    synthesis = _synthesis(hand, carton)
    pose = pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.2, 0.5), np.array([0.07, -0.01, -0.04]))
    edge = _proximity(carton, (0.03, 0.03, 0.0))  # a vertical edge: horizontal normal
    face = _proximity(carton, (0.0, -0.03, 0.05))
    end = _proximity(carton, (0.03, 0.0, 0.09))  # past the top edge
    in_palm = [Proximity(p.name, p.distance, pose.act(p.point_hand), pose.act(p.point_object),
                         pose.rotation @ p.normal, 0) for p in (edge, face, end)]
    flagged = synthesis._tilts(pose, in_palm)
    assert len(flagged) == 1 and flagged[0][0].point_object is in_palm[2].point_object
    assert np.allclose(flagged[0][0].normal, pose.rotation @ [0, 0, -1.0])


def test_far_pads_the_palm_and_round_objects_are_left_alone(hand, can):
    synthesis = _synthesis(hand, can)
    top = _proximity(can, (0.0, 0.0, 0.09))
    far = Proximity(top.name, 0.02, top.point_hand, top.point_object, top.normal, 0)
    palm = Proximity("palm", top.distance, top.point_hand, top.point_object, top.normal, 0)
    assert synthesis._tilts(pin.SE3.Identity(), [far, palm]) == []
    ball = GraspObject("ball", sphere(0.07), mass=0.1)
    assert _synthesis(hand, ball)._tilts(pin.SE3.Identity(), [_proximity(ball, (0, 0, 0.1))]) == []


def test_the_slide_row_is_the_pads_axial_speed_relative_to_the_object(hand, can):
    synthesis = _synthesis(hand, can)
    rim = _proximity(can, (0.045, 0.0, 0.07))
    (pad, _), = synthesis._tilts(pin.SE3.Identity(), [rim])
    row = rate_rows(hand, [pad])[0]
    lift = np.zeros(hand.nv + 6)
    lift[hand.nv + 2] = 1e-3  # the object moves 1 mm up its axis, the hand stays
    assert row @ lift == pytest.approx(1e-3)  # the pad slides 1 mm down it, off the rim
    turn = np.zeros(hand.nv + 6)
    turn[hand.nv + 3] = 1e-2  # a turn about x at the palm origin moves the pad's point
    expected = -np.cross([1e-2, 0, 0], rim.point_object) @ pad.normal
    assert row @ turn == pytest.approx(expected)


def test_an_elongated_wrap_starts_at_each_crossing(hand, can):
    q0 = hand.q_from_joints({k: v for k, v in WRAP.preshape.items() if k in hand.q_names})
    poses, direction, across = nominal_placements(hand, can, WRAP, q0)
    assert len(poses) == len(WRAP_CROSSINGS)
    axes = [pose.rotation @ [0, 0, 1.0] for pose in poses]
    for axis, angle in zip(axes, WRAP_CROSSINGS, strict=True):
        assert axis[2] == pytest.approx(0.0, abs=1e-12)  # in the palm plane
        assert np.degrees(np.arctan2(-axis[0], axis[1])) == pytest.approx(angle)
    assert np.allclose(poses[0].translation, poses[1].translation)
    assert across == (True,) * len(WRAP_CROSSINGS)
    assert direction is not None


def test_an_upright_round_object_gets_side_starts_in_a_wrap_and_a_flat_one_none(hand):
    body = GraspObject("body", cylinder(0.08, 0.09), mass=0.3)  # round, not elongated
    flat = GraspObject("flat", cylinder(0.09, 0.03), mass=0.1)
    q0 = hand.q_from_joints({k: v for k, v in WRAP.preshape.items() if k in hand.q_names})
    poses, _, across = nominal_placements(hand, body, WRAP, q0)
    assert across == (False,) + (True,) * len(WRAP_CROSSINGS)
    assert np.allclose(poses[0].rotation, np.eye(3))  # first from the top, as before
    for pose in poses[1:]:  # then from the side: z across the palm, beside it
        assert abs((pose.rotation @ [0, 0, 1.0])[2]) < 1e-12
        assert pose.translation[2] == pytest.approx(-0.0125 - 0.04 - 0.004)
    sphere_wrap = posture("schlesinger/spherical")  # after the top, side_starts' crossings
    sphere_poses, _, sphere_across = nominal_placements(hand, body, sphere_wrap, q0)
    assert sphere_across == (False,) + (True,) * len(SIDE_CROSSINGS)
    assert np.allclose(sphere_poses[0].rotation, np.eye(3))
    assert nominal_placements(hand, flat, WRAP, q0)[2] == (False,)


@pytest.mark.slow
def test_the_real_can_is_held_by_its_side(hand):
    from cyjplan.grasp import plan_grasp
    from cyjplan.objects.real_set import load_real

    can = load_real("can")
    grasp = plan_grasp(hand, can, WRAP)  # raises when no start satisfies the template
    assert grasp.max_object_mass >= can.mass
    thumb = [c for c in grasp.contacts if c.link.startswith("thumb")]
    assert thumb
    for contact in thumb:
        assert abs(float(contact.normal[2])) <= LATERAL_TILT
