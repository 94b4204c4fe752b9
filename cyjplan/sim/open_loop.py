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
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..actuators.motor import MotorParams
from ..actuators.sma import (
    SmaParams,
    SmaState,
    initial_state,
    martensite_fraction,
    steady_state_temperature,
)

if TYPE_CHECKING:
    from .actuation import Event

MOTOR_ACTIONS = {"fwd": 1, "rev": -1, "stop": 0}
"""A motor event's command: forward (+1: shortens the tendon), reverse (-1), stop (0)."""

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
        self.times: list[float] = []
        self.cursors: list[int] = []
        self._rows = 0
        # per row, each field of _FIELDS (grown by doubling: index it afresh after advance)
        self.arrays = {name: np.zeros((64, len(self.motor) if width == "n" else len(self.sma)),
                                       dtype=dtype) for name, (width, dtype) in _FIELDS.items()}
        cold = initial_state(sma_params)
        self._append(0.0, 0, np.asarray(initial, dtype=float), np.zeros(len(self.motor), int),
                     np.zeros(len(self.motor)), (np.full(len(self.sma), cold.temperature),
                     np.full(len(self.sma), cold.martensite_fraction),
                     np.full(len(self.sma), cold.reversal_temperature),
                     np.full(len(self.sma), cold.reversal_fraction),
                     np.full(len(self.sma), cold.heating)),
                     np.full(len(self.sma), cold.temperature))

    def advance(self, row: int, until: float) -> int:
        """The row at ``until`` [s] reached from ``row`` (made once, then looked up)."""
        key = (row, until)
        found = self._memo.get(key)
        if found is None:
            found = self._integrate(row, until)
            self._memo[key] = found
        return found

    def sma_state(self, row: int, channel: int) -> SmaState:
        """The thermal state of SMA channel ``channel`` (index in the channels) at ``row``."""
        j, a = self._column[channel], self.arrays
        return SmaState(float(a["temperature"][row, j]), float(a["fraction"][row, j]),
                        float(a["reversal_temperature"][row, j]),
                        float(a["reversal_fraction"][row, j]), bool(a["heating"][row, j]))

    def _integrate(self, row: int, until: float) -> int:
        """Integrate from ``row`` to ``until`` [s] exactly through the events; the new row."""
        a = self.arrays
        t, cursor = self.times[row], self.cursors[row]
        position, command, duty = (a["position"][row].copy(), a["command"][row].copy(),
                                   a["duty"][row].copy())
        sma = tuple(a[name][row].copy() for name in ("temperature", "fraction",
                                                      "reversal_temperature",
                                                      "reversal_fraction", "heating"))
        peak = a["peak"][row].copy()
        while True:
            event = self.events[cursor] if cursor < len(self.events) else None
            t_next = until if event is None or event.t > until else max(event.t, t)
            dt = t_next - t
            if dt > 0.0:
                moving = command != 0
                position = np.where(moving, np.clip(position + command * self.speed * dt, 0.0,
                                                    self.strokes), position)
                self._step_sma(sma, peak, duty[self.sma], dt)
                t = t_next
            if event is None or event.t > until:
                break
            if event.action in MOTOR_ACTIONS:
                command[event.channel] = MOTOR_ACTIONS[event.action]
            else:
                duty[event.channel] = event.duty if event.action == "on" else 0.0
            cursor += 1
        return self._append(t, cursor, position, command, duty, sma, peak)

    def _step_sma(self, sma: tuple[np.ndarray, ...], peak: np.ndarray, duty: np.ndarray,
                  dt: float) -> None:
        """:func:`~cyjplan.actuators.sma.sma_step` on the modules, in place.

        The cold unpowered ones are left as they are; the arithmetic is ``sma_step``'s.
        """
        temperature, fraction, reversal_t, reversal_f, heating = sma
        ambient = self.params.ambient_temperature
        active = np.flatnonzero((duty != 0.0) | (temperature > ambient))
        if not len(active):
            return
        decay = math.exp(-dt / self._tau)
        for j in active:
            u = float(duty[j])
            hot = self._hot.get(u)
            if hot is None:
                hot = self._hot[u] = steady_state_temperature(self.params, u)
            before = float(temperature[j])
            after = hot + (before - hot) * decay
            peak[j] = max(float(peak[j]), after)
            if after == before:
                continue
            warming = after > before
            if warming != bool(heating[j]):
                reversal_t[j], reversal_f[j] = before, fraction[j]
            fraction[j] = martensite_fraction(self.params, after, warming, float(reversal_t[j]),
                                              float(reversal_f[j]))
            temperature[j], heating[j] = after, warming

    def _append(self, t: float, cursor: int, position: np.ndarray, command: np.ndarray,
                duty: np.ndarray, sma: tuple[np.ndarray, ...], peak: np.ndarray) -> int:
        """Store a row and what the controls need at it; its index."""
        if self._rows == len(self.arrays["position"]):
            for name, array in self.arrays.items():
                self.arrays[name] = np.concatenate([array, np.zeros_like(array)])
        row, a, p = self._rows, self.arrays, self.params
        temperature, fraction = sma[0], sma[1]
        for name, value in zip(("position", "command", "duty", "temperature", "fraction",
                                "reversal_temperature", "reversal_fraction", "heating", "peak"),
                               (position, command, duty, *sma, peak), strict=True):
            a[name][row] = value
        expansion = fraction * p.expansion_martensite + (1.0 - fraction) * p.expansion_austenite
        wire = p.recoverable_strain * p.wire_length * (1.0 - fraction) - expansion * (
            p.wire_length * (temperature - p.ambient_temperature))
        contraction = np.maximum(p.amplification * wire, 0.0)
        force = np.minimum(p.max_force * (1.0 - fraction), self.limits[self.sma])
        target = self.zero.copy()
        target[self.motor] -= position[self.motor]
        target[self.sma] = self.zero[self.sma] - contraction
        a["target"][row] = target
        a["threshold"][row] = self.zero[self.sma] + force / self.stiffness
        a["neg_force"][row] = -force
        a["driven"][row] = self.motor & (command != 0)
        self.times.append(t)
        self.cursors.append(cursor)
        self._rows += 1
        return row

