"""The validated search's candidates: distinct grasps, planned on demand."""


import numpy as np
import pinocchio as pin
import pytest

from cyjplan.deadline import Deadline
from cyjplan.grasp import problems
from cyjplan.grasp.planner import DISTINCT_SHIFT, DISTINCT_TURN
from cyjplan.objects import load
from cyjplan.sim.grasp_candidates import CandidateSource, apart
from cyjplan.taxonomy import posture


class _Wrist:
    def __init__(self, wrist):
        self.wrist = wrist


def _moved(shift, turn):
    pose = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, turn), np.array([shift, 0.0, 0.0]))
    return _Wrist(pose.homogeneous)


def test_apart_is_a_shift_or_a_turn_beyond_the_distinct_bounds():
    origin = _moved(0.0, 0.0)
    assert not apart(origin, _moved(0.9 * DISTINCT_SHIFT, 0.9 * DISTINCT_TURN))
    assert apart(origin, _moved(1.1 * DISTINCT_SHIFT, 0.0))
    assert apart(origin, _moved(0.0, 1.1 * DISTINCT_TURN))
    assert apart(_moved(1.1 * DISTINCT_SHIFT, 0.0), origin)


@pytest.mark.slow
def test_later_candidates_are_distinct_grasps_that_satisfy_the_template(hand):
    template = posture("cutkosky/14-tripod")
    source = CandidateSource(hand, load("sphere_40mm"), template, 0, Deadline(600.0))
    found = [source.plan(index) for index in range(3)]
    kept = [c for c in found if not isinstance(c, str)]
    assert len(kept) >= 2, found
    for i, a in enumerate(kept):
        assert not problems(a.grasp, template)
        for b in kept[i + 1:]:
            assert apart(a.grasp, b.grasp)
    again = source.plan(3)
    assert isinstance(again, str) or all(apart(again.grasp, c.grasp) for c in kept)


def test_a_preshape_variant_starts_from_its_own_preshape(hand):
    from cyjplan.grasp.search import context
    from cyjplan.sim.grasp_candidates import preshape_variant

    obj, template = load("tennis_ball"), posture("cutkosky/14-tripod")
    variant = preshape_variant(hand, template, 1)  # the fingers closed by the offset
    assert variant.id == template.id and dict(variant.preshape) != dict(template.preshape)
    base = context(hand, obj, template, None, None)  # cached first, as the search does
    moved = context(hand, obj, variant, None, None)
    expected = hand.q_from_joints(
        {k: v for k, v in variant.preshape.items() if k in hand.q_names})
    np.testing.assert_allclose(moved.q0, expected)
    assert not np.allclose(moved.q0, base.q0)
    assert context(hand, obj, template, None, None) is base
