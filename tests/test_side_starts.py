"""Side starts of a wrap round a compact object (cyjplan.grasp.side_starts)."""

import numpy as np
import pytest

from cyjplan.grasp.placement import PALM_SURFACE, nominal_placements
from cyjplan.grasp.side_starts import CLEARANCE, SIDE_CROSSINGS, side_starts
from cyjplan.objects import load
from cyjplan.taxonomy import posture

EXTENTS = (0.100, 0.078, 0.047)  # a figurine lying on its side [m]


def test_round_object_in_a_wrap_gets_one_side_start_per_crossing():
    starts = side_starts(posture("schlesinger/spherical"), "round", EXTENTS, PALM_SURFACE)
    assert len(starts) == len(SIDE_CROSSINGS)
    for start, angle in zip(starts, SIDE_CROSSINGS, strict=True):
        axis = start.rotation[:, 2]  # the object's z axis in the palm frame
        assert abs(axis[2]) < 1e-12  # in the palm plane: across the palm
        expected = np.array([-np.sin(np.radians(angle)), np.cos(np.radians(angle)), 0.0])
        np.testing.assert_allclose(axis, expected, atol=1e-12)
        # the widest flank (half of 100 mm) clear of the palm's surface
        assert start.translation[2] == pytest.approx(PALM_SURFACE - 0.050 - CLEARANCE)


@pytest.mark.parametrize("template, shape", [
    ("cutkosky/6-thumb-4-finger", "round"),  # tips: the pads' own start
    ("schlesinger/spherical", "flat"),
    ("schlesinger/spherical", "elongated"),
    ("schlesinger/hook", "round"),
])
def test_no_side_starts_but_for_a_round_object_in_a_wrap(template, shape):
    assert side_starts(posture(template), shape, EXTENTS, PALM_SURFACE) == ()


def test_side_starts_follow_the_top_down_start_of_a_round_object(hand):
    spherical = posture("schlesinger/spherical")
    q0 = hand.q_from_joints({k: v for k, v in spherical.preshape.items() if k in hand.q_names})
    ball = load("tennis_ball")
    starts, direction, across = nominal_placements(hand, ball, spherical, q0)
    assert across == (False,) + (True,) * len(SIDE_CROSSINGS)
    np.testing.assert_allclose(starts[0].rotation, np.eye(3))  # the top-down start first
    np.testing.assert_allclose(direction, [0.0, 0.0, -1.0])
