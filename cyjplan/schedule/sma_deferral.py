r"""An SMA pre-shape deferred into the approach, checked on the executed path.

A motor follows its profile within a tracking tolerance, so a deferred pre-shape of motor-driven
coordinates is checked on the planned path (:mod:`~cyjplan.schedule.deferral`). An SMA's
contraction follows its wire's temperature, open loop: it starts only once the wire reaches its
transformation and lags its plan (a thumb CMC still swinging in while the wrist arrived knocked
a milk carton over in MuJoCo, its planned path clear). So a schedule whose cut defers an
SMA-only clock (ab/ad, the thumb's CMC) past the approach's start is kept only if its
**executed** path (:func:`~cyjplan.schedule.executed.reconstruct` with the joints' friction and
the links' weight: the wires' thermal lag, and where each joint really is) passes, for every
digit whose SMA pre-shape goes on after the approach has started (:func:`executed_near`), the
settle rule (:mod:`~cyjplan.schedule.sma_settle`): from the first moment it comes within
:data:`~cyjplan.schedule.deferred_path.DEFER_CLEARANCE` of the object or its support (each of
its links, at the executed configuration and the wrist's planned pose, every executed sample
from the approach's start), its SMA coordinates have stood still for
:data:`~cyjplan.schedule.sma_settle.SETTLE_TIME` before, and from then to the end of the phase
after the approach (the closing) they move as the plan has them move. A wire still catching up
then would swing the digit in next to the object (the planned path, which the deferral
checked, is no longer where the digit is; the executed path is quasi-static, and the joint lags
it further by its own dynamics); one that has arrived well before leaves the planned check
standing.

The digits that fail keep their SMA pre-shape before the approach and the compiler compiles the
schedule again, the other digits' SMA pre-shapes still deferred (and checked again). The cut
search refuses most such digits before, on the planned path.

Units: [s], [rad], [m] (the timer's times in [ms]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..hand import Hand
from ..motion.plan import Plan
from .deferral import deferred_of
from .deferred_path import Deferred, ObjectCheck, PathCheck
from .executed import reconstruct
from .format import Schedule
from .path import PathPoints
from .sma_settle import done_at, late_sma, unsettled
from .timing import Timeline, Timer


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
    late = late_sma(timer, timelines)
    if cut is None or not late:
        return None
    blocks, clocks = timer.blocks, timer.clocks
    cut_phase, approach, closing = blocks[cut.block], blocks[cut.block + 1], blocks[cut.block + 2]
    deferred = deferred_of(blocks, cut, clocks, timelines, path.q[cut_phase.last])
    if deferred is None:
        return None
    until: dict[str, int] = {}
    columns: dict[str, list[int]] = {}
    for digit, names in late.items():
        until[digit] = max([approach.end, *(done_at(timelines[c], cut_phase.last)
                                            for c in names)])
        columns[digit] = [i for c in names for i in clocks.coordinates[c]]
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
    measured = check if isinstance(check, PathCheck) else PathCheck(check, hand)
    start, end = tails.deferred.window[0] * 1e-3, tails.closing_end * 1e-3
    times = executed.times[(executed.times >= start) & (executed.times <= end)]
    columns = {d: tails.columns[d] for d in tails.until}
    return unsettled(measured, executed, columns, times, end, planned=plan)
