"""Objects in a pen cup are grasped and lifted out of it in MuJoCo.

The cup's gap (:data:`~cyjplan.grasp.support.HOLDER_GAP`) sets how far a pointed foot lets the
object lean before the hand arrives, which the plan (for the object standing upright) does
not know of: at 1.5 mm the pen leaned 4-5 deg and its two-finger pinch was lost as its foot
left the cup (the cup had been taking the push of the thumb); at 0.5 mm the cup held the
pen's foot against the closing of the thumb-2-finger grasp, which then slipped.
"""

import pytest

from cyjplan.grasp.support import support_of
from cyjplan.motion import Trajectory
from cyjplan.motion.collision import MotionChecker
from cyjplan.objects import load
from cyjplan.schedule import compile_schedule
from cyjplan.sim import validate
from cyjplan.taxonomy import posture


@pytest.mark.slow
@pytest.mark.parametrize("posture_id", ["schlesinger/two-finger-pinch",
                                        "cutkosky/8-thumb-2-finger"])
def test_the_pen_is_lifted_out_of_its_cup(hand, plans, posture_id):
    pen = load("pen")
    assert support_of(pen).kind == "holder"
    grasp, motion = plans.motion("pen", posture_id)
    schedule = compile_schedule(hand, Trajectory.from_samples(motion),
                                object_check=MotionChecker(hand, pen, grasp))
    report = validate(hand, pen, schedule, posture=posture(posture_id), seed=0)
    assert report.success, report.failure
    assert report.lift_height > 0.08
