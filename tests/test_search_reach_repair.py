"""A start the SMA wires cannot execute, run again with those coordinates at rest."""

import numpy as np

from cyjplan.grasp import plan_grasp, plan_grasps
from cyjplan.grasp.reach_repair import repaired, rest_limits
from cyjplan.grasp.search import context
from cyjplan.grasp.sma_reach import sma_reachable, sma_shortfalls
from cyjplan.objects import load
from cyjplan.taxonomy import posture
from cyjplan.tendons.reach import reachable_bounds
from tests.test_sma_reach import ADDUCTED_THUMB, ADDUCTED_WRIST


def _adducted(hand) -> np.ndarray:
    q = hand.neutral()
    for name, value in ADDUCTED_THUMB.items():
        q[hand.q_names.index(name)] = value
    return q


def test_rest_limits_hold_only_the_stalled_coordinate_at_rest(hand):
    """The adducted thumb's CMC ab/ad (7.04 N against 30 + 12.4 mN m) rests; nothing else."""
    lower, upper = reachable_bounds(hand)
    limits = rest_limits(hand, lower, upper, _adducted(hand), np.array(ADDUCTED_WRIST))
    assert limits is not None
    thumb = hand.q_names.index("thumb_cmc_abd")
    assert limits[0][thumb] == limits[1][thumb] == 0.0
    others = np.arange(hand.nq) != thumb
    assert np.array_equal(limits[0][others], lower[others])
    assert np.array_equal(limits[1][others], upper[others])
    assert lower[thumb] <= 0.0 < upper[thumb]  # the caller's bounds are left as they were


def test_no_limits_where_the_wires_reach(hand):
    lower, upper = reachable_bounds(hand)
    assert rest_limits(hand, lower, upper, hand.neutral(), np.eye(4)) is None
    q = _adducted(hand)
    q[hand.q_names.index("thumb_cmc_abd")] = 0.0  # the thumb left at rest: nothing to move
    assert rest_limits(hand, lower, upper, q, np.array(ADDUCTED_WRIST)) is None


def test_a_repaired_large_wrap_is_executable_and_ends_the_search_at_its_first_start(hand):
    """Every start of the large-diameter wrap lifts the index ab/ad against its weight (its
    held angle, 13 deg, is the least the bounds allow); run again with it at rest, start 0's grasp
    is one the wires execute, and plan_grasp stops there."""
    template = posture("cutkosky/1-large-diameter")
    obj = load(template.object)
    (first,) = plan_grasps(hand, obj, template, n=1, seed=0).q
    index = hand.q_names.index("index_mcp_abd")
    ctx = context(hand, obj, template, None, None)
    grasp = plan_grasp(hand, obj, template, seed=0)
    assert grasp.seed == 0
    assert sma_reachable(hand, grasp), sma_shortfalls(hand, np.asarray(grasp.q),
                                                      np.asarray(grasp.wrist))
    assert abs(first[index]) >= ctx.syntheses[0].lower[index] > 0.0
    assert grasp.q[index] == 0.0


def test_repaired_leaves_a_reachable_result_alone(hand):
    template = posture("cutkosky/14-tripod")
    obj = load(template.object)
    ctx = context(hand, obj, template, None, None)
    grasp = plan_grasp(hand, obj, template, seed=0)
    assert sma_reachable(hand, grasp)

    class Result:  # the two fields repaired reads
        q = np.asarray(grasp.q)
        object_pose = grasp.object_pose

    assert repaired(ctx.syntheses[0], Result(), ctx.q0, grasp.object_pose,  # type: ignore[arg-type]
                    None) is None
