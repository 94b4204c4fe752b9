"""The schedule JSON format, version 2, and the immutable :class:`Schedule`.

.. code-block:: json

    {"format": "cyjplan.schedule", "version": 2, "hand": "cyj_hand0",
     "channels": [{"name": "thumb_flex_proximal", "kind": "motor",
                   "pins": {"fwd": 22, "rev": 23}}, ...],
     "events": [{"t": 0.0, "channel": "index_flex_proximal", "action": "fwd"},
                {"t": 1.25, "channel": "thumb_abd", "action": "on", "duty": 0.2},
                ...],
     "duration": 17.3, "sma_pwm_period": 0.255,
     "initial": {"motor_position": {...}, "sma_temperature": 22.0},
     "makespan": {...}, "timing": {...}, "plan": {...},
     "meta": {"description": "...", ...}}

Times ``t`` in seconds from the start of the schedule (the firmware's 1 ms grid), sorted.
Motor actions ``fwd`` (the flexor pulls: its tendon shortens at 1.167 mm/s), ``rev`` (it pays
out), ``stop`` (the self-locking screw holds); SMA actions ``on`` with a relay ``duty`` in
[0, 1] (a PWM of period ``sma_pwm_period`` until the channel's next event) and ``off``. The
initial state, the makespan, the timing and the plan (:mod:`~cyjplan.schedule.records`,
:mod:`~cyjplan.schedule.plan_record`) are typed sections: what the validator, the
reconstruction, the simulation and the sender use comes from them. ``meta`` is free-form
(a description, what the compiler assumed) and nothing reads it. Version-1 files, which kept
those sections inside ``meta``, are read too (:mod:`~cyjplan.schedule.legacy`). The whole
contract, with the pin map: ``docs/schedule-format.md``.

Loading checks the *structure* (types, keys, the format's name and version) and raises
:class:`~cyjplan.exceptions.ScheduleFormatError`; what the events *mean* (their order, the
channels they name, the hardware's limits) is the validator's
(:func:`cyjplan.schedule.validate_schedule`, :func:`cyjplan.schedule.check_schedule`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..exceptions import ScheduleFormatError
from ..motion.plan import Plan
from ..tendons.actuation_spec import default_actuation_spec
from .canonical import (
    MAX_BYTES,
    MAX_CHANNELS,
    MAX_DURATION,
    MAX_EVENTS,
    PWM_PERIOD_RANGE,
    TICK,
    canonical_time,
)
from .json_values import bounded, freeze, record, string, thaw
from .legacy import translate_v1
from .plan_record import plan_from_dict, plan_to_dict
from .records import (
    ACTIONS,
    MOTOR_ACTIONS,
    SMA_ACTIONS,
    Event,
    InitialState,
    Makespan,
    ScheduleChannel,
    Timing,
)

FORMAT = "cyjplan.schedule"
"""The ``"format"`` field of every schedule file."""

VERSION = 2
"""The format version this module writes (it reads 1 and 2)."""

VERSIONS = (1, 2)
"""The versions this module reads."""

HAND = "cyj_hand0"
"""The ``"hand"`` field of schedules for the CYJ Hand-0."""

TIME_RESOLUTION = TICK
"""Event times are multiples of 1 ms, the firmware's tick [s]."""

def default_pwm_period() -> float:
    """The SMA relays' PWM period [s] for a schedule that does not give one.

    From ``actuation.toml`` ``[relay]``: 255 ticks of 1 ms, so a duty k / 255 is exactly k
    ticks high per period.
    """
    return default_actuation_spec().pwm_period


__all__ = ["ACTIONS", "FORMAT", "HAND", "MOTOR_ACTIONS", "SMA_ACTIONS",
           "TIME_RESOLUTION", "VERSION", "Event", "Schedule", "ScheduleChannel",
           "default_pwm_period"]

_REQUIRED = ("format", "version", "hand", "channels", "events")
_SECTIONS = ("duration", "sma_pwm_period", "initial", "makespan", "timing", "plan", "meta")
_V1_KEYS = ("format", "version", "hand", "channels", "events", "meta")


@dataclass(frozen=True, eq=False)
class Schedule:
    """An actuator schedule: channels with their pins, timed events, and what they execute.

    Immutable; ``meta`` is a read-only view (:meth:`to_dict` returns plain copies). Two
    schedules are equal when their JSON documents are.

    Attributes:
        channels: The channels, in channel order (15 motors, then 17 SMAs).
        events: The events, as given (the validator checks their order).
        meta: Free-form data (``description``, ...): nothing checks or trusts it.
        hand: The hand the schedule is for.
        duration: Length of the schedule [s]: at least the last event's time.
        sma_pwm_period: Period of the SMA relays' PWM [s].
        initial: The actuators at t = 0.
        makespan: The duration against its lower bounds, or None.
        timing: The phases' windows and the compiler's tolerances, or None.
        plan: The plan the schedule executes, on the schedule's clock (its clocks' times),
            or None.
    """

    channels: tuple[ScheduleChannel, ...]
    events: tuple[Event, ...]
    meta: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    hand: str = HAND
    duration: float = 0.0
    sma_pwm_period: float = field(default_factory=default_pwm_period)
    initial: InitialState = field(default_factory=InitialState)
    makespan: Makespan | None = None
    timing: Timing | None = None
    plan: Plan | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "channels", tuple(self.channels))
        object.__setattr__(self, "events", tuple(
            e if canonical_time(e.t) == e.t else replace(e, t=canonical_time(e.t))
            for e in self.events))
        object.__setattr__(self, "meta", freeze(dict(self.meta), "meta"))
        last = max((e.t for e in self.events), default=0.0)
        duration = max(float(self.duration), last)
        if not duration <= MAX_DURATION:  # also NaN
            raise ScheduleFormatError("duration", f"{duration!r} s (or the last event's time) "
                                                  f"is beyond the allowed {MAX_DURATION:g} s")
        object.__setattr__(self, "duration", duration)

    @property
    def version(self) -> int:
        """The format version the schedule is written in (:data:`VERSION`)."""
        return VERSION

    # ---- JSON -------------------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The JSON document as plain Python objects."""
        out: dict[str, Any] = {
            "format": FORMAT,
            "version": VERSION,
            "hand": self.hand,
            "channels": [c.to_dict() for c in self.channels],
            "events": [e.to_dict() for e in self.events],
            "duration": self.duration,
            "sma_pwm_period": self.sma_pwm_period,
            "initial": self.initial.to_dict(),
        }
        for key in ("makespan", "timing"):
            value = getattr(self, key)
            if value is not None:
                out[key] = value.to_dict()
        if self.plan is not None:
            out["plan"] = plan_to_dict(self.plan)
        out["meta"] = thaw(self.meta)
        return out

    def to_json(self, indent: int | None = None) -> str:
        """The JSON text (one event per line, one line per section, with ``indent=None``)."""
        document = self.to_dict()
        if indent is not None:
            return json.dumps(document, indent=indent, allow_nan=False)
        head = {k: document[k] for k in ("format", "version", "hand", "channels")}
        lines = [json.dumps(head, allow_nan=False)[:-1] + ', "events": [']
        events = [json.dumps(e, allow_nan=False) for e in document["events"]]
        lines += [f"  {e}," for e in events[:-1]] + ([f"  {events[-1]}"] if events else [])
        sections = [k for k in document if k not in (*head, "events")]
        lines += [("], " if i == 0 else ", ") + f"{json.dumps(k)}: "
                  + json.dumps(document[k], allow_nan=False) for i, k in enumerate(sections)]
        return "\n".join(lines) + "}\n"

    @classmethod
    def from_dict(cls, document: Any) -> Schedule:
        """Parse a JSON document (plain Python objects), of version 2 or 1.

        Raises:
            ScheduleFormatError: The document is not a ``cyjplan.schedule`` this reads.
        """
        version = _version(document)
        if version == 1:
            top = record(document, "", _V1_KEYS)
            if not isinstance(top["meta"], Mapping):
                raise ScheduleFormatError("meta", "expected an object")
            typed, meta = translate_v1(freeze(top["meta"], "meta"))
            sections = {**typed, "meta": meta}
        else:
            top = record(document, "", _REQUIRED, _SECTIONS)
            sections = _sections(top)
        hand = string(top["hand"], "hand")
        _check_lists(top)
        channels = tuple(ScheduleChannel.from_dict(c, f"channels[{i}]")
                         for i, c in enumerate(top["channels"]))
        events = tuple(Event.from_dict(e, f"events[{i}]") for i, e in enumerate(top["events"]))
        return cls(channels, events, hand=hand, **sections)

    @classmethod
    def from_json(cls, text: str | bytes) -> Schedule:
        """Parse JSON text.

        Raises:
            ScheduleFormatError: Not JSON, or not the format.
        """
        if len(text) > MAX_BYTES:
            raise ScheduleFormatError("", f"longer than the allowed {MAX_BYTES} bytes")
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
            with Path(path).open("rb") as file:
                text = file.read(MAX_BYTES + 1)
        except OSError as e:
            raise ScheduleFormatError("", f"cannot read {path}: {e}") from e
        return cls.from_json(text)

    # ---- queries ----------------------------------------------------------------------------
    @property
    def channel_names(self) -> tuple[str, ...]:
        """Names of the channels, in order."""
        return tuple(c.name for c in self.channels)

    def events_for(self, channel: str) -> tuple[Event, ...]:
        """The events of one channel, in schedule order."""
        return tuple(e for e in self.events if e.channel == channel)

    @property
    def target(self) -> np.ndarray | None:
        """The configuration the schedule should end at [rad] (the plan's last), or None."""
        return None if self.plan is None else self.plan.final.copy()

    def planned_q(self, t: float) -> np.ndarray | None:
        """The planned configuration at schedule time ``t`` [s] (:meth:`Plan.at`), or None.

        Each clock (a digit's motor-driven or SMA-driven coordinates) follows its own timing
        through the planned samples.
        """
        return None if self.plan is None else self.plan.at(t)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Schedule):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (f"Schedule({self.hand!r}, {len(self.channels)} channels, {len(self.events)} "
                f"events, {self.duration:.3f} s)")


def _version(document: Any) -> int:
    """The document's version, after checking its format's name."""
    if not isinstance(document, Mapping):
        raise ScheduleFormatError("", f"expected an object, got {type(document).__name__}")
    for key in ("format", "version"):
        if key not in document:
            raise ScheduleFormatError("", f"missing {key!r}")
    if document["format"] != FORMAT:
        raise ScheduleFormatError("format", f"expected {FORMAT!r}, got {document['format']!r}")
    version = document["version"]
    if isinstance(version, bool) or not isinstance(version, int):
        raise ScheduleFormatError("version", f"expected an integer, got {version!r}")
    if version not in VERSIONS:
        raise ScheduleFormatError(
            "version", f"this cyjplan reads versions {VERSIONS}, the file is version {version}"
        )
    return version


def _check_lists(top: Mapping[str, Any]) -> None:
    """The channel and event lists are lists, of at most the allowed lengths."""
    limits = (("channels", MAX_CHANNELS, "channel"), ("events", MAX_EVENTS, "event"))
    for key, limit, what in limits:
        if not isinstance(top[key], list):
            raise ScheduleFormatError(key, f"expected a list of {what} records")
        if len(top[key]) > limit:
            raise ScheduleFormatError(key, f"{len(top[key])} {what}s, more than the allowed "
                                           f"{limit}")


def _sections(top: Mapping[str, Any]) -> dict[str, Any]:
    """The typed sections of a version-2 document."""
    out: dict[str, Any] = {}
    if "duration" in top:
        out["duration"] = bounded(top["duration"], "duration", 0.0, MAX_DURATION, "s")
    if "sma_pwm_period" in top:
        out["sma_pwm_period"] = bounded(top["sma_pwm_period"], "sma_pwm_period",
                                        *PWM_PERIOD_RANGE, "s")
    if "initial" in top:
        out["initial"] = InitialState.from_dict(top["initial"])
    if "makespan" in top:
        out["makespan"] = Makespan.from_dict(top["makespan"])
    if "timing" in top:
        out["timing"] = Timing.from_dict(top["timing"])
    if "plan" in top:
        out["plan"] = plan_from_dict(top["plan"])
    meta = top.get("meta", {})
    if not isinstance(meta, Mapping):
        raise ScheduleFormatError("meta", "expected an object")
    out["meta"] = freeze(meta, "meta")
    return out
