import copy
import csv
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan import CyjplanError, Schedule, ScheduleFormatError, Trajectory
from cyjplan.schedule import FORMAT, PIN_MAP, Event, ScheduleChannel, channel_records
from cyjplan.schedule.pins import RESERVED_PINS, SMA_PINS


@pytest.fixture(scope="module")
def small(hand):
    """A short compiled schedule: the index finger flexes a little, then holds."""
    from cyjplan import compile_schedule

    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = np.radians(20.0)
    tr = Trajectory.from_waypoints(hand, [hand.neutral(), q, q], [0.0, 1.0, 1.5],
                                   ["open", "close", "hold"])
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
    assert list(document) == ["format", "version", "hand", "channels", "events", "meta"]
    assert document["format"] == FORMAT and document["version"] == 1
    assert document["hand"] == "cyj_hand0"
    times = [e["t"] for e in document["events"]]
    assert times == sorted(times)
    assert all(set(e) == ({"t", "channel", "action", "duty"} if e["action"] == "on"
                          else {"t", "channel", "action"}) for e in document["events"])
    assert all(abs(t * 1000 - round(t * 1000)) < 1e-9 for t in times)
    meta = document["meta"]
    assert meta["duration"] == pytest.approx(max(times))
    assert set(meta["initial"]["motor_position"]) == {n for n in PIN_MAP if "_flex_" in n}
    assert meta["makespan"]["ratio"] >= 1.0 - 1e-3  # knots are rounded to the ms


def test_round_trip_through_a_file(small, tmp_path):
    path = small.save(tmp_path / "s.json")
    loaded = Schedule.load(path)
    assert loaded == small
    assert loaded.to_json() == small.to_json()
    assert Schedule.from_json(small.to_json(indent=2)) == small
    assert loaded.events == small.events and loaded.channels == small.channels


def test_schedule_is_immutable(small):
    with pytest.raises(TypeError):
        small.meta["duration"] = 1.0  # type: ignore[index]
    with pytest.raises(AttributeError):
        small.events = ()  # type: ignore[misc]
    document = small.to_dict()
    document["meta"]["duration"] = -1.0
    assert small.duration > 0.0


def test_planned_q_and_target(small):
    assert np.allclose(small.target, np.array(small.meta["plan"]["q"][-1]))
    assert np.allclose(small.planned_q(0.0), small.meta["plan"]["q"][0])
    assert np.allclose(small.planned_q(small.duration), small.target)


def test_csv_export(small, tmp_path, hand):
    path = small.to_csv(tmp_path / "s.csv")
    rows = list(csv.reader(path.open()))
    assert rows[0] == ["t", "channel", "kind", "action", "duty"]
    assert len(rows) == len(small.events) + 1
    first = small.events[0]
    assert rows[1][1] == first.channel and float(rows[1][0]) == pytest.approx(first.t)


@pytest.mark.parametrize("mutate, where", [
    (lambda d: d.update(format="other"), "format"),
    (lambda d: d.update(version=2), "version"),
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


def _base():
    return {"format": FORMAT, "version": 1, "hand": "cyj_hand0",
            "channels": channel_records(), "events": [], "meta": {}}


@settings(max_examples=150, deadline=None)
@given(st.one_of(json_values, st.dictionaries(st.sampled_from(
    ["format", "version", "hand", "channels", "events", "meta", "x"]), json_values)))
def test_fuzz_any_json_value(value):
    try:
        Schedule.from_dict(value)
    except CyjplanError:
        pass


@settings(max_examples=150, deadline=None)
@given(st.lists(event_like, max_size=6), st.sampled_from(list(_base())), json_values,
       st.booleans())
def test_fuzz_mutated_documents(events, key, value, replace):
    document = copy.deepcopy(_base())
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
