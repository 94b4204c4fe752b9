"""The firmware in simavr, driven through the host code: timing, streaming, safety.

Synthetic stress schedules (every channel at once, more events than the device buffer, a
relay held on too long) go through the host's sending path after validation
(``_send_prepared``) or straight through :class:`~cyjplan.hardware.Controller`: they test
the firmware, not the planner, and some are unsafe on purpose. All times are simulated.
"""

import pytest
from hil_helpers import (
    CYCLES_PER_MS,
    check_against_schedule,
    schedule_document,
    streaming_events,
    timing_events,
)

from cyjplan.hardware import Controller, Outcome
from cyjplan.hardware.events import Action, Event, encode_events
from cyjplan.hardware.limits import device_limits, simulate_heat
from cyjplan.hardware.messages import Flag, LoadBegin
from cyjplan.hardware.pinmap import N_MOTORS, hand_pin_map, pin_map_hash
from cyjplan.hardware.sender import _send_prepared, prepare

PINS, _ = hand_pin_map()


def test_every_channel_changes_at_its_scheduled_time(mega, record_property):
    prepared = prepare(schedule_document(timing_events()), check=False)
    result = _send_prepared(prepared, mega.port)
    assert result.outcome is Outcome.COMPLETED
    assert result.executed == prepared.stream.n_events
    assert result.flags == Flag(0)
    report = check_against_schedule(mega.log(), prepared)
    record_property("max_event_error_ms", report.max_event_error)
    record_property("max_pwm_error_ms", report.max_pwm_error)
    print(f"\n{report.changes} pin changes; max |error| events {report.max_event_error:.3f} ms,"
          f" PWM edges {report.max_pwm_error:.3f} ms (simulated)")
    assert report.max_event_error <= 0.6  # 0.5 ms of rounding to the 1 ms tick, plus the ISR


def test_a_schedule_longer_than_the_buffer_streams_while_it_runs(mega):
    prepared = prepare(schedule_document(streaming_events(seconds=4.0)), check=False)
    assert len(prepared.stream.data) > 4096 * 1.3
    seen = []
    result = _send_prepared(prepared, mega.port, on_progress=seen.append)
    assert result.outcome is Outcome.COMPLETED
    assert result.executed == prepared.stream.n_events
    started = next(i for i, p in enumerate(seen) if p.stage == "run")
    assert seen[started].loaded < len(prepared.stream.data)  # not all of it fitted at START
    check_against_schedule(mega.log(), prepared)


def _controller(mega):
    controller = Controller.open(mega.port, pin_map_hash(PINS))
    controller.hello()
    return controller


def _run_events(controller, events, pwm_period=100, check_positions=False):
    stream = encode_events(events)
    controller.load_begin(LoadBegin(len(events), len(stream.data), pwm_period, check_positions,
                                    0, (0,) * N_MOTORS))
    controller.load(0, stream.data)
    controller.start()


def _wait_idle(controller, timeout=10.0):
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        status = controller.query()
        if status.state != 3:
            return status
        time.sleep(0.05)
    raise AssertionError("still running")


def _telemetry_after(controller, status, timeout=2.0):
    """The first STATUS sent after the run ended."""
    import time

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        telemetry = controller.telemetry
        if telemetry is not None and telemetry.state != 3 and \
                telemetry.schedule_time == status.schedule_time:
            return telemetry
        time.sleep(0.02)
    raise AssertionError("no STATUS after the run")


def test_sma_lockout_trips_on_the_heat_estimate(mega):
    """A relay held fully on: locked out when the estimate reaches 135 degC, as predicted
    by the integer model, and an ON during the lockout is not carried out."""
    relay = PINS[N_MOTORS].pins[0]
    limits = device_limits()
    heat = simulate_heat(limits, [True] * 5000)
    trip_ms = next(i + 1 for i, h in enumerate(heat) if h >= limits.sma_trip_heat)
    with _controller(mega) as controller:
        _run_events(controller, [Event(0, N_MOTORS, Action.ON, 255),
                                 Event(3500, N_MOTORS, Action.ON, 255),
                                 Event(3600, N_MOTORS, Action.OFF)])
        status = _wait_idle(controller)
    assert status.outcome is Outcome.COMPLETED
    assert status.flags & Flag.SMA_LOCKOUT and status.flags & Flag.REFUSED_EVENT
    log = mega.log()
    start = [c.cycle for c in log.for_pin(13) if c.value][-1]
    changes = [(c.cycle - start) / CYCLES_PER_MS for c in log.for_pin(relay) if c.cycle >= start]
    assert len(changes) == 2, changes  # on at 0, off at the trip; the ON at 3.5 s refused
    assert changes[0] == pytest.approx(0, abs=0.1)
    assert changes[1] == pytest.approx(trip_ms, abs=1.1)
    print(f"\nSMA lockout after {changes[1]:.1f} ms at full power (model {trip_ms} ms)")


def test_motor_stops_at_the_end_of_its_travel(mega):
    """Dead reckoning from a declared 19.9 mm: forward stops at 20.1 mm, 171 ms later."""
    forward = PINS[2].pins[0]
    with _controller(mega) as controller:
        controller.set_positions((0.0, 0.0, 19.9e-3) + (0.0,) * (N_MOTORS - 3))
        _run_events(controller, [Event(0, 2, Action.FWD), Event(1000, 2, Action.OFF),
                                 Event(1100, 2, Action.FWD), Event(1200, 2, Action.REV),
                                 Event(1300, 2, Action.OFF)])
        status = _wait_idle(controller)
        telemetry = _telemetry_after(controller, status)
    assert status.flags & Flag.MOTOR_LIMIT and status.flags & Flag.REFUSED_EVENT
    log = mega.log()
    start = [c.cycle for c in log.for_pin(13) if c.value][-1]
    changes = [((c.cycle - start) / CYCLES_PER_MS, c.value) for c in log.for_pin(forward)
               if c.cycle >= start]
    limits = device_limits()
    travel_ms = (limits.travel_max_nm - 19_900_000) / limits.motor_speed_nm_per_ms
    assert [v for _, v in changes] == [1, 0]  # the FWD at 1.1 s is refused
    assert changes[1][0] == pytest.approx(travel_ms, abs=1.5)
    assert telemetry is not None
    assert telemetry.motor_position[2] == pytest.approx(20100 - 100 * 1.167, abs=2)


def test_streaming_through_a_faulty_link_loses_and_repeats_nothing(mega, record_property):
    """1 % of the bytes dropped or corrupted both ways while a schedule larger than the
    device buffer streams: every event executed once, at its time."""
    from cyjplan.hardware.relay import FaultyRelay

    prepared = prepare(schedule_document(streaming_events(seconds=6.0, step=0.04, channels=10)),
                       check=False)
    assert len(prepared.stream.data) > 4096
    with FaultyRelay(mega.port, drop=0.005, corrupt=0.005, seed=3) as relay:
        result = _send_prepared(prepared, relay.port)
        faults = relay.stats
    assert result.outcome is Outcome.COMPLETED
    assert result.executed == prepared.stream.n_events
    report = check_against_schedule(mega.log(), prepared)
    record_property("faults", faults.faults)
    print(f"\n{prepared.stream.n_events} events, {len(prepared.stream.data)} bytes streamed; "
          f"{faults.faults} of {faults.to_device + faults.to_host} bytes dropped or corrupted, "
          f"{result.stats.retransmits} retransmissions, {result.stats.bad_frame_nacks} "
          f"BAD_FRAME NACKs; max |error| {report.max_event_error:.3f} ms")
    assert faults.faults > 50 and result.stats.retransmits > 0
