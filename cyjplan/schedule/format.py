"""The schedule JSON format, version 1, and the immutable :class:`Schedule`.

.. code-block:: json

    {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
     "channels": [{"name": "thumb_flex_proximal", "kind": "motor",
                   "pins": {"fwd": 22, "rev": 23}}, ...],
     "events": [{"t": 0.0, "channel": "index_flex_proximal", "action": "fwd"},
                {"t": 1.25, "channel": "thumb_abd", "action": "on", "duty": 0.2},
                ...],
     "meta": {"duration": 17.3, ...}}

Times ``t`` in seconds from the start of the schedule (the firmware's 1 ms grid), sorted.
Motor actions ``fwd`` (the flexor pulls: its tendon shortens at 1.167 mm/s), ``rev`` (it pays
out), ``stop`` (the self-locking screw holds); SMA actions ``on`` with a relay ``duty`` in
[0, 1] (a PWM until the channel's next event) and ``off``. The whole contract, with the pin
map and ``meta``'s fields: ``docs/schedule-format.md``.

Loading checks the *structure* (types, keys, the format's name and version) and raises
:class:`~cyjplan.exceptions.ScheduleFormatError`; what the events *mean* (their order, the
channels they name, the hardware's limits) is the validator's
(:func:`cyjplan.schedule.validate_schedule`, :meth:`Schedule.check`).
"""

from __future__ import annotations

import json
import math
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import ScheduleFormatError

if TYPE_CHECKING:
    from ..hand import Hand
    from .validator import Violation

FORMAT = "cyjplan.schedule"
"""The ``"format"`` field of every schedule file."""

VERSION = 1
"""The format version this module reads and writes."""

HAND = "cyj_hand0"
"""The ``"hand"`` field of schedules for the CYJ Hand-0."""

MOTOR_ACTIONS = ("fwd", "rev", "stop")
SMA_ACTIONS = ("on", "off")
ACTIONS = MOTOR_ACTIONS + SMA_ACTIONS

TIME_RESOLUTION = 1e-3
"""Event times are multiples of 1 ms, the firmware's tick [s]."""

_MAX_DEPTH = 64
_TOP_KEYS = ("format", "version", "hand", "channels", "events", "meta")


# ---- immutable JSON values ----------------------------------------------------------------


def _freeze(value: Any, where: str, depth: int = 0) -> Any:
    """A read-only copy of a JSON value (dicts -> mappingproxy, lists -> tuples)."""
    if depth > _MAX_DEPTH:
        raise ScheduleFormatError(where, f"nested deeper than {_MAX_DEPTH} levels")
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise ScheduleFormatError(where, f"{value} is not a JSON number (finite values only)")
        return value
    if isinstance(value, Mapping):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise ScheduleFormatError(where, f"object keys must be strings, got {key!r}")
            out[key] = _freeze(item, f"{where}.{key}", depth + 1)
        return MappingProxyType(out)
    if isinstance(value, (list, tuple)):
        return tuple(_freeze(item, f"{where}[{i}]", depth + 1) for i, item in enumerate(value))
    raise ScheduleFormatError(where, f"{type(value).__name__} is not a JSON value")


def _thaw(value: Any) -> Any:
    """A plain (mutable) JSON copy of a frozen value."""
    if isinstance(value, Mapping):
        return {key: _thaw(item) for key, item in value.items()}
    if isinstance(value, tuple):
        return [_thaw(item) for item in value]
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScheduleFormatError(where, f"expected a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise ScheduleFormatError(where, f"expected a finite number, got {value!r}")
    return number


def _string(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise ScheduleFormatError(where, f"expected a non-empty string, got {value!r}")
    return value


def _object(value: Any, where: str, required: Sequence[str], optional: Sequence[str] = ()
            ) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ScheduleFormatError(where, f"expected an object, got {type(value).__name__}")
    missing = [key for key in required if key not in value]
    if missing:
        raise ScheduleFormatError(where, f"missing {', '.join(repr(k) for k in missing)}")
    extra = [key for key in value if key not in (*required, *optional)]
    if extra:
        raise ScheduleFormatError(
            where, f"unknown field(s) {', '.join(repr(str(k)) for k in extra)}; the fields are "
            f"{', '.join(repr(k) for k in (*required, *optional))}"
        )
    return value


# ---- records --------------------------------------------------------------------------------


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
        record = _object(value, where, ("name", "kind", "pins"))
        name = _string(record["name"], f"{where}.name")
        kind = record["kind"]
        if kind not in ("motor", "sma"):
            raise ScheduleFormatError(f"{where}.kind", f"expected 'motor' or 'sma', got {kind!r}")
        pins = record["pins"]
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
        record = _object(value, where, ("t", "channel", "action"), ("duty",))
        t = _number(record["t"], f"{where}.t")
        channel = _string(record["channel"], f"{where}.channel")
        action = record["action"]
        if action not in ACTIONS:
            raise ScheduleFormatError(
                f"{where}.action", f"expected one of {', '.join(ACTIONS)}, got {action!r}"
            )
        duty = record.get("duty")
        if action == "on":
            if duty is None:
                raise ScheduleFormatError(f"{where}.duty", "an 'on' event needs a duty in [0, 1]")
            duty = _number(duty, f"{where}.duty")
            if not 0.0 <= duty <= 1.0:
                raise ScheduleFormatError(f"{where}.duty", f"duty must be in [0, 1], got {duty}")
        elif duty is not None:
            raise ScheduleFormatError(f"{where}.duty", f"only 'on' events have a duty ({action!r})")
        return cls(t, channel, action, duty)


@dataclass(frozen=True, eq=False)
class Schedule:
    """An actuator schedule: channels with their pins, timed events, and metadata.

    Immutable; ``meta`` is a read-only view (:meth:`to_dict` returns plain copies). Two
    schedules are equal when their JSON documents are.

    Attributes:
        channels: The channels, in channel order (15 motors, then 17 SMAs).
        events: The events, as given (the validator checks their order).
        meta: Metadata (``docs/schedule-format.md``): ``duration`` [s], ``initial``,
            ``limits``, ``makespan``, ``plan``, ...
        hand: The hand the schedule is for.
        version: Format version.
    """

    channels: tuple[ScheduleChannel, ...]
    events: tuple[Event, ...]
    meta: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    hand: str = HAND
    version: int = VERSION

    def __post_init__(self) -> None:
        object.__setattr__(self, "channels", tuple(self.channels))
        object.__setattr__(self, "events", tuple(self.events))
        object.__setattr__(self, "meta", _freeze(dict(self.meta), "meta"))

    # ---- JSON -------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The JSON document as plain Python objects."""
        return {
            "format": FORMAT,
            "version": self.version,
            "hand": self.hand,
            "channels": [c.to_dict() for c in self.channels],
            "events": [e.to_dict() for e in self.events],
            "meta": _thaw(self.meta),
        }

    def to_json(self, indent: int | None = None) -> str:
        """The JSON text (one event per line with ``indent=None``)."""
        document = self.to_dict()
        if indent is not None:
            return json.dumps(document, indent=indent, allow_nan=False)
        head = {k: v for k, v in document.items() if k not in ("events", "meta")}
        lines = [json.dumps(head, allow_nan=False)[:-1] + ', "events": [']
        events = [json.dumps(e, allow_nan=False) for e in document["events"]]
        lines += [f"  {e}," for e in events[:-1]] + ([f"  {events[-1]}"] if events else [])
        lines.append('], "meta": ' + json.dumps(document["meta"], allow_nan=False) + "}")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_dict(cls, document: Any) -> Schedule:
        """Parse a JSON document (plain Python objects).

        Raises:
            ScheduleFormatError: The document is not a version-1 ``cyjplan.schedule``.
        """
        top = _object(document, "", _TOP_KEYS)
        if top["format"] != FORMAT:
            raise ScheduleFormatError("format", f"expected {FORMAT!r}, got {top['format']!r}")
        version = top["version"]
        if isinstance(version, bool) or not isinstance(version, int):
            raise ScheduleFormatError("version", f"expected an integer, got {version!r}")
        if version != VERSION:
            raise ScheduleFormatError(
                "version", f"this cyjplan reads version {VERSION}, the file is version {version}"
            )
        hand = _string(top["hand"], "hand")
        if not isinstance(top["channels"], list):
            raise ScheduleFormatError("channels", "expected a list of channel records")
        if not isinstance(top["events"], list):
            raise ScheduleFormatError("events", "expected a list of event records")
        if not isinstance(top["meta"], Mapping):
            raise ScheduleFormatError("meta", "expected an object")
        channels = tuple(ScheduleChannel.from_dict(c, f"channels[{i}]")
                         for i, c in enumerate(top["channels"]))
        events = tuple(Event.from_dict(e, f"events[{i}]") for i, e in enumerate(top["events"]))
        return cls(channels, events, _freeze(top["meta"], "meta"), hand, version)

    @classmethod
    def from_json(cls, text: str | bytes) -> Schedule:
        """Parse JSON text.

        Raises:
            ScheduleFormatError: Not JSON, or not the format.
        """
        try:
            document = json.loads(text)
        except (ValueError, RecursionError, TypeError) as e:
            raise ScheduleFormatError("", f"not valid JSON: {e}") from e
        return cls.from_dict(document)

    def save(self, path: str | Path) -> Path:
        """Write the schedule as JSON; returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.to_json())
        return path

    @classmethod
    def load(cls, path: str | Path) -> Schedule:
        """Read a schedule JSON file.

        Raises:
            ScheduleFormatError: Unreadable, not JSON, or not the format.
        """
        try:
            text = Path(path).read_bytes()
        except OSError as e:
            raise ScheduleFormatError("", f"cannot read {path}: {e}") from e
        return cls.from_json(text)

    # ---- queries ----------------------------------------------------------------------------
    @property
    def channel_names(self) -> tuple[str, ...]:
        """Names of the channels, in order."""
        return tuple(c.name for c in self.channels)

    @property
    def duration(self) -> float:
        """Length of the schedule [s]: ``meta["duration"]``, else the last event's time."""
        last = max((e.t for e in self.events), default=0.0)
        value = self.meta.get("duration")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return max(float(value), last)
        return last

    def events_for(self, channel: str) -> tuple[Event, ...]:
        """The events of one channel, in schedule order."""
        return tuple(e for e in self.events if e.channel == channel)

    @property
    def makespan(self) -> Mapping[str, Any]:
        """``meta["makespan"]``: duration, lower bounds and ratios (empty if absent)."""
        value = self.meta.get("makespan", {})
        return value if isinstance(value, Mapping) else MappingProxyType({})

    @property
    def target(self) -> np.ndarray | None:
        """The configuration the schedule should end at [rad] (``meta["plan"]``), or None."""
        plan = self.meta.get("plan")
        if not isinstance(plan, Mapping) or "q" not in plan or not plan["q"]:
            return None
        return np.array(plan["q"][-1], dtype=float)

    def planned_q(self, t: float) -> np.ndarray | None:
        """The planned configuration at schedule time ``t`` [s] (``meta["plan"]``), or None.

        Each clock (``plan.clocks``: a digit's motor-driven or SMA-driven coordinates) follows
        its own timing (``plan.t[clock]``) through the planned samples.
        """
        plan = self.meta.get("plan")
        if not isinstance(plan, Mapping) or "q" not in plan:
            return None
        q = np.array(plan["q"], dtype=float)
        names = list(plan.get("q_names", ()))
        out = q[-1].copy()
        clocks = plan.get("clocks")
        if not isinstance(clocks, Mapping):
            clocks = {d: [n for n in names if n.startswith(f"{d}_")] for d in plan.get("t", {})}
        for clock, coordinates in clocks.items():
            times = np.array(plan.get("t", {}).get(clock, ()), dtype=float)
            columns = [names.index(n) for n in coordinates if n in names]
            if len(times) != len(q) or not columns:
                continue
            i = min(max(bisect_right(list(times), t) - 1, 0), len(times) - 1)
            if i >= len(times) - 1:
                out[columns] = q[-1, columns]
                continue
            span = times[i + 1] - times[i]
            s = 0.0 if span <= 0 else min(max((t - times[i]) / span, 0.0), 1.0)
            out[columns] = (1 - s) * q[i, columns] + s * q[i + 1, columns]
        return out

    # ---- checks and exports -----------------------------------------------------------------
    def validate(self, hand: Hand | None = None) -> list[Violation]:
        """The rules this schedule breaks (:func:`cyjplan.schedule.validate_schedule`)."""
        from ..hand import load_hand
        from .validator import validate_schedule

        return validate_schedule(hand if hand is not None else load_hand(), self)

    def check(self, hand: Hand | None = None) -> Schedule:
        """Raise :class:`~cyjplan.exceptions.UnsafeSchedule` if any rule is broken.

        Args:
            hand: The hand (default: ``cyjplan.load_hand()``).

        Returns:
            The schedule itself, when it is safe.
        """
        from ..exceptions import UnsafeSchedule

        violations = self.validate(hand)
        if violations:
            raise UnsafeSchedule(violations)
        return self

    def to_csv(self, path: str | Path) -> Path:
        """Write the events as CSV (``t,channel,kind,action,duty``); returns the path."""
        from .export import write_csv

        return write_csv(self, path)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Schedule):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"Schedule({self.hand!r}, {len(self.channels)} channels, {len(self.events)} "
                f"events, {self.duration:.3f} s)")
