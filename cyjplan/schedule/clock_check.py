"""Whether clocks on their own times keep the planned path clear of self-collision.

With each clock following its own times, the hand passes through configurations the
trajectory never had. A phase whose planned path (:func:`planned_paths`, interpolated by
:func:`~cyjplan.motion.interpolation.interpolate`) comes closer than :data:`CLOCK_CLEARANCE`
to self-collision where the trajectory itself did not is reported with the link pair, so that
the compiler puts the two digits' clocks on one time
(:func:`~cyjplan.schedule.blocks.merge_clocks`).

Units: [m], times [ms].
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..hand import Hand
from ..motion.interpolation import interpolate
from .blocks import Block
from .clocks import Clocks
from .memo import min_self_distance
from .path import MAX_JOINT_STEP, PathPoints
from .timing import Timeline

CLOCK_CLEARANCE = 0.5e-3
"""Separate clocks are kept only if the planned path stays this clear of self-collision (or as
clear as the trajectory itself), in [m]: the executed path deviates a little from it."""

ClockPaths = dict[tuple[int, ...], tuple[NDArray[np.int64], NDArray[np.float64]]]
"""Per clock: its coordinates -> its knot times [ms] and the coordinates' values there [rad]."""


def planned_paths(q: NDArray[np.float64], clocks: Clocks, timelines: dict[str, Timeline]
                  ) -> ClockPaths:
    """Each clock's coordinates along its knots (:data:`ClockPaths`)."""
    return {columns: (timelines[c].times, q[timelines[c].points][:, list(columns)])
            for c, columns in clocks.coordinates.items()}


def planned_at(start: NDArray[np.float64], paths: ClockPaths, t: float) -> NDArray[np.float64]:
    """The planned configuration at ``t`` [ms] [rad] (``start`` where no clock says)."""
    q = start.copy()
    for columns, (times, values) in paths.items():
        q[list(columns)] = interpolate(times, values, t)
    return q


class ClockCheck:
    """Self-collision checks of the planned path, phase by phase (module docstring).

    Args:
        hand: The hand.
        path: The path points.
        clocks: The hand's clocks.
    """

    def __init__(self, hand: Hand, path: PathPoints, clocks: Clocks):
        self.hand = hand
        self.path = path
        self.clocks = clocks
        self.distances: dict[int, float] = {}
        self.sample_points = {int(p) for p in path.sample_point}
        self.checked: set[tuple[object, ...]] = set()

    def own_distance(self, point: int) -> float:
        """Smallest self distance of the trajectory's own path at a point [m] (cached)."""
        if point not in self.distances:
            self.distances[point] = min_self_distance(self.hand, self.path.q[point])[0]
        return self.distances[point]

    def _collision(self, block: Block, moving: list[str], paths: ClockPaths,
                   timelines: dict[str, Timeline]) -> tuple[str, str] | None:
        """The link pair where the phase's planned path collides, or None."""
        own = min(self.own_distance(j) for j in range(block.first, block.last + 1)
                  if j in self.sample_points or j == block.last)
        stamps = sorted({int(t) for c in moving for t in timelines[c].times
                         if block.start <= t <= block.end})
        last = None
        for i, t in enumerate(stamps):
            q = planned_at(self.path.q[0], paths, t)
            if last is not None and i < len(stamps) - 1 and np.abs(q - last).max() < (
                MAX_JOINT_STEP
            ):
                continue
            last = q
            distance, pair = min_self_distance(self.hand, q)
            if distance < min(own, CLOCK_CLEARANCE) - 1e-4:
                return pair
        return None

    def _moving(self, paths: ClockPaths, block: Block) -> list[str]:
        """The clocks whose planned coordinates change while a phase runs."""
        out = []
        for c, columns in self.clocks.coordinates.items():
            times, values = paths[columns]
            inside = values[(times >= block.start) & (times <= block.end)]
            ends = [interpolate(times, values, float(t)) for t in (block.start, block.end)]
            seen = np.vstack([ends[0], inside, ends[1]])
            if np.abs(seen - seen[0]).max() > 0.0:
                out.append(c)
        return out

    def colliding(self, blocks: list[Block], timelines: dict[str, Timeline]
                  ) -> dict[int, tuple[str, str]]:
        """Phases whose planned path (each clock on its own time) self-collides, and where.

        A phase on one time (or a static one) is checked only when a clock that it does not
        move moves while it runs (a deferred pre-shape, :mod:`~cyjplan.schedule.layout`).
        """
        bad: dict[int, tuple[str, str]] = {}
        paths = planned_paths(self.path.q, self.clocks, timelines)
        for b, block in enumerate(blocks):
            if block.end <= block.start:
                continue
            moving = self._moving(paths, block)
            foreign = tuple(sorted(set(moving) - set(block.moving)))
            if block.static and not foreign:
                continue
            if not block.static and (len(moving) < 2 or (block.mode == "sync" and not foreign)):
                continue
            key = (b, tuple(tuple(g) for g in block.groups), foreign, block.start, block.end)
            if key in self.checked:
                continue
            pair = self._collision(block, moving, paths, timelines)
            if pair is not None:
                bad[b] = pair
            else:
                self.checked.add(key)
        return bad
