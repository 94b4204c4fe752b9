"""A schedule as the device's compact event stream (docs/protocol.md, section 9).

Each event is ``dt op [duty]``: the milliseconds since the previous event as unsigned LEB128
(1-3 bytes), one byte of channel index and action, and a duty byte after ``ON``. Typical
events take 2-3 bytes, so the device's 4 KB buffer holds well over a thousand of them; a
longer schedule streams while it runs.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import IntEnum
from typing import Any, NamedTuple

from ..exceptions import InvalidInput, UnknownName
from .pinmap import N_CHANNELS, N_MOTORS, ChannelPins

MAX_DT = (1 << 21) - 1  # [ms]: three LEB128 bytes


class Action(IntEnum):
    """Event actions on the wire (bits 5-7 of the op byte)."""

    OFF = 0  # STOP for a motor
    FWD = 1
    REV = 2
    ON = 3


_JSON_ACTIONS = {"stop": Action.OFF, "off": Action.OFF, "fwd": Action.FWD,
                 "rev": Action.REV, "on": Action.ON}
_KIND_ACTIONS = {"motor": ("fwd", "rev", "stop"), "sma": ("on", "off")}


class Event(NamedTuple):
    """One device event.

    Attributes:
        time: Schedule time, in [ms].
        channel: Channel index, 0..31.
        action: :class:`Action`.
        duty: Relay duty 1..255 for ``ON``, else 0.
    """

    time: int
    channel: int
    action: Action
    duty: int = 0


def duty_byte(duty: float) -> int:
    """A duty in [0, 1] as the protocol's byte: ``max(1, round(255 duty))`` (0 stays 0)."""
    if not 0.0 <= duty <= 1.0:
        raise InvalidInput(f"duty {duty!r} is outside [0, 1]")
    return 0 if duty == 0.0 else max(1, round(255 * duty))


def events_from_document(document: Mapping[str, Any], pins: Sequence[ChannelPins]
                         ) -> list[Event]:
    """Convert the schedule JSON's events to device events.

    Args:
        document: The schedule as its JSON document (``{"events": [...], ...}``).
        pins: The pin map in link order: names to channel indices.

    Returns:
        Events in time order, times rounded to whole milliseconds.

    Raises:
        UnknownName: An event names a channel the pin map does not have.
        InvalidInput: An action that does not fit its channel's kind, a bad time or duty,
            events out of order.
    """
    index = {channel.name: channel for channel in pins}
    events: list[Event] = []
    previous = 0.0
    for number, item in enumerate(document.get("events", ())):
        name = item.get("channel")
        if name not in index:
            raise UnknownName("channel", name, index)
        channel = index[name]
        action = item.get("action")
        if action not in _KIND_ACTIONS[channel.kind]:
            raise InvalidInput(f"event {number}: action {action!r} on {channel.kind} channel "
                               f"{name!r}; valid: {', '.join(_KIND_ACTIONS[channel.kind])}")
        t = float(item.get("t", float("nan")))
        if not t >= previous:  # also catches NaN
            raise InvalidInput(f"event {number}: time {t!r} s is before the previous event's "
                               f"{previous!r} s (events must be sorted by t, from 0)")
        previous = t
        code = _JSON_ACTIONS[action]
        duty = 0
        if code is Action.ON:
            duty = duty_byte(float(item.get("duty", 1.0)))
            if duty == 0:
                code = Action.OFF
        events.append(Event(round(t * 1000.0), channel.number, code, duty))
    return events


def _leb128(value: int) -> bytes:
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def encode_event(event: Event, previous_time: int) -> bytes:
    """One event's bytes, its ``dt`` counted from ``previous_time`` [ms]."""
    dt = event.time - previous_time
    if not 0 <= dt <= MAX_DT:
        raise InvalidInput(f"event at {event.time} ms: gap {dt} ms is outside 0..{MAX_DT} ms")
    if not 0 <= event.channel < N_CHANNELS:
        raise InvalidInput(f"channel index {event.channel} is outside 0..{N_CHANNELS - 1}")
    motor = event.channel < N_MOTORS
    if (event.action in (Action.FWD, Action.REV)) != motor and event.action != Action.OFF:
        raise InvalidInput(f"action {event.action.name} does not fit channel {event.channel}")
    out = _leb128(dt) + bytes((event.channel | (int(event.action) << 5),))
    if event.action is Action.ON:
        if not 1 <= event.duty <= 255:
            raise InvalidInput(f"ON needs a duty of 1..255, got {event.duty}")
        out += bytes((event.duty,))
    return out


@dataclass(frozen=True)
class EventStream:
    """A schedule's encoded events.

    Attributes:
        data: The stream bytes.
        boundaries: Byte offset where each event starts, then ``len(data)``.
        events: The events.
    """

    data: bytes
    boundaries: tuple[int, ...]
    events: tuple[Event, ...]

    @property
    def n_events(self) -> int:
        """Number of events."""
        return len(self.events)

    @property
    def duration(self) -> float:
        """Time of the last event, in [s]."""
        return self.events[-1].time / 1000.0 if self.events else 0.0

    def chunks(self, offset: int, size: int) -> Iterator[tuple[int, bytes]]:
        """Chunks of whole events from byte ``offset`` on, each at most ``size`` bytes.

        Raises:
            InvalidInput: ``offset`` is not an event boundary.
        """
        boundaries = self.boundaries
        if offset not in boundaries:
            raise InvalidInput(f"offset {offset} is not an event boundary of the stream")
        start = boundaries.index(offset)
        while start < len(boundaries) - 1:
            end = start + 1
            while end + 1 < len(boundaries) and boundaries[end + 1] - boundaries[start] <= size:
                end += 1
            yield boundaries[start], self.data[boundaries[start]:boundaries[end]]
            start = end

    def chunk_at(self, offset: int, size: int) -> bytes:
        """The chunk :meth:`chunks` would send at ``offset``."""
        return next(self.chunks(offset, size))[1]


def encode_events(events: Sequence[Event]) -> EventStream:
    """Encode events (in time order) as the device stream."""
    data = bytearray()
    boundaries = []
    previous = 0
    for event in events:
        boundaries.append(len(data))
        data += encode_event(event, previous)
        previous = event.time
    boundaries.append(len(data))
    return EventStream(bytes(data), tuple(boundaries), tuple(events))


def decode_events(data: bytes) -> list[Event]:
    """Decode a stream (the inverse of :func:`encode_events`).

    Raises:
        InvalidInput: A truncated or invalid event.
    """
    events = []
    index, time = 0, 0
    while index < len(data):
        dt, shift, length = 0, 0, 0
        while True:
            if index >= len(data) or length == 3:
                raise InvalidInput(f"bad dt at byte {index}")
            byte = data[index]
            index += 1
            length += 1
            dt |= (byte & 0x7F) << shift
            shift += 7
            if not byte & 0x80:
                break
        if index >= len(data):
            raise InvalidInput(f"event without op byte at {index}")
        op = data[index]
        index += 1
        channel, code = op & 0x1F, op >> 5
        if code > 3:
            raise InvalidInput(f"bad action {code} at byte {index - 1}")
        action = Action(code)
        duty = 0
        if action is Action.ON:
            if index >= len(data) or data[index] == 0:
                raise InvalidInput(f"ON without a duty at byte {index}")
            duty = data[index]
            index += 1
        time += dt
        events.append(Event(time, channel, action, duty))
    return events
