"""The thumb of a fingertip grasp of a small ball opposes the fingers."""

import numpy as np
import pytest

import cyjplan
from cyjplan.grasp import plan_grasp
from cyjplan.grasp.opposition import OPPOSITION_LIMIT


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


def test_precision_sphere_of_the_40mm_ball_opposes_the_thumb():
    """The thumb pushes across the ball's centre against the fingers (it did not at 1324aa1).

    There every verified grasp put the thumb pad beside the middle finger (error 1.47-1.52)
    and none held in MuJoCo; the precision variant's across rows
    (:data:`cyjplan.grasp.thumb_opposition.ACROSS_WEIGHT`) bring the ball out to where the
    thumb meets it from the wrist's side.
    """
    hand = cyjplan.load_hand()
    grasp = plan_grasp(hand, "sphere_40mm", "cutkosky/13-precision-sphere", seed=0)
    assert opposition_error(grasp) < OPPOSITION_LIMIT
    thumb = np.mean([c.position for c in grasp.contacts if c.link == "thumb_distal"], axis=0)
    fingers = np.mean([c.position for c in grasp.contacts
                       if c.link.endswith("_distal") and not c.link.startswith("thumb")], axis=0)
    # object frame, the ball's centre at the origin: thumb and fingers in opposite hemispheres
    assert float(thumb @ fingers) < 0.0
