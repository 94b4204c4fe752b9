r"""Playing a schedule's actuator events into the scene, as the hardware would execute them.

:func:`schedule_events` reads the events of a schedule (a :class:`cyjplan.Schedule`, its JSON
mapping, or a JSON file: the format of ``docs/schedule-format.md``) and :class:`Player`
turns them, every control period :math:`T`, into the MuJoCo controls of
:mod:`cyjplan.sim.scene`:

- **motors**: the nut position :math:`x_c(t)` is integrated exactly from the events
  (``fwd`` :math:`+v`, ``rev`` :math:`-v`, ``stop`` 0, clipped to the stroke; open loop, like
  the hardware); at a control tick :math:`t` the integrator actuator gets the velocity
  :math:`u = (s(t + T) - s_{sim}(t)) / T` that brings its setpoint
  :math:`s = \ell_0 - x` exactly to the schedule's value at the next tick, so event times are
  honoured to the step, whatever the tick. A motor driven while its tendon is at the
  overload tension burns (:attr:`SimSettings.burn_motors`): it stops for good and its
  self-locking screw holds.
- **SMA modules**: the thermal state (:func:`cyjplan.actuators.sma.sma_step`, the same model
  the compiler plans with) is stepped exactly through every relay event (``on`` with its
  duty, ``off``: duty 0; the relay period is far below the wire's time constant, so a duty is
  its average, as in the model). With the contraction :math:`y` and the wire's force
  :math:`F_w = F_{max}(1 - \xi)`, the module's slider sits where the wire wants it,
  :math:`\ell = \ell_0 - \max(y, 0)`, while the tendon's pull is below :math:`F_w`; a
  stronger pull stretches the wire back towards the end stop at :math:`\ell_0`, which then
  takes any tension. The tendon tension is therefore
  :math:`t = \max(\min(k (L - \ell), F_w),\ k (L - \ell_0))^+`: the actuator works on
  :math:`(\ell, F_w)` and switches to the stop :math:`(\ell_0, T_{max})` once
  :math:`L > \ell_0 + F_w / k` (continuous at the switch). A cold wire has :math:`F_w = 0`:
  slack, unless its tendon reaches the end stop.

After the last event every channel keeps its last command, as the firmware does: the motors
stopped, an SMA off or, at a grasp's held end (:mod:`cyjplan.schedule.held`), on at its held
duty through the hold and the gravity test.

All of this but the burn and the SMA stop (which read the simulated tendons) is open loop: the
player integrates it once per tick, ahead of the clock, into a table
(:class:`cyjplan.sim.open_loop.OpenLoop`) that a replayed tick reads again.

Units: [s], [m], [N], [degC].
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..actuators.motor import MotorParams
from ..actuators.sma import SmaParams, SmaState
from ..exceptions import InvalidInput, UnknownName
from ..hand import Hand
from .open_loop import MOTOR_ACTIONS, Event, OpenLoop
from .scene import Scene

SMA_ACTIONS = ("on", "off")
SATURATION = 0.999
"""A tension at this fraction of the limit or above counts as at the limit."""


def schedule_document(schedule: Any) -> Mapping[str, Any]:
    """The JSON mapping of a schedule given as an object, a mapping, a path or JSON text."""
    if isinstance(schedule, Mapping):
        return schedule
    if isinstance(schedule, Path) or (isinstance(schedule, str) and not schedule.lstrip()
                                      .startswith("{")):
        try:
            return dict(json.loads(Path(schedule).read_text()))
        except (OSError, ValueError) as e:
            raise InvalidInput(f"cannot read the schedule {schedule}: {e}") from e
    if isinstance(schedule, str):
        try:
            return dict(json.loads(schedule))
        except ValueError as e:
            raise InvalidInput(f"the schedule is not JSON: {e}") from e
    for method in ("to_dict", "as_dict", "to_json_dict"):
        if callable(getattr(schedule, method, None)):
            return dict(getattr(schedule, method)())
    if hasattr(schedule, "events"):
        return {"events": list(schedule.events), "meta": dict(getattr(schedule, "meta", {}))}
    raise InvalidInput(
        f"expected a Schedule, its JSON mapping or a JSON file, got {type(schedule).__name__}"
    )


def _field(event: Any, name: str, default: Any = None) -> Any:
    if isinstance(event, Mapping):
        return event.get(name, default)
    return getattr(event, name, default)


def schedule_events(hand: Hand, schedule: Any) -> tuple[Event, ...]:
    """The schedule's events, checked against the hand's channels, in time order.

    Args:
        hand: The hand.
        schedule: A :class:`cyjplan.Schedule`, its JSON mapping
            (``{"format": "cyjplan.schedule", "events": [...], ...}``), a JSON file or text.

    Raises:
        InvalidInput: Not a schedule, an event with a bad time, action or duty.
        UnknownName: An event names a channel the hand does not have.
    """
    document = schedule_document(schedule)
    if "format" in document and document["format"] != "cyjplan.schedule":
        raise InvalidInput(f"not a cyjplan schedule: format {document['format']!r}")
    raw = document.get("events")
    if not isinstance(raw, Sequence) or isinstance(raw, str):
        raise InvalidInput("a schedule needs an 'events' list")
    names = [c.name for c in hand.channels]
    kinds = [c.kind for c in hand.channels]
    events = []
    for i, item in enumerate(raw):
        name = _field(item, "channel")
        if name not in names:
            raise UnknownName("channel", name, names)
        index = names.index(name)
        action = _field(item, "action")
        valid = tuple(MOTOR_ACTIONS) if kinds[index] == "motor" else SMA_ACTIONS
        if action not in valid:
            raise InvalidInput(
                f"events[{i}]: action {action!r} on {kinds[index]} channel {name}; valid: "
                f"{', '.join(valid)}"
            )
        try:
            t = float(_field(item, "t"))
            duty = float(_field(item, "duty", 1.0 if action == "on" else 0.0) or 0.0)
        except (TypeError, ValueError) as e:
            raise InvalidInput(f"events[{i}]: t and duty must be numbers: {e}") from e
        if not math.isfinite(t) or t < 0.0:
            raise InvalidInput(f"events[{i}]: t must be finite and >= 0 [s], got {t}")
        if action == "on" and not 0.0 <= duty <= 1.0:
            raise InvalidInput(f"events[{i}]: duty must be in [0, 1], got {duty}")
        events.append(Event(t, index, str(action), duty if action == "on" else 0.0))
    return tuple(sorted(events, key=lambda e: e.t))


@dataclass
class _State:
    """What the player carries from tick to tick (copied for the gravity tests).

    The open-loop numbers (nut positions, commands, duties, SMA states) are the row ``row``
    of the player's :class:`~cyjplan.sim.open_loop.OpenLoop`; a burned motor keeps the
    position and setpoint it had when it burned.
    """

    loop: OpenLoop
    time: float
    row: int
    burned: np.ndarray  # bool
    stopped_at_limit: np.ndarray  # bool: a motor burned (driven at its limit)
    frozen: np.ndarray  # a burned motor's nut position [m]
    frozen_target: np.ndarray  # a burned motor's tendon setpoint [m]

    def copy(self) -> _State:
        return _State(self.loop, self.time, self.row, self.burned.copy(),
                      self.stopped_at_limit.copy(), self.frozen.copy(), self.frozen_target.copy())

    @property
    def position(self) -> np.ndarray:
        """Motor nut positions x [m] (0 for SMA channels)."""
        return np.where(self.burned, self.frozen, self.loop.arrays["position"][self.row])

    @property
    def command(self) -> np.ndarray:
        """Motor commands -1 / 0 / +1."""
        return self.loop.arrays["command"][self.row].copy()

    @property
    def duty(self) -> np.ndarray:
        """Relay duties."""
        return self.loop.arrays["duty"][self.row].copy()

    @property
    def cursor(self) -> int:
        """The next event's index."""
        return self.loop.cursors[self.row]

    @property
    def sma(self) -> dict[int, SmaState]:
        """The SMA modules' thermal states, by channel index."""
        return {int(c): self.loop.sma_state(self.row, int(c)) for c in self.loop.sma}

    @property
    def peak_temperature(self) -> np.ndarray:
        """The highest temperature so far [degC] per channel (nan for motors)."""
        peak = np.full(len(self.burned), np.nan)
        peak[self.loop.sma] = self.loop.arrays["peak"][self.row]
        return peak


class Player:
    """Feeds a schedule's events to a scene's actuators (module docstring).

    What the events alone decide is integrated once per tick and kept
    (:class:`~cyjplan.sim.open_loop.OpenLoop`); a tick replayed (the gravity tests start each
    direction from the held state) reads it again.

    Args:
        scene: The scene.
        events: The events (:func:`schedule_events`).
        motor: Motor module parameters.
        sma: SMA module parameters.
        initial: Motor nut positions at the start [m], per channel (default 0: paid out).
    """

    def __init__(
        self,
        scene: Scene,
        events: Sequence[Event],
        motor: MotorParams | None = None,
        sma: SmaParams | None = None,
        initial: np.ndarray | None = None,
    ):
        self.scene = scene
        self.events = tuple(sorted(events, key=lambda e: e.t))
        self.motor_params = motor or MotorParams()
        self.sma_params = sma or SmaParams()
        self.period = scene.settings.steps_per_control * scene.settings.timestep
        n = len(scene.hand.channels)
        self.strokes = np.array([c.stroke for c in scene.hand.channels])
        self.sma_index: list[int] = [int(i) for i in np.flatnonzero(~scene.motor)]
        self.motor_index = np.flatnonzero(scene.motor)
        self._sma = np.array(self.sma_index, dtype=int)
        self._actadr = np.array(scene.model.actuator_actadr[scene.actuators])
        self._sma_tendons = np.array(scene.tendons[self._sma])
        self._sma_actuators = np.array(scene.actuators[self._sma])
        self._sma_zero = np.array(scene.zero_lengths[self._sma])
        self._sma_stop = -np.array(scene.limits[self._sma])
        self._actuators = np.array(scene.actuators)
        loop = OpenLoop(self.events, scene.motor, self.strokes, scene.zero_lengths,
                        scene.limits, scene.settings.tendon_stiffness,
                        np.zeros(n) if initial is None else np.array(initial, dtype=float),
                        self.motor_params, self.sma_params)
        self.state = _State(loop, 0.0, 0, np.zeros(n, dtype=bool), np.zeros(n, dtype=bool),
                            np.zeros(n), np.zeros(n))

    @property
    def end(self) -> float:
        """Time of the last event [s] (0 without events)."""
        return self.events[-1].t if self.events else 0.0

    def snapshot(self) -> _State:
        """A copy of the player's state (to rerun from here)."""
        return self.state.copy()

    def restore(self, state: _State) -> None:
        """Go back to a :meth:`snapshot`."""
        self.state = state.copy()

    def sma_states(self) -> dict[str, SmaState]:
        """The thermal state of every SMA module, by channel name."""
        names = [c.name for c in self.scene.hand.channels]
        return {names[i]: s for i, s in self.state.sma.items()}

    def _advance(self, until: float, period: float | None = None) -> None:
        """Integrate motors and SMA modules exactly from ``state.time`` to ``until`` [s].

        ``period`` [s]: the ticks after ``until`` will be that far apart (integrated ahead).
        """
        state = self.state
        state.row = state.loop.advance(state.row, until, period)
        state.time = state.loop.times[state.row]

    def control(self, data: Any) -> None:
        """Set the controls for the next control period, starting at ``state.time``.

        Reads the tendon lengths in ``data`` (for the SMA stop) and writes ``data.ctrl`` and
        the SMA force ranges of ``scene.model``.
        """
        state = self.state
        self._advance(state.time + self.period, self.period)
        arrays, row = state.loop.arrays, state.row
        gave = data.ten_length[self._sma_tendons] > arrays["threshold"][row]
        # the wire gave way: its end stop holds; else it pulls to its contraction
        self.scene.model.actuator_forcerange[self._sma_actuators, 0] = np.where(
            gave, self._sma_stop, arrays["neg_force"][row])
        target = arrays["target"][row].copy()
        target[self._sma] = np.where(gave, self._sma_zero, target[self._sma])
        if state.burned.any():
            target[state.burned] = state.frozen_target[state.burned]
        data.ctrl[self._actuators] = (target - data.act[self._actadr]) / self.period

    def check_overload(self, data: Any) -> None:
        """Burn every motor that is driven while its tendon is at the overload limit."""
        if not self.scene.settings.burn_motors:
            return
        state = self.state
        arrays, row = state.loop.arrays, state.row
        if not state.loop.any_driven[row]:
            return
        driven = arrays["driven"][row] & ~state.burned
        if not driven.any():
            return
        tensions = -np.asarray(data.actuator_force[self._actuators])
        burning = driven & (tensions >= SATURATION * self.scene.limits)
        if np.any(burning):
            state.burned |= burning
            state.stopped_at_limit |= burning
            state.frozen[burning] = arrays["position"][row][burning]
            state.frozen_target[burning] = arrays["target"][row][burning]
