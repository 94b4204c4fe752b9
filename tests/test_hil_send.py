"""``cyjplan.hardware.send`` with compiled schedules into the simulated Mega (simavr).

The schedules are gestures compiled by ``cyjplan.compile_schedule``: 01100 (index and middle
flexed: 15 s of motor events) and 10000 (the thumb flexed: motors and SMA PWM, 9 s); the
firmware runs in simavr, its pins logged in simulated time.
"""

import pytest
from hil_helpers import (
    CYCLES_PER_MS,
    all_off_cycle,
    check_against_schedule,
    schedule_start,
)

from cyjplan.exceptions import LinkError, RunFailed
from cyjplan.hardware import Outcome, send
from cyjplan.hardware.held import held_channels
from cyjplan.hardware.messages import MessageType
from cyjplan.hardware.relay import FaultyRelay
from cyjplan.hardware.sender import prepare
from cyjplan.hardware.simulator import channel_pin_set


@pytest.fixture(scope="module")
def compiled(hand):
    from cyjplan.motion.gesture_motion import gesture_trajectory
    from cyjplan.schedule import compile_schedule

    return {name: compile_schedule(hand, gesture_trajectory(hand, name))
            for name in ("01100", "10000")}


@pytest.fixture(scope="module")
def gesture(compiled):
    return compiled["01100"]


@pytest.fixture(scope="module")
def thumb(compiled):
    schedule = compiled["10000"]
    assert any(e.action == "on" for e in schedule.events)
    return schedule


class Interrupted(Exception):
    pass


def test_compiled_gesture_runs_at_its_scheduled_times(mega, gesture, hand,
                                                      record_property):
    progress = []
    result = send(gesture, mega.port, hand=hand, on_progress=progress.append)
    assert result.outcome is Outcome.COMPLETED
    prepared = prepare(gesture, check=False)
    assert result.executed == prepared.stream.n_events == len(gesture.events)
    assert [p.stage for p in progress][-1] == "done"
    report = check_against_schedule(mega.log(), prepared)
    record_property("max_event_error_ms", report.max_event_error)
    print(f"\ngesture 01100: {prepared.stream.n_events} events, {report.changes} pin changes, "
          f"max |error| {report.max_event_error:.3f} ms (simulated), wall "
          f"{result.wall_time:.1f} s, {result.stats.retransmits} retransmissions")
    assert report.max_event_error <= 2.0


def test_compiled_grasp_runs_at_its_scheduled_times(mega, hand, plans):
    """A grasp schedule (plan_grasp -> plan_motion -> compile_schedule) through send()."""
    import cyjplan
    from cyjplan.motion import Trajectory

    grasp, motion = plans.motion("cylinder_medium", "cutkosky/3-medium-wrap")
    schedule = cyjplan.compile_schedule(hand, Trajectory.from_samples(motion))
    assert cyjplan.validate_schedule(hand, schedule) == []
    result = send(schedule, mega.port, hand=hand)
    assert result.outcome is Outcome.COMPLETED
    prepared = prepare(schedule, check=False)
    assert result.executed == prepared.stream.n_events == len(schedule.events)
    # the grasp ends holding: its SMAs stay on until send() releases them (hold=0: at once)
    assert result.held == held_channels(prepared.stream) != ()
    report = check_against_schedule(mega.log(), prepared)  # the held PWM up to the STOP too
    print(f"\ngrasp 3-medium-wrap: {prepared.stream.n_events} events, max |error| "
          f"{report.max_event_error:.3f} ms (simulated)")
    assert report.max_event_error <= 2.0


def test_stop_switches_every_output_off_within_1_ms(mega, gesture, hand,
                                                    record_property):
    def interrupt(progress):
        if progress.stage == "run" and progress.schedule_time > 1.0:
            raise Interrupted

    with pytest.raises(Interrupted):
        send(gesture, mega.port, hand=hand, on_progress=interrupt)
    log = mega.log()
    prepared = prepare(gesture, check=False)
    stops = [cycle for cycle, frame in log.rx_frames() if frame.type == MessageType.STOP]
    assert stops, "send() did not send STOP"
    stop = stops[0]
    pins = channel_pin_set(prepared.pins)
    high = {c.pin for c in log.changes if c.cycle < stop and c.pin in pins}
    level = {}
    for c in log.changes:
        if c.cycle < stop:
            level[c.pin] = c.value
    assert any(level.get(p) for p in high), "nothing was on when STOP came"
    off = all_off_cycle(log, pins, stop)
    latency = (off - stop) / CYCLES_PER_MS
    record_property("stop_latency_ms", latency)
    print(f"\nSTOP: every output off {latency * 1e3:.0f} us after the frame's last byte "
          "(simulated)")
    assert 0 <= latency <= 1.0


def test_host_silence_trips_the_watchdog_within_200_ms(mega, gesture, hand,
                                                       record_property):
    with FaultyRelay(mega.port, drop=0.0, corrupt=0.0) as relay:
        def pull_the_cable(progress):
            if progress.stage == "run" and progress.schedule_time > 1.0:
                relay.cut()

        with pytest.raises(LinkError):
            send(gesture, relay.port, hand=hand, on_progress=pull_the_cable,
                 link_options={"max_attempts": 4})
    log = mega.log()
    start = schedule_start(log)
    pins = channel_pin_set(prepare(gesture, check=False).pins)
    last_byte = log.rx[-1][0]
    assert last_byte > start
    off = all_off_cycle(log, pins, last_byte)
    silence = (off - last_byte) / CYCLES_PER_MS
    record_property("watchdog_latency_ms", silence)
    print(f"\nwatchdog: outputs off {silence:.2f} ms after the host's last byte (simulated)")
    assert 150 <= silence <= 200
    assert not [c for c in log.changes if c.cycle > off and c.pin in pins]


def test_faulty_link_loses_and_repeats_no_command(mega, thumb, hand, record_property):
    """1 % of the bytes dropped or corrupted, both ways: the run is exactly the schedule,
    motor pins and SMA PWM alike."""
    with FaultyRelay(mega.port, drop=0.005, corrupt=0.005, seed=8) as relay:
        result = send(thumb, relay.port, hand=hand)
        faults = relay.stats
    assert result.outcome is Outcome.COMPLETED
    prepared = prepare(thumb, check=False)
    assert result.executed == prepared.stream.n_events
    report = check_against_schedule(mega.log(), prepared)
    record_property("faults", faults.faults)
    record_property("retransmits", result.stats.retransmits)
    print(f"\nfaulty link: {faults.faults} bytes dropped or corrupted of "
          f"{faults.to_device + faults.to_host}, {result.stats.retransmits} retransmissions; "
          f"max |error| {report.max_event_error:.3f} ms")
    assert faults.faults > 0 and result.stats.retransmits > 0


def test_run_failed_reports_the_outcome():
    error = RunFailed("x", Outcome.WATCHDOG)
    assert error.outcome is Outcome.WATCHDOG


def test_cli_send_runs_a_schedule_with_live_telemetry(mega, tmp_path):
    import json

    from typer.testing import CliRunner

    from cyjplan.cli import app
    from cyjplan.schedule.pins import channel_records

    path = tmp_path / "two.json"
    path.write_text(json.dumps({
        "format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
        "channels": channel_records(), "meta": {},
        "events": [{"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
                   {"t": 0.8, "channel": "index_flex_middle", "action": "stop"}]}))
    result = CliRunner().invoke(app, ["send", str(path), "--port", mega.port])
    assert result.exit_code == 0, result.output
    assert "COMPLETED: 2/2 events" in result.output
    assert "telemetry" in result.output or "device" in result.output
