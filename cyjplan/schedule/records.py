"""The records of a schedule document: channels, events, the initial state, timing, makespan.

Each record is immutable, writes its JSON with ``to_dict`` and reads it (structure only,
raising :class:`~cyjplan.exceptions.ScheduleFormatError`) with ``from_dict``. The layout of
each: ``docs/schedule-format.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from ..exceptions import InvalidInput, ScheduleFormatError
from ..motion.phase import Phase, PhaseLabel
from .canonical import POSITION_RANGE, grid_time
from .json_values import boolean, bounded, number, record, string, string_list

MOTOR_ACTIONS = ("fwd", "rev", "stop")
SMA_ACTIONS = ("on", "off")
ACTIONS = MOTOR_ACTIONS + SMA_ACTIONS

MODES = ("static", "async", "sync")
"""How a phase is timed: fixed durations, a clock per digit part, or one clock for all."""


def label(value: Any, where: str) -> PhaseLabel:
    """A phase label from its JSON spelling (``"squeeze"``, ``"close:thumb+index"``)."""
    try:
        return PhaseLabel.parse(string(value, where))
    except InvalidInput as e:
        if isinstance(e, ScheduleFormatError):
            raise
        raise ScheduleFormatError(where, str(e)) from e


@dataclass(frozen=True)
class ScheduleChannel:
    """One channel of a schedule: its name, kind and Arduino Mega pins.

    Attributes:
        name: Channel name (``hand.channels``).
        kind: ``"motor"`` or ``"sma"``.
        pins: ``{"fwd", "rev"}`` (motor) or ``{"relay"}`` (SMA) Arduino pin numbers.
    """

    name: str
    kind: str
    pins: Mapping[str, int] = field(default_factory=lambda: MappingProxyType({}))

    def __post_init__(self) -> None:
        object.__setattr__(self, "pins", MappingProxyType(dict(self.pins)))

    def to_dict(self) -> dict[str, Any]:
        """The JSON record."""
        return {"name": self.name, "kind": self.kind, "pins": dict(self.pins)}

    @classmethod
    def from_dict(cls, value: Any, where: str = "channel") -> ScheduleChannel:
        """Parse a JSON record (structure only)."""
        fields = record(value, where, ("name", "kind", "pins"))
        name = string(fields["name"], f"{where}.name")
        kind = fields["kind"]
        if kind not in ("motor", "sma"):
            raise ScheduleFormatError(f"{where}.kind", f"expected 'motor' or 'sma', got {kind!r}")
        pins = fields["pins"]
        if not isinstance(pins, Mapping):
            raise ScheduleFormatError(f"{where}.pins", "expected an object of pin numbers")
        out: dict[str, int] = {}
        for key, pin in pins.items():
            if (not isinstance(key, str) or isinstance(pin, bool) or not isinstance(pin, int)
                    or not 0 <= pin <= 255):
                raise ScheduleFormatError(
                    f"{where}.pins", f"expected {{name: pin number 0..255}}, got {key!r}: {pin!r}"
                )
            out[key] = pin
        return cls(name, kind, out)


@dataclass(frozen=True)
class Event:
    """One timed command.

    Attributes:
        t: Time from the start of the schedule [s].
        channel: The channel's name.
        action: ``"fwd"``, ``"rev"``, ``"stop"`` (motor), ``"on"``, ``"off"`` (SMA).
        duty: Relay duty in [0, 1] for ``"on"``, else None.
    """

    t: float
    channel: str
    action: str
    duty: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON record (``duty`` only for ``"on"``)."""
        out: dict[str, Any] = {"t": self.t, "channel": self.channel, "action": self.action}
        if self.action == "on":
            out["duty"] = self.duty
        return out

    @classmethod
    def from_dict(cls, value: Any, where: str = "event") -> Event:
        """Parse a JSON record (structure only)."""
        fields = record(value, where, ("t", "channel", "action"), ("duty",))
        t = grid_time(number(fields["t"], f"{where}.t"), f"{where}.t")
        channel = string(fields["channel"], f"{where}.channel")
        action = fields["action"]
        if action not in ACTIONS:
            raise ScheduleFormatError(
                f"{where}.action", f"expected one of {', '.join(ACTIONS)}, got {action!r}"
            )
        duty = fields.get("duty")
        if action == "on":
            if duty is None:
                raise ScheduleFormatError(f"{where}.duty", "an 'on' event needs a duty in [0, 1]")
            duty = number(duty, f"{where}.duty")
            if not 0.0 <= duty <= 1.0:
                raise ScheduleFormatError(f"{where}.duty", f"duty must be in [0, 1], got {duty}")
        elif duty is not None:
            raise ScheduleFormatError(f"{where}.duty", f"only 'on' events have a duty ({action!r})")
        return cls(t, channel, action, duty)


@dataclass(frozen=True)
class InitialState:
    """The hand's actuators at t = 0.

    Attributes:
        motor_position: Nut position of each motor [m], by channel name (absent: 0, homed).
        sma_temperature: Wire temperature of every SMA [degC], or None (ambient).
    """

    motor_position: Mapping[str, float] = field(default_factory=lambda: MappingProxyType({}))
    sma_temperature: float | None = None

    def __post_init__(self) -> None:
        positions = {str(k): float(v) for k, v in dict(self.motor_position).items()}
        if not all(math.isfinite(v) for v in positions.values()):
            raise InvalidInput("initial motor positions must be finite [m]")
        object.__setattr__(self, "motor_position", MappingProxyType(positions))

    def position(self, channel: str) -> float:
        """Nut position of a motor at t = 0 [m] (0 when not given)."""
        return self.motor_position.get(channel, 0.0)

    def to_dict(self) -> dict[str, Any]:
        """The JSON record."""
        out: dict[str, Any] = {"motor_position": dict(self.motor_position)}
        if self.sma_temperature is not None:
            out["sma_temperature"] = self.sma_temperature
        return out

    @classmethod
    def from_dict(cls, value: Any, where: str = "initial") -> InitialState:
        """Parse a JSON record (structure only)."""
        fields = record(value, where, (), ("motor_position", "sma_temperature"))
        positions = fields.get("motor_position", {})
        if not isinstance(positions, Mapping):
            raise ScheduleFormatError(f"{where}.motor_position", "expected {channel: [m]}")
        read = {string(k, f"{where}.motor_position"):
                bounded(v, f"{where}.motor_position.{k}", *POSITION_RANGE, "m")
                for k, v in positions.items()}
        temperature = fields.get("sma_temperature")
        if temperature is not None:
            temperature = bounded(temperature, f"{where}.sma_temperature", -50.0, 200.0, "degC")
        return cls(read, temperature)


@dataclass(frozen=True)
class Makespan:
    """A compiled schedule's length against lower bounds (:mod:`~cyjplan.schedule.makespan`).

    No schedule beats them while nothing moves in its static phases; one with a pre-shape
    deferred into the approach may (its ratios are then below 1).

    Attributes:
        duration: The schedule's length [s].
        lower_bound: The whole trajectory's lower bound [s].
        ratio: ``duration / lower_bound`` [-] (1 when the bound is 0).
        phase_lower_bound: The sum of the phases' lower bounds [s].
        phase_ratio: ``duration / phase_lower_bound`` [-].
    """

    duration: float
    lower_bound: float
    ratio: float
    phase_lower_bound: float
    phase_ratio: float

    def to_dict(self) -> dict[str, Any]:
        """The JSON record."""
        return {"duration": self.duration, "lower_bound": self.lower_bound, "ratio": self.ratio,
                "phase_lower_bound": self.phase_lower_bound, "phase_ratio": self.phase_ratio}

    @classmethod
    def from_dict(cls, value: Any, where: str = "makespan") -> Makespan:
        """Parse a JSON record (structure only)."""
        names = ("duration", "lower_bound", "ratio", "phase_lower_bound", "phase_ratio")
        fields = record(value, where, names)
        return cls(*(number(fields[n], f"{where}.{n}") for n in names))


@dataclass(frozen=True)
class PhaseWindow:
    """When a phase of the plan runs in a compiled schedule.

    Attributes:
        phase: The phase's label.
        start: Its start [s].
        end: Its end [s].
        mode: :data:`MODES`: ``"static"`` (the trajectory's durations), ``"async"`` (each
            clock on its own time), ``"sync"`` (one time for the hand).
        clocks: For ``"async"``: the groups of clocks that share their durations.
    """

    phase: PhaseLabel
    start: float
    end: float
    mode: str
    clocks: tuple[tuple[str, ...], ...] = ()

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise InvalidInput(f"mode must be one of {MODES}, got {self.mode!r}")
        object.__setattr__(self, "clocks", tuple(tuple(g) for g in self.clocks))

    def to_dict(self) -> dict[str, Any]:
        """The JSON record (``clocks`` only for ``"async"``)."""
        out: dict[str, Any] = {"phase": str(self.phase), "start": self.start, "end": self.end,
                               "mode": self.mode}
        if self.mode == "async":
            out["clocks"] = [list(g) for g in self.clocks]
        return out

    @classmethod
    def from_dict(cls, value: Any, where: str = "phase") -> PhaseWindow:
        """Parse a JSON record (structure only)."""
        fields = record(value, where, ("phase", "start", "end", "mode"), ("clocks",))
        mode = fields["mode"]
        if mode not in MODES:
            raise ScheduleFormatError(f"{where}.mode", f"expected one of {MODES}, got {mode!r}")
        groups = fields.get("clocks", ())
        if not isinstance(groups, (list, tuple)):
            raise ScheduleFormatError(f"{where}.clocks", "expected a list of clock groups")
        return cls(label(fields["phase"], f"{where}.phase"),
                   number(fields["start"], f"{where}.start"),
                   number(fields["end"], f"{where}.end"), mode,
                   tuple(tuple(string_list(g, f"{where}.clocks[{i}]"))
                         for i, g in enumerate(groups)))


@dataclass(frozen=True)
class Timing:
    """How a compiled schedule times its plan.

    Attributes:
        phases: The phases' windows, in order.
        tracking_tolerance: Largest lead of a motor over its profile [m] (None: unbounded).
        extensor_assist: Whether extensor SMAs took up their tendons while joints extended.
    """

    phases: tuple[PhaseWindow, ...]
    tracking_tolerance: float | None = None
    extensor_assist: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "phases", tuple(self.phases))

    def starts(self, phase: Phase) -> list[float]:
        """The start times [s] of the windows of ``phase``."""
        return [w.start for w in self.phases if w.phase.phase is phase]

    def to_dict(self) -> dict[str, Any]:
        """The JSON record."""
        return {"tracking_tolerance": self.tracking_tolerance,
                "extensor_assist": self.extensor_assist,
                "phases": [w.to_dict() for w in self.phases]}

    @classmethod
    def from_dict(cls, value: Any, where: str = "timing") -> Timing:
        """Parse a JSON record (structure only)."""
        fields = record(value, where, ("phases",), ("tracking_tolerance", "extensor_assist"))
        windows = fields["phases"]
        if not isinstance(windows, (list, tuple)):
            raise ScheduleFormatError(f"{where}.phases", "expected a list of phase records")
        tolerance = fields.get("tracking_tolerance")
        return cls(
            tuple(PhaseWindow.from_dict(w, f"{where}.phases[{i}]") for i, w in enumerate(windows)),
            None if tolerance is None else number(tolerance, f"{where}.tracking_tolerance"),
            boolean(fields.get("extensor_assist", True), f"{where}.extensor_assist"),
        )
