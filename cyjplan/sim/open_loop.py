r"""The open-loop part of playing a schedule: what its events alone decide, computed once.

A schedule drives its actuators open loop: the motor nut positions (until a motor burns, which
only freezes it), the motor commands, the relay duties and the SMA modules' thermal states
depend on the events and the time only, never on the simulated hand. :class:`OpenLoop` keeps
them as numbered *rows*, one per time the player reached, with what the controls need per
row (each motor's tendon setpoint, each SMA module's tension limit and contraction). A row is
made once by integrating from another row to a time (:meth:`OpenLoop.advance`) and then
looked up: the six gravity directions of a validation replay the same ticks from the held
state and reuse them.

The integration is :class:`cyjplan.sim.actuation.Player`'s exact one (motors exactly through
every event, :func:`cyjplan.actuators.sma.sma_step`'s exponential per SMA module between
events, a cold unpowered module left as it is), done for all channels at once with the same
floating-point operations: a row's numbers are bit for bit those of stepping each module's
:class:`~cyjplan.actuators.sma.SmaState` (``tests/test_sim_speed.py``).

Units: [s], [m], [N], [degC].
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..actuators.motor import MotorParams
from ..actuators.sma import (
    SmaParams,
    SmaState,
    initial_state,
    martensite_fraction,
    steady_state_temperature,
)

BLOCK = 64
"""Ticks integrated at once when the player's clock needs a new one."""
MOTOR_ACTIONS = {"fwd": 1, "rev": -1, "stop": 0}
"""A motor event's command: forward (+1: shortens the tendon), reverse (-1), stop (0)."""


@dataclass(frozen=True)
class Event:
    """One actuator event.

    Attributes:
        t: Time in [s].
        channel: Index of the channel in ``hand.channels``.
        action: ``"fwd"``, ``"rev"``, ``"stop"`` (motors), ``"on"``, ``"off"`` (SMA relays).
        duty: Relay duty in [0, 1] (``on``; 0 for every other action).
    """

    t: float
    channel: int
    action: str
    duty: float = 0.0


_FIELDS = {  # per row: name -> (width: "n" channels or "s" SMA modules, dtype)
    "position": ("n", float), "command": ("n", np.int64), "duty": ("n", float),
    "temperature": ("s", float), "fraction": ("s", float), "reversal_temperature": ("s", float),
    "reversal_fraction": ("s", float), "heating": ("s", bool), "peak": ("s", float),
    "target": ("n", float), "threshold": ("s", float), "neg_force": ("s", float),
    "driven": ("n", bool),
}


class OpenLoop:
    """The open-loop actuator states of one schedule, by row (module docstring).

    Args:
        events: The schedule's events, in time order.
        motor: Per channel, whether it is a motor channel.
        strokes: Per channel, the motor's stroke [m].
        zero_lengths: Per channel, the tendon length at actuator position 0 [m].
        limits: Per channel, the largest tension [N].
        stiffness: The actuated tendons' stiffness [N/m].
        initial: Motor nut positions at the start [m] (row 0, time 0).
        motor_params: Motor module parameters (speed).
        sma_params: SMA module parameters.
    """

    def __init__(self, events: Sequence[Event], motor: np.ndarray, strokes: np.ndarray,
                 zero_lengths: np.ndarray, limits: np.ndarray, stiffness: float,
                 initial: np.ndarray, motor_params: MotorParams, sma_params: SmaParams):
        self.events = tuple(events)
        self.motor = np.asarray(motor, dtype=bool)
        self.sma = np.flatnonzero(~self.motor)
        self.strokes = np.asarray(strokes, dtype=float)
        self.zero = np.asarray(zero_lengths, dtype=float)
        self.limits = np.asarray(limits, dtype=float)
        self.stiffness = float(stiffness)
        self.speed = motor_params.speed
        self.params = sma_params
        self._column = {int(c): j for j, c in enumerate(self.sma)}
        self._tau = sma_params.time_constant
        self._hot: dict[float, float] = {}  # duty -> steady-state temperature [degC]
        self._memo: dict[tuple[int, float], int] = {}
        self._lock = threading.Lock()
        self.times: list[float] = []  # per row [s]
        self.cursors: list[int] = []  # per row, the next event's index
        self.any_driven: list[bool] = []  # per row, whether a motor is driven
        self._rows = 0
        # per row, each field of _FIELDS (grown by doubling: index it afresh after advance)
        self.arrays = {name: np.zeros((64, len(self.motor) if width == "n" else len(self.sma)),
                                       dtype=dtype) for name, (width, dtype) in _FIELDS.items()}
        cold, m = initial_state(sma_params), len(self.sma)
        start = {"temperature": cold.temperature, "fraction": cold.martensite_fraction,
                 "reversal_temperature": cold.reversal_temperature,
                 "reversal_fraction": cold.reversal_fraction, "heating": cold.heating,
                 "peak": cold.temperature}
        self._store([(0.0, 0, np.asarray(initial, dtype=float), np.zeros(len(self.motor), int),
                      np.zeros(len(self.motor)))],
                    {name: np.full((1, m), value) for name, value in start.items()})

    @property
    def rows(self) -> int:
        """How many rows were made."""
        return self._rows

    def advance(self, row: int, until: float, period: float | None = None) -> int:
        """The row at ``until`` [s] reached from ``row`` (made once, then looked up).

        With ``period`` [s], a miss also integrates the next :data:`BLOCK` - 1 ticks, each
        ``period`` after the one before (as the player's clock adds it), and keeps them.
        """
        found = self._memo.get((row, until))
        if found is None:
            with self._lock:  # threads may share the rows (the gravity test's lanes)
                found = self._memo.get((row, until))
                if found is None:
                    self._integrate(row, until, BLOCK if period else 1, period or 0.0)
                    found = self._memo[(row, until)]
        return found

    def sma_state(self, row: int, channel: int) -> SmaState:
        """The thermal state of SMA channel ``channel`` (index in the channels) at ``row``."""
        j, a = self._column[channel], self.arrays
        return SmaState(float(a["temperature"][row, j]), float(a["fraction"][row, j]),
                        float(a["reversal_temperature"][row, j]),
                        float(a["reversal_fraction"][row, j]), bool(a["heating"][row, j]))

    def _integrate(self, row: int, until: float, ticks: int, period: float) -> None:
        """Integrate ``ticks`` ticks from ``row`` to ``until`` [s], then ``period`` [s] apart.

        Exactly through the events: the motors per segment between events, all at once; the
        SMA modules then one by one over the segments.
        """
        a = self.arrays
        t, cursor = self.times[row], self.cursors[row]
        position, command, duty = (a["position"][row].copy(), a["command"][row].copy(),
                                   a["duty"][row].copy())
        rows: list[tuple[float, int, np.ndarray, np.ndarray, np.ndarray]] = []
        segments: list[tuple[float, np.ndarray]] = []  # (dt, the SMA duties)
        ends = []  # per tick, the number of segments up to its end
        keys = []  # per tick, (the row it starts from, the time it ends at)
        for k in range(ticks):
            keys.append((row if k == 0 else self._rows + k - 1, until))
            while True:
                event = self.events[cursor] if cursor < len(self.events) else None
                t_next = until if event is None or event.t > until else max(event.t, t)
                dt = t_next - t
                if dt > 0.0:
                    moving = command != 0
                    if moving.any():
                        position = np.where(moving, np.clip(
                            position + command * self.speed * dt, 0.0, self.strokes), position)
                    segments.append((dt, duty[self.sma]))
                    t = t_next
                if event is None or event.t > until:
                    break
                if event.action in MOTOR_ACTIONS:
                    command = command.copy()
                    command[event.channel] = MOTOR_ACTIONS[event.action]
                else:
                    duty = duty.copy()
                    duty[event.channel] = event.duty if event.action == "on" else 0.0
                cursor += 1
            rows.append((t, cursor, position, command, duty))
            ends.append(len(segments))
            until = t + period
        first = self._rows
        self._store(rows, self._step_sma(row, segments, ends))
        for k, key in enumerate(keys):
            self._memo[key] = first + k

    def _step_sma(self, row: int, segments: list[tuple[float, np.ndarray]],
                  ends: list[int]) -> dict[str, np.ndarray]:
        """Every SMA module from ``row`` through ``segments`` (``sma_step``'s arithmetic).

        A cold unpowered module is left as it is. Returns, per tick (the segment counts
        ``ends``), each module's temperature, fraction, reversal point, branch and peak.
        """
        a, params, ambient = self.arrays, self.params, self.params.ambient_temperature
        names = ("temperature", "fraction", "reversal_temperature", "reversal_fraction",
                 "heating", "peak")
        out = {name: np.repeat(a[name][row][None, :], len(ends), axis=0) for name in names}
        decays = {dt: math.exp(-dt / self._tau) for dt in {dt for dt, _ in segments}}
        for j in range(len(self.sma)):
            temperature, fraction = float(a["temperature"][row, j]), float(a["fraction"][row, j])
            reversal_t = float(a["reversal_temperature"][row, j])
            reversal_f = float(a["reversal_fraction"][row, j])
            heating, peak = bool(a["heating"][row, j]), float(a["peak"][row, j])
            if temperature <= ambient and not any(duty[j] for _, duty in segments):
                continue
            segment = 0
            for tick, end in enumerate(ends):
                for dt, duty in segments[segment:end]:
                    u = float(duty[j])
                    if u == 0.0 and temperature <= ambient:
                        continue
                    hot = self._hot.get(u)
                    if hot is None:
                        hot = self._hot[u] = steady_state_temperature(params, u)
                    after = hot + (temperature - hot) * decays[dt]
                    peak = max(peak, after)
                    if after == temperature:
                        continue
                    warming = after > temperature
                    if warming != heating:
                        reversal_t, reversal_f = temperature, fraction
                    fraction = martensite_fraction(params, after, warming, reversal_t,
                                                   reversal_f)
                    temperature, heating = after, warming
                segment = end
                for name, value in zip(names, (temperature, fraction, reversal_t, reversal_f,
                                               heating, peak), strict=True):
                    out[name][tick, j] = value
        return out

    def _store(self, rows: list[tuple[float, int, np.ndarray, np.ndarray, np.ndarray]],
               sma: dict[str, np.ndarray]) -> None:
        """Append the rows and what the controls need at them."""
        first, count = self._rows, len(rows)
        while first + count > len(self.arrays["position"]):
            for name, array in self.arrays.items():
                self.arrays[name] = np.concatenate([array, np.zeros_like(array)])
        a, p, block = self.arrays, self.params, slice(first, first + count)
        for k, name in enumerate(("position", "command", "duty"), start=2):
            a[name][block] = [r[k] for r in rows]
        for name, values in sma.items():
            a[name][block] = values
        temperature, fraction, position = sma["temperature"], sma["fraction"], a["position"][block]
        expansion = fraction * p.expansion_martensite + (1.0 - fraction) * p.expansion_austenite
        wire = p.recoverable_strain * p.wire_length * (1.0 - fraction) - expansion * (
            p.wire_length * (temperature - p.ambient_temperature))
        contraction = np.maximum(p.amplification * wire, 0.0)
        force = np.minimum(p.max_force * (1.0 - fraction), self.limits[self.sma])
        target = np.repeat(self.zero[None, :], count, axis=0)
        target[:, self.motor] -= position[:, self.motor]
        target[:, self.sma] = self.zero[self.sma] - contraction
        a["target"][block] = target
        a["threshold"][block] = self.zero[self.sma] + force / self.stiffness
        a["neg_force"][block] = -force
        a["driven"][block] = self.motor & (a["command"][block] != 0)
        self.times.extend(r[0] for r in rows)
        self.cursors.extend(r[1] for r in rows)
        self.any_driven.extend(np.any(a["driven"][block], axis=1).tolist())
        self._rows += count
