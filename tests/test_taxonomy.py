"""The 22 posture templates: each geometrically distinct, as the taxonomies describe them."""

import math
from itertools import combinations

import numpy as np
import pytest

from cyjplan.exceptions import UnknownName
from cyjplan.grasp import plan_grasp
from cyjplan.objects import load
from cyjplan.taxonomy import Posture, posture, postures

WRAP_PAIRS = [
    ("schlesinger/cylindrical", "cutkosky/3-medium-wrap"),
    ("schlesinger/spherical", "cutkosky/11-power-sphere"),
    ("cutkosky/1-large-diameter", "cutkosky/2-small-diameter"),
    ("cutkosky/4-adducted-thumb", "cutkosky/5-light-tool"),
    ("schlesinger/two-finger-pinch", "cutkosky/9-thumb-index-finger"),
    ("schlesinger/side-pinch", "cutkosky/16-lateral-pinch"),
]


def _geometry(p: Posture) -> tuple:
    """What the hand does in a template: everything but its name and its canonical object."""
    preshape = tuple(sorted((k, round(v, 9)) for k, v in p.preshape.items() if v != 0.0))
    return (p.kind, p.thumb, p.digits, p.contacts, p.palm_contact, preshape, p.approach,
            p.close_order, p.lift)


def _angle(p: Posture, joint: str) -> float:
    """A pre-shape angle [deg] (0 for a joint it does not name)."""
    return math.degrees(p.preshape.get(joint, 0.0))


def test_there_are_22_templates_6_schlesinger_16_cutkosky():
    assert len(postures()) == 22
    assert len(postures("schlesinger")) == 6 and len(postures("cutkosky")) == 16
    with pytest.raises(UnknownName):
        postures("kapandji")
    with pytest.raises(UnknownName):
        posture("cutkosky/17-nothing")


def test_no_two_templates_do_the_same_thing_with_the_hand():
    for a, b in combinations(postures(), 2):
        assert _geometry(a) != _geometry(b), f"{a.id} and {b.id} are the same grasp"


@pytest.mark.parametrize(("first", "second"), WRAP_PAIRS)
def test_paired_templates_differ_in_preshape(first, second):
    a, b = posture(first), posture(second)
    assert dict(a.preshape) != dict(b.preshape)


def test_the_heavy_wraps_open_with_the_diameter():
    large, medium, small = (posture(f"cutkosky/{i}") for i in
                            ("1-large-diameter", "3-medium-wrap", "2-small-diameter"))
    for joint in ("index_mcp", "index_pip", "little_pip"):
        assert _angle(large, joint) < _angle(medium, joint) < _angle(small, joint)
    assert _angle(large, "thumb_cmc_abd") > _angle(medium, "thumb_cmc_abd") \
        > _angle(small, "thumb_cmc_abd")


def test_adducted_thumb_templates_keep_the_thumb_by_the_fingers():
    for p in postures():
        if p.kind == "power" and p.thumb == "adducted":
            assert _angle(p, "thumb_cmc_abd") <= 25.0, p.id
        if p.thumb == "opposed":
            assert _angle(p, "thumb_cmc_abd") >= 30.0, p.id


def test_every_preshape_is_within_the_joint_ranges(hand):
    for p in postures():
        for joint, value in p.preshape.items():
            if joint in hand.q_names:
                i = hand.q_names.index(joint)
                assert hand.lower[i] <= value <= hand.upper[i], (p.id, joint)


def test_power_sphere_spreads_wider_than_spherical_and_precision_fingers_fold():
    sphere, spherical = posture("cutkosky/11-power-sphere"), posture("schlesinger/spherical")
    assert _angle(sphere, "index_mcp_abd") > _angle(spherical, "index_mcp_abd")
    pinch = posture("cutkosky/9-thumb-index-finger")
    for finger in ("middle", "ring", "little"):
        assert _angle(pinch, f"{finger}_mcp") >= 60.0
        assert _angle(posture("schlesinger/two-finger-pinch"), f"{finger}_mcp") < 20.0


def test_cylindrical_and_medium_wrap_give_different_grasps_of_one_object(hand):
    bottle = load("cylinder_medium")
    a = plan_grasp(hand, bottle, "schlesinger/cylindrical", seed=0)
    b = plan_grasp(hand, bottle, "cutkosky/3-medium-wrap", seed=0)
    assert not np.allclose(a.q, b.q, atol=1e-3)


def test_untouched_names_the_closing_digits_and_the_palm_no_contact_is_on():
    from cyjplan.taxonomy import untouched

    thumb_4 = posture("cutkosky/6-thumb-4-finger")
    touching = ["thumb_distal", "thumb_distal", "middle_distal", "ring_distal"]
    assert untouched(thumb_4, touching) == " (nothing touches on the index, little)"
    assert untouched(thumb_4, touching + ["index_middle", "little_distal"]) == ""
    wrap = posture("schlesinger/cylindrical")
    assert wrap.palm_contact and untouched(wrap, []).endswith("little, palm)")
