"""A held end in simavr: the firmware keeps the last SMA PWM levels after a completed run.

A grasp's schedule ends with some SMA relays still on (``cyjplan.schedule.held``). The real
firmware keeps their PWM exactly as the stream left it, motors stopped, until the host
releases it (STOP, within 1 ms), and its watchdog switches everything off when the host goes
silent, as in any other state. All times are simulated (the simulator is throttled to real
time).
"""

import pytest
from hil_helpers import (
    CYCLES_PER_MS,
    all_off_cycle,
    check_against_schedule,
    schedule_document,
    schedule_start,
)

from cyjplan.exceptions import LinkError
from cyjplan.hardware import Outcome, send
from cyjplan.hardware.held import held_channels
from cyjplan.hardware.messages import Flag, MessageType
from cyjplan.hardware.pinmap import hand_pin_map
from cyjplan.hardware.relay import FaultyRelay
from cyjplan.hardware.sender import prepare
from cyjplan.hardware.simulator import channel_pin_set
from cyjplan.schedule.held import held_duty

PINS, _ = hand_pin_map()
HELD = ("thumb_abd", "index_lat_radial")


def _held_document(hand, pwm_period: float = 0.255) -> dict:
    """Two SMAs warmed at 0.4 for 0.6 s, then held at the steady holding duty from 0.6 s on
    (the schedule's end); a motor forward for 0.3 s in between. PWM period in [s]."""
    duty = held_duty(hand.actuation.sma)
    events = [{"t": 0.0, "channel": "index_flex_proximal", "action": "fwd"},
              {"t": 0.3, "channel": "index_flex_proximal", "action": "stop"}]
    for name in HELD:
        events += [{"t": 0.0, "channel": name, "action": "on", "duty": 0.4},
                   {"t": 0.6, "channel": name, "action": "on", "duty": duty}]
    return {**schedule_document(events), "version": 2, "sma_pwm_period": pwm_period}


def test_a_held_end_keeps_its_pwm_until_the_host_releases_it(mega, hand, record_property):
    """send(hold=1.5): the relays keep their 39/255 PWM for 1.5 s after the last event, edge
    for edge as the protocol predicts, and go off within 1 ms of the STOP that ends it."""
    document = _held_document(hand)
    prepared = prepare(document, hand)  # the validator accepts the held duty
    held = held_channels(prepared.stream)
    assert [PINS[c].name for c in held] == sorted(HELD, key=[p.name for p in PINS].index)
    result = send(document, mega.port, hand=hand, hold=1.5)
    assert result.outcome is Outcome.COMPLETED and result.flags == Flag(0)
    assert result.held == held and result.held_time >= 1.5
    log = mega.log()
    report = check_against_schedule(log, prepared)  # through the hold to the release
    start = schedule_start(log)
    end = start + round(prepared.stream.duration * 1000) * CYCLES_PER_MS
    relays = {PINS[c].pins[0] for c in held}
    rises = [c.cycle for c in log.changes if c.pin in relays and c.value == 1 and c.cycle > end]
    stop = next(cycle for cycle, frame in log.rx_frames()
                if frame.type == MessageType.STOP and cycle > end)
    off = all_off_cycle(log, channel_pin_set(PINS), stop)
    held_ms = (stop - end) / CYCLES_PER_MS
    record_property("held_ms", held_ms)
    print(f"\nheld {held_ms:.0f} ms after the end, {len(rises)} PWM periods, every output "
          f"off by {(off - stop) / CYCLES_PER_MS * 1e3:.0f} us after STOP; max |error| "
          f"{report.max_pwm_error:.3f} ms")
    assert held_ms >= 1500
    assert len(rises) >= 2 * 5  # two relays, a 255 ms period: at least 5 periods each
    assert 0 <= (off - stop) / CYCLES_PER_MS <= 1.0
    assert report.max_pwm_error <= 1.0


def test_a_held_end_is_released_by_the_watchdog_when_the_host_goes_silent(mega, hand,
                                                                          record_property):
    """The link is cut 0.3 s into the hold (a 20 ms PWM period: the relays rise every 20 ms
    while held): they keep rising while the host is quiet, until 200 ms after its last byte,
    and never after; the last output goes off 180-200 ms after that byte."""
    document = _held_document(hand, pwm_period=0.02)
    with FaultyRelay(mega.port, drop=0.0, corrupt=0.0) as relay:
        polls = []

        def pull_the_cable(progress):
            if progress.stage == "hold":
                polls.append(progress)
                if len(polls) == 3:
                    relay.cut()

        with pytest.raises(LinkError):
            send(document, relay.port, hand=hand, hold=5.0, on_progress=pull_the_cable,
                 link_options={"max_attempts": 4})
    log = mega.log()
    pins = channel_pin_set(PINS)
    last_byte = log.rx[-1][0]
    relays = {PINS[c].pins[0] for c in held_channels(prepare(document, hand).stream)}
    assert [c for c in log.changes if c.pin in relays and c.value == 1
            and schedule_start(log) + 700 * CYCLES_PER_MS < c.cycle < last_byte], (
        "the relays were not held after the end")
    rises = [(c.cycle - last_byte) / CYCLES_PER_MS for c in log.changes
             if c.pin in relays and c.value == 1 and c.cycle > last_byte]
    off = all_off_cycle(log, pins, last_byte)
    silence = (off - last_byte) / CYCLES_PER_MS
    record_property("watchdog_latency_ms", silence)
    print(f"\nheld end: relays still rising {max(rises):.1f} ms after the host's last byte, "
          f"every output off {silence:.2f} ms after it (simulated)")
    assert rises and 180 <= max(rises) <= 200
    assert 180 <= silence <= 200
    assert not [c for c in log.changes if c.cycle > off and c.pin in pins]
