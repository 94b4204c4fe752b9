"""The failure text of a validation run: where the object went, in the order it happened."""

import math

from cyjplan.sim.report import failure_reason


def test_a_push_before_the_lift_is_said_last():
    pushed = (0.029, math.radians(12.0))
    text = failure_reason(False, 0.0, 0.0, 0.08, "table", (), pushed=pushed)
    assert text.startswith("not lifted (rose 0 mm of 80)")  # the cause the bench groups by
    assert text.endswith(
        "after it moved 29 mm, 12 deg on the table between its settle and the lift")
    lost = failure_reason(False, 0.0, 0.019, 0.08, "table", (), pushed=pushed)
    assert lost.startswith("lost during the lift") and "moved 29 mm" in lost
    both = failure_reason(False, -0.3, 0.0, 0.08, "stand", (), dropped=True,
                          unsettled=(0.004, 0.12), pushed=(0.01, 0.0))
    assert both.startswith("not at rest where planned") and "knocked off" in both
    assert both.endswith("moved 10 mm, 0 deg on the stand between its settle and the lift")


def test_no_push_and_no_failure_say_nothing_more():
    assert "moved" not in failure_reason(False, 0.0, 0.0, 0.08, "table", ())
    assert failure_reason(True, 0.1, 0.1, 0.08, "table", (), pushed=(0.01, 0.0)) == ""


def test_a_joint_far_from_its_plan_is_named():
    text = failure_reason(False, 0.0, 0.0, 0.08, "table", (),
                          off_plan=("thumb_ip", math.radians(25.6)), pushed=(0.004, 0.0))
    assert text == ("not lifted (rose 0 mm of 80), with thumb_ip 26 deg off its plan at the end "
                    "of the closing, after it moved 4 mm, 0 deg on the table between its settle "
                    "and the lift")
    close = failure_reason(False, 0.0, 0.0, 0.08, "table", (), off_plan=("index_pip", 0.05))
    assert "off its plan" not in close
