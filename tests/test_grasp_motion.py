"""The grasp motion: phases in order, limits, collision-free away from the intended contacts."""

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.exceptions import NoSolutionFound
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.grasp.planner import plan_grasp
from cyjplan.motion import plan_grasp_motion, plan_motion
from cyjplan.objects import load

PHASES = ("open", "preshape", "approach", "close", "squeeze", "lift")


@pytest.mark.parametrize(
    "posture",
    ["schlesinger/cylindrical", "schlesinger/spherical", "cutkosky/9-thumb-index-finger",
     "cutkosky/15-hook-platform"],
)
def test_motion_of_a_grasp(hand, posture):
    from cyjplan.taxonomy import posture as get

    template = get(posture)
    obj = load(template.object)
    grasp, motion = plan_grasp_motion(hand, obj, template.id)
    # Phases appear in order, each at least once.
    kinds = [phase.split(":")[0] for phase in motion.phases]
    order = [PHASES.index(k) for k in kinds]
    assert order == sorted(order) and set(kinds) == set(PHASES)
    assert np.all(np.diff(motion.times) > 0)
    # Starts open, reaches the grasp before the squeeze, lifts 10 cm.
    assert np.allclose(motion.q[0], hand.neutral())
    last_close = max(i for i, k in enumerate(kinds) if k == "close")
    assert np.allclose(motion.q[last_close], grasp.q)
    lift = motion.wrist[-1][:3, 3] - motion.wrist[last_close][:3, 3]
    assert lift == pytest.approx([0.0, 0.0, 0.10], abs=1e-9)
    # Limits (the coupling is built into q) and sampling fine enough to check collisions.
    for q in motion.q:
        assert hand.within_limits(q)
    assert np.max(np.abs(np.diff(motion.q, axis=0))) <= np.radians(1.0) + 1e-9
    steps = np.linalg.norm(np.diff(motion.wrist[:, :3, 3], axis=0), axis=1)
    assert steps.max() <= 0.002 + 1e-9
    # Collision-free before contact: no link within the object until the hand closes.
    distances = HandObjectDistances(hand, convex_parts(obj))
    touching = set(grasp.contact_links)
    for q, wrist, kind in zip(motion.q, motion.wrist, kinds, strict=True):
        if kind in ("squeeze", "lift"):
            continue
        for link in distances.links(q, pin.SE3(wrist).inverse()):
            floor = -1e-3 if link.name in touching else -1e-4
            assert link.distance >= floor, (kind, link.name, link.distance)
        assert hand.min_self_distance(q)[0] > -1e-4


def test_motion_refuses_a_grasp_it_cannot_reach(hand):
    obj = load("cylinder_medium")
    grasp = plan_grasp(hand, obj, "cutkosky/3-medium-wrap")
    # The same grasp with the object moved into the palm: no collision-free approach.
    sunk = pin.SE3(np.array(grasp.wrist)) * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.03]))
    from dataclasses import replace

    with pytest.raises(NoSolutionFound):
        plan_motion(hand, obj, replace(grasp, wrist=sunk.homogeneous))
