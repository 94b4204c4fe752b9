"""The compiled plan: the trajectory's path points on the schedule's clocks, with its wrist.

Each clock reaches a point at its first knot there; the whole hand (and the wrist, which
follows :attr:`~cyjplan.motion.Plan.times`) when its last clock does, but in a static phase
(an approach, a lift: only the wrist moves), which keeps its own times. A pre-shape deferred
into the approach (:mod:`~cyjplan.schedule.layout`) has clocks reach the pre-shape's last
points after the approach has started: the hand's times of those points are its start.

Units: [s], [rad].
"""

from __future__ import annotations

import numpy as np

from ..hand import Hand
from ..motion.plan import Plan
from .clocks import Clocks
from .path import PathPoints
from .timing import Timeline


def compiled_plan(hand: Hand, tr: Plan, path: PathPoints, clocks: Clocks,
                  timelines: dict[str, Timeline], static_times: dict[int, int]) -> Plan:
    """The plan at every path point (after the ready copy), on the schedule's clocks.

    Args:
        hand: The hand.
        tr: The trajectory (its wrist path, phases and description).
        path: Its path points.
        clocks: The hand's clocks.
        timelines: Every clock's knots [ms].
        static_times: When the static phases reach their points [ms] (the wrist's times).
    """
    points = range(1, path.n)
    point_times: dict[str, list[float]] = {}
    for clock in clocks.coordinates:  # first knot reaching each point
        line = timelines[clock]
        first: dict[int, int] = {}
        for t, p in zip(line.times, line.points, strict=True):
            first.setdefault(int(p), int(t))
        point_times[clock] = [first.get(p, 0) * 1e-3 for p in points]
    hand_times = np.array([static_times[p] * 1e-3 if p in static_times
                           else max(times[i] for times in point_times.values())
                           for i, p in enumerate(points)])
    # the points of a pre-shape deferred past the approach: the hand's, no later than it starts
    hand_times = np.minimum.accumulate(hand_times[::-1])[::-1]
    nominal = tr.times[0] + np.concatenate([[0.0], np.cumsum(path.nominal[1:])])
    wrist = None
    if tr.wrist is not None:
        wrist = np.array([np.asarray(tr.wrist_at(float(t))) for t in nominal])
    names = hand.q_names
    return Plan(hand_times, path.q[1:], path.labels(tr), wrist, names, tr.description,
                {c: tuple(names[j] for j in columns) for c, columns in clocks.coordinates.items()},
                {c: np.array(times) for c, times in point_times.items()})
