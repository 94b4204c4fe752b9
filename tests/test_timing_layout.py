"""The phases' lay-out with a deferred pre-shape: closed-form two-clock cases.

Clock ``a`` curls out of the way in the pre-shape (6 s) and does nothing after; clock ``b``
pre-shapes for 2 s and closes for 3 s; the approach and the lift take 1 s each, nothing
moving. One after another: 6 + 1 + 3 + 1 = 11 s. The global bound: the fixed 2 s plus the
longest travel, a's 6 s: 8 s. A deferred tail goes on through the approach without stopping
(the wrist moves, a digit finishes its pre-shape), so cutting the pre-shape when b is done
(2 s) runs a's last 4 s during the approach and b's closing: max(a's 6 s, b's 2 + 1 + 3 s)
and the lift, 7 s, below the global bound (which counts the approach whole). A cut before a's
knot at 3 s still ends the pre-shape at 2 s (no clock stops later); a cut at 3 s or later
costs what it is late by.
"""

import numpy as np
import pytest

from cyjplan.motion.phase import Phase, PhaseLabel
from cyjplan.schedule.blocks import Block
from cyjplan.schedule.clocks import Clocks
from cyjplan.schedule.deferral import CUT_STEP, _narrowed, free_cut
from cyjplan.schedule.layout import Cut, cut_candidate, lay_out
from cyjplan.schedule.timing import Timeline

CLOCKS = Clocks({"a.motor": (0,), "b.motor": (1,)}, {"a.motor": "a", "b.motor": "b"}, {})
# per phase, each clock's interval durations [ms]
DURATIONS = {
    "ready": {"a.motor": [0.0], "b.motor": [0.0]},
    "preshape": {"a.motor": [1000.0] * 6, "b.motor": [1000.0] * 2 + [0.0] * 4},
    "approach": {"a.motor": [1000.0], "b.motor": [1000.0]},
    "close": {"a.motor": [0.0] * 3, "b.motor": [1000.0] * 3},
    "lift": {"a.motor": [1000.0], "b.motor": [1000.0]},
}


def _blocks(close_mode="async"):
    def block(phase, first, last, static):
        fixed = np.full(last - first, 1000 if static and phase != "ready" else 0, dtype=np.int64)
        label = PhaseLabel(Phase.CLOSE, ("b",)) if phase == "close" else PhaseLabel(Phase(phase))
        mode = "sync" if static else (close_mode if phase == "close" else "async")
        groups = [] if mode == "sync" else [["a.motor"], ["b.motor"]]
        return Block(label, first, last, static, static, fixed, mode, groups)

    return [block("ready", 0, 1, True), block("preshape", 1, 7, False),
            block("approach", 7, 8, True), block("close", 8, 11, False),
            block("lift", 11, 12, True)]


def _durations(block):
    return {c: list(d) for c, d in DURATIONS[block.phase.phase.value].items()}


def _movers(block):
    return {c for c, d in _durations(block).items() if sum(d) > 0 and not block.static}


class _Layout:
    """What the cut search needs of a timer: the phases, a cut and a lay-out."""

    def __init__(self, blocks):
        self.blocks = blocks
        self.cut = None

    def lay_out(self):
        return lay_out(self.blocks, CLOCKS, _durations, _movers, self.cut)[0]


def _end(blocks, at):
    lay_out(blocks, CLOCKS, _durations, _movers, None if at is None else Cut(1, at))
    return blocks[-1].end


@pytest.mark.parametrize("close_mode", ["async", "sync"])
def test_phases_one_after_another_without_a_cut(close_mode):
    blocks = _blocks(close_mode)
    assert _end(blocks, None) == 11000
    assert [(b.start, b.end) for b in blocks[1:]] == [
        (0, 6000), (6000, 7000), (7000, 10000), (10000, 11000)]


@pytest.mark.parametrize("close_mode", ["async", "sync"])
def test_the_latest_free_cut_reaches_the_global_bound(close_mode):
    blocks = _blocks(close_mode)
    assert cut_candidate(blocks) == 1
    cut, uncut, length = free_cut(_Layout(blocks))
    assert (uncut, length) == (11000, 6000)
    # the pre-shape ends at the clocks' last knot before the cut: a cut in [2 s, 3 s) is 2 s
    assert 2000 <= cut.at < 3000 and 3000 - cut.at <= 2 * CUT_STEP
    assert _end(blocks, cut.at) == _end(blocks, 2000) == 7000  # max(6, 2 + 1 + 3) + 1 s
    assert blocks[2].start == 2000
    assert _end(blocks, 0) == 7000  # earlier cuts gain nothing more
    assert _end(blocks, 3000) == 8000  # a later one costs what it is late by
    assert _end(blocks, 4000) == 9000
    assert _end(blocks, 6000) == 11000


def test_a_deferred_tail_goes_on_through_the_approach():
    blocks = _blocks()
    knots, static_times = lay_out(blocks, CLOCKS, _durations, _movers, Cut(1, 3000))
    approach = blocks[2]
    assert (approach.start, approach.end) == (3000, 4000)
    assert static_times[8] == 4000
    a = knots["a.motor"]
    steps = zip(a.times[:-1], a.times[1:], a.points[:-1], a.points[1:], strict=True)
    moving = [(t0, t1) for t0, t1, p0, p1 in steps if p1 != p0 and 1 <= p0 < 7]
    assert moving == [(t, t + 1000) for t in range(0, 6000, 1000)]  # never stops
    assert (3000, 4000) in moving  # the approach's second: a pre-shapes on
    assert a.times[a.points.index(8)] == 6000  # through the approach's point once done
    b = knots["b.motor"]  # b closes from the approach's end
    assert b.times[b.points.index(11)] == 7000


def test_no_cut_without_a_free_motion_before_a_static_approach():
    blocks = _blocks()
    blocks[1].phase = PhaseLabel(Phase.CLOSE, ("a",))  # a closing is not cut
    assert cut_candidate(blocks) is None
    assert free_cut(_Layout(blocks)) is None


def _end_cut(blocks, cut):
    lay_out(blocks, CLOCKS, _durations, _movers, cut)
    return blocks[-1].end


def test_a_cut_of_some_clocks_defers_only_theirs():
    blocks = _blocks()
    # a, the long pre-shape, deferred alone: what deferring both gains (b is done by 3 s)
    assert _end_cut(blocks, Cut(1, 3000, frozenset({"a.motor"}))) == 8000
    # b deferred alone: a's 6 s hold the approach back; b goes on to its 2 s: 6+1+3+1 s
    assert _end_cut(blocks, Cut(1, 1000, frozenset({"b.motor"}))) == 11000
    assert (blocks[2].start, blocks[2].end) == (6000, 7000)
    # nothing deferred: one phase after another
    assert _end_cut(blocks, Cut(1, 3000, frozenset())) == _end(blocks, None) == 11000


def test_a_clock_kept_on_the_sequential_lay_out_does_its_whole_pre_shape_first():
    blocks = _blocks()
    knots, _ = lay_out(blocks, CLOCKS, _durations, _movers, Cut(1, 1000, frozenset({"b.motor"})))
    a, b = knots["a.motor"], knots["b.motor"]
    assert a.times[a.points.index(7)] == 6000  # a's pre-shape whole, before the approach
    assert b.times[b.points.index(2)] == 1000 and b.times[b.points.index(3)] == 2000


def test_a_digit_near_the_object_keeps_first_the_clock_done_first():
    clocks = Clocks({"a.motor": (0,), "a.sma": (1,), "b.motor": (2,)},
                    {"a.motor": "a", "a.sma": "a", "b.motor": "b"}, {})
    blocks = _blocks()
    blocks[2].start = 3000  # the approach; the pre-shape ends at point 7

    def line(done):  # reaches the pre-shape's end (point 7) at ``done`` [ms]
        return Timeline(np.array([0, done, done + 10]), np.array([0, 7, 8]), [])

    lines = {"a.motor": line(5000), "a.sma": line(4000), "b.motor": line(6000)}
    cut = _narrowed(blocks, Cut(1, 3000), {"a"}, clocks, lines)
    assert cut.clocks == {"a.motor", "b.motor"}  # a's SMA tail is done first: kept
    cut = _narrowed(blocks, cut, {"a"}, clocks, lines)
    assert cut.clocks == {"b.motor"}  # one tail left: the whole digit kept
    assert _narrowed(blocks, cut, {"b"}, clocks, lines) is None  # nothing left to defer
    lines["a.sma"] = line(2000)  # done before the approach: a has one tail, kept whole
    assert _narrowed(blocks, Cut(1, 3000), {"a"}, clocks, lines).clocks == {"b.motor"}
