"""Shared pieces of the hardware-in-the-loop tests (tests/test_hil_*.py).

The HIL tests run the real firmware ELF in simavr (firmware/build/cyj_sim) and judge it by
its pin log, in simulated time. They need avr-gcc, avr-libc and libsimavr-dev (.ci/run
installs them); without them they fail, unless CYJPLAN_SKIP_HIL=1 skips them.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from cyjplan.hardware.events import Action
from cyjplan.hardware.held import held_channels
from cyjplan.hardware.messages import MessageType
from cyjplan.hardware.pinmap import N_MOTORS
from cyjplan.hardware.simulator import (
    FREQUENCY,
    LED_PIN,
    PinLog,
    SimulatedMega,
    channel_pin_set,
    expected_pin_changes,
)

CYCLES_PER_MS = FREQUENCY // 1000


def toolchain_missing() -> str | None:
    """Why the HIL tests cannot run here, or None."""
    for tool in ("avr-gcc", "gcc", "make"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed"
    if not Path("/usr/include/simavr/sim_avr.h").exists():
        return "libsimavr-dev is not installed"
    return None


def require_toolchain() -> None:
    """Fail (or, with CYJPLAN_SKIP_HIL=1, skip) when the toolchain is missing."""
    reason = toolchain_missing()
    if reason is None:
        return
    message = f"{reason}: apt-get install gcc-avr avr-libc libsimavr-dev libsimavrparts1 " \
              "libelf-dev (or set CYJPLAN_SKIP_HIL=1)"
    if os.environ.get("CYJPLAN_SKIP_HIL") == "1":
        pytest.skip(message)
    pytest.fail(message)


def start_mega(tmp_path: Path, name: str = "pins.log") -> SimulatedMega:
    """A fresh simulated Mega (firmware booted, real-time throttled)."""
    return SimulatedMega(tmp_path / name, build=False).start()


def schedule_document(events: list[dict], meta: dict | None = None) -> dict:
    """A schedule JSON document for the hand's channels."""
    from cyjplan.schedule.pins import channel_records

    return {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
            "channels": channel_records(), "events": sorted(events, key=lambda e: e["t"]),
            "meta": meta or {}}


def timing_events() -> list[dict]:
    """Every channel busy for about 3 s: each motor forward, stop, reverse, stop (net
    forward: it stays in its stroke); each SMA at a different duty, changed once, then off.
    Times are on the firmware's 1 ms grid (the format refuses fractions: issue 16), rounded
    from odd offsets."""
    from cyjplan.schedule.pins import PIN_MAP

    names = list(PIN_MAP)
    events = []
    for k, name in enumerate(names[:N_MOTORS]):
        t = 0.013 * k
        events += [
            {"t": round(t, 3), "channel": name, "action": "fwd"},
            {"t": round(t + 0.9001 + 0.011 * k, 3), "channel": name, "action": "stop"},
            {"t": round(t + 1.2004, 3), "channel": name, "action": "rev"},
            {"t": round(t + 1.8, 3), "channel": name, "action": "stop"},
        ]
    for k, name in enumerate(names[N_MOTORS:]):
        t = 0.05 + 0.021 * k
        events += [
            {"t": round(t, 3), "channel": name, "action": "on", "duty": 0.1 + 0.05 * k},
            {"t": round(t + 0.6003, 3), "channel": name, "action": "on", "duty": 1.0 if k % 3 == 0
             else 0.2},
            {"t": round(t + 1.1, 3), "channel": name, "action": "off"},
        ]
    events.append({"t": 2.9, "channel": names[0], "action": "stop"})
    return events


def streaming_events(seconds: float = 5.0, step: float = 0.01, channels: int = 8) -> list[dict]:
    """More events than the device buffer holds: SMA duties that change every ``step``
    seconds on several channels (a ramp between 5 % and 25 %), and motors stepping."""
    from cyjplan.schedule.pins import PIN_MAP

    names = list(PIN_MAP)
    smas = names[N_MOTORS:N_MOTORS + channels]
    events = []
    n = int(seconds / step)
    for k, name in enumerate(smas):
        for i in range(n):
            duty = 0.05 + 0.2 * ((i + 7 * k) % 20) / 19
            events.append({"t": round(i * step + 0.001 * k, 4), "channel": name,
                           "action": "on", "duty": round(duty, 4)})
        events.append({"t": round(n * step + 0.001 * k, 4), "channel": name, "action": "off"})
    for k, name in enumerate(names[:N_MOTORS]):
        for i in range(int(seconds / 0.5)):
            t = i * 0.5 + 0.003 * k
            events.append({"t": round(t, 4), "channel": name, "action": "fwd"})
            events.append({"t": round(t + 0.2, 4), "channel": name, "action": "stop"})
    return events


@dataclass
class TimingReport:
    """How the pin log compares with the schedule (times in simulated [ms])."""

    changes: int
    max_event_error: float
    max_pwm_error: float
    start_cycle: int


def schedule_start(log: PinLog) -> int:
    """Cycle of schedule time 0: the status LED's rising edge."""
    rises = [c.cycle for c in log.for_pin(LED_PIN) if c.value == 1]
    assert rises, "the status LED never came on: the schedule did not start"
    return rises[-1]


def check_against_schedule(log: PinLog, prepared, tolerance_ms: float = 2.0) -> TimingReport:
    """Every channel pin changes exactly as the schedule says, each within the tolerance of
    its scheduled time; nothing else changes; no motor has both direction pins high."""
    start = schedule_start(log)
    events = prepared.stream.events
    times = [1000.0 * float(e["t"]) for e in prepared.document["events"]]
    expected = expected_pin_changes(events, prepared.pins, round(prepared.pwm_period * 1000),
                                    times, release_time(log, start, prepared))
    allowed = channel_pin_set(prepared.pins) | {LED_PIN}
    changes = [c for c in log.changes if c.cycle >= start]
    stray = {c.pin for c in log.changes if c.pin not in allowed}
    assert not stray, f"pins outside the pin map changed: {sorted(stray)}"
    worst = {"event": 0.0, "pwm": 0.0, "end": 0.0, "release": 0.0}
    for pin in sorted(channel_pin_set(prepared.pins)):
        got = [c for c in changes if c.pin == pin]
        want = [e for e in expected if e.pin == pin]
        seen = [(round((c.cycle - start) / CYCLES_PER_MS, 2), c.value) for c in got]
        assert [c.value for c in got] == [e.value for e in want], (
            f"pin {pin}: {len(got)} changes {seen[:12]} but expected {len(want)} "
            f"{[(round(e.time, 2), e.value) for e in want][:12]}")
        for c, e in zip(got, want, strict=True):
            error = (c.cycle - start) / CYCLES_PER_MS - e.time
            assert abs(error) <= tolerance_ms, (pin, e, error)
            worst[e.source] = max(worst[e.source], abs(error))
    _check_direction_pins(log, prepared)
    return TimingReport(len(changes), worst["event"],
                        max(worst["pwm"], worst["end"], worst["release"]), start)


def release_time(log: PinLog, start: int, prepared) -> float | None:
    """When the host's STOP released a held end, in [ms] of schedule time (None: not held)."""
    if not held_channels(prepared.stream):
        return None
    end = start + prepared.stream.duration * 1000 * CYCLES_PER_MS
    stops = [cycle for cycle, frame in log.rx_frames()
             if frame.type == MessageType.STOP and cycle >= end]
    assert stops, "the schedule ends held, but no STOP released it"
    return (stops[0] - start) / CYCLES_PER_MS


def _check_direction_pins(log: PinLog, prepared) -> None:
    level: dict[int, int] = {}
    for change in log.changes:
        level[change.pin] = change.value
        for channel in prepared.pins[:N_MOTORS]:
            forward, reverse = channel.pins
            assert not (level.get(forward) and level.get(reverse)), (
                f"{channel.name}: both direction pins high at cycle {change.cycle}")


def all_off_cycle(log: PinLog, pins, after: int) -> int:
    """The cycle by which every channel pin is low (searching from cycle ``after``)."""
    level: dict[int, int] = {}
    last = after
    for change in log.changes:
        level[change.pin] = change.value
        if change.cycle >= after and change.pin in pins and change.value == 0:
            last = change.cycle
    assert not any(level.get(p) for p in pins), "a channel pin is still high"
    return last


def motor_event_count(prepared) -> int:
    """Motor events in a prepared schedule."""
    return sum(e.channel < N_MOTORS and e.action is not Action.ON for e in prepared.stream.events)
