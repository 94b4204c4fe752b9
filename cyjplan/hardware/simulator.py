"""The firmware in a simulated Arduino Mega: start the simavr harness, read its pin log.

:class:`SimulatedMega` runs ``firmware/build/cyj_sim`` on the real firmware ELF: simavr's
ATmega2560 at 16 MHz, UART0 bridged to a pty that :func:`cyjplan.hardware.send` opens like
``/dev/ttyACM0``, every output pin change logged with its simulated time, throttled to real
time (the device's watchdog and the host's heartbeats must share one clock).
:class:`PinLog` parses that log; :func:`expected_pin_changes` says what the log must show
for an event stream, from the firmware's documented semantics (docs/protocol.md, 6.2).
Times here are **simulated**: ``cycle / 16e6`` s.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import tempfile
import time
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import NamedTuple

from ..exceptions import HardwareError
from .events import Action, Event
from .firmware import elf_path, ensure_built, harness_path
from .frames import Frame, FrameDecoder
from .pinmap import MEGA_PINS, N_MOTORS, ChannelPins

FREQUENCY = 16_000_000
LED_PIN = 13
_PORT_BIT_TO_PIN = {port_bit: pin for pin, port_bit in MEGA_PINS.items()}


class PinChange(NamedTuple):
    """An output pin change in the log.

    Attributes:
        cycle: Simulated CPU cycle.
        pin: Arduino Mega pin number (-1 for a port bit that is no Arduino pin).
        value: 0 or 1.
    """

    cycle: int
    pin: int
    value: int

    @property
    def time(self) -> float:
        """Simulated time, in [s]."""
        return self.cycle / FREQUENCY


class PinLog:
    """The harness's log: pin changes, UART bytes and simulator events.

    Attributes:
        changes: Every output change, in order.
        rx: ``(cycle, byte)`` for every byte delivered to the firmware.
        tx: ``(cycle, byte)`` for every byte the firmware sent.
        events: ``(cycle, text)`` simulator events ("start", "crashed ...", "end").
    """

    def __init__(self, text: str):
        self.changes: list[PinChange] = []
        self.rx: list[tuple[int, int]] = []
        self.tx: list[tuple[int, int]] = []
        self.events: list[tuple[int, str]] = []
        for line in text.splitlines():
            if not line or line.startswith("#"):
                continue
            parts = line.split(maxsplit=2)
            if len(parts) < 3:
                continue  # a line being written
            cycle, kind, rest = int(parts[0]), parts[1], parts[2]
            if kind == "P":
                fields = rest.split()
                if len(fields) != 3:
                    continue
                port, bit, value = fields
                pin = _PORT_BIT_TO_PIN.get((port, int(bit)), -1)
                self.changes.append(PinChange(cycle, pin, int(value)))
            elif kind == "R":
                self.rx.append((cycle, int(rest, 16)))
            elif kind == "T":
                self.tx.append((cycle, int(rest, 16)))
            elif kind == "X":
                self.events.append((cycle, rest))

    @classmethod
    def read(cls, path: str | Path) -> PinLog:
        """Parse a log file."""
        return cls(Path(path).read_text())

    def for_pin(self, pin: int) -> list[PinChange]:
        """The changes of one pin."""
        return [c for c in self.changes if c.pin == pin]

    def rx_frames(self) -> list[tuple[int, Frame]]:
        """Frames delivered to the firmware, each with the cycle of its final 0x00."""
        decoder = FrameDecoder()
        out = []
        for cycle, byte in self.rx:
            for frame in decoder.feed(bytes((byte,))):
                out.append((cycle, frame))
        return out

    def crashed(self) -> bool:
        """Whether the simulated MCU crashed."""
        return any(text.startswith(("crashed", "done")) for _, text in self.events)


class SimulatedMega:
    """The firmware running in the simavr harness, its UART0 on a pty.

    Args:
        log_path: Where the harness writes its log (default: a temporary file).
        speed: Simulated seconds per wall second: 1 throttles to real time, 0 runs free.
        log_bytes: Also log every UART byte (needed to time latencies against frames).
        build: Build the firmware and the harness first if they are missing or stale.
    """

    def __init__(self, log_path: str | Path | None = None, *, speed: float = 1.0,
                 log_bytes: bool = True, build: bool = True):
        if build:
            ensure_built(sim=True)
        if log_path is None:
            handle, name = tempfile.mkstemp(prefix="cyj_sim_", suffix=".log")
            os.close(handle)
            log_path = name
        self.log_path = Path(log_path)
        self.speed = speed
        self.log_bytes = log_bytes
        self.port = ""
        self._process: subprocess.Popen[bytes] | None = None
        self._stdout = self.log_path.with_suffix(".stdout")

    def start(self, timeout: float = 10.0) -> SimulatedMega:
        """Start the harness and wait for its pty.

        Raises:
            HardwareError: The harness exited or printed no pty in time.
        """
        command = [str(harness_path()), str(elf_path()), "--log", str(self.log_path),
                   "--speed", str(self.speed)]
        if self.log_bytes:
            command.append("--log-bytes")
        with open(self._stdout, "wb") as out:
            self._process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            text = self._stdout.read_text(errors="replace")
            for line in text.splitlines():
                if line.startswith("pty "):
                    self.port = line[4:].strip()
                    return self
            if self._process.poll() is not None:
                break
            time.sleep(0.01)
        self.stop()
        raise HardwareError(f"the simulator harness did not start: {command}\n"
                            f"{self._stdout.read_text(errors='replace')}")

    @property
    def running(self) -> bool:
        """Whether the harness still runs."""
        return self._process is not None and self._process.poll() is None

    def log(self) -> PinLog:
        """The log so far."""
        return PinLog.read(self.log_path)

    def stop(self) -> int | None:
        """Stop the harness (SIGTERM, it flushes its log); its exit status."""
        if self._process is None:
            return None
        if self._process.poll() is None:
            self._process.send_signal(signal.SIGTERM)
            try:
                self._process.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        return self._process.returncode

    def __enter__(self) -> SimulatedMega:
        return self.start() if self._process is None else self

    def __exit__(self, *exc: object) -> None:
        self.stop()


class ExpectedChange(NamedTuple):
    """A pin change the firmware must make.

    Attributes:
        time: Schedule time, in [ms] (fractional for events: the schedule's own time).
        tick: The firmware tick it happens in, in [ms] of schedule time.
        pin: Arduino pin.
        value: 0 or 1.
        source: ``"event"``, ``"pwm"``, ``"end"`` or ``"release"`` (a held end's STOP).
    """

    time: float
    tick: int
    pin: int
    value: int
    source: str


def expected_pin_changes(events: Sequence[Event], pins: Sequence[ChannelPins],
                         pwm_period: int, times: Sequence[float] | None = None,
                         release: float | None = None) -> list[ExpectedChange]:
    """The pin changes a stream must cause, per docs/protocol.md 6.2 (no limits, no lockout).

    Motors: each event sets its direction pins (the other pin low first). SMAs: an ``ON``
    from off starts a PWM period at its tick; each period is high for ``duty x period``
    whole ticks with the remainder carried to the next (dithering), a new duty takes effect
    with the next period, ``OFF`` ends it. Within a tick the PWM comes before the events,
    and the tick of the last event ends with every motor stopped and every relay off but
    those the last events leave on: a held grasp keeps their PWM (protocol 6.2) until
    ``release``, when every output goes off.

    Args:
        events: The stream's events (times in [ms]).
        pins: The pin map in link order.
        pwm_period: SMA PWM period, in [ms].
        times: The schedule's own event times in [ms] (unrounded), for the ``time`` field;
            default: the events' times.
        release: When the host released a held end (its STOP), in [ms] of schedule time:
            the held relays' PWM is predicted up to it. Default: nothing past the last
            event (a held relay is then left as it is there).

    Returns:
        The changes in firmware order.
    """
    times = list(times) if times is not None else [float(e.time) for e in events]
    end = events[-1].time if events else 0
    # (tick, order, pin, value, time, source): order 0 PWM edge, 1 event, 2 end of schedule,
    # 3 the release of a held end
    steps: list[tuple[int, int, int, int, float, str]] = []
    per_sma: dict[int, list[tuple[Event, float]]] = {}
    for event, t in zip(events, times, strict=True):
        if event.channel >= N_MOTORS:
            per_sma.setdefault(event.channel, []).append((event, t))
            continue
        forward, reverse = pins[event.channel].pins
        if event.action != Action.FWD:
            steps.append((event.time, 1, forward, 0, t, "event"))
        if event.action != Action.REV:
            steps.append((event.time, 1, reverse, 0, t, "event"))
        if event.action == Action.FWD:
            steps.append((event.time, 1, forward, 1, t, "event"))
        elif event.action == Action.REV:
            steps.append((event.time, 1, reverse, 1, t, "event"))
    held = {number for number, channel_events in per_sma.items()
            if channel_events[-1][0].action == Action.ON}
    until = end if release is None else max(end, math.floor(release))
    for number, channel_events in per_sma.items():
        steps += _sma_steps(channel_events, pins[number].pins[0], pwm_period,
                            until if number in held else end)
    for number, record in enumerate(pins):
        for pin in record.pins:
            if number not in held:
                steps.append((end, 2, pin, 0, float(end), "end"))
            elif release is not None:
                steps.append((until, 3, pin, 0, float(release), "release"))
    steps.sort(key=lambda step: (step[0], step[1]))
    state: dict[int, int] = {}
    out = []
    for tick, _, pin, value, t, source in steps:
        if state.get(pin, 0) != value:
            state[pin] = value
            out.append(ExpectedChange(t, tick, pin, value, source))
    return out


def _sma_steps(channel_events: list[tuple[Event, float]], relay: int, period: int, end: int
               ) -> list[tuple[int, int, int, int, float, str]]:
    """One SMA's relay, tick by tick while it is on (the firmware's integer PWM)."""
    steps: list[tuple[int, int, int, int, float, str]] = []
    on, phase, on_ticks, carry, duty = False, 0, 0, 0, 0

    def start_period() -> int:
        nonlocal phase, on_ticks, carry
        phase = 0
        carry += duty * period
        on_ticks = carry // 255
        carry -= on_ticks * 255
        return int(on_ticks > 0)

    k, tick = 0, channel_events[0][0].time
    while tick <= end:
        if on:  # the tick's PWM step comes first
            phase += 1
            high = start_period() if phase >= period else int(phase < on_ticks)
            steps.append((tick, 0, relay, high, float(tick), "pwm"))
        while k < len(channel_events) and channel_events[k][0].time == tick:
            event, t = channel_events[k]
            k += 1
            if event.action == Action.OFF:
                on = False
                steps.append((tick, 1, relay, 0, t, "event"))
                continue
            duty = event.duty
            if not on:
                on, carry = True, 127
                steps.append((tick, 1, relay, start_period(), t, "event"))
        if not on:
            if k == len(channel_events):
                break
            tick = channel_events[k][0].time
        else:
            tick += 1
    return steps


def channel_pin_set(pins: Iterable[ChannelPins]) -> set[int]:
    """Every Arduino pin of the pin map."""
    return {pin for channel in pins for pin in channel.pins}
