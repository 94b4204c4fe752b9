"""The gate between a schedule file and the hand: parse once, validate exactly what is sent.

:func:`read_schedule` parses its source once (a file is read once, with the loader's limits:
:mod:`~cyjplan.schedule.canonical`); everything after works on that one
:class:`~cyjplan.schedule.Schedule`. :func:`as_sent` turns the encoded stream back into a
schedule (the decoded bytes: whole milliseconds, the duty bytes k / 255, the PWM period and
the start positions as the link carries them), and :func:`admit` validates that, so the
validator judges the very events the firmware will run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from ..exceptions import ScheduleFormatError, UnsafeSchedule
from ..schedule import Event, Schedule, check_schedule
from ..schedule.validator import structure_violations
from .events import Action, EventStream, decode_events
from .pinmap import ChannelPins


def read_schedule(source: Any) -> Schedule:
    """The schedule of ``source``, parsed once.

    Args:
        source: A :class:`Schedule`, a path to its JSON file, its JSON text or bytes, or its
            JSON document (a mapping).

    Raises:
        ScheduleFormatError: Unreadable, not JSON, not the format, or beyond its limits.
    """
    if isinstance(source, Schedule):
        return source
    if isinstance(source, Path) or (isinstance(source, str)
                                    and not source.lstrip().startswith("{")):
        return Schedule.load(source)
    if isinstance(source, (str, bytes, bytearray)):
        return Schedule.from_json(bytes(source) if isinstance(source, bytearray) else source)
    if isinstance(source, Mapping):
        return Schedule.from_dict(dict(source))
    raise ScheduleFormatError("", f"expected a Schedule, a path, JSON text or a mapping, got "
                                  f"{type(source).__name__}")


def check_structure(hand: Any, schedule: Schedule) -> None:
    """Raise :class:`UnsafeSchedule` for the structural rules, before anything is encoded."""
    violations = structure_violations(hand, schedule)
    if violations:
        raise UnsafeSchedule(violations)


def as_sent(schedule: Schedule, stream: EventStream, pins: Sequence[ChannelPins],
            pwm_period: float, start_positions: Sequence[float]) -> Schedule:
    """The schedule the device will run: ``schedule`` with the events of ``stream``'s bytes.

    Args:
        schedule: The parsed schedule (its channels, duration, initial state and plan).
        stream: Its encoded events.
        pins: The pin map in link order.
        pwm_period: The SMA PWM period sent [s] (whole milliseconds).
        start_positions: The motor start positions sent [m] (whole micrometres), link order.
    """
    events = []
    for event in decode_events(stream.data):
        channel = pins[event.channel]
        if channel.kind == "motor":
            action = {Action.FWD: "fwd", Action.REV: "rev"}.get(event.action, "stop")
            events.append(Event(event.time / 1000.0, channel.name, action))
        elif event.action is Action.ON:
            events.append(Event(event.time / 1000.0, channel.name, "on", event.duty / 255.0))
        else:
            events.append(Event(event.time / 1000.0, channel.name, "off"))
    positions = {c.name: float(p) for c, p in zip(pins, start_positions, strict=False)}
    initial = replace(schedule.initial, motor_position=positions)
    return replace(schedule, events=tuple(events), sma_pwm_period=pwm_period, initial=initial)


def admit(hand: Any, schedule: Schedule, stream: EventStream, pins: Sequence[ChannelPins],
          pwm_period: float, start_positions: Sequence[float]) -> None:
    """Raise :class:`UnsafeSchedule` unless the schedule as sent (:func:`as_sent`) is safe."""
    check_schedule(hand, as_sent(schedule, stream, pins, pwm_period, start_positions))
