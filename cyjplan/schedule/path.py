"""The compiler's path points: a trajectory's samples split so no joint moves more than 1 deg.

The path is linear in ``q`` between samples; a segment becomes as many equal point intervals
as its largest joint change needs (:data:`MAX_JOINT_STEP`). A zero-length *ready* interval
comes first, so that SMAs may heat before the motion starts.

Units: [rad], [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..motion.phase import PhaseLabel
from ..motion.plan import Plan

MAX_JOINT_STEP = np.radians(1.0)
"""Largest joint change between two path points [rad]."""


@dataclass(frozen=True)
class PathPoints:
    """The points of a trajectory's path (module docstring).

    Attributes:
        q: Configurations [rad], (n, nq): the ready copy of the first, then the path.
        interval_sample: For each point interval, the trajectory segment it is part of (its
            sample index ``i``: from sample ``i`` to ``i + 1``; -1 for the ready interval).
        sample_point: For each trajectory sample, its point.
        nominal: Each point interval's share of the trajectory's own duration [s].
    """

    q: NDArray[np.float64]
    interval_sample: NDArray[np.int64]
    sample_point: NDArray[np.int64]
    nominal: NDArray[np.float64]

    @property
    def n(self) -> int:
        """Number of points."""
        return len(self.q)

    def labels(self, trajectory: Plan) -> tuple[PhaseLabel, ...]:
        """The phase of each point after the ready copy (the segment arriving at it)."""
        phases = trajectory.phases
        return (phases[0], *(phases[int(i) + 1] for i in self.interval_sample[1:]))


def path_points(trajectory: Plan) -> PathPoints:
    """Split a trajectory's segments into path points (module docstring)."""
    qs = [trajectory.q[0]]
    interval_sample: list[int] = []
    sample_point = [0]
    nominal: list[float] = []
    for i in range(trajectory.n - 1):
        a, b = trajectory.q[i], trajectory.q[i + 1]
        count = max(1, int(math.ceil(np.abs(b - a).max() / MAX_JOINT_STEP - 1e-9)))
        span = float(trajectory.times[i + 1] - trajectory.times[i])
        for j in range(1, count + 1):
            qs.append(a + (b - a) * (j / count))
            interval_sample.append(i)
            nominal.append(span / count)
        sample_point.append(len(qs) - 1)
    points = np.array(qs)
    return PathPoints(np.vstack([points[:1], points]),
                      np.concatenate([[-1], np.array(interval_sample, dtype=np.int64)]),
                      np.array(sample_point, dtype=np.int64) + 1,
                      np.concatenate([[0.0], np.array(nominal)]))
