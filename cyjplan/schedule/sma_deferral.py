r"""An SMA pre-shape deferred into the approach, checked on the executed path.

A motor follows its profile within a tracking tolerance, so a deferred pre-shape of motor-driven
coordinates is checked on the planned path (:mod:`~cyjplan.schedule.deferral`). An SMA's
contraction follows its wire's temperature, open loop: it starts only once the wire reaches its
transformation and lags its plan (a thumb CMC still swinging in while the wrist arrived knocked
a milk carton over in MuJoCo, its planned path clear). So a schedule whose cut defers an
SMA-only clock (ab/ad, the thumb's CMC) past the approach's start is kept only if its
**executed** path (:func:`~cyjplan.schedule.executed.reconstruct` with the joints' friction and
the links' weight: the wires' thermal lag, and where each joint really is) passes, for every
digit whose SMA pre-shape goes on after the approach has started (:func:`executed_near`): from
the first moment it comes within :data:`~cyjplan.schedule.deferred_path.DEFER_CLEARANCE` of the
object or its support (each of its links, at the executed configuration and the wrist's planned
pose, every executed sample from the approach's start), its SMA coordinates have stood still
(within :data:`LAG_TOLERANCE`) for :data:`SETTLE_TIME` before, and from then to the end of the
phase after the approach (the closing) they move as the plan has them move, within
:data:`LAG_TOLERANCE`. A wire still catching up then would swing the digit in next to the
object (the planned path, which the deferral checked, is no longer where the digit is; the
executed path is quasi-static, and the joint lags it further by its own dynamics); one that
has arrived well before leaves the planned check standing.

Otherwise the compiler compiles the schedule again with only motor-driven clocks deferred.

Units: [s], [rad], [m] (the timer's times in [ms]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..hand import Hand
from ..motion.plan import Plan
from .deferral import deferred_of, done_at, motor_clocks
from .deferred_path import DEFER_CLEARANCE, Deferred, ObjectCheck, PathCheck
from .executed import reconstruct
from .format import Schedule
from .path import PathPoints
from .timing import Timeline, Timer

LAG_TOLERANCE = np.radians(2.0)
"""Largest difference between an SMA coordinate's executed and planned motion after its
deferred pre-shape [rad] (the executed path's final tolerance)."""

SETTLE_TIME = 1.0
"""How long a deferred SMA coordinate must have stopped before its digit comes near [s]: the
executed path is quasi-static, and a joint an SMA swings lags it further by its own dynamics
(in MuJoCo a thumb CMC abduction the executed path has at 52 of 53 deg had made 14 deg, and
48 deg only 0.45 s later); twice that."""


@dataclass(frozen=True)
class SmaTails:
    """The SMA pre-shapes a cut defers past the approach's start.

    Attributes:
        deferred: What the cut defers (its window starts with the approach).
        until: Each digit with a deferred SMA pre-shape -> when it is planned done with it, or
            the approach's end if later [ms].
        columns: Each of those digits' SMA-only coordinates (indices into ``q``).
        closing_end: The end of the phase after the approach [ms].
    """

    deferred: Deferred
    until: dict[str, int]
    columns: dict[str, list[int]]
    closing_end: int


def sma_tails(timer: Timer, timelines: dict[str, Timeline], path: PathPoints
              ) -> SmaTails | None:
    """The SMA pre-shapes the timer's cut defers past the approach's start (None: none)."""
    cut = timer.cut
    if cut is None:
        return None
    blocks, clocks = timer.blocks, timer.clocks
    cut_phase, approach, closing = blocks[cut.block], blocks[cut.block + 1], blocks[cut.block + 2]
    motors = motor_clocks(timer)
    late = [c for c in clocks.names if c not in motors and cut.defers(c)
            and done_at(timelines[c], cut_phase.last) > approach.start]
    deferred = deferred_of(blocks, cut, clocks, timelines, path.q[cut_phase.last])
    if not late or deferred is None:
        return None
    until: dict[str, int] = {}
    columns: dict[str, list[int]] = {}
    for c in late:
        digit = clocks.digit[c]
        until[digit] = max(until.get(digit, 0), done_at(timelines[c], cut_phase.last),
                           approach.end)
        columns.setdefault(digit, []).extend(clocks.coordinates[c])
    return SmaTails(deferred, until, columns, closing.end)


def executed_plan(hand: Hand, schedule: Schedule) -> Plan:
    """The schedule's executed path as a plan, the wrist on its planned path [rad], [m].

    The executed path with the joints' friction and the links' weight
    (:func:`~cyjplan.schedule.executed.reconstruct`).
    """
    plan = schedule.plan
    assert plan is not None and plan.wrist is not None  # a grasp's compiled plan
    path = reconstruct(hand, schedule, collisions=False, friction=True, gravity=True)
    times = [float(t) for t in path.times]
    wrist = np.array([np.asarray(plan.wrist_at(t)) for t in times])
    return Plan(np.asarray(path.times), path.q, tuple(plan.phase_at(t) for t in times), wrist,
                hand.q_names)


def _motion(plan: Plan, columns: list[int], times: np.ndarray, start: float) -> np.ndarray:
    """How far the ``columns`` have moved at ``times`` since ``start`` [rad]."""
    return plan.at_many(times)[:, columns] - plan.at(start)[columns]


def _times(executed: Plan, start: float, end: float) -> np.ndarray:
    """The executed samples after ``start`` and before ``end``, and ``end`` [s]."""
    return np.append(executed.times[(executed.times > start) & (executed.times < end)], end)


def _lagging(executed: Plan, planned: Plan, columns: list[int], start: float, end: float
             ) -> bool:
    """Whether the ``columns`` move otherwise than planned from ``start`` to ``end`` [s]."""
    times = _times(executed, start, end)
    off = _motion(executed, columns, times, start) - _motion(planned, columns, times, start)
    return bool(np.any(np.abs(off) > LAG_TOLERANCE))


def _moving(executed: Plan, columns: list[int], start: float, end: float) -> bool:
    """Whether the ``columns`` move by more than :data:`LAG_TOLERANCE` in ``start``-``end`` [s]."""
    moved = _motion(executed, columns, _times(executed, start, end), start)
    return bool(np.any(np.abs(moved) > LAG_TOLERANCE))


def _first_near(check: PathCheck, executed: Plan, digit: str, start: float, end: float
                ) -> float | None:
    """When the ``digit``'s links first come within the clearance, from ``start`` to ``end`` [s]."""
    for t in executed.times[(executed.times >= start) & (executed.times <= end)]:
        wrist = executed.wrist_at(float(t))
        assert wrist is not None
        measured = check.distances(executed.at(float(t)), pin.SE3(np.asarray(wrist)).inverse())
        if any(d < DEFER_CLEARANCE for name, d in measured.items()
               if name.split("_")[0] == digit):
            return float(t)
    return None


def executed_near(hand: Hand, schedule: Schedule, check: ObjectCheck | PathCheck,
                  tails: SmaTails) -> set[str]:
    """The digits whose deferred SMA pre-shape fails on the executed path (module docstring).

    Args:
        hand: The hand.
        schedule: The compiled schedule (a grasp's: its plan has the wrist).
        check: The grasp's object check.
        tails: What its cut defers of the SMAs (:func:`sma_tails`).
    """
    plan = schedule.plan
    assert plan is not None
    executed = executed_plan(hand, schedule)
    measured = check if isinstance(check, PathCheck) else PathCheck(check)
    start, end = tails.deferred.window[0] * 1e-3, tails.closing_end * 1e-3
    near: set[str] = set()
    for digit in tails.until:
        t = _first_near(measured, executed, digit, start, end)
        if t is not None and (_moving(executed, tails.columns[digit], t - SETTLE_TIME, t)
                              or _lagging(executed, plan, tails.columns[digit], t, end)):
            near.add(digit)
    return near
