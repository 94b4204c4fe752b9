"""The schedule gate (issue 16): the attacks on the way from a file to the hand are refused
before any byte is sent, and every bad input is a typed CyjplanError."""

import json

import numpy as np
import pytest

from cyjplan import Schedule, UnsafeSchedule, validate_schedule
from cyjplan.exceptions import CyjplanError, InvalidInput, ScheduleFormatError
from cyjplan.hardware import sender
from cyjplan.hardware.sender import prepare, send
from cyjplan.schedule import Event, channel_records
from cyjplan.schedule.canonical import MAX_DURATION, MAX_EVENTS

MOTOR = "index_flex_proximal"


def base(**sections):
    return {"format": "cyjplan.schedule", "version": 2, "hand": "cyj_hand0",
            "channels": channel_records(), "events": [], **sections}


def pulse_train(n=568):
    """Forward 30 ms, stop 20 ms, ``n`` times: 19.9 mm of the 20 mm stroke; every 50 ms
    sample of the reconstruction falls while the motor is stopped."""
    events = []
    for k in range(n):
        events += [Event(k * 0.05 + 0.01, MOTOR, "fwd"), Event(k * 0.05 + 0.04, MOTOR, "stop")]
    return Schedule(Schedule.from_dict(base()).channels, events, duration=n * 0.05)


class NoPort:
    """A port that fails the test if anything is written to it."""

    def write(self, data):
        raise AssertionError("a byte was sent")

    def __getattr__(self, name):
        raise AssertionError(f"the port was used ({name})")


# ---- item 1: the pulse train ---------------------------------------------------------------

def test_the_pulse_train_overload_is_refused_before_anything_is_sent(hand):
    schedule = pulse_train()
    violations = validate_schedule(hand, schedule)
    assert [v.rule for v in violations] == ["motor_overload"], violations
    assert violations[0].channel == MOTOR
    with pytest.raises(UnsafeSchedule):
        send(schedule, NoPort(), hand=hand, dry_run=True)
    with pytest.raises(UnsafeSchedule):
        send(schedule, NoPort(), hand=hand)


def test_a_short_pulse_train_within_the_limits_passes(hand):
    assert validate_schedule(hand, pulse_train(100)) == []


def test_driven_is_judged_on_both_sides_of_each_event(hand):
    from cyjplan.schedule.commands import Commands
    from cyjplan.schedule.motor_rules import _driven

    commands = Commands.from_schedule(pulse_train(2), hand.actuation.names)
    c = hand.actuation.names.index(MOTOR)
    times = np.array([0.0, 0.01, 0.03, 0.04, 0.05, 0.06, 0.09, 0.1])
    assert _driven(commands, c, times).tolist() == [False, True, True, True, False, True, True,
                                                    False]


# ---- item 2: whole milliseconds ------------------------------------------------------------

@pytest.mark.parametrize("t", [0.0024999, 0.0025001, 1e-4, 0.0005])
def test_sub_millisecond_times_are_refused_at_load(t):
    document = base(events=[{"t": t, "channel": MOTOR, "action": "fwd"}])
    with pytest.raises(ScheduleFormatError) as error:
        Schedule.from_dict(document)
    assert error.value.where == "events[0].t" and repr(t) in str(error.value)


def test_the_half_millisecond_attack_is_refused(hand):
    events = []
    for k in range(200):
        events += [{"t": (2 * k + 0.4999) / 1000, "channel": MOTOR, "action": "fwd"},
                   {"t": (2 * k + 0.5001) / 1000, "channel": MOTOR, "action": "stop"}]
    document = base(events=events)
    with pytest.raises(ScheduleFormatError):
        prepare(document, hand)
    assert [v.rule for v in validate_schedule(hand, document)] == ["format"]


def test_times_are_canonical_and_the_encoder_sees_them(hand):
    document = base(events=[{"t": 0.007000000000001, "channel": MOTOR, "action": "fwd"},
                            {"t": 0.5, "channel": MOTOR, "action": "stop"}])
    schedule = Schedule.from_dict(document)
    assert [e.t for e in schedule.events] == [0.007, 0.5]
    prepared = prepare(document, hand)
    assert [e.time for e in prepared.stream.events] == [7, 500]


def test_two_events_of_a_channel_in_one_millisecond_are_refused(hand):
    document = base(events=[{"t": 0.0070000000001, "channel": MOTOR, "action": "fwd"},
                            {"t": 0.007, "channel": MOTOR, "action": "stop"}])
    assert "event_order" in {v.rule for v in validate_schedule(hand, document)}


# ---- item 3: one read ----------------------------------------------------------------------

def test_send_reads_the_file_once(hand, tmp_path, monkeypatch):
    import io
    from pathlib import Path

    safe = base(events=[{"t": 0.0, "channel": MOTOR, "action": "fwd"},
                        {"t": 1.0, "channel": MOTOR, "action": "stop"}])
    unsafe = base(events=[{"t": 0.0, "channel": MOTOR, "action": "fwd"},
                          {"t": 17.0, "channel": MOTOR, "action": "stop"}])
    assert validate_schedule(hand, safe) == [] and validate_schedule(hand, unsafe)
    path = tmp_path / "s.json"
    path.write_text(json.dumps(safe))
    reads = []
    original = Path.open

    def swapping_open(self, *args, **kwargs):  # the first read sees the safe file; then it
        if self != path:  # is replaced by the unsafe one
            return original(self, *args, **kwargs)
        reads.append(1)
        return io.BytesIO(json.dumps(safe if len(reads) == 1 else unsafe).encode())

    monkeypatch.setattr(Path, "open", swapping_open)
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: json.dumps(unsafe))
    monkeypatch.setattr(Path, "read_bytes", lambda self: json.dumps(unsafe).encode())
    prepared = prepare(path, hand)
    assert [e.time for e in prepared.stream.events] == [0, 1000]  # the safe one, validated
    assert len(reads) == 1
    with pytest.raises(UnsafeSchedule):  # a second send reads the replaced file, once
        send(path, NoPort(), hand=hand)
    assert len(reads) == 2


def test_the_validated_document_is_the_encoded_one(hand):
    document = base(events=[{"t": 0.0, "channel": "thumb_abd", "action": "on", "duty": 0.5},
                            {"t": 0.5, "channel": "thumb_abd", "action": "off"}])
    prepared = prepare(document, hand)
    assert prepared.stream.events[0].duty == 128  # the duty validated: 128 / 255
    assert prepared.document == Schedule.from_dict(document).to_dict()


# ---- item 4: nothing the validator trusts comes from meta ----------------------------------

@pytest.mark.parametrize("value", ["0.019", True, [0.019], None, {"x": 1}, 1e300])
def test_wrong_initial_positions_are_refused_at_load(hand, value):
    document = base(initial={"motor_position": {MOTOR: value}})
    with pytest.raises(ScheduleFormatError) as error:
        Schedule.from_dict(document)
    assert error.value.where == f"initial.motor_position.{MOTOR}"
    with pytest.raises(ScheduleFormatError):
        send(document, NoPort(), hand=hand, dry_run=True)


def test_a_start_position_the_link_cannot_carry_is_refused_unchecked_too():
    from cyjplan.schedule.records import InitialState

    schedule = Schedule(Schedule.from_dict(base()).channels, (),
                        initial=InitialState({MOTOR: 0.05}))
    with pytest.raises(InvalidInput):
        prepare(schedule, check=False)


def test_a_start_position_of_no_motor_is_refused(hand):
    document = base(initial={"motor_position": {"thumb_abd": 0.01}})
    assert [v.rule for v in validate_schedule(hand, document)] == ["unknown_channel"]


def test_meta_is_never_read(hand):
    events = [{"t": 0.0, "channel": MOTOR, "action": "fwd"},
              {"t": 17.0, "channel": MOTOR, "action": "stop"}]
    document = base(events=events, meta={"initial": {"motor_position": {MOTOR: -0.02}},
                                         "duration": 0.1, "plan": "trusted"})
    assert "motor_overload" in {v.rule for v in validate_schedule(hand, document)}


def test_a_plan_cannot_excuse_a_self_collision(hand):
    from tests.test_schedule_validator import UNSAFE, document

    colliding = Schedule.from_dict(document(UNSAFE["self_collision"]))
    assert "self_collision" in {v.rule for v in validate_schedule(hand, colliding)}
    # the squeeze of a forged plan that "holds" the digits open as an object would
    q_open = hand.neutral()
    q_squeezed = q_open + 0.5 * (hand.upper - q_open)
    forged = base(
        events=colliding.to_dict()["events"], duration=colliding.duration,
        timing={"phases": [{"phase": "close", "start": 0.0, "end": 0.1, "mode": "static"},
                           {"phase": "squeeze", "start": 0.1, "end": 12.5, "mode": "static"}]},
        plan={"q_names": list(hand.q_names), "q": [q_open.tolist(), q_open.tolist(),
                                                   q_squeezed.tolist()],
              "phases": ["open", "close", "squeeze"], "times": [0.0, 0.1, 12.5]})
    from cyjplan.schedule import reconstruct

    stopped = reconstruct(hand, Schedule.from_dict(forged))
    assert stopped.min_distance > 0.0  # the forged object holds the thumb off the index
    assert "self_collision" in {v.rule for v in validate_schedule(hand, forged)}


# ---- item 6: crashes become errors ---------------------------------------------------------

@pytest.mark.parametrize("text", [b"", b"\xef\xbb\xbf{}", b"{not json", b"[" * 100_000,
                                  b"\xff\xfe", b'{"a": ' * 10_000, b"null", b"1e999"])
def test_malformed_files_are_format_errors(hand, tmp_path, text):
    path = tmp_path / "bad.json"
    path.write_bytes(text)
    with pytest.raises(ScheduleFormatError):
        Schedule.load(path)
    with pytest.raises(ScheduleFormatError):
        send(path, NoPort(), hand=hand, dry_run=True)


@pytest.mark.parametrize("change, where", [
    (lambda d: d["events"].append({"t": 10**400, "channel": MOTOR, "action": "fwd"}),
     "events[0].t"),
    (lambda d: d["events"].append({"t": 1e6, "channel": MOTOR, "action": "fwd"}),
     "events[0].t"),
    (lambda d: d.update(duration=1e9), "duration"),
    (lambda d: d.update(duration=-1.0), "duration"),
    (lambda d: d.update(sma_pwm_period=0.0), "sma_pwm_period"),
    (lambda d: d.update(events=[{"t": 0.0, "channel": MOTOR, "action": "stop"}]
                        * (MAX_EVENTS + 1)), "events"),
])
def test_limits_are_refused_at_load(change, where):
    document = base()
    change(document)
    with pytest.raises(ScheduleFormatError) as error:
        Schedule.from_dict(document)
    assert error.value.where == where


def test_a_schedule_built_in_python_is_bounded_too():
    with pytest.raises(ScheduleFormatError):
        Schedule((), (Event(MAX_DURATION + 1.0, MOTOR, "fwd"),))


def test_gantt_of_a_channel_without_events(hand, tmp_path):
    from cyjplan.schedule.export import write_gantt

    schedule = Schedule.from_dict(base(events=[{"t": 0.0, "channel": MOTOR, "action": "fwd"},
                                               {"t": 1.0, "channel": MOTOR, "action": "stop"}]))
    assert write_gantt(schedule, tmp_path / "g.png", hand).exists()


@pytest.mark.parametrize("q", ["abc", ["a"] * 17, None, {"q": 1}, object(), np.full(17, 1e10),
                               np.full(17, np.nan), np.zeros(3), np.zeros((17, 2)),
                               np.zeros(17, dtype=complex)])
def test_bad_configurations_are_invalid_input(hand, q):
    from cyjplan.tendons.statics import allocate_tensions

    for call in (hand.fk, hand.tendon_lengths, hand.moment_arms,
                 lambda q: hand.frame_placement(q, "palm"),
                 lambda q: allocate_tensions(hand, q, np.zeros(hand.nv))):
        with pytest.raises(InvalidInput):
            call(q)


@pytest.mark.parametrize("args", [(42, "schlesinger/cylindrical"), ("bottle_550ml", 42),
                                  ("bottle_550ml", "schlesinger/cylindrical", -1),
                                  ("bottle_550ml", "schlesinger/cylindrical", 1.5),
                                  ("bottle_550ml", "schlesinger/cylindrical", 0, 0)])
def test_bad_grasp_arguments_are_invalid_input(hand, args):
    from cyjplan import plan_grasp

    with pytest.raises(InvalidInput):
        plan_grasp(hand, *args)


def test_every_error_here_is_a_cyjplan_error():
    assert issubclass(ScheduleFormatError, CyjplanError)
    assert issubclass(UnsafeSchedule, CyjplanError)
    assert sender.PWM_PERIOD_RANGE == (10, 255)
