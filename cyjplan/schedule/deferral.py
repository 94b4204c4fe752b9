r"""Deferring the end of a pre-shape past the approach, where the object leaves room for it.

The phases of a grasp run one after another: the digits pre-shape, the wrist approaches (no
digit moves), they close, squeeze, and the wrist lifts. A digit that pre-shapes longer than
the others (fingers curling out of the way of a hook, a lateral pinch) then holds every other
digit's closing back. A :class:`~cyjplan.schedule.layout.Cut` stops the pre-shape early: the
approach starts, and each digit still pre-shaping goes on while the wrist moves in and, if
need be, after it, while the others close (before its own closing, if it closes). The
makespan's global bound (:func:`~cyjplan.schedule.makespan.lower_bounds`) counts the approach
whole, as if no digit moved in it: a schedule with a cut may end before it.

A digit that finishes its pre-shape while the hand arrives, or at the object, may hit it (a
finger that curls towards the palm is straighter while the hand arrives), and the compiler
does not know the object. So a
cut is made only with an :class:`~cyjplan.schedule.deferred_path.ObjectCheck` of the grasp's
object (the motion's :class:`~cyjplan.motion.collision.MotionChecker`), and defers only the
digits that, on the planned path (each clock on its times, the wrist on its own:
:func:`~cyjplan.schedule.compiled_plan.compiled_plan`), keep clear of the object and its
support (:func:`~cyjplan.schedule.deferred_path.colliding_digits`). A digit that comes near
is kept on the sequential lay-out (its whole pre-shape before the approach; of a digit with
two clocks still pre-shaping, first the one done first), and the others are checked again,
their times changed, until those still deferred keep clear (:func:`_settle`). The cut is:

1. the one with the most pre-shape before the approach that costs nothing (the schedule is
   no longer than with the pre-shape cut at its start; bisection to :data:`CUT_STEP`), laid
   out with the SMAs' requests of the sequential schedule;
2. if a digit is in the object's way there, the best of a bisection towards later cuts
   (:data:`SEARCH_STEPS` steps: the more of the pre-shape is done before the approach, the
   less there is to hit), each with the digits near the object kept;

kept only if it still shortens the schedule by more than :data:`CUT_GAIN`, once the SMAs
are timed with it (:func:`_timed`: digits it then brings near are kept too).

A motor tracks its profile within a tracking tolerance, but an SMA's contraction follows its
wire's temperature, open loop, and lags its plan (the executed thumb CMC was seen 20 deg off
its plan); a thumb whose CMC still swung in while the wrist arrived knocked a milk carton over
in MuJoCo with its planned path clear. So the SMA-only clocks (ab/ad, the thumb's CMC) are
deferred only when asked (``sma``), and the compiler then keeps the schedule only if its
executed path passes (:mod:`~cyjplan.schedule.sma_deferral`); else only the clocks that
follow motors are (:func:`~cyjplan.schedule.sma_settle.motor_clocks`). The search itself keeps
on the sequential lay-out the SMA clocks of a digit whose planned path already fails the
settle rule (:mod:`~cyjplan.schedule.sma_settle`), as it keeps a digit near the object.

Times in [ms].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..hand import Hand
from ..motion.plan import Plan
from .blocks import Block
from .clocks import Clocks
from .compiled_plan import compiled_plan
from .deferred_path import Deferred, ObjectCheck, PathCheck, colliding_digits
from .layout import Cut, cut_candidate
from .path import PathPoints
from .sma_settle import done_at, late_sma, motor_clocks, planned_times, unsettled
from .timing import Timeline, Timer

CUT_GAIN = 5
"""A cut is made only if it shortens the schedule by more than this [ms]."""

CUT_STEP = 5
"""Resolution of the search for the latest cut that costs nothing [ms]."""

SEARCH_STEPS = 4
"""Bisection steps towards a cut that the object leaves room for."""


def _end(timer: Timer, cut: Cut | None) -> int:
    """The schedule's end with a cut [ms] (one lay-out with the present requests)."""
    timer.cut = cut
    timer.lay_out()
    return timer.blocks[-1].end


def free_cut(timer: Timer, deferrable: frozenset[str] | None = None
             ) -> tuple[Cut, int, int] | None:
    """The latest cut that costs nothing; the schedule's end and the cut phase's length [ms].

    The end and the length are without the cut; the cut defers the ``deferrable`` clocks
    (None: every clock). None when no phase may be cut
    (:func:`~cyjplan.schedule.layout.cut_candidate`) or cutting gains no more than
    :data:`CUT_GAIN`.
    """
    b = cut_candidate(timer.blocks)
    if b is None:
        return None
    uncut = _end(timer, None)
    length = timer.blocks[b].end - timer.blocks[b].start
    best = _end(timer, Cut(b, 0.0, deferrable))
    timer.cut = None
    if best >= uncut - CUT_GAIN:
        return None
    low, high = 0.0, float(length)
    while high - low > CUT_STEP:
        middle = 0.5 * (low + high)
        if _end(timer, Cut(b, middle, deferrable)) <= best + CUT_STEP:
            low = middle
        else:
            high = middle
    timer.cut = None
    return Cut(b, low, deferrable), uncut, length


def deferred_of(blocks: list[Block], cut: Cut, clocks: Clocks, timelines: dict[str, Timeline],
              q_done: NDArray[np.float64]) -> Deferred | None:
    """What the cut defers, from the approach's start to when the last deferred digit is done.

    None when one is not done by the next static phase (a lift waits for it: nothing there
    says where the object is).
    """
    cut_phase, approach = blocks[cut.block], blocks[cut.block + 1]
    done: dict[str, int] = {}
    columns: dict[str, list[int]] = {}
    for c, line in timelines.items():
        done[clocks.digit[c]] = max(done.get(clocks.digit[c], 0), done_at(line, cut_phase.last))
        columns.setdefault(clocks.digit[c], []).extend(clocks.coordinates[c])
    end = max([approach.end, *done.values()])
    limit = next((b.start for b in blocks[cut.block + 2:] if b.static), blocks[-1].end)
    return Deferred((approach.start, end), done, q_done, columns) if end <= limit else None


def _colliding(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
               timelines: dict[str, Timeline], check: PathCheck
               ) -> tuple[set[str], set[str]] | None:
    """The deferred digits the timer's cut brings near the object; those failing to settle.

    The second: the digits whose deferred SMA pre-shape fails the settle rule on the planned
    path (:mod:`~cyjplan.schedule.sma_settle`). None when the cut may not be checked
    (:func:`deferred_of`).
    """
    if timer.cut is None:
        return set(), set()
    q_done = path.q[timer.blocks[timer.cut.block].last]
    deferred = deferred_of(timer.blocks, timer.cut, clocks, timelines, q_done)
    if deferred is None:
        return None
    plan = compiled_plan(hand, tr, path, clocks, timelines, timer.static_times)
    late = late_sma(timer, timelines)
    settling: set[str] = set()
    if late:
        start, end = deferred.window[0] * 1e-3, timer.blocks[timer.cut.block + 2].end * 1e-3
        columns = {d: [i for c in names for i in clocks.coordinates[c]]
                   for d, names in late.items()}
        settling = unsettled(check, plan, columns, planned_times(start, end), end)
    return colliding_digits(check, plan, deferred), settling


def _narrowed_all(timer: Timer, near: tuple[set[str], set[str]],
                  timelines: dict[str, Timeline]) -> Cut | None:
    """The timer's cut, narrowed for the digits :func:`_colliding` found (``near``).

    Without the deferred SMA clocks of the digits that fail the settle rule, if any; else
    keeping a clock of each digit near the object (:func:`_narrowed`).
    """
    cut = timer.cut
    assert cut is not None
    colliding, settling = near
    if not settling:
        return _narrowed(timer.blocks, cut, colliding, timer.clocks, timelines)
    late = late_sma(timer, timelines)
    refused = {c for d in settling for c in late[d]}
    deferring = set(timer.clocks.names if cut.clocks is None else cut.clocks) - refused
    return Cut(cut.block, cut.at, frozenset(deferring)) if deferring else None


def _narrowed(blocks: list[Block], cut: Cut, near: set[str], clocks: Clocks,
              timelines: dict[str, Timeline]) -> Cut | None:
    """The cut keeping, of each digit ``near`` the object, a clock on the sequential lay-out.

    A digit with two clocks still pre-shaping after the approach starts keeps the one done
    first (the other may be what saves time, and may be clear on its own); a digit with one
    keeps all its clocks. None when no clock is left to defer.
    """
    deferring = set(clocks.names if cut.clocks is None else cut.clocks)
    start, last = blocks[cut.block + 1].start, blocks[cut.block].last
    for digit in near:
        done = {c: done_at(timelines[c], last) for c in clocks.of_digits({digit}) & deferring}
        tails = sorted((t, c) for c, t in done.items() if t > start)
        deferring -= {tails[0][1]} if len(tails) > 1 else set(done)
    return Cut(cut.block, cut.at, frozenset(deferring)) if deferring else None


def _settle(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
            check: PathCheck) -> tuple[Cut | None, int]:
    """The timer's cut, keeping the digits it brings near the object; the schedule's end [ms].

    The digits near the object do their whole pre-shape before the approach, and the rest is
    checked again (their times change), until the digits still deferred stay clear. None when
    none does (or the cut may not be checked).
    """
    for _ in range(len(clocks.names) + 1):
        cut = timer.cut
        if cut is None:
            break
        timelines = timer.lay_out()
        near = _colliding(hand, tr, path, clocks, timer, timelines, check)
        if near is None:
            return None, 0
        if not any(near):
            return cut, timer.blocks[-1].end
        timer.cut = _narrowed_all(timer, near, timelines)
    return None, 0


@dataclass(frozen=True)
class Sequential:
    """The sequential timing (no cut) and the SMA requests and plans it left.

    Timing the phases afresh without a cut gives it again; when its SMA plans asked for
    nothing more (:func:`_same`), restoring it stands for that.
    """

    requests: dict[str, NDArray[np.int64]]
    idle: list[dict[str, int]]
    sma_plans: dict[int, Any]

    @classmethod
    def of(cls, timer: Timer) -> Sequential:
        """The timer's present requests and plans."""
        return cls({c: r.copy() for c, r in timer.requests.items()},
                   [dict(b.idle_request) for b in timer.blocks], dict(timer.sma_plans))

    def restore(self, timer: Timer) -> dict[str, Timeline]:
        """Set the timer back to the sequential timing; its knots."""
        timer.cut = None
        for c, r in self.requests.items():
            timer.requests[c][:] = r
        for block, idle in zip(timer.blocks, self.idle, strict=True):
            block.idle_request.clear()
            block.idle_request.update(idle)
        timer.sma_plans = dict(self.sma_plans)
        return timer.lay_out()


def defer(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
          check: ObjectCheck, sma: bool = False, refused: frozenset[str] = frozenset()
          ) -> tuple[dict[str, Timeline], Sequential | None]:
    """Time the phases with the cut the object leaves room for (module docstring), if any.

    The search lays the phases out with the SMAs' requests of the sequential lay-out; the cut
    found is timed with its own (:func:`_timed`).

    Args:
        hand: The hand.
        tr: The trajectory.
        path: Its path points.
        clocks: The hand's clocks.
        timer: The timer (its ``cut`` is set here).
        check: The object check.
        sma: Whether the SMA-only clocks may be deferred too (the compiler then checks the
            schedule's executed path: :mod:`~cyjplan.schedule.sma_deferral`); else only the
            motor-driven ones (:func:`~cyjplan.schedule.sma_settle.motor_clocks`).
        refused: The digits whose SMA-only clocks may not be deferred even so (their executed
            path failed).

    Returns:
        Every clock's knots, and the :class:`Sequential` timing when restoring it stands for
        timing afresh without a cut (else None).
    """
    timer.cut = None
    if tr.wrist is None:
        return timer.time(), None
    measured = PathCheck(check, hand)  # the distances measured, kept through the search
    timelines = timer.time()  # its SMAs' requests: the search lays out with them
    sequential = Sequential.of(timer) if _same(timelines, timer.lay_out()) else None
    choice = free_cut(timer, _deferrable(timer, sma, refused))
    timer.cut = None
    if choice is None:
        return (timer.time() if sequential is None else timer.lay_out()), sequential
    cut, uncut, length = choice
    low, high = cut.at, float(length)
    best: tuple[int, Cut] | None = None
    floor = _end(timer, cut)  # every digit deferred from the free cut: no cut ends sooner
    at = low
    for _ in range(SEARCH_STEPS + 1):
        if best is not None and best[0] <= floor + CUT_STEP:
            break
        if _end(timer, Cut(cut.block, at, cut.clocks)) >= uncut - CUT_GAIN:
            high = at  # too late to gain even with every digit deferred
        else:
            timer.cut = Cut(cut.block, at, cut.clocks)
            settled, end = _settle(hand, tr, path, clocks, timer, measured)
            if settled is not None and end < uncut - CUT_GAIN and (
                    best is None or end < best[0]):
                best = (end, settled)
            if settled is not None and settled.clocks == cut.clocks:  # all clear: earlier
                high = at
            else:  # a digit near the object: later, more of its pre-shape is done before
                low = at
        at = 0.5 * (low + high)
    timer.cut = None if best is None else best[1]
    if best is None and sequential is not None:
        return timer.lay_out(), sequential
    return _timed(hand, tr, path, clocks, timer, measured, uncut), sequential


def _deferrable(timer: Timer, sma: bool, refused: frozenset[str]) -> frozenset[str] | None:
    """The clocks a cut may defer (None: every clock).

    The motors', and with ``sma`` the SMA-only ones but for the ``refused`` digits'.
    """
    motors = motor_clocks(timer)
    if not sma:
        return motors
    if not refused:
        return None
    clocks = timer.clocks
    return frozenset(c for c in clocks.names if c in motors or clocks.digit[c] not in refused)


def _same(a: dict[str, Timeline], b: dict[str, Timeline]) -> bool:
    """Whether two timings have the same knots.

    The sequential timing laid out again with the requests its SMA plans left is the same
    when those plans asked for nothing more: timing it again (afresh, or from there) gives
    the same knots and plans, so a lay-out stands for it.
    """
    return a.keys() == b.keys() and all(
        np.array_equal(a[c].times, b[c].times) and np.array_equal(a[c].points, b[c].points)
        and a[c].owner == b[c].owner for c in a)


def _timed(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
           check: PathCheck, uncut: int) -> dict[str, Timeline]:
    """Time the phases with the SMAs' requests and the timer's cut.

    The SMAs' requests move the clocks: a deferred digit the cut now brings near the object
    is kept on the sequential lay-out (and the rest timed again); the cut is dropped when no
    digit is left to defer or it no longer gains more than :data:`CUT_GAIN` on ``uncut`` [ms].
    """
    timer.reset()
    timelines = timer.time()
    for _ in range(len(clocks.names) + 1):
        cut = timer.cut
        if cut is None:
            return timelines
        near = _colliding(hand, tr, path, clocks, timer, timelines, check)
        if near is not None and not any(near) and timer.blocks[-1].end < uncut - CUT_GAIN:
            return timelines
        timer.cut = _narrowed_all(timer, near, timelines) if near is not None and any(
            near) else None
        timer.reset()
        timelines = timer.time()
    return timelines
