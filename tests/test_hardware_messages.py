"""Payload layouts: sizes as in docs/protocol.md, pack/unpack round trips."""

import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cyjplan.exceptions import InvalidInput
from cyjplan.hardware.messages import (
    BriefStatus,
    DeviceState,
    Flag,
    Hello,
    HelloAck,
    Load,
    LoadBegin,
    MessageType,
    Nack,
    Outcome,
    SetPositions,
    Telemetry,
)

DOC = (Path(__file__).resolve().parents[1] / "docs" / "protocol.md").read_text()
FIRMWARE = Path(__file__).resolve().parents[1] / "firmware" / "cyj_hand0"


def _doc_size(name):
    """The payload size the table of docs/protocol.md section 3 gives for a type."""
    match = re.search(rf"\| `0x[0-9a-f]+` \| {name} \|[^\n]*\| (\d+) \|", DOC)
    assert match, name
    return int(match.group(1))


@pytest.mark.parametrize(("kind", "name"), [
    (Hello, "HELLO"), (HelloAck, "HELLO_ACK"), (LoadBegin, "LOAD_BEGIN"),
    (SetPositions, "SET_POSITIONS"), (BriefStatus, "ACK"), (Nack, "NACK"),
    (Telemetry, "STATUS"),
])
def test_payload_sizes_are_the_documented_ones(kind, name):
    import struct

    assert struct.calcsize(kind.FORMAT) == _doc_size(name)


def test_message_codes_match_the_firmware():
    header = (FIRMWARE / "protocol.h").read_text()
    for member in MessageType:
        assert re.search(rf"MSG_{member.name} = 0x{member.value:02X}\b", header), member


u8, u16, u32 = st.integers(0, 255), st.integers(0, 65535), st.integers(0, 2**32 - 1)
i16 = st.integers(-32768, 32767)


@given(u8, u32, u16)
def test_hello_round_trip(version, hash_, period):
    hello = Hello(version, hash_, period)
    assert Hello.unpack(hello.pack()) == hello


@given(u32, u32, u16, st.booleans(), u16, st.lists(i16, min_size=15, max_size=15))
def test_load_begin_round_trip(n_events, n_bytes, period, check, tolerance, positions):
    begin = LoadBegin(n_events, n_bytes, period, check, tolerance, tuple(positions))
    assert LoadBegin.unpack(begin.pack()) == begin


@given(u8, st.sampled_from(DeviceState), st.sampled_from(Outcome), st.integers(0, 63), u16,
       u32, u32, u32)
def test_brief_status_round_trip(acked, state, outcome, flags, free, received, executed, t):
    status = BriefStatus(acked, state, outcome, Flag(flags), free, received, executed, t)
    assert BriefStatus.unpack(status.pack()) == status


@given(st.data())
def test_telemetry_round_trip(data):
    telemetry = Telemetry(
        data.draw(u32), data.draw(u32), data.draw(st.sampled_from(DeviceState)),
        data.draw(st.sampled_from(Outcome)), Flag(data.draw(st.integers(0, 63))),
        data.draw(u32), data.draw(u32), data.draw(u16), data.draw(u16),
        tuple(data.draw(st.lists(u8, min_size=32, max_size=32))),
        tuple(data.draw(st.lists(i16, min_size=15, max_size=15))),
        tuple(data.draw(st.lists(u8, min_size=17, max_size=17))),
        tuple(data.draw(st.lists(u16, min_size=17, max_size=17))),
        tuple(data.draw(st.lists(u16, min_size=17, max_size=17))),
    )
    assert Telemetry.unpack(telemetry.pack()) == telemetry


def test_hello_ack_and_load_round_trip():
    ack = HelloAck(0, 1, 0xDEADBEEF, 15, 17, 4096, 200, 200, 1, 1234, 1167, -100, 20100, 2028,
                   682, 6411, "cyjfw1")
    assert HelloAck.unpack(ack.pack()) == ack
    load = Load(77, b"\x00\x20")
    assert Load.unpack(load.pack()) == load


@given(st.binary(max_size=250))
def test_unpacking_garbage_raises_only_invalid_input(payload):
    for kind in (Hello, HelloAck, LoadBegin, Load, SetPositions, BriefStatus, Nack, Telemetry):
        try:
            kind.unpack(payload)
        except InvalidInput:
            pass
