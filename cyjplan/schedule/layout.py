r"""Laying the phases out in time: each clock's knots, phase after phase, with a deferred tail.

The phases keep their order, and nothing moves in a static phase (an approach, a lift: only
the wrist moves there, so the makespan's bound counts their durations whole) but a deferred
tail. Within that, a clock does not wait for the others more than the phases need:

- **A phase** starts when the one before ends, and its moving clocks (their coordinates change
  in it, or their actuators work) start with it, or when they are done with what they still
  had to do; a clock that does not move in it goes on with what it still had to do. The phase
  ends when its moving clocks have arrived (a clock on one time with others starts when all of
  them may; a phase whose digits arrive together, ``together``, has each clock's intervals
  stretched to end with it). The next static phase waits for every clock.
- **A deferred tail** (:class:`Cut`): the free motion before an approach (a pre-shape) may
  end ``at`` some time after its start (at the last knot a clock reaches by then), for all
  clocks or for some (the others finish it before the approach, as without a cut); what a
  clock had still to do of it then, it goes on doing, without stopping, while the wrist
  approaches, and, if that is not enough, after the approach, before its own part of the
  phase after. The approach thus starts before the slowest pre-shaping digit is done, which
  finishes its pre-shape while the wrist moves in and the others close (or, a digit that
  closes too, before it closes). The schedule may then end before the makespan's global
  bound (:mod:`~cyjplan.schedule.makespan`), which counts the approach whole. Nothing is
  deferred without the object: :mod:`~cyjplan.schedule.deferral` chooses the cut.

Times in [ms] (exact while laid out, knots rounded to the millisecond one by one).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..motion.phase import Phase
from .blocks import Block
from .clocks import Clocks

Owner = tuple[int, int]
"""What a knot interval is: ``(interval index, -1)``, or ``(-1, block index)`` for a wait."""


@dataclass(frozen=True)
class Cut:
    """Where the free motion before an approach stops, the rest deferred (module docstring).

    Attributes:
        block: The index of the phase whose tail is deferred.
        at: How long after its start it stops [ms] (>= 0).
        clocks: The clocks whose tails are deferred (None: every clock); the others do the
            whole phase before the approach, as without a cut.
    """

    block: int
    at: float
    clocks: frozenset[str] | None = None

    def defers(self, clock: str) -> bool:
        """Whether ``clock``'s tail is deferred."""
        return self.clocks is None or clock in self.clocks


@dataclass
class ClockKnots:
    """One clock's knots while they are laid out.

    Attributes:
        times: Knot times [ms].
        points: The path point reached at each knot.
        owner: What each knot interval is (:data:`Owner`).
        free: When the clock is done with its last knot [ms] (exact).
        pending: Intervals it still has to do, deferred: ``(owner, duration [ms], point)``.
    """

    times: list[int] = field(default_factory=lambda: [0])
    points: list[int] = field(default_factory=lambda: [0])
    owner: list[Owner] = field(default_factory=list)
    free: float = 0.0
    pending: list[tuple[Owner, float, int]] = field(default_factory=list)

    def add(self, t: float, point: int, owner: Owner) -> None:
        """A knot at ``t`` [ms] (never before the last one)."""
        self.free = max(self.free, t)
        self.times.append(max(round(t), self.times[-1]))
        self.points.append(point)
        self.owner.append(owner)

    def run(self, start: float, items: list[tuple[Owner, float, int]], wait: Owner) -> None:
        """Do intervals one after another from ``start`` [ms] (or when it is free).

        If it is free before ``start``, it waits there (a knot at ``start``, owned by
        ``wait``) rather than creeping towards its next point.
        """
        if round(start) > self.times[-1]:
            self.add(start, self.points[-1], wait)
        t = max(start, self.free)
        for owner, duration, point in items:
            t += duration
            self.add(t, point, owner)

    def flush(self, start: float, wait: Owner) -> float:
        """Do what it still had to do from ``start`` [ms]; when it is done [ms]."""
        if self.pending:
            self.run(start, self.pending, wait)
            self.pending = []
        return max(start, self.free)


Durations = Callable[[Block], dict[str, list[float]]]
"""A phase's interval durations per clock [ms] (shared within a group)."""


def _intervals(block: Block, durations: list[float]) -> list[tuple[Owner, float, int]]:
    """A phase's intervals as ``(owner, duration, point reached)``."""
    return [((j, -1), d, j + 1)
            for j, d in zip(range(block.first, block.last), durations, strict=True)]


def _static(b: int, block: Block, knots: dict[str, ClockKnots], own: dict[str, list[float]],
            now: float, length: float, static_times: dict[int, int]) -> float:
    """Lay out a static phase from ``now`` [ms]; its end [ms].

    A clock with a deferred tail goes on with it there (:func:`_tail_through`).
    """
    start = max([now] + [k.free for k in knots.values() if not k.pending])
    t = start
    for j, duration in zip(range(block.first, block.last), next(iter(own.values())),
                           strict=True):
        t += duration
        static_times[j + 1] = round(t)
    for c, k in knots.items():
        if k.pending:
            _tail_through(b, block, k, static_times)
            continue
        k.run(start, _intervals(block, own[c]), (-1, b))
        if k.times[-1] < round(start + length):
            k.add(start + length, block.last, (-1, b))
    block.start, block.end = round(start), round(start + length)
    return start + length


def _tail_through(b: int, block: Block, k: ClockKnots, static_times: dict[int, int]) -> None:
    """A clock with a deferred tail goes on with it, without stopping, through the approach.

    It then goes through the phase's points with the wrist (it does not move there), or,
    when the tail outlasts the phase, right after the tail, taking no time.
    """
    k.flush(k.free, (-1, b))
    for j in range(block.first, block.last):
        k.add(max(float(static_times[j + 1]), k.free), j + 1, (j, -1))


def _cut_tail(b: int, block: Block, k: ClockKnots, items: list[tuple[Owner, float, int]],
              start: float, limit: float, idle: int) -> None:
    """Lay out a clock's part of a cut phase from ``start`` up to ``limit`` [ms]; defer the rest."""
    k.run(start, [], (-1, b))
    t = max(start, k.free)
    for i, (owner, duration, point) in enumerate(items):
        if t + duration > limit + 1e-6:
            k.pending = items[i:] + ([((-1, b), float(idle), block.last)] if idle else [])
            return
        t += duration
        k.add(t, point, owner)
    if idle:
        k.add(t + idle, block.last, (-1, b))


def _moving_phase(b: int, block: Block, knots: dict[str, ClockKnots], groups: list[list[str]],
                  own: dict[str, list[float]], movers: set[str], now: float, cut: Cut | None
                  ) -> float:
    """Lay out a phase in which the hand moves, from ``now`` [ms]; its end [ms].

    A clock that does not move in it but is still busy with a deferred tail goes through it
    taking no time; one that is free keeps its group's durations (its SMAs may use them).
    """
    idle = block.idle_request
    ready = {c: k.flush(now, (-1, b)) for c, k in knots.items()}
    begin: dict[str, float] = {}
    for group in groups:
        moving = [c for c in group if c in movers]
        shared = max([now] + [ready[c] for c in moving])
        for c in group:
            begin[c] = shared if c in moving else ready[c]
    work = {c: sum(own[c]) + idle.get(c, 0) for c in knots}
    if cut is not None and cut.block == b:
        for c, k in knots.items():
            limit = now + cut.at if cut.defers(c) else np.inf
            _cut_tail(b, block, k, _intervals(block, own[c]), begin[c], limit, idle.get(c, 0))
        ends = [k.free for c, k in knots.items() if c in movers] or [now]
        length = max(ends) - now
    else:
        length = max([0.0] + [begin[c] - now + work[c] for c in movers])
        for c, k in knots.items():
            durations = own[c]
            if c not in movers and ready[c] > now + 1e-9:
                durations = [0.0] * len(durations)
            if block.together and block.mode == "async" and c in movers and sum(durations) > 0:
                scale = (length - (begin[c] - now) - idle.get(c, 0)) / sum(durations)
                durations = [d * max(scale, 1.0) for d in durations]
            k.run(begin[c], _intervals(block, durations), (-1, b))
    end = now + length
    for k in knots.values():
        if not k.pending and k.times[-1] < round(end):
            k.add(end, block.last, (-1, b))
    block.start, block.end = round(now), round(end)
    return end


def lay_out(blocks: list[Block], clocks: Clocks, durations: Durations,
            movers: Callable[[Block], set[str]], cut: Cut | None = None
            ) -> tuple[dict[str, ClockKnots], dict[int, int]]:
    """Every clock's knots, and the times [ms] at which the static phases reach their points.

    Args:
        blocks: The phases (their ``start`` and ``end`` are set here [ms]).
        clocks: The hand's clocks.
        durations: Each phase's interval durations per clock [ms].
        movers: The clocks that move in a phase.
        cut: The deferred tail, if any (module docstring).
    """
    knots = {c: ClockKnots() for c in clocks.coordinates}
    static_times: dict[int, int] = {}
    now = 0.0
    for b, block in enumerate(blocks):
        own = durations(block)
        if block.static:
            length = max(sum(own[c]) + block.idle_request.get(c, 0) for c in clocks.names)
            now = _static(b, block, knots, own, now, length, static_times)
        else:
            now = _moving_phase(b, block, knots, block.clock_groups(clocks), own, movers(block),
                                now, cut)
    for k in knots.values():  # a tail deferred to the end (no phase after the cut moves)
        k.flush(now, (-1, len(blocks) - 1))
    return knots, static_times


def cut_candidate(blocks: list[Block]) -> int | None:
    """The phase whose tail may be deferred: a free motion just before a static approach."""
    free = (Phase.OPEN, Phase.MOVE, Phase.PRESHAPE)
    for b in range(len(blocks) - 2):
        before, approach, after = blocks[b], blocks[b + 1], blocks[b + 2]
        if (not before.static and before.phase.phase in free and approach.static
                and approach.phase.phase is Phase.APPROACH and not after.static):
            return b
    return None


def as_arrays(k: ClockKnots) -> tuple[np.ndarray, np.ndarray]:
    """A clock's knot times [ms] and points as arrays."""
    return np.array(k.times, dtype=np.int64), np.array(k.points, dtype=np.int64)
