"""Grasp robustness: pinch antipodality, the perturbation set, holding under pose errors."""

import math
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.exceptions import InvalidInput
from cyjplan.grasp import Contact, plan_grasp
from cyjplan.grasp.closing_contacts import closing_margin
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.holding import ContactSet, Statics, max_object_mass
from cyjplan.grasp.object_parts import collided_normal_error, convex_parts
from cyjplan.grasp.robustness import (
    FRICTIONS,
    MASS_FACTOR,
    POSE_SHIFT,
    POSE_TILT,
    Robustness,
    antipodal_margin,
    holding_margins,
    perturbed_contacts,
    pinch_margin,
    pose_perturbations,
    robustness,
)
from cyjplan.objects import load
from cyjplan.taxonomy import posture as get_posture

R = 0.02  # [m] radius of the 40 mm sphere


def _tilted(angle: float) -> np.ndarray:
    """The outward normal of the +x pad tilted by ``angle`` [rad] about z."""
    return np.array([math.cos(angle), math.sin(angle), 0.0])


def test_ideal_antipodal_pinch_has_the_cone_half_angle_as_margin():
    points = np.array([[-R, 0, 0], [R, 0, 0]])
    normals = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    for mu in (0.3, 0.4, 0.7):
        assert antipodal_margin(points, normals, mu) == pytest.approx(math.atan(mu), abs=1e-12)


def test_pinch_20_deg_off_the_line_keeps_1_8_deg_inside_a_mu_04_cone():
    points = np.array([[-R, 0, 0], [R, 0, 0]])
    normals = np.array([[-1.0, 0, 0], _tilted(math.radians(20.0))])
    margin = math.degrees(antipodal_margin(points, normals, 0.4))
    assert margin == pytest.approx(math.degrees(math.atan(0.4)) - 20.0, abs=1e-9)
    assert margin == pytest.approx(1.80, abs=0.01)


def test_the_worse_pad_decides_and_outside_the_cone_is_negative():
    points = np.array([[-R, 0, 0], [R, 0, 0]])
    normals = np.array([-_tilted(math.radians(30.0)), _tilted(math.radians(5.0))])
    margin = antipodal_margin(points, normals, 0.4)
    assert margin == pytest.approx(math.atan(0.4) - math.radians(30.0), abs=1e-9)
    assert margin < 0.0


@pytest.mark.parametrize(("points", "normals", "mu"), [
    (np.zeros((3, 3)), np.zeros((3, 3)), 0.5),
    (np.array([[0.0, 0, 0], [0, 0, 0]]), np.array([[-1.0, 0, 0], [1, 0, 0]]), 0.5),
    (np.array([[-R, 0, 0], [R, 0, 0]]), np.array([[-1.0, 0, 0], [1, 0, 0]]), 0.0),
])
def test_a_bad_pinch_raises(points, normals, mu):
    with pytest.raises(InvalidInput):
        antipodal_margin(points, normals, mu)


def test_the_perturbation_set_is_deterministic_and_has_the_stated_sizes():
    first, second = pose_perturbations(), pose_perturbations()
    assert len(first) == 13
    for a, b in zip(first, second, strict=True):
        assert np.array_equal(a.homogeneous, b.homogeneous)
    assert first[0].isIdentity()
    shifts = sorted(float(np.linalg.norm(e.translation)) for e in first[1:])
    angles = sorted(float(np.linalg.norm(pin.log3(e.rotation))) for e in first[1:])
    assert shifts[-6:] == pytest.approx([POSE_SHIFT] * 6)
    assert angles[-6:] == pytest.approx([POSE_TILT] * 6)
    assert shifts[:6] == pytest.approx([0.0] * 6) and angles[:6] == pytest.approx([0.0] * 6)


def test_a_shifted_sphere_slides_its_contacts_on_the_surface():
    sphere = load("sphere_40mm")
    radius = float(np.linalg.norm(sphere.mesh.vertices, axis=1).max())
    contacts = ContactSet(np.array([[radius, 0, 0], [0, radius, 0]]),
                          np.array([[1.0, 0, 0], [0, 1.0, 0]]), ("thumb_distal", "index_distal"))
    same = perturbed_contacts(sphere, contacts, pin.SE3.Identity())
    assert np.allclose(same.positions, contacts.positions, atol=2e-4)
    shift = pin.SE3(np.eye(3), np.array([POSE_SHIFT, 0.0, 0.0]))
    moved = perturbed_contacts(sphere, contacts, shift)
    # the pad on the shift's axis stays; the pad beside it tilts by atan(shift / radius)
    assert np.allclose(moved.positions[0], [radius, 0, 0], atol=3e-4)
    tilt = math.acos(float(moved.normals[1] @ [0, 1.0, 0]))
    assert tilt == pytest.approx(math.atan(POSE_SHIFT / radius), abs=math.radians(1.5))
    assert moved.normals[1][0] < 0  # towards -x: the hand's point is at -shift in the object
    assert moved.links == contacts.links


@pytest.fixture(scope="module")
def ball_grasp(hand):
    ball = load("sphere_40mm")
    return ball, plan_grasp(hand, ball, "schlesinger/three-finger-pinch", seed=0, seeds=1)


def test_holding_under_perturbations_matches_the_lp(hand, ball_grasp):
    ball, grasp = ball_grasp
    result = robustness(hand, ball, grasp)
    assert isinstance(result, Robustness)
    assert -1.0 <= result.score <= 1.0 and 0.0 <= result.holds_fraction <= 1.0
    contacts = ContactSet(np.array([c.position for c in grasp.contacts]),
                          np.array([c.normal for c in grasp.contacts]),
                          tuple(c.link for c in grasp.contacts))
    pose = pin.SE3(grasp.wrist).inverse()
    margins = holding_margins(hand, ball, grasp)
    assert margins.shape == (13, len(FRICTIONS))
    # the identity row is the LP on the contacts projected onto the surface (they move < 1 mm)
    projected = perturbed_contacts(ball, contacts, pin.SE3.Identity())
    assert np.linalg.norm(projected.positions - contacts.positions, axis=1).max() < 1e-3
    for j, mu in enumerate(FRICTIONS):
        statics = Statics(hand, grasp.q, pose, projected, mu, ball.characteristic_length,
                          collided_normal_error(ball))
        held = max_object_mass(hand, grasp.q, pose, projected, mu, ball.characteristic_length,
                               statics=statics, reserves=False)
        assert margins[0, j] == pytest.approx(held / (MASS_FACTOR * ball.mass), rel=1e-9)
        # the joints' friction and near stops only add to what the tendons hold
        with_reserves = max_object_mass(hand, grasp.q, pose, projected, mu,
                                        ball.characteristic_length, statics=statics)
        assert with_reserves >= held - 1e-9
    # more friction only widens the cones
    assert np.all(np.diff(margins, axis=1) >= -1e-6)
    assert result.worst_margin == pytest.approx(margins.min())
    assert result.holds_fraction == pytest.approx(np.mean(margins >= 1.0))
    assert result.antipodal_margin_deg is None  # three digits: not a pinch
    assert result.palm_contact is False
    assert (result.holds_fraction < 1.0) == any("perturbed" in r for r in result.reasons)
    # the closing's margin is closing_contacts' own, and a reason exactly when below 1
    distances = HandObjectDistances(hand, convex_parts(ball))
    made = closing_margin(hand, ball, distances, grasp, get_posture(grasp.posture))
    assert result.closing_margin == pytest.approx(made, rel=1e-9)
    assert (made < 1.0) == any("closing" in r for r in result.reasons)


def test_turning_a_sphere_about_its_centre_changes_nothing(hand, ball_grasp):
    ball, grasp = ball_grasp
    margins = holding_margins(hand, ball, grasp)
    assert len(margins) == len(pose_perturbations())
    # rows 7-12 turn the object about its centre: the same surface under the same pads
    assert margins[0].max() > 0.5  # it holds something, so the comparison means something
    for row in margins[7:]:
        assert row == pytest.approx(margins[0], rel=0.1, abs=0.02)


def test_a_power_grasp_without_the_palm_says_so(hand):
    bottle = load("bottle_550ml")
    grasp = plan_grasp(hand, bottle, "schlesinger/cylindrical", seed=0)
    result = robustness(hand, bottle, grasp)
    palm = any(c.link == "palm" for c in grasp.contacts)
    assert result.palm_contact == palm
    assert ("power grasp without a palm contact" in result.reasons) == (not palm)


def test_candidate_preshapes_are_deterministic_distinct_and_in_range(hand):
    from cyjplan.sim.grasp_candidates import PRESHAPE_OFFSET, preshape_variant
    from cyjplan.taxonomy import posture

    template = posture("schlesinger/cylindrical")
    assert preshape_variant(hand, template, 0) is template
    variants = [preshape_variant(hand, template, k) for k in range(1, 7)]
    assert variants[0] == preshape_variant(hand, template, 1)
    shapes = [tuple(sorted(v.preshape.items())) for v in variants]
    assert len(set(shapes)) == len(shapes)
    for variant in variants:
        assert variant.id == template.id
        for joint, value in variant.preshape.items():
            i = hand.q_names.index(joint)
            assert hand.lower[i] <= value <= hand.upper[i]
            assert abs(value - template.preshape[joint]) <= 2 * PRESHAPE_OFFSET + 1e-12
    closed = variants[0].preshape["index_mcp"] - template.preshape["index_mcp"]
    assert closed == pytest.approx(PRESHAPE_OFFSET)
    assert variants[2].preshape["index_mcp"] == template.preshape["index_mcp"]


def test_validated_search_is_bounded_by_its_timeout(hand):
    from cyjplan.exceptions import PlanningTimeout
    from cyjplan.sim.grasp_search import plan_grasp_motion

    with pytest.raises(PlanningTimeout, match="grasp candidate 0"):
        plan_grasp_motion(hand, "bottle_550ml", "schlesinger/cylindrical", validate=True,
                          timeout=1e-9)


def test_the_facade_is_the_validated_search():
    import cyjplan
    from cyjplan.sim import grasp_search

    assert cyjplan.plan_grasp_motion is grasp_search.plan_grasp_motion


def _contact(link, position, normal):
    return Contact(link, np.array(position, dtype=float), np.array(normal, dtype=float), 0.0)


def test_a_pinch_patch_acts_through_its_best_aligned_pair(ball_grasp):
    _, grasp = ball_grasp
    thumb = [_contact("thumb_distal", [-R, 0, z], [-1.0, 0, 0]) for z in (0.0, 0.005)]
    index = [_contact("index_distal", [R, 0, 0.005], [1.0, 0, 0])]
    pinch = replace(grasp, contacts=(*thumb, *index))
    assert pinch_margin(pinch, 0.4) == pytest.approx(math.atan(0.4), abs=1e-12)
    off = replace(grasp, contacts=(thumb[0], *index))
    assert pinch_margin(off, 0.4) == pytest.approx(math.atan(0.4) - math.atan(0.005 / (2 * R)))
    third = _contact("middle_distal", [0, R, 0], [0, 1.0, 0])
    assert pinch_margin(replace(grasp, contacts=(*thumb, *index, third)), 0.4) is None


def test_a_candidates_motion_gets_its_share_of_the_time_left():
    from cyjplan.deadline import Deadline
    from cyjplan.sim.grasp_search import MOTION_BUDGET, motion_budget

    assert motion_budget(Deadline(), 4).seconds == MOTION_BUDGET
    assert motion_budget(Deadline(400.0), 4).seconds == pytest.approx(100.0, abs=0.1)
    assert motion_budget(Deadline(100.0), 4).seconds == pytest.approx(MOTION_BUDGET, abs=0.1)
    assert motion_budget(Deadline(30.0), 4).seconds == pytest.approx(30.0, abs=0.1)
    assert motion_budget(Deadline(400.0), 1).seconds == pytest.approx(400.0, abs=0.1)


def test_a_candidate_whose_motion_runs_out_of_its_budget_is_left_for_the_next(hand,
                                                                              monkeypatch):
    from cyjplan.deadline import Deadline
    from cyjplan.exceptions import NoSolutionFound, PlanningTimeout
    from cyjplan.sim import grasp_search
    from cyjplan.taxonomy import posture

    given = []

    def motion(hand, obj, grasp, timeout=None):  # plan_motion with a time bound
        given.append(timeout)
        if len(given) == 1:
            raise PlanningTimeout("motion", timeout.seconds, timeout.seconds)
        raise NoSolutionFound("no collision-free closing")

    monkeypatch.setattr(grasp_search, "plan_motion", motion)
    stages = []
    found = grasp_search.search(hand, load("sphere_40mm"), posture("cutkosky/14-tripod"), 2,
                                timeout=Deadline(400.0), on_stage=stages.append)
    assert found.found is None
    tried = [a for a in found.attempts if a.stage != "grasp"]
    assert [a.stage for a in tried] == ["motion"] * len(tried) and len(tried) == len(given)
    assert "over its" in tried[0].reason and "budget" in tried[0].reason
    assert given[0].seconds == pytest.approx(200.0, abs=5.0)  # 400 s over 2 candidates
    if len(tried) == 2:
        assert "no collision-free closing" in tried[1].reason
    assert stages[0] == "grasp" and "motion" in stages
    with pytest.raises(PlanningTimeout):  # the search's own bound is not a candidate's
        grasp_search.search(hand, load("sphere_40mm"), posture("cutkosky/14-tripod"), 2,
                            timeout=1e-6)
