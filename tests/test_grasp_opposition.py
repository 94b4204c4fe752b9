"""The thumb of a fingertip grasp of a small ball opposes the fingers (a known gap)."""

import numpy as np
import pytest

import cyjplan
from cyjplan.grasp import plan_grasp


def opposition_error(grasp) -> float:
    """|n_thumb + mean n_fingers| of the distal contacts' object normals (0: opposed)."""
    thumb = [c.normal for c in grasp.contacts if c.link == "thumb_distal"]
    fingers = [c.normal for c in grasp.contacts
               if c.link.endswith("_distal") and not c.link.startswith("thumb")]
    assert thumb and fingers
    return float(np.linalg.norm(np.mean(thumb, axis=0) + np.mean(fingers, axis=0)))


def test_opposition_error_of_opposed_and_side_by_side_normals():
    class C:
        def __init__(self, link, normal):
            self.link, self.normal = link, np.array(normal, float)

    class G:
        def __init__(self, contacts):
            self.contacts = contacts

    opposed = G([C("thumb_distal", [0, 1, 0]), C("index_distal", [0, -1, 0])])
    same = G([C("thumb_distal", [0, -1, 0]), C("index_distal", [0, -1, 0])])
    assert opposition_error(opposed) == pytest.approx(0.0)
    assert opposition_error(same) == pytest.approx(2.0)


@pytest.mark.xfail(strict=True, reason="every verified precision sphere of the 40 mm ball puts "
                   "the thumb pad beside the middle finger (error 1.47-1.52 over the 10 distinct "
                   "grasps of 32 starts; none holds in MuJoCo). The thumb ends at its travel's "
                   "end (CMC abducted and rotated fully, MCP straight); starts from a "
                   "configuration whose pads oppose on a 40 mm sphere (error 0.32) also end at "
                   "1.43-1.58. In MuJoCo the thumb then has no contact at the lift's start: "
                   "index (+x) and little (-x) pinch the ball alone, so it slips along x")
def test_precision_sphere_of_the_40mm_ball_opposes_the_thumb():
    hand = cyjplan.load_hand()
    grasp = plan_grasp(hand, "sphere_40mm", "cutkosky/13-precision-sphere", seed=0)
    assert opposition_error(grasp) < 1.0
