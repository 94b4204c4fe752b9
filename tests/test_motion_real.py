"""The grasp motion on a real mesh: links touching at the grasp, the time bound, fast failure."""

import time
from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.deadline import Deadline
from cyjplan.exceptions import NoSolutionFound, PlanningTimeout
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.motion import plan_motion
from cyjplan.objects.real_set import load_real

OBJECT, POSTURE = "bread_roll", "schlesinger/spherical"


@pytest.fixture(scope="module")
def roll():
    return load_real(OBJECT)


@pytest.fixture(scope="module")
def roll_grasp(hand, roll):
    import cyjplan

    return cyjplan.plan_grasp(hand, roll, POSTURE, seed=0)


def test_links_touching_at_the_grasp_may_touch_and_the_rest_stay_clear(hand, roll, roll_grasp):
    """The grasp's contacts are measured on the mesh, the motion's checks on its convex parts
    (which hull it): a link a fraction of a millimetre off the mesh may overlap the parts at the
    grasp. The motion must reach that grasp, with every other link clear all the way."""
    distances = HandObjectDistances(hand, convex_parts(roll))
    wrist = pin.SE3(np.array(roll_grasp.wrist))
    at_grasp = {link.name: link.distance
                for link in distances.links(np.array(roll_grasp.q), wrist.inverse())}
    extra = {name for name, d in at_grasp.items()
             if d < 0.0 and name not in roll_grasp.contact_links}
    assert extra, "this grasp has no link overlapping the parts outside its contacts"
    assert min(at_grasp.values()) > -1e-3  # the grasp itself within the contact bound
    touching = set(roll_grasp.contact_links) | extra

    start = time.perf_counter()
    motion = plan_motion(hand, roll, roll_grasp, timeout=120.0)
    assert time.perf_counter() - start < 60.0
    kinds = [label.phase.value for label in motion.phases]
    last_close = max(i for i, k in enumerate(kinds) if k == "close")
    assert np.allclose(motion.q[last_close], roll_grasp.q)
    approach = [i for i, k in enumerate(kinds) if k == "approach"]
    for i, (q, pose) in enumerate(zip(motion.q, motion.wrist, strict=True)):
        if kinds[i] in ("squeeze", "lift"):
            continue
        for link in distances.links(q, pin.SE3(pose).inverse()):
            floor = -1e-3 if link.name in touching else -1e-4
            assert link.distance >= floor, (kinds[i], link.name, link.distance)
        assert hand.min_self_distance(q)[0] > -1e-4
    # the approach ends open: nothing that does not touch at the grasp touches on the way in
    end = pin.SE3(motion.wrist[approach[-1]]).inverse()
    clear = [link for link in distances.links(motion.q[approach[-1]], end)
             if link.name not in touching]
    assert min(link.distance for link in clear) >= -1e-4


def test_a_timeout_raises_planning_timeout_in_the_motion_stage(hand, roll, roll_grasp):
    with pytest.raises(PlanningTimeout) as caught:
        plan_motion(hand, roll, roll_grasp, timeout=1e-6)
    assert caught.value.stage == "motion"
    assert caught.value.seconds == pytest.approx(1e-6)
    # a Deadline already running is shared, not restarted
    deadline = Deadline(0.01)
    time.sleep(0.02)
    with pytest.raises(PlanningTimeout) as caught:
        plan_motion(hand, roll, roll_grasp, timeout=deadline)
    assert caught.value.elapsed >= 0.02


def test_a_grasp_that_itself_collides_fails_at_once(hand, roll, roll_grasp):
    """The object moved 2 cm into the palm: no approach can end there, so none is tried."""
    sunk = pin.SE3(np.array(roll_grasp.wrist)) * pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.02]))
    start = time.perf_counter()
    with pytest.raises(NoSolutionFound, match="the grasp itself collides"):
        plan_motion(hand, roll, replace(roll_grasp, wrist=sunk.homogeneous))
    assert time.perf_counter() - start < 10.0



def test_the_way_in_never_flexes_a_pip_or_the_thumb_ip_past_the_grasp(hand):
    """Only flexors turn a PIP or the thumb IP back (the IP's spring is weaker than its
    friction): the pre-shape and the approach keep them at or below the grasp's angle, so the
    closing only flexes them. On the 40 mm ball's precision sphere the way in used to curl
    the middle PIP to 97 deg for a grasp at 75 deg; MuJoCo's finger then stayed there."""
    import cyjplan
    from cyjplan.motion.grasp_motion import _flexor_only

    curl = _flexor_only(hand)
    names = {n for n, c in zip(hand.q_names, curl, strict=True) if c}
    assert names == {"index_pip", "middle_pip", "ring_pip", "little_pip", "thumb_ip"}
    grasp = cyjplan.plan_grasp(hand, "sphere_40mm", "cutkosky/13-precision-sphere", seed=0)
    motion = plan_motion(hand, "sphere_40mm", grasp, timeout=120.0)
    kinds = [label.phase.value for label in motion.phases]
    q_grasp = np.array(grasp.q)
    way_in = [q for q, k in zip(motion.q, kinds, strict=True) if k in ("open", "preshape",
                                                                       "approach")]
    assert way_in
    assert np.all(np.array(way_in)[:, curl] <= q_grasp[curl] + 1e-9)
