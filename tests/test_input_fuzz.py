"""Fuzzing the gate (issue 16): every input is accepted and safe, or refused with a CyjplanError.

Never another exception, never a hang (a deadline per example, bounded sizes). The counts
(tried, refused, crashed, accepted-unsafe per entry point) are printed by the last test
(``pytest -s tests/test_input_fuzz.py``).
"""

import collections
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from cyjplan.exceptions import CyjplanError
from cyjplan.hardware.sender import prepare
from cyjplan.schedule import channel_records, reconstruct
from cyjplan.schedule.canonical import TICK

COUNTS: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
FUZZ = settings(max_examples=200, deadline=20_000, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                       HealthCheck.data_too_large])
MOTORS = ("index_flex_proximal", "thumb_flex_proximal", "middle_flex_proximal")
SMAS = ("thumb_abd", "index_lat_radial", "index_ext_proximal")

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.integers(10**300, 10**400)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=6),
    lambda children: st.lists(children, max_size=3)
    | st.dictionaries(st.text(max_size=6), children, max_size=3),
    max_leaves=12,
)

times = st.one_of(
    st.integers(0, 3000).map(lambda ms: ms / 1000.0),  # on the grid, up to 3 s
    st.floats(0.0, 3.0),  # mostly off the grid
    st.integers(0, 3000).map(lambda ms: (ms + 0.4999) / 1000.0),
    st.sampled_from([1e6, -1.0, 1e300, 10**400, float("nan")]),
    json_values,
)

event = st.fixed_dictionaries(
    {"t": times,
     "channel": st.sampled_from(MOTORS + SMAS + ("nope",)) | json_values,
     "action": st.sampled_from(["fwd", "rev", "stop", "on", "off"]) | json_values},
    optional={"duty": st.floats(-0.5, 1.5) | st.sampled_from([0.0, 1.0, 1 / 255]) | json_values},
)


def _time_key(event):
    t = event["t"]
    if isinstance(t, float) and math.isfinite(t):
        return t
    return 0.0


def _document(events, sections):
    out = {"format": "cyjplan.schedule", "version": 2, "hand": "cyj_hand0",
           "channels": channel_records(), "events": sorted(events, key=_time_key)}
    out.update(sections)
    return out


def _nested(depth):
    value: list = []
    for _ in range(depth):
        value = [value]
    return value


sections = st.fixed_dictionaries({}, optional={
    "duration": st.floats(0.0, 3.0) | st.sampled_from([1e9, -1.0]) | json_values,
    "sma_pwm_period": st.sampled_from([0.255, 0.1, 0.0]) | json_values,
    "initial": st.fixed_dictionaries({"motor_position": st.dictionaries(
        st.sampled_from(MOTORS), st.floats(-0.005, 0.025) | json_values, max_size=2)})
    | json_values,
    "meta": json_values,
    "plan": json_values,
})

def _timed(steps):
    """Events on the 1 ms grid from ``(gap [ms], channel, action, duty byte)`` steps."""
    out, now = [], 0
    for gap, channel, action, duty in steps:
        now += gap
        if channel in SMAS:
            action = "on" if action in ("fwd", "on") else "off"
        elif action in ("on", "off"):
            action = "stop"
        item = {"t": now / 1000.0, "channel": channel, "action": action}
        if action == "on":
            item["duty"] = duty / 255.0
        out.append(item)
    return out


valid_looking = st.lists(st.tuples(
    st.integers(1, 200), st.sampled_from(MOTORS + SMAS),
    st.sampled_from(["fwd", "rev", "stop", "on", "off"]), st.integers(1, 255)), max_size=20)

pulse_trains = st.builds(  # forward ``on`` ms, stop ``off`` ms, from ``phase`` ms on
    lambda on, off, n, phase, channel: [e for k in range(n) for e in (
        {"t": (phase + k * (on + off)) / 1000.0, "channel": channel, "action": "fwd"},
        {"t": (phase + k * (on + off) + on) / 1000.0, "channel": channel, "action": "stop"})],
    st.integers(1, 60), st.integers(1, 60), st.integers(1, 600), st.integers(0, 49),
    st.sampled_from(MOTORS))

documents = st.one_of(
    st.builds(_document, st.lists(event, max_size=10), sections),
    st.builds(_document, valid_looking.map(_timed), st.just({})),
    st.builds(_document, valid_looking.map(_timed), sections),
    st.builds(_document, pulse_trains, st.just({})),
    json_values,
    st.builds(lambda depth: {"format": "cyjplan.schedule", "version": 2, "hand": "cyj_hand0",
                             "channels": [], "events": [], "meta": _nested(depth)},
              st.integers(1, 500)),
)


def _attempt(entry, call):
    """Run ``call`` and count it under ``entry``: ``(accepted, its result)``."""
    counts = COUNTS[entry]
    counts["tried"] += 1
    try:
        result = call()
    except CyjplanError:
        counts["refused"] += 1
        return False, None
    except Exception:
        counts["crashed"] += 1
        raise
    counts["accepted"] += 1
    return True, result


def _judge(entry, problem):
    """Count an accepted input that is unsafe, and fail on it."""
    if problem is not None:
        COUNTS[entry]["accepted-unsafe"] += 1
    assert problem is None, problem


def _unsafe(hand, prepared) -> str | None:
    """An independent check of an accepted schedule: stroke and overload, densely."""
    from cyjplan.hardware.admission import read_schedule

    schedule = read_schedule(prepared.document)
    act = hand.actuation
    speed, stroke = act.motor.speed, act.motor.stroke
    for j, c in enumerate(act.motor_index):
        name = act.names[int(c)]
        x, now, command = prepared.start_positions[j], 0.0, 0.0
        for e in [e for e in prepared.stream.events if e.channel == j] + [None]:
            t = schedule.duration if e is None else e.time * TICK
            x += command * speed * (t - now)
            if not -5e-6 <= x <= stroke + 5e-6:
                return f"{name} at {x} m"
            now = t
            if e is not None:
                command = {1: 1.0, 2: -1.0}.get(int(e.action), 0.0)
    if not any(e.channel < 15 for e in prepared.stream.events):
        return None
    dense = reconstruct(hand, schedule, step=0.01, collisions=False)
    over = (dense.tensions[:, act.motor_index] > act.motor.overload_tension) & (
        dense.motor_command != 0)
    return "overload" if over.any() else None


@pytest.mark.slow  # 200 documents, each reconstructed
@FUZZ
@given(documents)
def test_fuzz_schedule_documents(hand, document):
    entry = "prepare(document) + validate"
    accepted, prepared = _attempt(entry, lambda: prepare(document, hand))
    if accepted:
        _judge(entry, _unsafe(hand, prepared))


def _mutated_text(cut, insert):
    text = json.dumps(_document(_timed([(5, MOTORS[0], "fwd", 1), (300, MOTORS[0], "stop", 1)]),
                                {"duration": 1.0}))
    cut = cut % (len(text) + 1)
    return (text[:cut] + insert + text[cut + 1:]).encode()


@FUZZ
@given(st.binary(max_size=200) | st.text(max_size=200).map(str.encode)
       | st.builds(_mutated_text, st.integers(0, 10_000), st.text(max_size=3))
       | st.sampled_from([b"\xef\xbb\xbf{}", b"", b"[" * 100_000, b'{"a":' * 5_000]))
def test_fuzz_schedule_bytes(tmp_path_factory, data):
    from cyjplan import Schedule

    path = tmp_path_factory.mktemp("fuzz") / "s.json"
    path.write_bytes(data)
    _attempt("Schedule.load(bytes)", lambda: Schedule.load(path))


q_values = st.one_of(
    st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=20).map(
        np.array),
    st.lists(st.floats(-1e12, 1e12), min_size=17, max_size=17).map(np.array),
    st.lists(st.floats(-0.5, 1.5), min_size=17, max_size=17).map(np.array),
    st.lists(st.integers(-3, 3), min_size=17, max_size=17),
    st.lists(st.text(max_size=3), min_size=17, max_size=17),
    st.sampled_from([None, "abc", {"q": 1}, object(), np.zeros((17, 2)),
                     np.zeros(17, dtype=complex), np.zeros(17, dtype=bool)]),
    json_values,
)


@FUZZ
@given(q_values, st.sampled_from(["fk", "tendon_lengths", "moment_arms", "allocate_tensions",
                                  "frame_placement"]))
def test_fuzz_configurations(hand, q, entry):
    from cyjplan.tendons.statics import allocate_tensions

    calls = {"fk": hand.fk, "tendon_lengths": hand.tendon_lengths,
             "moment_arms": hand.moment_arms,
             "frame_placement": lambda q: hand.frame_placement(q, "palm"),
             "allocate_tensions": lambda q: allocate_tensions(hand, q, np.zeros(hand.nv))}
    accepted, _ = _attempt(f"hand.{entry}(q)", lambda: calls[entry](q))
    if accepted:
        array = np.asarray(q, dtype=float)
        sane = array.shape == (hand.nq,) and bool(np.all(np.abs(array) < 10.0))
        _judge(f"hand.{entry}(q)", None if sane else f"accepted q = {array}")


@settings(max_examples=200, deadline=5_000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["bottle_550ml", "nope", 42, None, 1.5]) | json_values,
       st.sampled_from(["schlesinger/cylindrical", "x", 42, None]) | json_values,
       st.sampled_from([0, -1, 1.5, True, "0", 10**30]))
def test_fuzz_grasp_arguments(hand, obj, posture, seed):
    from cyjplan import plan_grasp

    assume(not (obj == "bottle_550ml" and posture == "schlesinger/cylindrical"
                and seed in (0, 10**30) and seed is not True))
    entry = "plan_grasp(obj, posture, seed)"
    accepted, _ = _attempt(entry, lambda: plan_grasp(hand, obj, posture, seed=seed))
    if accepted:  # every example has a bad argument
        _judge(entry, f"accepted {obj!r}, {posture!r}, seed {seed!r}")


_RAMPS: dict = {}


def _tension_of_travel(hand, motor):
    """``(nut positions [m], tensions [N])`` of ``motor`` driven alone from 0, every 20 ms."""
    if motor not in _RAMPS:
        from cyjplan.schedule import Event, Schedule

        act = hand.actuation
        c, channels = act.names.index(motor), [r for r in channel_records()]
        ramp = Schedule.from_dict({"format": "cyjplan.schedule", "version": 2,
                                   "hand": "cyj_hand0", "channels": channels, "events": []})
        ramp = Schedule(ramp.channels, [Event(0.0, motor, "fwd"), Event(17.5, motor, "stop")])
        path = reconstruct(hand, ramp, step=0.02, collisions=False)
        j = list(act.motor_index).index(c)
        _RAMPS[motor] = (path.motor_position[:, j].copy(), path.tensions[:, c].copy())
    return _RAMPS[motor]


@pytest.mark.slow  # each train reconstructed over 17 s
@settings(max_examples=12, deadline=20_000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(st.sampled_from([50, 100]) | st.integers(21, 100), st.integers(20, 60),
       st.floats(10.0, 17.5), st.integers(0, 49), st.sampled_from(MOTORS))
@example(50, 30, 17.04, 10, "index_flex_proximal")  # the train: 568 pulses, 237 N
@example(100, 45, 15.0, 30, "thumb_flex_proximal")
def test_fuzz_pulse_trains_against_the_travel(hand, period, on, forward, phase, motor):
    """Pulses of ``on`` ms every ``period`` ms (50 ms: in step with the samples), ``forward`` s
    of drive in all: refused exactly when their travel, integrated here, overloads the
    tendon or leaves the stroke."""
    from cyjplan.schedule import validate_schedule

    on = min(on, period - 1)
    n = int(forward * 1000 // on)
    events = [e for k in range(n) for e in (
        {"t": (phase + k * period) / 1000.0, "channel": motor, "action": "fwd"},
        {"t": (phase + k * period + on) / 1000.0, "channel": motor, "action": "stop"})]
    last = (phase + (n - 1) * period + on) / 1000.0
    document = _document(events, {"duration": math.ceil(last * 20.0) / 20.0})  # 50 ms samples
    travel = n * on / 1000.0 * hand.actuation.motor.speed  # the nut at the last stop [m]
    positions, tensions = _tension_of_travel(hand, motor)
    limit = hand.actuation.motor.overload_tension
    tension = float(np.interp(travel, positions, tensions))
    entry = "pulse trains (exact motor rules)"
    accepted, _ = _attempt(entry, lambda: prepare(document, hand))
    stroke = hand.actuation.motor.stroke
    if accepted:
        _judge(entry, f"{travel * 1e3:.2f} mm, {tension:.1f} N accepted"
               if tension > limit + 1.0 or travel > stroke + 1e-5 else None)
    elif tension < limit - 1.0 and travel < stroke - 1e-5:
        rules = {v.rule for v in validate_schedule(hand, document)}
        assert not rules & {"motor_overload", "motor_stroke"}, (travel, tension, rules)


def test_zz_print_the_counts():
    print("\nfuzz counts (issue 16):")
    for entry, counts in sorted(COUNTS.items()):
        print(f"  {entry:34s} " + ", ".join(
            f"{k} {counts[k]}" for k in ("tried", "refused", "accepted", "crashed",
                                         "accepted-unsafe")))
    assert all(c["crashed"] == 0 and c["accepted-unsafe"] == 0 for c in COUNTS.values())
