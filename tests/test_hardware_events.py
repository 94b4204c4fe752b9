"""The device event stream: encoding, chunking, conversion from the schedule JSON."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cyjplan.exceptions import InvalidInput, UnknownName
from cyjplan.hardware.events import (
    MAX_DT,
    Action,
    Event,
    decode_events,
    duty_byte,
    encode_events,
    events_from_document,
)
from cyjplan.hardware.pinmap import hand_pin_map


@st.composite
def event_lists(draw, max_size=60):
    n = draw(st.integers(0, max_size))
    time, events = 0, []
    for _ in range(n):
        time += draw(st.one_of(st.integers(0, 200), st.integers(0, MAX_DT)))
        channel = draw(st.integers(0, 31))
        if channel < 15:
            events.append(Event(time, channel, draw(st.sampled_from(
                [Action.OFF, Action.FWD, Action.REV]))))
        elif draw(st.booleans()):
            events.append(Event(time, channel, Action.ON, draw(st.integers(1, 255))))
        else:
            events.append(Event(time, channel, Action.OFF))
    return events


@given(event_lists())
def test_stream_round_trip(events):
    stream = encode_events(events)
    assert decode_events(stream.data) == events
    assert len(stream.boundaries) == len(events) + 1
    starts, ends = stream.boundaries[:-1], stream.boundaries[1:]
    assert all(2 <= b - a <= 5 for a, b in zip(starts, ends, strict=True))


@given(event_lists(), st.integers(5, 200))
def test_chunks_hold_whole_events_and_cover_the_stream(events, size):
    stream = encode_events(events)
    chunks = list(stream.chunks(0, size))
    assert b"".join(data for _, data in chunks) == stream.data
    for offset, data in chunks:
        assert offset in stream.boundaries and offset + len(data) in stream.boundaries
        assert len(data) <= size


def test_typical_events_are_compact():
    events = [Event(i * 37, i % 15, Action.FWD) for i in range(100)]
    assert len(encode_events(events).data) == 200


def test_encoding_rejects_what_the_device_would():
    with pytest.raises(InvalidInput):
        encode_events([Event(0, 15, Action.FWD)])  # FWD on an SMA
    with pytest.raises(InvalidInput):
        encode_events([Event(0, 0, Action.ON, 10)])  # ON on a motor
    with pytest.raises(InvalidInput):
        encode_events([Event(MAX_DT + 1, 0, Action.OFF)])
    with pytest.raises(InvalidInput):
        encode_events([Event(5, 0, Action.OFF), Event(4, 0, Action.OFF)])
    with pytest.raises(InvalidInput):
        decode_events(b"\x80\x80\x80\x01\x00")  # a 4-byte dt


def test_duty_bytes():
    assert duty_byte(1.0) == 255 and duty_byte(0.0) == 0 and duty_byte(1e-6) == 1
    assert duty_byte(0.5) == 128
    with pytest.raises(InvalidInput):
        duty_byte(1.5)


def _document(events):
    from cyjplan.schedule.pins import channel_records

    return {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
            "channels": channel_records(), "events": events, "meta": {}}


def test_json_events_become_device_events():
    pins, _ = hand_pin_map()
    document = _document([
        {"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
        {"t": 0.0004, "channel": "index_ext_middle", "action": "on", "duty": 0.25},
        {"t": 1.2345, "channel": "index_flex_middle", "action": "stop"},
        {"t": 1.5, "channel": "index_ext_middle", "action": "on", "duty": 0.0},
        {"t": 2.0, "channel": "thumb_flex_distal", "action": "rev"},
    ])
    events = events_from_document(document, pins)
    names = [pins[e.channel].name for e in events]
    assert names == ["index_flex_middle", "index_ext_middle", "index_flex_middle",
                     "index_ext_middle", "thumb_flex_distal"]
    assert [e.time for e in events] == [0, 0, 1234, 1500, 2000]
    assert [e.action for e in events] == [Action.FWD, Action.ON, Action.OFF, Action.OFF,
                                          Action.REV]
    assert events[1].duty == 64


def test_json_errors_name_the_problem():
    pins, _ = hand_pin_map()
    with pytest.raises(UnknownName, match="index_flex_middle"):
        events_from_document(_document([{"t": 0, "channel": "nope", "action": "fwd"}]), pins)
    with pytest.raises(InvalidInput, match="valid: on, off"):
        events_from_document(
            _document([{"t": 0, "channel": "index_ext_middle", "action": "fwd"}]), pins)
    with pytest.raises(InvalidInput, match="sorted"):
        events_from_document(_document([
            {"t": 1, "channel": "index_flex_middle", "action": "fwd"},
            {"t": 0.5, "channel": "index_flex_middle", "action": "stop"}]), pins)
