r"""Timing the path: each clock's knot times, as fast as its actuators allow.

Within a phase each group of clocks (:class:`~cyjplan.schedule.blocks.Block`) follows its
part of the path on its own time: a point-to-point interval lasts
:math:`\max_c |\Delta x_c| / v` over the group's motors (the exact time-optimal scaling of a
piecewise-linear path under the per-channel speed limit :math:`v`; knots on the millisecond
grid), at least its fixed duration in a static phase. The SMA plans
(:func:`~cyjplan.schedule.sma_control.plan_sma`) then ask for longer intervals where heating or
cooling cannot keep up (or a wait at a phase's end), and the timing is redone until they need
nothing more (:meth:`Timer.time`).

Times in integer milliseconds [ms].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..tendons.actuation import Actuation
from .blocks import Block
from .clocks import Clocks
from .layout import Cut, as_arrays, lay_out
from .sma_control import DutyPlan, plan_sma
from .targets import Targets

ROUNDS = 200
"""Most rounds of timing and SMA planning."""


@dataclass
class Timeline:
    """One clock's knots: their times [ms] and the path point reached at each.

    Attributes:
        times: Knot times [ms].
        points: The path point at each knot.
        owner: What each knot interval is: ``(interval index, -1)``, or ``(-1, block index)``
            for a wait at a phase's end.
    """

    times: NDArray[np.int64]
    points: NDArray[np.int64]
    owner: list[tuple[int, int]]


def base_durations(act: Actuation, clocks: Clocks, X: NDArray[np.float64]
                   ) -> dict[str, NDArray[np.float64]]:
    """Motor-limited duration of each point interval per clock [ms] (not rounded)."""
    dX = np.abs(np.diff(X, axis=0))  # (n-1, 15)
    out = {}
    for clock in clocks.coordinates:
        motors = [k for k, c in enumerate(act.motor_index) if clocks.channel[int(c)] == clock]
        if motors:
            out[clock] = dX[:, motors].max(axis=1) / act.motor.speed * 1e3
        else:
            out[clock] = np.zeros(len(X) - 1)
    return out


class Timer:
    """Times the phases' clocks, with the SMA plans' requests (module docstring).

    Args:
        act: The actuation model.
        clocks: The hand's clocks.
        blocks: The phases (their start, end and idle requests are set here).
        targets: The actuator targets at the path points.
    """

    def __init__(self, act: Actuation, clocks: Clocks, blocks: list[Block], targets: Targets):
        self.act = act
        self.clocks = clocks
        self.blocks = blocks
        self.targets = targets
        self.base = base_durations(act, clocks, targets.X)
        n = len(targets.X)
        self.requests = {c: np.zeros(n - 1, dtype=np.int64) for c in clocks.coordinates}
        self.sma_plans: dict[int, DutyPlan | None] = {}
        self.static_times: dict[int, int] = {}  # point -> when a static phase reaches it [ms]
        self.cut: Cut | None = None  # the pre-shape's deferred tail (:mod:`.layout`)

    def reset(self) -> None:
        """Forget the SMAs' requests (they depend on the timing)."""
        for clock in self.requests:
            self.requests[clock][:] = 0
        for block in self.blocks:
            block.idle_request.clear()

    def _durations(self, block: Block) -> dict[str, list[float]]:
        """Each clock's interval durations in a phase [ms], shared within its group."""
        own: dict[str, list[float]] = {}
        for group in block.clock_groups(self.clocks):
            durations = [
                max([float(block.fixed[j - block.first])]
                    + [max(float(self.base[c][j]), float(self.requests[c][j])) for c in group])
                for j in range(block.first, block.last)
            ]
            for c in group:
                own[c] = durations
        return own

    def movers(self, block: Block) -> set[str]:
        """The clocks that move in a phase: coordinates, motors or SMA requests."""
        span = slice(block.first, block.last)
        return set(block.moving) | {
            c for c in self.clocks.coordinates
            if np.any(self.base[c][span] > 0.0) or np.any(self.requests[c][span] > 0)
            or block.idle_request.get(c, 0)}

    def lay_out(self) -> dict[str, Timeline]:
        """Every clock's knots with the present requests and cut.

        Sets the phases' starts and ends, and :attr:`static_times`
        (:func:`~cyjplan.schedule.layout.lay_out`).
        """
        knots, self.static_times = lay_out(self.blocks, self.clocks, self._durations,
                                           self.movers, self.cut)
        return {c: Timeline(*as_arrays(k), k.owner) for c, k in knots.items()}

    def _request(self, clock: str, line: Timeline, requests: dict[int, int]) -> bool:
        """Record the longer intervals an SMA plan needs; True if it needs any."""
        wants = False
        for interval, need in requests.items():
            j, b = line.owner[interval]
            have = int(line.times[interval + 1] - line.times[interval])
            if need <= have:
                continue
            wants = True
            if j >= 0:
                self.requests[clock][j] = max(int(self.requests[clock][j]), need)
            else:
                block = self.blocks[b]
                block.idle_request[clock] = max(block.idle_request.get(clock, 0), need)
        return wants

    def plan_smas(self, timelines: dict[str, Timeline]) -> bool:
        """Run every SMA plan; record longer intervals it needs. True if it needs any."""
        act, targets = self.act, self.targets
        wants = False
        self.sma_plans = {}
        for k, e in enumerate(act.sma_index):
            clock = self.clocks.channel[int(e)]
            line = timelines[clock]
            points = line.points
            desired = targets.desired[points, k]
            if not np.any(desired > 0.0):
                self.sma_plans[e] = None
                continue
            plan, requests = plan_sma(act.sma, act.channels[e].role, line.times, desired,
                                      targets.ceiling[points, k], targets.hold[points, k])
            self.sma_plans[e] = plan
            wants = self._request(clock, line, requests) or wants
        return wants

    def time(self) -> dict[str, Timeline]:
        """Lay out and plan the SMAs until they need nothing more (at most :data:`ROUNDS`)."""
        for _ in range(ROUNDS):
            timelines = self.lay_out()
            if not self.plan_smas(timelines):
                return timelines
        return timelines
