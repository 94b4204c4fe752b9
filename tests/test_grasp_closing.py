"""The closing of a planned grasp motion flexes its digits; it does not extend them.

Nothing extends a flexion joint while the digits close: the motors only pay their flexors
out, the extensor SMA modules stay cold, and the joint's dry friction holds it. In MuJoCo a
joint the closing asked to extend ended where the approach had left it, as far off its plan
as the extension asked (canonical set of 2026-12-17: the pen's ring and little MCPs 60 and
56 deg in the two-finger pinch, the medium wrap's thumb CMC flexion 26 deg; real set: the
block's little MCP 28 deg, the orange's ring and little MCPs 30 and 28 deg).

The way in therefore keeps every flexion coordinate of the grasping digits at or below the
grasp's angle (``cyjplan.motion.grasp_motion``): first all of them, then only the PIPs and
the thumb IP, then none, where the approach collides otherwise; a digit that takes no part in
the grasp (the pinch's and the tripod's ring and little) stays where the way in left it.
"""

import numpy as np
import pytest

from cyjplan.grasp import plan_grasp
from cyjplan.motion import plan_motion
from cyjplan.motion.phase import Phase
from cyjplan.objects import load

TOLERANCE = np.radians(1.0)
"""Largest extension [rad] of a flexion coordinate over the closing (the QP-IK's rounding)."""


def _closing_extension(hand, motion) -> dict[str, float]:
    """Per flexion coordinate, how far [rad] the closing extends it (start minus end, >= 0)."""
    closing = [i for i, label in enumerate(motion.phases) if label.phase is Phase.CLOSE]
    start, end = motion.q[closing[0] - 1], motion.q[closing[-1]]
    return {name: float(start[j] - end[j]) for j, name in enumerate(hand.q_names)
            if not name.endswith(("_abd", "_rot"))}


@pytest.mark.slow
@pytest.mark.parametrize(("name", "posture"), [
    ("pen", "schlesinger/two-finger-pinch"),
    ("cylinder_medium", "cutkosky/3-medium-wrap"),
    ("tennis_ball", "cutkosky/14-tripod"),
    ("sphere_65mm", "cutkosky/11-power-sphere"),
])
def test_the_closing_extends_no_flexion_joint(hand, name, posture):
    obj = load(name)
    grasp = plan_grasp(hand, obj, posture, seed=0)
    motion = plan_motion(hand, obj, grasp)
    extension = _closing_extension(hand, motion)
    worst = max(extension, key=extension.get)
    assert extension[worst] <= TOLERANCE, (
        f"the closing extends {worst} by {np.degrees(extension[worst]):.1f} deg")


@pytest.mark.slow
@pytest.mark.parametrize(("name", "posture"), [
    ("pen", "schlesinger/two-finger-pinch"),
    ("tennis_ball", "cutkosky/14-tripod"),
])
def test_the_executed_closing_with_friction_ends_no_joint_curled_past_its_plan(hand, name,
                                                                              posture):
    """The schedule's executed path with the joints' dry friction (what MuJoCo and the hand
    do) ends the closing with no flexion coordinate more flexed than the plan: the way in
    used to curl the pen's and the tripod's ring and little MCPs 56-60 deg past it there."""
    from cyjplan.schedule import compile_schedule, reconstruct

    obj = load(name)
    grasp = plan_grasp(hand, obj, posture, seed=0)
    schedule = compile_schedule(hand, plan_motion(hand, obj, grasp))
    path = reconstruct(hand, schedule, friction=True, collisions=False)
    plan = schedule.plan
    closed = max(i for i, label in enumerate(plan.phases) if label.phase is Phase.CLOSE)
    at = min(int(np.searchsorted(path.times, plan.times[closed])), len(path.times) - 1)
    flexion = [j for j, n in enumerate(hand.q_names) if not n.endswith(("_abd", "_rot"))]
    past = path.q[at][flexion] - plan.q[closed][flexion]
    worst = int(np.argmax(past))
    assert past[worst] <= TOLERANCE, (
        f"{hand.q_names[flexion[worst]]} ends {np.degrees(past[worst]):.1f} deg past its plan")
