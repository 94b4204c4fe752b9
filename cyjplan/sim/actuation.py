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

Units: [s], [m], [N], [degC].
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..actuators.motor import MotorParams
from ..actuators.sma import SmaParams, SmaState, initial_state, max_tension, sma_step, stroke
from ..exceptions import InvalidInput, UnknownName
from ..hand import Hand
from .scene import Scene

MOTOR_ACTIONS = {"fwd": 1, "rev": -1, "stop": 0}
SMA_ACTIONS = ("on", "off")
SATURATION = 0.999
"""A tension at this fraction of the limit or above counts as at the limit."""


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
    """What the player carries from tick to tick (copied for the gravity tests)."""

    time: float
    position: np.ndarray  # motor nut positions x [m] (0 for SMA channels)
    command: np.ndarray  # motor commands -1 / 0 / +1
    burned: np.ndarray  # bool
    duty: np.ndarray  # relay duties
    sma: dict[int, SmaState]  # by channel index
    cursor: int  # next event index
    peak_temperature: np.ndarray  # [degC] per channel (nan for motors)
    stopped_at_limit: np.ndarray  # bool: a motor burned (driven at its limit)


class Player:
    """Feeds a schedule's events to a scene's actuators (module docstring).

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
        self._actadr = np.array(scene.model.actuator_actadr[scene.actuators])
        self._sma = np.array(self.sma_index, dtype=int)
        count = len(self.sma_index)
        # the module states the limits were computed for, the limits [N], contractions [m]
        self._sma_known: tuple[list[SmaState | None], np.ndarray, np.ndarray] = (
            [None] * count, np.zeros(count), np.zeros(count))
        cold = initial_state(self.sma_params)
        self.state = _State(
            time=0.0,
            position=np.zeros(n) if initial is None else np.array(initial, dtype=float),
            command=np.zeros(n, dtype=int),
            burned=np.zeros(n, dtype=bool),
            duty=np.zeros(n),
            sma={int(i): cold for i in np.flatnonzero(~scene.motor)},
            cursor=0,
            peak_temperature=np.where(scene.motor, np.nan, cold.temperature),
            stopped_at_limit=np.zeros(n, dtype=bool),
        )

    @property
    def end(self) -> float:
        """Time of the last event [s] (0 without events)."""
        return self.events[-1].t if self.events else 0.0

    def snapshot(self) -> _State:
        """A copy of the player's state (to rerun from here)."""
        return copy.deepcopy(self.state)

    def restore(self, state: _State) -> None:
        """Go back to a :meth:`snapshot`."""
        self.state = copy.deepcopy(state)

    def sma_states(self) -> dict[str, SmaState]:
        """The thermal state of every SMA module, by channel name."""
        names = [c.name for c in self.scene.hand.channels]
        return {names[i]: s for i, s in self.state.sma.items()}

    def _advance(self, until: float) -> None:
        """Integrate motors and SMA modules exactly from ``state.time`` to ``until`` [s]."""
        state = self.state
        speed = self.motor_params.speed
        while True:
            event = self.events[state.cursor] if state.cursor < len(self.events) else None
            t_next = until if event is None or event.t > until else max(event.t, state.time)
            dt = t_next - state.time
            if dt > 0.0:
                moving = ~state.burned & (state.command != 0)
                state.position = np.where(
                    moving, np.clip(state.position + state.command * speed * dt, 0.0,
                                    self.strokes), state.position)
                ambient = self.sma_params.ambient_temperature
                for i in self.sma_index:
                    module = state.sma[i]
                    if state.duty[i] == 0.0 and module.temperature <= ambient:
                        continue  # cold and unpowered: the step would change nothing
                    module = sma_step(self.sma_params, module, float(state.duty[i]), dt)
                    state.sma[i] = module
                    state.peak_temperature[i] = max(state.peak_temperature[i],
                                                    module.temperature)
                state.time = t_next
            if event is None or event.t > until:
                return
            if event.action in MOTOR_ACTIONS:
                state.command[event.channel] = MOTOR_ACTIONS[event.action]
            else:
                state.duty[event.channel] = event.duty if event.action == "on" else 0.0
            state.cursor += 1

    def control(self, data: Any) -> None:
        """Set the controls for the next control period, starting at ``state.time``.

        Reads the tendon lengths in ``data`` (for the SMA stop) and writes ``data.ctrl`` and
        the SMA force ranges of ``scene.model``.
        """
        scene, model = self.scene, self.scene.model
        start = self.state.time
        self._advance(start + self.period)
        state = self.state
        target = np.array(scene.zero_lengths)
        target[self.motor_index] -= state.position[self.motor_index]
        k = scene.settings.tendon_stiffness
        forces, contractions = self._sma_forces()
        sma = self._sma
        zero = scene.zero_lengths[sma]
        gave = data.ten_length[scene.tendons[sma]] > zero + forces / k
        # the wire gave way: its end stop holds; else it pulls to its contraction
        model.actuator_forcerange[scene.actuators[sma], 0] = np.where(
            gave, -scene.limits[sma], -forces)
        target[sma] = np.where(gave, target[sma], zero - contractions)
        current = data.act[self._actadr]
        data.ctrl[scene.actuators] = (target - current) / self.period

    def _sma_forces(self) -> tuple[np.ndarray, np.ndarray]:
        """Per SMA channel (``sma_index`` order), its tension limit [N] and contraction [m].

        Computed again only for the modules whose state changed (an unpowered cold module
        keeps its state object).
        """
        known, forces, contractions = self._sma_known
        for j, i in enumerate(self.sma_index):
            module = self.state.sma[i]
            if known[j] is not module:
                forces[j] = min(max_tension(self.sma_params, module), self.scene.limits[i])
                contractions[j] = max(stroke(self.sma_params, module), 0.0)
                known[j] = module
        return forces, contractions

    def check_overload(self, data: Any) -> None:
        """Burn every motor that is driven while its tendon is at the overload limit."""
        if not self.scene.settings.burn_motors:
            return
        state = self.state
        if not state.command.any():
            return
        driven = self.scene.motor & (state.command != 0) & ~state.burned
        if not driven.any():
            return
        tensions = -np.asarray(data.actuator_force[self.scene.actuators])
        burning = driven & (tensions >= SATURATION * self.scene.limits)
        if np.any(burning):
            state.burned |= burning
            state.stopped_at_limit |= burning
