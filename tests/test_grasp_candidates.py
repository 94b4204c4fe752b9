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
