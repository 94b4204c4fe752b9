"""The firmware's own protections in simavr, with the host's validator bypassed.

An attacker (or a broken host) sends frames straight to the device through
:class:`~cyjplan.hardware.Controller`: nothing here is validated. The firmware alone must stop
the two motor pulse-train overloads of issue 16 (each pulse short, together past the point
where the tendon overloads), a continuous forward drive longer than any motion needs and an
SMA kept above its safe temperature; each ends the run with outcome FAULT, a fault flag and
every output off. A compiled schedule still runs to COMPLETED with no flag. Times are
simulated (the simulator is throttled to real time, so each attack takes its real 15-35 s).
"""

import time

import pytest
from hil_helpers import CYCLES_PER_MS, schedule_start
from test_hil_firmware import _telemetry_after

from cyjplan.exceptions import DeviceRefused
from cyjplan.hardware import Controller, Outcome, send
from cyjplan.hardware.events import Action, Event, encode_events
from cyjplan.hardware.limits import (
    BUDGET_SCALE,
    HEAT_SCALE,
    device_limits,
    drive_limits,
    simulate_budget,
    simulate_heat,
)
from cyjplan.hardware.messages import FAULT_FLAGS, Flag, LoadBegin
from cyjplan.hardware.pinmap import N_MOTORS, hand_pin_map, pin_map_hash
from cyjplan.hardware.simulator import channel_pin_set, expected_pin_changes

PINS, _ = hand_pin_map()
NAMES = [channel.name for channel in PINS]
CHUNK = 180  # [bytes] of events per LOAD


def _controller(mega):
    controller = Controller.open(mega.port, pin_map_hash(PINS))
    controller.hello(telemetry_period=0.05)
    return controller


def _run(controller, events, pwm_period=100, timeout=60.0):
    """LOAD_BEGIN, the stream (more while it runs, as space frees up), START; wait for the
    end. Returns the brief status at the end."""
    stream = encode_events(events)
    controller.load_begin(LoadBegin(len(events), len(stream.data), pwm_period, False, 0,
                                    (0,) * N_MOTORS))
    offset, started = 0, False
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if offset < len(stream.data):
            chunk = stream.chunk_at(offset, CHUNK)
            try:
                status, _ = controller.load(offset, chunk)
            except DeviceRefused as e:  # BAD_STATE: the run has ended (a fault)
                assert started and e.reason == "BAD_STATE", e
                offset = len(stream.data)
                continue
            if status is not None:
                offset += len(chunk)
                continue
        if not started:
            controller.start()
            started = True
            continue
        status = controller.query()
        if status.state != 3:  # no longer RUNNING
            return status
        time.sleep(0.05 if offset < len(stream.data) else 0.1)
    raise AssertionError("the run did not end")


def _pin_times(log, pin, start):
    """(time [ms] since schedule time 0, value) of every change of a pin from ``start``."""
    return [((c.cycle - start) / CYCLES_PER_MS, c.value) for c in log.for_pin(pin)
            if c.cycle >= start]


def _assert_all_off_after(log, when):
    """Every channel pin is low after cycle ``when`` and none rises again."""
    pins = channel_pin_set(PINS)
    level = {}
    for change in log.changes:
        level[change.pin] = change.value
        if change.cycle > when and change.pin in pins:
            assert change.value == 0, f"pin {change.pin} rose after the fault"
    assert not any(level.get(p) for p in pins), "a channel pin is still high"


def _forward_ms_to_fault(motor):
    """Forward ticks after which the advance limit trips, from the declared position."""
    speed = device_limits().motor_speed_nm_per_ms
    return drive_limits().advance_max_nm[motor] // speed + 1


def _check_fault(mega, controller, status, channel, expected_ms, flag, n_events):
    """The run ended with FAULT and only this fault's flag, in the tick ``expected_ms`` of
    schedule time: the channel's first pin (forward or relay) went low then and no channel
    pin rose again. Returns the first STATUS after the run and the cycle of the fault."""
    telemetry = _telemetry_after(controller, status)
    assert status.outcome is Outcome.FAULT
    assert status.flags & flag and not status.flags & (FAULT_FLAGS & ~flag)
    assert status.executed < n_events  # the rest of the attack never ran
    assert telemetry.channel_state[channel] & 0x08  # the faulting channel is marked
    log = mega.log()
    start = schedule_start(log)
    changes = _pin_times(log, PINS[channel].pins[0], start)
    assert changes[-1][1] == 0
    assert changes[-1][0] == pytest.approx(expected_ms, abs=1.5)
    off = start + round(expected_ms * CYCLES_PER_MS)
    _assert_all_off_after(log, off)
    return telemetry, off


def test_a_30_ms_pulse_train_is_stopped_before_it_overloads_the_tendon(mega):
    """Forward 30 ms / stop 20 ms, 568 times, on index_flex_proximal (issue 16, item 1):
    each pulse is short, together they pull 19.9 mm, 6.8 mm past the tendon's taut end
    (237 N). The firmware faults when the drive passes the usable stroke plus the overload
    stretch (14.83 mm), 423 pulses and 19 ms in."""
    motor = NAMES.index("index_flex_proximal")
    events = []
    for k in range(568):
        events += [Event(50 * k, motor, Action.FWD), Event(50 * k + 30, motor, Action.OFF)]
    forward_ms = _forward_ms_to_fault(motor)
    pulses, rest = divmod(forward_ms - 1, 30)  # the tick of the last forward ms
    expected = 50 * pulses + rest + 1
    with _controller(mega) as controller:
        status = _run(controller, events)
        telemetry, off = _check_fault(mega, controller, status, motor, expected,
                                      Flag.MOTOR_ADVANCE, len(events))
        # at its limit, a new schedule's forward drive faults at once, without moving (a new
        # handshake first, as the sender makes for every schedule: the checks above take host
        # time, and 200 ms without a frame disconnect the device)
        controller.hello(telemetry_period=0.05)
        again = _run(controller, [Event(0, motor, Action.FWD), Event(300, motor, Action.OFF)])
    assert again.outcome is Outcome.FAULT and again.flags & Flag.MOTOR_ADVANCE
    assert again.schedule_time == 0
    assert not [c for c in mega.log().for_pin(PINS[motor].pins[0])
                if c.cycle > off + CYCLES_PER_MS]
    assert telemetry.motor_position[motor] == pytest.approx(
        drive_limits().advance_max_nm[motor] / 1000, abs=2)
    print(f"\n30/20 ms pulse train: FAULT {Flag(status.flags)!r} at {expected} ms, nut at "
          f"{telemetry.motor_position[motor] / 1000:.2f} mm (the attack would reach 19.88 mm)")


def test_sub_millisecond_pulses_are_stopped_at_the_same_travel(mega):
    """fwd at (2k + 0.4999) ms, stop at (2k + 0.5001) ms (issue 16, item 2): what the
    host's millisecond rounding turns them into, forward at 2k ms and stop at 2k + 1 ms,
    17000 times (17 s forward, 19.8 mm), streamed while it runs. Each pulse is one tick;
    the firmware counts every tick a pin is high, so it faults at the same travel as for any
    other pulse train."""
    motor = NAMES.index("index_flex_proximal")
    events = []
    for k in range(17000):
        events += [Event(round(2 * k + 0.4999), motor, Action.FWD),
                   Event(round(2 * k + 0.5001), motor, Action.OFF)]
    forward_ms = _forward_ms_to_fault(motor)
    expected = 2 * (forward_ms - 1) + 1
    with _controller(mega) as controller:
        status = _run(controller, events)
        _check_fault(mega, controller, status, motor, expected, Flag.MOTOR_ADVANCE,
                     len(events))


def test_a_continuous_forward_drive_longer_than_any_motion_faults(mega):
    """index_flex_distal declared at 5 mm, reversed to 0, then driven forward without a stop:
    its advance beyond the declared position stays below the limit, but one forward drive
    may last only as long as the full travel takes (12.1 s)."""
    motor = NAMES.index("index_flex_distal")
    run_max = drive_limits().run_max_ms[motor]
    events = [Event(0, motor, Action.REV), Event(4285, motor, Action.OFF),
              Event(4300, motor, Action.FWD), Event(4300 + run_max + 2000, motor, Action.OFF)]
    positions = [0.0] * N_MOTORS
    positions[motor] = 5e-3
    with _controller(mega) as controller:
        controller.set_positions(tuple(positions))
        status = _run(controller, events)
        telemetry, _ = _check_fault(mega, controller, status, motor, 4300 + run_max + 1,
                                    Flag.MOTOR_RUN, len(events))
    assert 0 < telemetry.motor_position[motor] < 5000 + drive_limits().advance_max_nm[motor]


def _relay_waveform(events, channel, pwm_period, end):
    """The relay of one SMA, per millisecond of schedule time (the firmware's integer PWM,
    as :func:`~cyjplan.hardware.simulator.expected_pin_changes` predicts it)."""
    relay = PINS[channel].pins[0]
    level, value, t = [], 0, 0
    for change in expected_pin_changes(events, PINS, pwm_period):
        if change.pin != relay:
            continue
        level += [bool(value)] * (change.tick - t)
        value, t = change.value, change.tick
    return level + [bool(value)] * (end - t)


def _hot_hold(channel, burst, seconds=60):
    """Full power for ``burst`` ms, then duty 80/255 for 2 s and 79/255 for 1 s in turn (the
    wire between 130 and 135 degC), then off."""
    events, t = [Event(0, channel, Action.ON, 255)], burst
    while t < burst + 1000 * seconds:
        events += [Event(t, channel, Action.ON, 80), Event(t + 2000, channel, Action.ON, 79)]
        t += 3000
    return events + [Event(t, channel, Action.OFF)]


def test_an_sma_held_above_its_safe_temperature_exhausts_its_budget(mega):
    """Full power until the wire is near 134 degC, then a 31 % duty that keeps it between
    130 and 135 degC: the heat lockout (135 degC) never trips, the on-time budget does,
    when the model predicts (27 s); the channel then cools down: an ON right after is
    refused."""
    channel = N_MOTORS + 1
    limits = device_limits()
    heat = simulate_heat(limits, [True] * 3000)
    burst = next(i + 1 for i, h in enumerate(heat) if h >= 514_000)
    events = _hot_hold(channel, burst)
    relay = _relay_waveform(events, channel, 10, events[-1].time)
    budget = simulate_budget(limits, relay)
    fault_ms = next(i + 1 for i, b in enumerate(budget) if b >= limits.sma_budget)
    assert max(simulate_heat(limits, relay[:fault_ms])) < limits.sma_trip_heat
    with _controller(mega) as controller:
        status = _run(controller, events, pwm_period=10, timeout=fault_ms / 1000 + 20)
        _, off = _check_fault(mega, controller, status, channel, fault_ms, Flag.SMA_BUDGET,
                              len(events))
        assert not status.flags & Flag.SMA_LOCKOUT
        # the forced cool-down outlasts a new handshake: a new schedule's ON is not carried out
        controller.hello(telemetry_period=0.05)
        again = _run(controller, [Event(0, channel, Action.ON, 255),
                                  Event(500, channel, Action.OFF)])
    assert again.outcome is Outcome.COMPLETED and again.flags & Flag.REFUSED_EVENT
    assert not [c for c in mega.log().for_pin(PINS[channel].pins[0])
                if c.cycle > off + CYCLES_PER_MS]
    print(f"\nSMA budget: FAULT after {fault_ms} ms ({burst} ms at full power, then duty 80/255)")


@pytest.fixture(scope="module")
def thumb(hand):
    from cyjplan.motion.gesture_motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule

    return compile_schedule(hand, gesture_trajectory(hand, "10000"))


def _motor_peaks(events):
    """Per motor: the largest net forward advance [nm] and the longest forward drive [ms]
    of an event stream, from 0 (the firmware's dead reckoning)."""
    speed = device_limits().motor_speed_nm_per_ms
    position, advance, run, command, since = ([0] * N_MOTORS for _ in range(5))
    for event in events:
        m = event.channel
        if m >= N_MOTORS:
            continue
        if command[m] == Action.FWD:
            position[m] += speed * (event.time - since[m])
            run[m] = max(run[m], event.time - since[m])
        elif command[m] == Action.REV:
            position[m] -= speed * (event.time - since[m])
        advance[m] = max(advance[m], position[m])
        if not (command[m] == Action.FWD and event.action == Action.FWD):
            since[m], command[m] = event.time, event.action
    return advance, run


def test_a_compiled_schedule_completes_with_no_fault(mega, thumb, hand):
    """The thumb gesture (motors and SMA PWM) runs to COMPLETED with no flag, and leaves
    most of every limit unused."""
    from cyjplan.hardware.sender import prepare

    prepared = prepare(thumb, hand)
    drive, limits = drive_limits(hand), device_limits()
    advance, run = _motor_peaks(prepared.stream.events)
    assert all(a < 0.7 * limit for a, limit in zip(advance, drive.advance_max_nm, strict=True))
    assert all(r < 0.5 * limit for r, limit in zip(run, drive.run_max_ms, strict=True))
    period, end = round(prepared.pwm_period * 1000), prepared.stream.events[-1].time
    for channel in {e.channel for e in prepared.stream.events if e.channel >= N_MOTORS}:
        relay = _relay_waveform(prepared.stream.events, channel, period, end)
        assert max(simulate_budget(limits, relay)) < 0.6 * limits.sma_budget
    result = send(thumb, mega.port, hand=hand)
    assert result.outcome is Outcome.COMPLETED
    assert result.flags == Flag(0)


def test_the_budget_never_runs_ahead_of_the_heat_while_the_wire_is_safe():
    """Random relay waveforms: as long as the heat estimate has stayed at or below the
    budget (the wire at or below 130 degC), the bucket holds no more than the heat, so a
    schedule the thermal model accepts can never exhaust it."""
    import random

    limits = device_limits()
    rng = random.Random(16)
    for _ in range(40):
        relay = []
        while len(relay) < 20_000:
            on, off = rng.randrange(0, 400), rng.randrange(0, 900)
            relay += [True] * on + [False] * off
        heat, budget = simulate_heat(limits, relay), simulate_budget(limits, relay)
        for h, b in zip(heat, budget, strict=True):
            if h * BUDGET_SCALE > limits.sma_budget * HEAT_SCALE:
                break  # the wire passed 130 degC: the proof no longer holds, nor matters
            assert b * HEAT_SCALE <= h * BUDGET_SCALE, (h, b)


def test_drive_limits_are_the_usable_stroke_plus_the_overload_stretch(hand):
    from cyjplan.actuators.motor import OVERLOAD_TENSION

    actuation = hand.actuation
    drive = drive_limits(hand)
    stretch = OVERLOAD_TENSION / actuation.tendon_stiffness
    assert stretch == pytest.approx(1.719e-3, abs=1e-6)
    for name, advance, run in zip(drive.names, drive.advance_max_nm, drive.run_max_ms,
                                  strict=True):
        usable = actuation.channel(name).usable_stroke
        assert advance == round((usable + stretch) * 1e9)
        assert (run - 1) * 1167 < advance <= run * 1167
    assert drive.advance_max_nm[NAMES.index("index_flex_proximal")] == pytest.approx(
        14.83e6, abs=0.01e6)  # the 30/20 ms attack reaches 19.88 mm
