"""Digits closing together: a wrap's on their own times arriving together, a pinch's in lockstep."""

import numpy as np
import pytest

from cyjplan.motion import Plan
from cyjplan.motion.phase import Phase, PhaseLabel
from cyjplan.schedule import compile_schedule


def _closing(hand, spelling):
    """The index and the little finger flexing in one closing phase."""
    names = list(hand.q_names)
    q0 = hand.neutral()
    q1 = q0.copy()
    q1[names.index("index_mcp")] += np.radians(60.0)
    q1[names.index("index_pip")] += np.radians(60.0)
    q1[names.index("little_mcp")] += np.radians(50.0)
    q1[names.index("little_pip")] += np.radians(50.0)
    # the little finger done halfway (as a QP-IK closing stops a digit on contact), the
    # index straight on
    q_half = 0.5 * (q0 + q1)
    for name in ("little_mcp", "little_pip"):
        q_half[names.index(name)] = q1[names.index(name)]
    return Plan.from_waypoints(hand, [q0, q_half, q1], times=[0.0, 1.0, 2.0],
                               phases=["open", spelling, spelling])


def _window(schedule):
    (window,) = [w for w in schedule.timing.phases if w.phase.phase is Phase.CLOSE]
    return window


def test_labels_spell_lockstep_and_own_times():
    wrap = PhaseLabel.parse("close:index,little")
    pinch = PhaseLabel.parse("close:index+little")
    assert wrap.digits == pinch.digits == ("index", "little")
    assert not wrap.lockstep and pinch.lockstep and wrap != pinch
    assert str(wrap) == "close:index,little" and str(pinch) == "close:index+little"
    assert PhaseLabel(Phase.CLOSE, ("index",), lockstep=False).lockstep  # one digit: moot
    with pytest.raises(Exception, match="mixes"):
        PhaseLabel.parse("close:index+little,thumb")


def test_a_wrap_arrives_together_as_fast_as_its_slowest_digit(hand):
    wrap = compile_schedule(hand, _closing(hand, "close:index,little"))
    pinch = compile_schedule(hand, _closing(hand, "close:index+little"))
    w, p = _window(wrap), _window(pinch)
    assert w.mode == "async" and p.mode == "sync"
    # the pinch keeps to the path in time: the little finger's part holds up the index in the
    # first half; the wrap's index runs its own path at full speed
    assert w.end - w.start < p.end - p.start - 0.05
    plan = wrap.plan
    moving = [c for c, names in plan.clocks.items()
              if c.endswith(".motor") and c.split(".")[0] in ("index", "little")]
    assert len(moving) == 2
    closing = [i for i, label in enumerate(plan.phases) if label.phase is Phase.CLOSE]
    for clock in moving:
        times = plan.clock_times[clock][closing]
        # every moving clock starts with the phase and reaches the grasp at its end
        assert times[-1] == pytest.approx(w.end, abs=2e-3)
        assert times[0] > w.start and times[0] < w.start + 0.2 * (w.end - w.start)
    # the phase lasts its slowest channel's travel: the global bound, nothing else moves
    assert wrap.makespan.ratio == pytest.approx(1.0, abs=0.02)
    assert pinch.makespan.ratio > wrap.makespan.ratio + 0.02


def test_a_wrap_schedule_reads_back_with_its_labels(hand):
    from cyjplan import Schedule

    wrap = compile_schedule(hand, _closing(hand, "close:index,little"))
    back = Schedule.from_json(wrap.to_json())
    assert _window(back).phase == _window(wrap).phase
    assert not _window(back).phase.lockstep
    assert back.plan.phases == wrap.plan.phases
