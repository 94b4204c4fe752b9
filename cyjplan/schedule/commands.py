r"""A schedule's commands as piecewise-constant histories, and the actuators they drive.

A motor's nut position is the integral of its commands, :math:`x(t) = x_0 + \int u\,v\,dt`
(open loop, as the firmware dead-reckons it), held within its stroke by the module's ends. An
SMA's state follows the lumped thermal model under the relay duties
(:func:`~cyjplan.actuators.sma.sma_step`, exact for each constant-duty piece), starting cold.

Units: [s], [m].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import SmaParams, SmaState, initial_state, sma_constants
from ..tendons.actuation import Actuation
from .format import Schedule
from .memo import sma_step


@dataclass(frozen=True)
class Commands:
    """Piecewise-constant commands of every channel, from a schedule's events.

    Attributes:
        names: Channel names (the hand's order).
        times: Per channel, the times [s] its command changes (sorted).
        values: Per channel, the command from each change on: motor -1/0/+1, SMA duty.
    """

    names: tuple[str, ...]
    times: tuple[NDArray[np.float64], ...]
    values: tuple[NDArray[np.float64], ...]

    @classmethod
    def from_schedule(cls, schedule: Schedule, names: Sequence[str]) -> Commands:
        """Read the events (stable-sorted by time; unknown channels are ignored)."""
        index = {name: i for i, name in enumerate(names)}
        per: list[list[tuple[float, int, float]]] = [[] for _ in names]
        for order, event in enumerate(schedule.events):
            i = index.get(event.channel)
            if i is None:
                continue
            value = {"fwd": 1.0, "rev": -1.0, "stop": 0.0, "off": 0.0}.get(event.action)
            if event.action == "on":
                value = float(event.duty or 0.0)
            if value is None:
                continue
            per[i].append((event.t, order, value))
        times, values = [], []
        for items in per:
            items.sort()
            times.append(np.array([t for t, _, _ in items], dtype=float))
            values.append(np.array([v for _, _, v in items], dtype=float))
        return cls(tuple(names), tuple(times), tuple(values))

    def value_at(self, channel: int, t: float) -> float:
        """The command of a channel at time ``t`` (0 before its first event)."""
        times = self.times[channel]
        i = int(np.searchsorted(times, t, side="right")) - 1
        return float(self.values[channel][i]) if i >= 0 else 0.0

    def values_at(self, channel: int, times: NDArray[np.float64]) -> NDArray[np.float64]:
        """:meth:`value_at` at every one of ``times`` [s]."""
        after = np.searchsorted(self.times[channel], times, side="right") - 1
        values = self.values[channel]
        return np.where(after >= 0, values[np.maximum(after, 0)] if len(values) else 0.0, 0.0)


def motor_positions(commands: Commands, channel: int, start: float, speed: float,
                    stroke: float, times: NDArray[np.float64], clip: bool = True
                    ) -> NDArray[np.float64]:
    """Nut positions [m] of one motor at ``times`` [s] (held within its stroke if ``clip``)."""
    changes, values = commands.times[channel], commands.values[channel]
    knots = np.concatenate([[0.0], changes])
    commands_after = np.concatenate([[0.0], values])
    positions = np.empty(len(knots))
    x = start
    for i in range(len(knots)):
        positions[i] = x
        if i + 1 < len(knots):
            x = x + commands_after[i] * speed * (knots[i + 1] - knots[i])
            if clip:
                x = min(max(x, 0.0), stroke)
    at = np.clip(np.searchsorted(knots, times, side="right") - 1, 0, len(knots) - 1)
    out = positions[at] + commands_after[at] * speed * (times - knots[at])
    return np.clip(out, 0.0, stroke) if clip else out


def sma_states(commands: Commands, channel: int, params, times: NDArray[np.float64]
               ) -> list[SmaState]:
    """SMA states at ``times`` [s] (sorted), stepping the thermal model exactly."""
    changes, values = commands.times[channel], commands.values[channel]
    state = initial_state(params)
    out: list[SmaState] = []
    if len(changes) == 0:
        return [state] * len(times)
    c = sma_constants(params)
    now, duty, j, k, m = 0.0, 0.0, 0, 0, len(times)
    while k < m:
        t = times[k]
        while j < len(changes) and changes[j] <= t:
            state = sma_step(params, state, duty, max(changes[j] - now, 0.0))
            now, duty = max(changes[j], now), values[j]
            j += 1
        state = sma_step(params, state, duty, max(t - now, 0.0))
        now = max(t, now)
        out.append(state)
        k += 1
        if state.temperature == c.ambient + float(duty) * c.power / c.conductance:
            # at its steady state: every step until the next change returns it unchanged
            until = int(np.searchsorted(times, changes[j], side="left")) if j < len(changes) \
                else m
            if until > k:
                out.extend([state] * (until - k))
                now, k = max(float(times[until - 1]), now), until
    return out


class Histories(NamedTuple):
    """Every actuator's state at some times: motors (m, 15), SMAs (m, 17)."""

    motor_position: NDArray[np.float64]  # [m], within the stroke
    motor_travel: NDArray[np.float64]  # [m], without the stroke's ends
    motor_command: NDArray[np.float64]  # -1/0/+1
    sma_stroke: NDArray[np.float64]  # [m]
    sma_temperature: NDArray[np.float64]  # [degC]
    sma_force: NDArray[np.float64]  # what each wire holds [N]

    def at(self, i: int) -> Histories:
        """The states at the ``i``-th time only."""
        return Histories(*(a[i:i + 1] for a in self))


def histories(schedule: Schedule, act: Actuation, times: NDArray[np.float64]) -> Histories:
    """Every actuator's state at ``times`` [s] under the schedule's commands (module docstring).

    Motors start at ``schedule.initial`` (0 where it says nothing) [m].
    """
    commands = Commands.from_schedule(schedule, act.names)
    initial = [schedule.initial.position(act.names[int(c)]) for c in act.motor_index]
    speed, stroke = act.motor.speed, act.motor.stroke
    n_motor, n_sma = len(act.motor_index), len(act.sma_index)
    positions = np.empty((len(times), n_motor))
    travel = np.empty((len(times), n_motor))
    command = np.empty((len(times), n_motor))
    for j, c in enumerate(act.motor_index):
        positions[:, j] = motor_positions(commands, int(c), initial[j], speed, stroke, times)
        travel[:, j] = motor_positions(commands, int(c), initial[j], speed, stroke, times,
                                       clip=False)
        command[:, j] = commands.values_at(int(c), times)
    strokes = np.zeros((len(times), n_sma))
    temperatures = np.full((len(times), n_sma), act.sma.ambient_temperature)
    forces = np.zeros((len(times), n_sma))
    for j, c in enumerate(act.sma_index):
        if len(commands.times[int(c)]) == 0:
            continue
        states = sma_states(commands, int(c), act.sma, times)
        temperature = np.array([s.temperature for s in states])
        fraction = np.array([s.martensite_fraction for s in states])
        strokes[:, j] = effective_strokes(act.sma, temperature, fraction)
        temperatures[:, j] = temperature
        forces[:, j] = sma_constants(act.sma).max_force * (1.0 - fraction)
    return Histories(positions, travel, command, strokes, temperatures, forces)


def effective_strokes(params: SmaParams, temperature: NDArray[np.float64],
                       fraction: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`~cyjplan.schedule.sma_branches.effective_stroke` of many states [m].

    The states at ``temperature`` [degC] with martensite ``fraction``: the same arithmetic
    as :func:`~cyjplan.actuators.sma.stroke_at`, element by element (the same floats).
    """
    c = sma_constants(params)
    expansion = fraction * c.expansion_martensite + (1.0 - fraction) * c.expansion_austenite
    wire = c.strain_length * (1.0 - fraction) - expansion * (
        c.wire_length * (temperature - c.ambient))
    return np.maximum(c.amplification * wire, 0.0)
