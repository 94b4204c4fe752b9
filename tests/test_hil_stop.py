"""STOP while the firmware's main loop is busy: the receive interrupt switches off at once.

The device composes a STATUS frame (171 bytes, COBS and CRC) in its main loop, about a
millisecond of work; with a 1 ms telemetry period it does so whenever its transmit ring has
room, so STOPs sent at random moments meet it busy. All times are simulated.
"""

import random
import time

from hil_helpers import CYCLES_PER_MS

from cyjplan.hardware import Controller
from cyjplan.hardware.events import Action, Event, encode_events
from cyjplan.hardware.messages import LoadBegin, MessageType
from cyjplan.hardware.pinmap import N_MOTORS, hand_pin_map, pin_map_hash
from cyjplan.hardware.simulator import channel_pin_set

PINS, _ = hand_pin_map()
RUNS = 20


def _latencies(log, pins):
    """Per STOP frame that found a channel pin high, [ms] from its last byte until every
    channel pin is low."""
    stops = [cycle for cycle, frame in log.rx_frames() if frame.type == MessageType.STOP]
    changes = sorted((c for c in log.changes if c.pin in pins), key=lambda c: c.cycle)
    out = []
    for stop in stops:
        level = {c.pin: c.value for c in changes if c.cycle < stop}
        if not any(level.values()):
            continue  # nothing on (the STOPs of opening and closing the link)
        off = None
        for change in changes:
            if change.cycle < stop:
                continue
            level[change.pin] = change.value
            if not any(level.values()):
                off = change.cycle
                break
        assert off is not None, "a channel pin stayed high after a STOP"
        out.append((off - stop) / CYCLES_PER_MS)
    return out


def test_stops_against_a_busy_main_loop_switch_every_output_off_within_1_ms(mega):
    rng = random.Random(0)
    events = [Event(0, channel, Action.FWD) for channel in range(N_MOTORS)]
    events += [Event(5000, channel, Action.OFF) for channel in range(N_MOTORS)]  # runs 5 s
    stream = encode_events(events)
    with Controller.open(mega.port, pin_map_hash(PINS)) as controller:
        controller.hello(telemetry_period=0.001)
        controller.set_positions((10e-3,) * N_MOTORS)  # mid-travel: forward for seconds
        for _ in range(RUNS):
            controller.load_begin(LoadBegin(len(events), len(stream.data), 100, False, 0,
                                            (0,) * N_MOTORS))
            controller.load(0, stream.data)
            controller.start()
            time.sleep(rng.uniform(0.02, 0.05))
            controller.stop()
    latencies = _latencies(mega.log(), channel_pin_set(PINS))
    assert len(latencies) == RUNS
    print(f"\nSTOP against a 1 ms telemetry: every output off within {max(latencies):.3f} ms "
          f"(median {sorted(latencies)[RUNS // 2]:.3f} ms) of the frame's last byte")
    assert max(latencies) <= 1.0
