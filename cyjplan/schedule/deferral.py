r"""Deferring the end of a pre-shape past the approach, where the object leaves room for it.

The phases of a grasp run one after another: the digits pre-shape, the wrist approaches (no
digit moves), they close, squeeze, and the wrist lifts. A digit that pre-shapes longer than
the others (fingers curling out of the way of a hook, a lateral pinch) then holds every other
digit's closing back. A :class:`~cyjplan.schedule.layout.Cut` stops the pre-shape early: the
approach starts, and each digit still pre-shaping finishes after it, while the others close
(before its own closing, if it closes). No digit moves during the approach, so the makespan's
lower bound (:func:`~cyjplan.schedule.makespan.lower_bounds`) still holds.

A digit that finishes its pre-shape at the object may hit it (a finger that curls towards the
palm is straighter while the hand arrives), and the compiler does not know the object. So a
cut is made only with an :class:`ObjectCheck` of the grasp's object (the motion's
:class:`~cyjplan.motion.collision.MotionChecker`), and only where, on the planned path (each
clock on its times, the wrist on its own: :func:`~cyjplan.schedule.compiled_plan.compiled_plan`),
every link of a digit still doing its deferred pre-shape keeps :data:`DEFER_CLEARANCE` from the
object and its support (:func:`object_clear`, sampled every :data:`OBJECT_STEP`):

1. the cut with the most pre-shape before the approach that costs nothing (the schedule is
   no longer than with the pre-shape cut at its start; bisection to :data:`CUT_STEP`);
2. if the object is in its way, the earliest cut after it (bisection,
   :data:`SEARCH_STEPS` steps: the more of the pre-shape is done before the approach, the
   less there is to hit), kept only if it still shortens the schedule by more than
   :data:`CUT_GAIN`.

Times in [ms] (``OBJECT_STEP`` in [s]).
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from ..hand import Hand
from ..motion.plan import Plan
from .blocks import Block
from .clocks import Clocks
from .compiled_plan import compiled_plan
from .layout import Cut, cut_candidate
from .path import PathPoints
from .timing import Timeline, Timer

CUT_GAIN = 5
"""A cut is made only if it shortens the schedule by more than this [ms]."""

CUT_STEP = 5
"""Resolution of the search for the latest cut that costs nothing [ms]."""

SEARCH_STEPS = 4
"""Bisection steps towards a cut that the object leaves room for."""

OBJECT_STEP = 0.05
"""Time between object checks of the planned path while a deferred digit moves [s]."""


DEFER_CLEARANCE = 3e-3
"""Each link of a digit still doing its deferred pre-shape keeps this far from the object and
its support [m]: the hardware (and MuJoCo) follow the planned path only within a few degrees
(3 deg at the 60 mm of a finger is 3 mm), and a digit that pushes a light object while the
others close on it moves it away from the grasp."""


class ObjectCheck(Protocol):
    """The grasp's object as the motion checks it (``MotionChecker``).

    Its ``distances`` to the object and to the ``support`` (None when nothing supports it),
    each with ``links(q, object_pose)`` giving every link's ``name`` and ``distance`` [m].
    """

    distances: Any
    support: Any


def _end(timer: Timer, cut: Cut | None) -> int:
    """The schedule's end with a cut [ms] (one lay-out with the present requests)."""
    timer.cut = cut
    timer.lay_out()
    return timer.blocks[-1].end


def free_cut(timer: Timer) -> tuple[Cut, int, int] | None:
    """The latest cut that costs nothing; the schedule's end and the cut phase's length [ms].

    The end and the length are without the cut. None when no phase may be cut
    (:func:`~cyjplan.schedule.layout.cut_candidate`) or cutting gains no more than
    :data:`CUT_GAIN`.
    """
    b = cut_candidate(timer.blocks)
    if b is None:
        return None
    uncut = _end(timer, None)
    length = timer.blocks[b].end - timer.blocks[b].start
    best = _end(timer, Cut(b, 0.0))
    timer.cut = None
    if best >= uncut - CUT_GAIN:
        return None
    low, high = 0.0, float(length)
    while high - low > CUT_STEP:
        middle = 0.5 * (low + high)
        if _end(timer, Cut(b, middle)) <= best + CUT_STEP:
            low = middle
        else:
            high = middle
    timer.cut = None
    return Cut(b, low), uncut, length


def _deferred(blocks: list[Block], cut: Cut, clocks: Clocks, timelines: dict[str, Timeline]
              ) -> tuple[tuple[int, int], dict[str, int]] | None:
    """From the approach's start to when the last deferred digit is done, and each digit [ms].

    None when one is not done by the end of the phase after the approach (a squeeze presses
    past the object, so the plan there does not say where the digits are).
    """
    cut_phase, approach, after = blocks[cut.block], blocks[cut.block + 1], blocks[cut.block + 2]
    done: dict[str, int] = {}
    for c, line in timelines.items():
        t = int(line.times[int(np.argmax(line.points >= cut_phase.last))])
        done[clocks.digit[c]] = max(done.get(clocks.digit[c], 0), t)
    end = max([approach.end, *done.values()])
    return ((approach.start, end), done) if end <= after.end else None


def _clear_links(check: ObjectCheck, q: Any, pose: pin.SE3, digits: set[str]) -> bool:
    """Whether the links of ``digits`` keep :data:`DEFER_CLEARANCE` from object and support."""
    for distances in (check.distances, check.support):
        if distances is None:
            continue
        for link in distances.links(q, pose):
            if link.name.split("_")[0] in digits and link.distance < DEFER_CLEARANCE:
                return False
    return True


def object_clear(check: ObjectCheck, plan: Plan, window: tuple[int, int],
                 done: dict[str, int]) -> bool:
    """Whether the digits still pre-shaping keep clear of the object in a window [ms].

    Each link of a digit not ``done`` [ms] keeps :data:`DEFER_CLEARANCE` from the object and
    its support, every :data:`OBJECT_STEP`.
    The other digits are where they would be without the cut, at the same wrist pose (their
    pre-shape done during the approach, their closing after it): the motion checked them.
    """
    start, end = window[0] * 1e-3, window[1] * 1e-3
    for t in np.append(np.arange(start, end, OBJECT_STEP), end):
        digits = {d for d, until in done.items() if until > t * 1e3}
        if not digits:
            continue
        pose = pin.SE3(np.asarray(plan.wrist_at(float(t)))).inverse()
        if not _clear_links(check, plan.at(float(t)), pose, digits):
            return False
    return True


def _clear(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
           timelines: dict[str, Timeline], check: ObjectCheck) -> bool:
    """Whether the timer's cut keeps the deferred digits clear of the object."""
    if timer.cut is None:
        return True
    deferred = _deferred(timer.blocks, timer.cut, clocks, timelines)
    return deferred is not None and object_clear(
        check, compiled_plan(hand, tr, path, clocks, timelines, timer.static_times), *deferred)


def defer(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks, timer: Timer,
          check: ObjectCheck) -> dict[str, Timeline]:
    """Time the phases with the cut the object leaves room for (module docstring), if any.

    The search lays the phases out without the SMAs' requests; the cut found is checked again
    once they are timed with them (and dropped if it no longer clears the object or gains).

    Args:
        hand: The hand.
        tr: The trajectory.
        path: Its path points.
        clocks: The hand's clocks.
        timer: The timer (its ``cut`` is set here).
        check: The object check.
    """
    choice = free_cut(timer) if tr.wrist is not None else None
    timer.cut = None
    if choice is None:
        return timer.time()
    cut, uncut, length = choice
    low, high = cut.at, float(length)
    best: Cut | None = None
    at = low
    for step in range(SEARCH_STEPS + 1):
        timer.cut = Cut(cut.block, at)
        timelines = timer.lay_out()
        if timer.blocks[-1].end >= uncut - CUT_GAIN:
            high = at
        elif _clear(hand, tr, path, clocks, timer, timelines, check):
            best, high = timer.cut, at
            if step == 0:
                break
        else:
            low = at
        at = 0.5 * (low + high)
    timer.cut = best
    timelines = timer.time()
    if best is not None and (timer.blocks[-1].end >= uncut - CUT_GAIN
                             or not _clear(hand, tr, path, clocks, timer, timelines, check)):
        timer.cut = None
        timer.reset()
        timelines = timer.time()
    return timelines
