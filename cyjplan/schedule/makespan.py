"""Lower bounds on a schedule's length, and its :class:`~cyjplan.schedule.records.Makespan`.

No schedule of a trajectory in which nothing moves during the static phases (an approach, a
lift) can beat the phases' fixed durations plus the largest, over the channels, of a motor's
total travel over its speed and an SMA's unavoidable heating (cold to :math:`A_s` at full
power, for every SMA that must contract). The phase bound adds that per phase (phases run in
order). A pre-shape deferred into the approach (:mod:`~cyjplan.schedule.layout`) moves a
digit while the wrist does, so its schedule may end before either: its ratio is then below 1.

Units: [s].
"""

from __future__ import annotations

import numpy as np

from ..actuators.sma import heating_time, initial_state
from ..tendons.actuation import Actuation
from .blocks import Block
from .records import Makespan
from .sma_control import heating_threshold
from .targets import Targets


def _heating(act: Actuation) -> float:
    """Time to heat a cold wire to its transformation at full power [s]."""
    return heating_time(act.sma, heating_threshold(act.sma, initial_state(act.sma)), 1.0)


def _first_needs(targets: Targets) -> list[int]:
    """The first point at which each SMA that must contract does."""
    needs_heat = np.any(targets.desired > 0.0, axis=0)
    return [int(np.argmax(targets.desired[:, k] > 0.0))
            for k in range(targets.desired.shape[1]) if needs_heat[k]]


def lower_bounds(act: Actuation, blocks: list[Block], targets: Targets) -> tuple[float, float]:
    """The whole trajectory's lower bound and the sum of the phases' [s] (module docstring)."""
    heat = _heating(act)
    speed = act.motor.speed
    fixed = sum(int(b.fixed.sum()) for b in blocks if b.static) * 1e-3
    travel = np.abs(np.diff(targets.X, axis=0))
    overall = max([0.0] + list(travel.sum(axis=0) / speed))
    first_need = _first_needs(targets)
    if first_need:
        overall = max(overall, heat)
    per_phase = 0.0
    for block in blocks:
        if block.static:
            part = int(block.fixed.sum()) * 1e-3
        else:
            part = max([0.0] + list(travel[block.first:block.last].sum(axis=0) / speed))
        if any(block.first < p <= block.last or (block.first == 0 and p == 0)
               for p in first_need):
            part = max(part, heat)
        per_phase += part
    return fixed + overall, per_phase


def makespan(duration: float, bounds: tuple[float, float]) -> Makespan:
    """The makespan of a schedule of ``duration`` [s] against its two lower ``bounds`` [s]."""
    bound, phase_bound = bounds
    return Makespan(duration, float(bound), float(duration / bound) if bound > 0 else 1.0,
                    float(phase_bound), float(duration / phase_bound) if phase_bound > 0 else 1.0)
