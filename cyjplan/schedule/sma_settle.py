r"""The settle rule of an SMA pre-shape deferred into the approach, on a path.

An SMA's contraction follows its wire's temperature, open loop, and lags its plan; so a digit
whose SMA-only coordinates (ab/ad, the thumb's CMC) still pre-shape after the approach has
started must have them stand still (within :data:`LAG_TOLERANCE`) for :data:`SETTLE_TIME`
before it first comes within :data:`~cyjplan.schedule.deferred_path.DEFER_CLEARANCE` of the
object or its support, and from then on move as planned (:func:`unsettled`).

The compiler applies the rule to the schedule's executed path
(:mod:`~cyjplan.schedule.sma_deferral`), which needs a reconstruction with the joints'
friction and the links' weight. The cut search (:mod:`~cyjplan.schedule.deferral`) applies
its first half to the planned (compiled) path, as a pre-filter: the executed SMA coordinates
lag the planned ones (they start once the wire is warm and follow its temperature), and the
wrist, which brings the digit near, is on its planned path in both, so a digit whose planned
SMA coordinates still move within :data:`SETTLE_TIME` of its planned approach to the object
still move on the executed path then too (or lag it by more than :data:`LAG_TOLERANCE`
after). Such a digit's SMA clocks are kept on the sequential lay-out before any
reconstruction; the executed path still decides for the others.

Units: [s], [rad], [m] (the timer's times in [ms]).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..motion.plan import Plan
from .deferred_path import DEFER_CLEARANCE, OBJECT_STEP, PathCheck
from .timing import Timeline, Timer

LAG_TOLERANCE = np.radians(2.0)
"""Largest difference between an SMA coordinate's executed and planned motion after its
deferred pre-shape [rad] (the executed path's final tolerance)."""

SETTLE_TIME = 1.0
"""How long a deferred SMA coordinate must have stopped before its digit comes near [s]: the
executed path is quasi-static, and a joint an SMA swings lags it further by its own dynamics
(in MuJoCo a thumb CMC abduction the executed path has at 52 of 53 deg had made 14 deg, and
48 deg only 0.45 s later); twice that."""


def done_at(line: Timeline, last: int) -> int:
    """When a clock first reaches path point ``last`` (the cut phase's end) [ms]."""
    return int(line.times[int(np.argmax(line.points >= last))])


def motor_clocks(timer: Timer) -> frozenset[str]:
    """The clocks that follow motors (the others are SMA-only)."""
    return frozenset(timer.clocks.channel[int(c)] for c in timer.act.motor_index)


def late_sma(timer: Timer, timelines: dict[str, Timeline]) -> dict[str, list[str]]:
    """Each digit -> its SMA-only clocks the timer's cut has pre-shape past the approach's start."""
    cut = timer.cut
    if cut is None:
        return {}
    blocks, clocks = timer.blocks, timer.clocks
    last, start = blocks[cut.block].last, blocks[cut.block + 1].start
    motors = motor_clocks(timer)
    late: dict[str, list[str]] = {}
    for c in clocks.names:
        if c not in motors and cut.defers(c) and done_at(timelines[c], last) > start:
            late.setdefault(clocks.digit[c], []).append(c)
    return late


def _motion(plan: Plan, columns: list[int], times: np.ndarray, start: float) -> np.ndarray:
    """How far the ``columns`` have moved at ``times`` since ``start`` [rad]."""
    return plan.at_many(times)[:, columns] - plan.at(start)[columns]


def _times(plan: Plan, start: float, end: float) -> np.ndarray:
    """The plan's samples after ``start`` and before ``end``, and ``end`` [s]."""
    return np.append(plan.times[(plan.times > start) & (plan.times < end)], end)


def lagging(executed: Plan, planned: Plan, columns: list[int], start: float, end: float
            ) -> bool:
    """Whether the ``columns`` move otherwise than planned from ``start`` to ``end`` [s]."""
    times = _times(executed, start, end)
    off = _motion(executed, columns, times, start) - _motion(planned, columns, times, start)
    return bool(np.any(np.abs(off) > LAG_TOLERANCE))


def moving(plan: Plan, columns: list[int], start: float, end: float) -> bool:
    """Whether the ``columns`` move by more than :data:`LAG_TOLERANCE` in ``start``-``end`` [s].

    The plan is piecewise linear between its samples, so its samples and ``end`` bound it.
    """
    moved = _motion(plan, columns, _times(plan, start, end), start)
    return bool(np.any(np.abs(moved) > LAG_TOLERANCE))


def first_near(check: PathCheck, plan: Plan, digit: str, times: np.ndarray) -> float | None:
    """The first of ``times`` [s] at which the ``digit``'s links are within the clearance.

    With the hand's sweep (``check``), a sample at which the digit is surely clear is skipped.
    """
    last = None
    for t in times:
        wrist = pin.SE3(np.asarray(plan.wrist_at(float(t))))
        q = np.asarray(plan.at(float(t)), dtype=float)
        if last is not None and check.clear(last, q, wrist, {digit}):
            continue
        measured = check.distances(q, wrist.inverse())
        last = (q, wrist, measured)
        if any(d < DEFER_CLEARANCE for name, d in measured.items()
               if name.split("_")[0] == digit):
            return float(t)
    return None


def planned_times(start: float, end: float) -> np.ndarray:
    """The samples the planned check takes: every :data:`OBJECT_STEP`, as the deferral's [s]."""
    return np.append(np.arange(start, end, OBJECT_STEP), end)


def unsettled(check: PathCheck, path: Plan, columns: dict[str, list[int]], times: np.ndarray,
              end: float, planned: Plan | None = None) -> set[str]:
    """The digits whose SMA ``columns`` fail the settle rule on ``path`` (module docstring).

    Args:
        check: The object check, measuring.
        path: The path checked (planned or executed), its wrist on the planned path.
        columns: Each digit -> its deferred SMA-only coordinates (indices into ``q``).
        times: The samples at which a digit may first come near, from the approach's start [s].
        end: Where the rule ends (the end of the phase after the approach) [s].
        planned: The planned path the executed ``path`` must follow after that moment (None:
            ``path`` is the planned path).
    """
    failing: set[str] = set()
    for digit, cols in columns.items():
        t = first_near(check, path, digit, times)
        if t is None:
            continue
        if moving(path, cols, t - SETTLE_TIME, t) or (
                planned is not None and lagging(path, planned, cols, t, end)):
            failing.add(digit)
    return failing
