import copy
import csv
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan import CyjplanError, Schedule, ScheduleFormatError, Trajectory
from cyjplan.motion import Phase
from cyjplan.schedule import (
    FORMAT,
    PIN_MAP,
    VERSION,
    Event,
    InitialState,
    ScheduleChannel,
    channel_records,
)
from cyjplan.schedule.export import write_csv
from cyjplan.schedule.pins import RESERVED_PINS, SMA_PINS


@pytest.fixture(scope="module")
def small(hand):
    """A short compiled schedule: the index finger flexes a little, then holds."""
    from cyjplan import compile_schedule

    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = np.radians(20.0)
    tr = Trajectory.from_waypoints(hand, [hand.neutral(), q, q], [0.0, 1.0, 1.5],
                                   [Phase.OPEN, Phase.CLOSE, Phase.HOLD])
    return compile_schedule(hand, tr)


def test_pin_map_is_47_distinct_mega_pins(hand):
    pins = [p for name in PIN_MAP for p in PIN_MAP[name].values()]
    assert len(PIN_MAP) == 32 and len(pins) == 15 * 2 + 17 == 47
    assert len(set(pins)) == 47
    assert all(2 <= p <= 69 for p in pins) and not set(pins) & set(RESERVED_PINS)
    assert [c.name for c in hand.channels] == list(PIN_MAP)
    for channel in hand.channels:
        keys = set(PIN_MAP[channel.name])
        assert keys == ({"fwd", "rev"} if channel.kind == "motor" else {"relay"})
    assert PIN_MAP["thumb_flex_proximal"] == {"fwd": 22, "rev": 23}
    assert PIN_MAP["little_flex_distal"] == {"fwd": 50, "rev": 51}
    assert [PIN_MAP[c.name]["relay"] for c in hand.channels if c.kind == "sma"] == list(SMA_PINS)
    assert channel_records()[0] == {"name": "thumb_flex_proximal", "kind": "motor",
                                    "pins": {"fwd": 22, "rev": 23}}


def test_document_layout(small):
    document = small.to_dict()
    assert list(document) == ["format", "version", "hand", "channels", "events", "duration",
                              "sma_pwm_period", "initial", "makespan", "timing", "plan", "meta"]
    assert document["format"] == FORMAT and document["version"] == VERSION == 2
    assert document["hand"] == "cyj_hand0"
    times = [e["t"] for e in document["events"]]
    assert times == sorted(times)
    assert all(set(e) == ({"t", "channel", "action", "duty"} if e["action"] == "on"
                          else {"t", "channel", "action"}) for e in document["events"])
    assert all(abs(t * 1000 - round(t * 1000)) < 1e-9 for t in times)
    assert document["duration"] == pytest.approx(max(times))
    assert set(document["initial"]["motor_position"]) == {n for n in PIN_MAP if "_flex_" in n}
    assert document["makespan"]["ratio"] >= 1.0 - 1e-3  # knots are rounded to the ms
    assert small.makespan is not None and small.makespan.ratio >= 1.0 - 1e-3
    # nothing a reader trusts is in meta
    assert not {"duration", "initial", "makespan", "timing", "plan", "sma_pwm_period"} & set(
        document["meta"])


def test_round_trip_through_a_file(small, tmp_path):
    path = small.save(tmp_path / "s.json")
    loaded = Schedule.load(path)
    assert loaded == small
    assert loaded.to_json() == small.to_json()
    assert Schedule.from_json(small.to_json(indent=2)) == small
    assert loaded.events == small.events and loaded.channels == small.channels


def test_schedule_is_immutable(small):
    with pytest.raises(TypeError):
        small.meta["description"] = "x"  # type: ignore[index]
    with pytest.raises(AttributeError):
        small.events = ()  # type: ignore[misc]
    with pytest.raises(ValueError):
        small.plan.q[0, 0] = 1.0
    document = small.to_dict()
    document["duration"] = -1.0
    assert small.duration > 0.0


def test_planned_q_and_target(small):
    assert np.allclose(small.target, small.plan.q[-1])
    assert np.allclose(small.planned_q(0.0), small.plan.q[0])
    assert np.allclose(small.planned_q(small.duration), small.target)
    assert [label.phase for label in small.plan.phases][:2] == [Phase.OPEN, Phase.CLOSE]
    assert [w.phase.phase for w in small.timing.phases] == [Phase.CLOSE, Phase.HOLD]


def _as_version_1(document):
    """The document as version 1 wrote it: the typed sections inside ``meta``."""
    plan = document["plan"]
    meta = {**document["meta"], "duration": document["duration"], "time_unit": "s",
            "time_resolution": 1e-3, "sma_pwm_period": document["sma_pwm_period"],
            "duty_levels": 255, "initial": document["initial"],
            "makespan": document["makespan"], "timing": document["timing"],
            "plan": {"q_names": plan["q_names"], "q": plan["q"], "phases": plan["phases"],
                     "clocks": plan["clocks"],
                     "t": {**plan["clock_times"], "wrist": plan["times"]}}}
    return {"format": FORMAT, "version": 1, "hand": document["hand"],
            "channels": document["channels"], "events": document["events"], "meta": meta}


def test_version_1_files_are_read_into_the_typed_sections(small):
    old = _as_version_1(small.to_dict())
    assert Schedule.from_dict(old) == small
    assert Schedule.from_dict(old).to_dict()["version"] == 2
    # a version-1 field of the wrong type was ignored by version 1: it stays in meta, unread
    old["meta"]["initial"] = "cold"
    loaded = Schedule.from_dict(old)
    assert loaded.initial == InitialState() and loaded.meta["initial"] == "cold"
    # the earliest files: no clocks, a clock per digit named in t
    old = _as_version_1(small.to_dict())
    del old["meta"]["plan"]["clocks"]
    old["meta"]["plan"]["t"] = {"index": old["meta"]["plan"]["t"]["index.motor"]}
    plan = Schedule.from_dict(old).plan
    assert plan.clocks["index"] == tuple(n for n in plan.q_names if n.startswith("index_"))


def test_typed_sections_are_checked(small):
    document = small.to_dict()
    document["plan"]["phases"][1] = "grab"
    with pytest.raises(ScheduleFormatError) as error:
        Schedule.from_dict(document)
    assert error.value.where == "plan.phases[1]"
    document = small.to_dict()
    document["initial"]["motor_position"]["index_flex_proximal"] = "far"
    with pytest.raises(ScheduleFormatError, match="initial.motor_position"):
        Schedule.from_dict(document)
    document = small.to_dict()
    document["timing"]["phases"][0]["mode"] = "fast"
    with pytest.raises(ScheduleFormatError, match="timing.phases"):
        Schedule.from_dict(document)


def test_csv_export(small, tmp_path, hand):
    path = write_csv(small, tmp_path / "s.csv")
    rows = list(csv.reader(path.open()))
    assert rows[0] == ["t", "channel", "kind", "action", "duty"]
    assert len(rows) == len(small.events) + 1
    first = small.events[0]
    assert rows[1][1] == first.channel and float(rows[1][0]) == pytest.approx(first.t)


@pytest.mark.parametrize("mutate, where", [
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.update(version=3), "version"),
    (lambda d: d.update(version=True), "version"),
    (lambda d: d.pop("events"), ""),
    (lambda d: d.update(extra=1), ""),
    (lambda d: d["events"].append({"t": "1", "channel": "x", "action": "fwd"}), "events[0].t"),
    (lambda d: d["events"].append({"t": 1.0, "channel": "x", "action": "jump"}),
     "events[0].action"),
    (lambda d: d["events"].append({"t": 1.0, "channel": "x", "action": "on"}), "events[0].duty"),
    (lambda d: d["events"].append({"t": 1.0, "channel": "x", "action": "on", "duty": 1.5}),
     "events[0].duty"),
    (lambda d: d["events"].append({"t": 1.0, "channel": "x", "action": "off", "duty": 0.5}),
     "events[0].duty"),
    (lambda d: d["channels"][0].update(kind="servo"), "channels[0].kind"),
    (lambda d: d["channels"][0].update(pins={"fwd": -1}), "channels[0].pins"),
    (lambda d: d.update(meta={"x": float("nan")}), "meta.x"),
])
def test_structural_errors_name_where(mutate, where):
    document = {"format": FORMAT, "version": 1, "hand": "cyj_hand0",
                "channels": channel_records(), "events": [], "meta": {}}
    mutate(document)
    with pytest.raises(ScheduleFormatError) as error:
        Schedule.from_dict(document)
    assert error.value.where == where
    assert "docs/schedule-format.md" in str(error.value)


def test_load_errors(tmp_path):
    with pytest.raises(ScheduleFormatError):
        Schedule.load(tmp_path / "missing.json")
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(ScheduleFormatError):
        Schedule.load(tmp_path / "bad.json")
    with pytest.raises(ScheduleFormatError):
        Schedule.from_json("[" * 100_000)


def test_records():
    event = Event(1.0, "thumb_abd", "on", 0.5)
    assert event.to_dict() == {"t": 1.0, "channel": "thumb_abd", "action": "on", "duty": 0.5}
    assert Event(1.0, "thumb_abd", "off").to_dict() == {"t": 1.0, "channel": "thumb_abd",
                                                         "action": "off"}
    channel = ScheduleChannel("thumb_abd", "sma", {"relay": 2})
    assert ScheduleChannel.from_dict(channel.to_dict()) == channel


# ---- fuzzing the loader: any input gives a Schedule or a CyjplanError ------------------------

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=20,
)

event_like = st.fixed_dictionaries(
    {"t": st.one_of(st.floats(-1, 100), st.integers(-5, 5), st.text(max_size=3), st.none()),
     "channel": st.sampled_from(["index_flex_proximal", "thumb_abd", "nope", ""]) | st.integers(),
     "action": st.sampled_from(["fwd", "rev", "stop", "on", "off", "jump"]) | json_values},
    optional={"duty": st.one_of(st.floats(-1, 2), st.none(), st.text(max_size=2)),
              "extra": json_values},
)


def _base(version=1):
    if version == 1:
        return {"format": FORMAT, "version": 1, "hand": "cyj_hand0",
                "channels": channel_records(), "events": [], "meta": {}}
    return {"format": FORMAT, "version": 2, "hand": "cyj_hand0", "channels": channel_records(),
            "events": [], "duration": 1.0, "sma_pwm_period": 0.255,
            "initial": {"motor_position": {"index_flex_proximal": 0.001}},
            "makespan": {"duration": 1.0, "lower_bound": 1.0, "ratio": 1.0,
                         "phase_lower_bound": 1.0, "phase_ratio": 1.0},
            "timing": {"tracking_tolerance": 5e-5, "extensor_assist": True,
                       "phases": [{"phase": "close:index", "start": 0.0, "end": 1.0,
                                   "mode": "async", "clocks": [["index.motor"]]}]},
            "plan": {"q_names": ["a", "b"], "q": [[0.0, 0.0], [0.1, 0.2]],
                     "phases": ["open", "close:index"], "times": [0.0, 1.0],
                     "clocks": {"c": ["a"]}, "clock_times": {"c": [0.0, 0.5]}},
            "meta": {"description": "two samples"}}


@settings(max_examples=150, deadline=None)
@given(st.one_of(json_values, st.dictionaries(st.sampled_from(
    ["format", "version", "hand", "channels", "events", "meta", "x"]), json_values)))
def test_fuzz_any_json_value(value):
    try:
        Schedule.from_dict(value)
    except CyjplanError:
        pass


def test_the_version_2_base_reads():
    schedule = Schedule.from_dict(_base(2))
    assert schedule.plan.at(0.25)[0] == pytest.approx(0.05) and schedule.plan.at(0.25)[1] == 0.2
    assert schedule.initial.position("index_flex_proximal") == 0.001
    assert Schedule.from_json(schedule.to_json()).to_dict() == _base(2)


@settings(max_examples=150, deadline=None)
@given(st.lists(event_like, max_size=6), st.sampled_from((1, 2)).flatmap(
    lambda v: st.tuples(st.just(v), st.sampled_from(list(_base(v))))), json_values,
       st.booleans())
def test_fuzz_mutated_documents(events, where, value, replace):
    version, key = where
    document = copy.deepcopy(_base(version))
    document["events"] = events
    if replace:
        document[key] = value
    try:
        schedule = Schedule.from_dict(document)
    except CyjplanError:
        return
    assert Schedule.from_json(schedule.to_json()) == schedule


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=200) | st.text(max_size=200))
def test_fuzz_raw_text(text):
    try:
        Schedule.from_json(text)
    except CyjplanError:
        pass


def test_json_is_strict(small):
    text = small.to_json()
    assert "NaN" not in text and "Infinity" not in text
    assert json.loads(text)["format"] == FORMAT
