"""The compiler's phases: a trajectory's phases as runs of path-point intervals.

The phases are kept in order (each starts when every clock has finished the previous one).
A phase in which no joint and no motor moves is *static*: it keeps the trajectory's own
durations (holds, wrist motions without the hand). A phase whose wrist moves while the hand
does runs on one clock (``"sync"``), and so does a phase in which several digits close in
lockstep (``close:thumb+index``): they meet the object at the same time, as a pinch must (a
light object is pushed over if one side arrives first). A phase in which several digits
close each on its own time (``close:index,middle,thumb``, a wrap) *arrives together*: each
clock follows its own path as fast as its actuators allow, then its intervals are stretched
in proportion so that every clock starts with the phase and ends with it; the phase lasts
as long as its slowest clock. A lockstep closing followed by a squeeze (:func:`holding_digits`)
arrives together too: it ends where the digits meet the object (the squeeze then presses),
so they meet it at the same time, each having run its own path (a digit's path clears the
object whatever the others' timing; :mod:`~cyjplan.schedule.clock_check` keeps the digits
clear of each other) instead of waiting at every step for the slowest one. Any other phase
starts ``"async"`` (each clock on its own time); an async phase may have clocks put on one
time where they would collide (:func:`merge_clocks`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from ..motion.phase import Phase, PhaseLabel
from ..motion.plan import Plan
from ..tendons.actuation import Actuation
from .clocks import Clocks
from .path import PathPoints
from .targets import Targets


@dataclass
class Block:
    """One phase of the trajectory: a run of path-point intervals, and how it is timed.

    Attributes:
        phase: The phase's label.
        first: Its first interval (index of the point it starts from).
        last: One past its last interval (the point it ends at).
        static: Whether nothing moves in it (the trajectory's durations are kept).
        wrist_moves: Whether the wrist moves in it.
        fixed: The fixed duration of each interval [ms] (static phases; 0 otherwise).
        mode: ``"async"`` or ``"sync"``.
        groups: The clocks that share their durations (``"async"``).
        together: Whether every clock's intervals are stretched to end with the phase (a
            closing of several digits, ``"async"`` only).
        moving: The clocks whose coordinates change in it (set by the compiler).
        start: Its start [ms] (set by the timing).
        end: Its end [ms] (set by the timing).
        idle_request: Per clock, the waiting an SMA needs at the phase's end [ms].
    """

    phase: PhaseLabel
    first: int
    last: int
    static: bool
    wrist_moves: bool
    fixed: NDArray[np.int64]
    mode: str = "async"
    groups: list[list[str]] = field(default_factory=list)
    together: bool = False
    moving: frozenset[str] = frozenset()
    start: int = 0
    end: int = 0
    idle_request: dict[str, int] = field(default_factory=dict)

    def clock_groups(self, clocks: Clocks) -> list[list[str]]:
        """The clocks that share their durations in this phase."""
        if self.mode == "sync" or not self.groups:
            return [clocks.names]
        return self.groups


def holding_digits(trajectory: Plan, names: Sequence[str]) -> set[str]:
    """The digits that move in the trajectory's squeeze (they hold the object).

    Args:
        trajectory: The trajectory.
        names: The names of its coordinates (``"index_mcp"``: digit first).
    """
    digits: set[str] = set()
    for span in trajectory.phase_spans():
        if span.phase.phase is not Phase.SQUEEZE:
            continue
        q = trajectory.q[span.start_sample : span.last + 1]
        moving = np.abs(np.diff(q, axis=0)).max(axis=0, initial=0.0) > 1e-9
        digits |= {names[int(j)].split("_")[0] for j in np.flatnonzero(moving)}
    return digits


def phase_blocks(trajectory: Plan, path: PathPoints, X: NDArray[np.float64],
                 names: Sequence[str] = ()) -> list[Block]:
    """The phases of the trajectory on the path (module docstring), after a *ready* phase.

    Args:
        trajectory: The trajectory.
        path: Its path points.
        X: The motors' nut positions at the points [m], (n, 15).
        names: The names of the coordinates (empty: every lockstep closing keeps its
            digits on one time).
    """
    holding = holding_digits(trajectory, names) if names else set()
    blocks = [Block(PhaseLabel(Phase.READY), 0, 1, True, False, np.zeros(1, dtype=np.int64),
                    "sync")]
    motor_moves = np.abs(np.diff(X, axis=0)).max(axis=1) > 1e-9
    joint_moves = np.abs(np.diff(path.q, axis=0)).max(axis=1) > 1e-12
    for span in trajectory.phase_spans():
        if span.first == 0:
            continue  # the starting state: no motion
        first = int(path.sample_point[span.first - 1])
        last = int(path.sample_point[span.last])
        static = not bool(np.any(joint_moves[first:last] | motor_moves[first:last]))
        wrist = False
        if trajectory.wrist is not None:
            a, b = span.first - 1, span.last
            wrist = not np.allclose(trajectory.wrist[a : b + 1], trajectory.wrist[a], atol=1e-9)
        fixed = (np.ceil(path.nominal[first:last] * 1e3 - 1e-6).astype(np.int64)
                 if static else np.zeros(last - first, dtype=np.int64))
        # digits that close in one phase meet the object together (a pinch pushes a light
        # object over if one side arrives first)
        together = span.phase.phase is Phase.CLOSE and span.phase.together
        lockstep = together and span.phase.lockstep
        lockstep = lockstep and not holding & set(span.phase.digits)
        mode = "sync" if static or wrist or lockstep else "async"
        blocks.append(Block(span.phase, first, last, static, wrist, fixed, mode,
                            together=together and mode == "async"))
    return blocks


def phase_of(blocks: list[Block], point: int) -> PhaseLabel:
    """The phase a path point ends an interval of."""
    for block in blocks:
        if block.first < point <= block.last:
            return block.phase
    return blocks[0].phase


def merge_clocks(block: Block, pair: tuple[str, str], clocks: Clocks) -> None:
    """Put the clocks of the digits a colliding link pair belongs to on one time."""
    digits = {link.split("_")[0] for link in pair} & set(clocks.digit.values())
    involved = clocks.of_digits(digits)
    joined = [g for g in block.groups if involved & set(g)]
    merged = sorted({c for g in joined for c in g} | involved)
    if len(joined) <= 1 and (not joined or set(joined[0]) >= involved):
        block.mode, block.groups = "sync", []  # merging cannot help: one clock for all
        return
    block.groups = [g for g in block.groups if not involved & set(g)] + [merged]
    if len(block.groups) == 1:
        block.mode, block.groups = "sync", []


def without_closing_assists(act: Actuation, targets: Targets, blocks: list[Block]) -> Targets:
    """The targets with no extensor assisting an extension that starts in a closing phase.

    In a closing the flexors drive the digits onto the object; a joint that extends on the
    way (a QP-IK closing path curls one joint while it straightens another) is flexed again
    before the phase ends, so an extensor heated for it would have to cool before its flexor
    may pull, holding up its digit (and, in lockstep, every digit) for seconds, for a motion
    the return spring makes anyway.
    """
    closing = np.zeros(len(targets.desired), dtype=bool)
    for block in blocks:
        if block.phase.phase is Phase.CLOSE:
            closing[block.first + 1 : block.last + 1] = True
    desired = targets.desired.copy()
    for k, e in enumerate(act.sma_index):
        if act.channels[int(e)].role != "extensor":
            continue
        on = desired[:, k] > 0.0
        starts = np.flatnonzero(on & ~np.concatenate([[False], on[:-1]]))
        for start in starts:
            if not closing[start]:
                continue
            off = np.flatnonzero(~on[start:])
            end = start + int(off[0]) if len(off) else len(on)
            desired[start:end, k] = 0.0
    return replace(targets, desired=desired)
