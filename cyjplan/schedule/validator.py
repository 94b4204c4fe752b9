r"""``validate_schedule``: the hardware rules a schedule breaks, as :class:`Violation` records.

Structure (checked first; a schedule that breaks any of these is not simulated):

- ``format``: not the JSON format (only when the schedule is given as text, a file or a
  mapping; :meth:`Schedule.load` raises :class:`~cyjplan.exceptions.ScheduleFormatError`).
- ``hand_mismatch``: written for another hand.
- ``unknown_channel``: a channel record, an event or ``initial.motor_position`` names a
  channel the hand does not have (for an event, also one the schedule does not declare; for
  a start position, one that is not a motor).
- ``channel_mismatch``: the channel records are not the hand's 32 channels in order, with
  their kind and the pins of :data:`~cyjplan.schedule.pins.PIN_MAP` (the firmware drives that
  map and no other).
- ``bad_action``: an action the channel's kind does not have (``on`` for a motor, ``fwd``
  for an SMA).
- ``event_order``: an event before time 0, before the one listed ahead of it, or a second
  event of the same channel at the same time (millisecond).
- ``time_grid``: an event time that is not a whole millisecond (a :class:`Schedule` built
  in Python; :meth:`Schedule.load` refuses such a file).

Physics, on the path reconstructed from the schedule alone (:mod:`~cyjplan.schedule.executed`):

- ``motor_stroke``: a motor commanded past either end of its 20 mm stroke (its nut position,
  the integral of its commands from ``Schedule.initial``, leaves [0, 20] mm).
- ``sma_stroke``: an SMA contracting further than its usable stroke: the 18 mm of the module,
  or less where its tendon's joints reach the end of their range first (the wire would then
  pull its joint into the stop with its full recovery force).
- ``sma_on_time``: a relay kept on, at a duty whose steady state is above the wire's safe
  temperature, for longer than that duty takes to bring a cold wire to it
  (``heating_time(max_safe_temperature, duty)``: 2.31 s at full power). A rule the firmware can
  check without a thermal model. A relay still on at the schedule's end is held on
  (:mod:`~cyjplan.schedule.held`): its last duty must be steady-state safe.
- ``sma_temperature``: the thermal model's wire temperature above the safe limit (130 degC),
  from any sequence of duties (e.g. bursts too close together).
- ``antagonists``: two channels that pull against each other on a joint (a flexor and its
  extensor, the thumb's abductor and adductor) both carrying more than
  :data:`ANTAGONIST_TENSION` at once.
- ``motor_overload``: a motor driven while its tendon's tension is above the overload tension
  (60.17 N, the motor burns out). The tension is the statics estimate of the reconstruction:
  elastic tendons holding the return springs, the antagonists and the joint stops at the
  executed pose. Loads from an object are not in a schedule and are not included (the grasp
  planner's holding analysis and the MuJoCo validation cover them).
- ``self_collision``: the executed path passes through the hand itself (any overlap; nothing
  in the plan excuses an overlap). Where the plan says an object stops the digits from the
  squeeze on, the path is reconstructed without the object too: if there the events drive a
  coordinate further past the claimed stop than a squeeze does (:data:`SQUEEZE_ALLOWANCE`),
  the claimed object is not a squeeze's, and the rule (with ``antagonists``) is judged on the
  path without it. A real grasp's schedule run without its object may let the digits meet
  under the squeeze's pull (at most 40 N a flexor, below the overload); that is allowed.

The motor rules are exact between the samples (:mod:`~cyjplan.schedule.motor_rules`): a
pulse shorter than the 50 ms sampling is judged by its real travel and tension.

Times in [s].
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..actuators.sma import heating_time, steady_state_temperature
from ..exceptions import ScheduleFormatError, UnsafeSchedule
from ..hand import Hand
from ..tendons.actuation import Actuation
from .canonical import on_grid
from .commands import Commands, effective_strokes, sma_states
from .executed import ExecutedPath, ObjectStops, is_reconstruction, object_stops, reconstruct
from .format import MOTOR_ACTIONS, SMA_ACTIONS, Schedule
from .memo import schedule_memo
from .motor_rules import STROKE_TOLERANCE, motor_violations  # noqa: F401 (re-exported)
from .pins import PIN_MAP
from .violation import Violation, first_time

RULES: Mapping[str, str] = {
    "format": "not the cyjplan.schedule JSON format",
    "hand_mismatch": "written for another hand",
    "unknown_channel": "a channel the hand (or the schedule) does not have",
    "channel_mismatch": "channel records differ from the hand's channels and pin map",
    "bad_action": "an action the channel's kind does not have",
    "event_order": "events not in time order, before 0, or twice at one time",
    "time_grid": "an event time that is not a whole millisecond",
    "motor_stroke": "motor commanded past the ends of its stroke",
    "sma_stroke": "SMA contracting beyond its usable stroke",
    "sma_on_time": "SMA relay on too long at an unsafe duty",
    "sma_temperature": "SMA wire above its safe temperature",
    "antagonists": "antagonist channels pulling together",
    "motor_overload": "motor driven above its overload tension",
    "self_collision": "the executed path collides with itself",
}
"""Every rule, by name."""

ANTAGONIST_TENSION = 1.0
"""Two antagonists both above this tension [N] are pulling against each other."""

SMA_STROKE_TOLERANCE = 0.2e-3
"""Slack allowed beyond an SMA's usable stroke [m]: the tendon stretch of holding a joint at
the end of its range against its return spring (2 N at 35 kN/m is 0.06 mm), with margin."""


SQUEEZE_ALLOWANCE = float(np.radians(25.0))
"""How far past a claimed object's stop [rad] the events may drive a coordinate for the object
to count as a squeeze's: the motion squeezes at most 20 deg past the contact
(:data:`cyjplan.motion.grasp_motion.MAX_SQUEEZE`), plus 5 deg of tendon stretch."""

def _as_schedule(value: Any) -> Schedule:
    if isinstance(value, Schedule):
        return value
    if isinstance(value, Mapping):
        return Schedule.from_dict(dict(value))
    if isinstance(value, (bytes, bytearray)):
        return Schedule.from_json(bytes(value))
    if isinstance(value, Path) or (isinstance(value, str) and not value.lstrip().startswith("{")):
        return Schedule.load(value)
    if isinstance(value, str):
        return Schedule.from_json(value)
    raise ScheduleFormatError("", f"expected a Schedule, JSON text, a path or a mapping, got "
                                  f"{type(value).__name__}")


def structure_violations(hand: Hand, schedule: Schedule) -> list[Violation]:
    """The structural rules (module docstring) a schedule breaks."""
    out: list[Violation] = []
    if schedule.hand != hand.spec.name:
        out.append(Violation("hand_mismatch", None, None,
                             f"the schedule is for {schedule.hand!r}, this hand is "
                             f"{hand.spec.name!r}"))
    kinds = {c.name: c.kind for c in hand.channels}
    declared: dict[str, str] = {}
    for record in schedule.channels:
        if record.name not in kinds:
            out.append(Violation("unknown_channel", record.name, None,
                                 f"the hand has no channel {record.name!r}; its channels: "
                                 f"{', '.join(kinds)}"))
            continue
        if record.name in declared:
            out.append(Violation("channel_mismatch", record.name, None, "declared twice"))
        declared[record.name] = record.kind
        if record.kind != kinds[record.name]:
            out.append(Violation("channel_mismatch", record.name, None,
                                 f"kind {record.kind!r}, the hand's is {kinds[record.name]!r}"))
        if dict(record.pins) != dict(PIN_MAP[record.name]):
            out.append(Violation("channel_mismatch", record.name, None,
                                 f"pins {dict(record.pins)}, the pin map's are "
                                 f"{dict(PIN_MAP[record.name])}"))
    names = [r.name for r in schedule.channels if r.name in kinds]
    if names != list(kinds) and not any(v.rule == "channel_mismatch" for v in out):
        missing = [n for n in kinds if n not in declared]
        detail = f"missing {', '.join(missing)}" if missing else "not in the hand's order"
        out.append(Violation("channel_mismatch", None, None,
                             f"the channels must be the hand's 32, in its order: {detail}"))
    motors = [c.name for c in hand.channels if c.kind == "motor"]
    for name in schedule.initial.motor_position:
        if name not in motors:
            out.append(Violation("unknown_channel", name, None,
                                 f"initial.motor_position names {name!r}, not one of the "
                                 f"hand's motors: {', '.join(motors)}"))
    previous = -math.inf
    seen: set[tuple[str, float]] = set()
    for i, event in enumerate(schedule.events):
        if event.channel not in declared:
            known = event.channel in kinds
            out.append(Violation("unknown_channel", event.channel, event.t,
                                 f"event {i} names a channel the schedule does not declare"
                                 if known else f"event {i}: the hand has no channel "
                                 f"{event.channel!r}"))
        else:
            allowed = MOTOR_ACTIONS if declared[event.channel] == "motor" else SMA_ACTIONS
            if event.action not in allowed:
                out.append(Violation("bad_action", event.channel, event.t,
                                     f"event {i}: {event.action!r} is not a "
                                     f"{declared[event.channel]} action ({', '.join(allowed)})"))
        if event.t < 0.0:
            out.append(Violation("event_order", event.channel, event.t,
                                 f"event {i} is before time 0"))
        elif event.t < previous:
            out.append(Violation("event_order", event.channel, event.t,
                                 f"event {i} at {event.t:.6g} s comes after one at "
                                 f"{previous:.6g} s"))
        if not on_grid(event.t):
            out.append(Violation("time_grid", event.channel, event.t,
                                 f"event {i} at {event.t!r} s is not a whole millisecond (the "
                                 "firmware's tick)"))
        if (event.channel, event.t) in seen:
            out.append(Violation("event_order", event.channel, event.t,
                                 f"event {i}: a second event of the channel at the same time"))
        seen.add((event.channel, event.t))
        previous = max(previous, event.t)
    return out


def _on_time_violations(act: Actuation, name: str, changes: np.ndarray, values: np.ndarray,
                        duration: float) -> list[Violation]:
    """``sma_on_time``: runs of unsafe duties longer than they take to heat a cold wire."""
    sma = act.sma
    safe = sma.max_safe_temperature
    out: list[Violation] = []
    # a relay still on at the end stays on (the firmware keeps it: schedule.held): forever
    bounds = np.append(changes, math.inf if values[-1] > 0 else max(duration, changes[-1]))
    unsafe = {v: steady_state_temperature(sma, v) > safe for v in set(values.tolist())}
    hot = [unsafe[v] for v in values.tolist()]
    for i in range(len(changes)):
        if not hot[i] or (i > 0 and hot[i - 1]):
            continue  # safe, or inside a run already checked
        run_end = i
        while run_end + 1 < len(changes) and hot[run_end + 1]:
            run_end += 1
        length = float(bounds[run_end + 1] - changes[i])
        lowest = float(min(values[i:run_end + 1]))
        limit = heating_time(sma, safe, lowest)
        if length > limit + 1e-3:
            out.append(Violation("sma_on_time", name, float(changes[i]),
                                 f"on for {length:.2f} s at duty >= {lowest:.2f}, longer "
                                 f"than the {limit:.2f} s that heats a cold wire to "
                                 f"{safe:.0f} degC" + (" (held on after the end: its steady "
                                 f"state is {steady_state_temperature(sma, lowest):.0f} degC)"
                                 if math.isinf(length) else "")))
    return out


def _sma_violations(act: Actuation, schedule: Schedule, path: ExecutedPath,
                    commands: Commands) -> list[Violation]:
    """``sma_temperature``, ``sma_stroke`` and ``sma_on_time``."""
    sma = act.sma
    safe = sma.max_safe_temperature
    out: list[Violation] = []
    for c in act.sma_index:
        name = act.names[int(c)]
        changes, values = commands.times[int(c)], commands.values[int(c)]
        if len(changes) == 0:
            continue
        # exact states at every change and sample: the extremes of T and y lie at them
        times = np.unique(np.concatenate([changes, path.times]))
        states = sma_states(commands, int(c), sma, times)
        temperatures = np.array([state.temperature for state in states])
        strokes = effective_strokes(sma, temperatures,
                                    np.array([state.martensite_fraction for state in states]))
        when = first_time(times, temperatures > safe + 1e-6)
        if when is not None:
            out.append(Violation("sma_temperature", name, when,
                                 f"wire at {temperatures.max():.1f} degC, above its {safe:.0f} "
                                 "degC limit"))
        usable = act.channels[int(c)].usable_stroke
        when = first_time(times, strokes > usable + SMA_STROKE_TOLERANCE)
        if when is not None:
            out.append(Violation("sma_stroke", name, when,
                                 f"contracts {strokes.max() * 1e3:.2f} mm, beyond its usable "
                                 f"{usable * 1e3:.2f} mm"))
        out += _on_time_violations(act, name, changes, values, schedule.duration)
    return out


def _antagonist_violations(act: Actuation, path: ExecutedPath) -> list[Violation]:
    """``antagonists``: two channels pulling against each other."""
    out: list[Violation] = []
    for a, b in act.antagonist_pairs:
        both = (path.tensions[:, a] > ANTAGONIST_TENSION) & (
            path.tensions[:, b] > ANTAGONIST_TENSION)
        when = first_time(path.times, both)
        if when is not None:
            i = int(np.flatnonzero(both)[0])
            out.append(Violation("antagonists", act.names[a], when,
                                 f"{act.names[a]} ({path.tensions[i, a]:.1f} N) and "
                                 f"{act.names[b]} ({path.tensions[i, b]:.1f} N) pull against "
                                 "each other"))
    return out


def _collision_violations(path: ExecutedPath) -> list[Violation]:
    """``self_collision``: the first overlap of the path."""
    for overlap in np.flatnonzero(path.distances < 0.0):
        k = int(overlap)
        pair = path.pairs[k]
        return [Violation("self_collision", None, float(path.times[int(path.checked[k])]),
                          f"{pair[0]} and {pair[1]} overlap by "
                          f"{-path.distances[k] * 1e3:.2f} mm")]
    return []


def _past_stops(path: ExecutedPath, stops: ObjectStops) -> float:
    """How far [rad] the path goes past the claimed object's stops, at the most."""
    after = path.times >= stops.start
    if not np.any(after):
        return 0.0
    q = path.q[after]
    return float(max(np.max(q - stops.upper), np.max(stops.lower - q), 0.0))


def physics_violations(hand: Hand, schedule: Schedule, executed: ExecutedPath | None = None,
                       actuation: Actuation | None = None) -> list[Violation]:
    """The physical rules (module docstring) a structurally valid schedule breaks.

    Where the plan claims an object stops the digits (:func:`object_stops`), the path is
    reconstructed again without it; if the events drive the digits further past the claimed
    stops than a squeeze does, ``self_collision`` and ``antagonists`` are judged on that path
    too: a plan cannot hold the fingers apart beyond a squeeze.
    """
    act = actuation or hand.actuation
    path = executed if executed is not None else reconstruct(hand, schedule, act)
    free = path
    stops = object_stops(hand, schedule)
    if stops is not None:
        without = reconstruct(hand, schedule, act, collisions=False, with_object=False)
        if _past_stops(without, stops) > SQUEEZE_ALLOWANCE:
            free = reconstruct(hand, schedule, act, with_object=False)  # its collisions too
    commands = Commands.from_schedule(schedule, act.names)
    antagonists = _antagonist_violations(act, path)
    if free is not path:
        named = {v.channel for v in antagonists}
        antagonists += [v for v in _antagonist_violations(act, free) if v.channel not in named]
    return (motor_violations(hand, act, schedule, path, commands)
            + _sma_violations(act, schedule, path, commands)
            + antagonists + _collision_violations(free))


def validate_schedule(
    hand: Hand,
    schedule: Schedule | str | Path | bytes | Mapping[str, Any],
    executed: ExecutedPath | None = None,
    actuation: Actuation | None = None,
) -> list[Violation]:
    """Every rule the schedule breaks (module docstring), in time order.

    Args:
        hand: The hand.
        schedule: A :class:`Schedule`, or its JSON (text, bytes, a file path, a mapping).
        executed: Its reconstruction, if already made (:func:`~cyjplan.schedule.reconstruct`).
        actuation: The actuation model (default: built from ``hand``).

    Returns:
        The violations (empty: the schedule is safe to run). The physical rules are only
        checked when the structural ones all pass. The verdict on a :class:`Schedule` object
        and its default reconstruction is worked out once (:mod:`~cyjplan.schedule.memo`): the
        compiler's check of the schedule it returns is the caller's; a schedule read from its
        JSON is a new object, checked afresh.
    """
    try:
        parsed = _as_schedule(schedule)
    except ScheduleFormatError as e:
        return [Violation("format", None, None, str(e))]
    act = actuation or hand.actuation
    shared = executed is None or is_reconstruction(hand, parsed, act, executed)
    memo = schedule_memo(parsed, hand, act)
    if shared and "violations" in memo:  # this schedule was validated already: same verdict
        return list(memo["violations"])
    out = structure_violations(hand, parsed)
    if not out:
        out = physics_violations(hand, parsed, executed, act)
    out = sorted(out, key=lambda v: (-1.0 if v.time is None else v.time, v.rule))
    if shared:
        memo["violations"] = tuple(out)
    return out


def check_schedule(hand: Hand, schedule: Schedule, executed: ExecutedPath | None = None,
                   actuation: Actuation | None = None) -> Schedule:
    """Raise :class:`~cyjplan.exceptions.UnsafeSchedule` if the schedule breaks any rule.

    Args:
        hand: The hand.
        schedule: The schedule.
        executed: Its reconstruction, if already made.
        actuation: The actuation model (default: built from ``hand``).

    Returns:
        The schedule itself, when it is safe.
    """
    violations = validate_schedule(hand, schedule, executed, actuation)
    if violations:
        raise UnsafeSchedule(violations)
    return schedule


def violations_json(violations: list[Violation]) -> str:
    """The violations as a JSON list of ``{"rule", "channel", "time", "message"}``."""
    return json.dumps([v._asdict() for v in violations], indent=2)
