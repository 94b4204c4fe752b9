"""Frame codec: CRC-16/CCITT-FALSE, COBS, frames; property-based (hypothesis)."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan.exceptions import InvalidInput
from cyjplan.hardware.frames import (
    MAX_ENCODED,
    MAX_PAYLOAD,
    FrameDecoder,
    cobs_decode,
    cobs_encode,
    crc16,
    decode_frame,
    encode_frame,
    frame_body,
)

payloads = st.binary(max_size=MAX_PAYLOAD)
bytes_ = st.integers(0, 255)


def test_crc_check_value_of_ccitt_false():
    assert crc16(b"123456789") == 0x29B1
    assert crc16(b"") == 0xFFFF


def test_crc_matches_a_bitwise_reference():
    def reference(data):
        crc = 0xFFFF
        for byte in data:
            crc ^= byte << 8
            for _ in range(8):
                crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
        return crc

    for data in (b"\x00", b"\xff" * 7, bytes(range(256))):
        assert crc16(data) == reference(data)


@pytest.mark.parametrize(("data", "encoded"), [
    (b"", b"\x01"),
    (b"\x00", b"\x01\x01"),
    (b"\x00\x00", b"\x01\x01\x01"),
    (b"\x11\x22\x00\x33", b"\x03\x11\x22\x02\x33"),
    (b"\x11\x22\x33\x44", b"\x05\x11\x22\x33\x44"),
    (b"\x11\x00\x00\x00", b"\x02\x11\x01\x01\x01"),
    (bytes(range(1, 255)), b"\xff" + bytes(range(1, 255)) + b"\x01"),
    (bytes(range(1, 256)), b"\xff" + bytes(range(1, 255)) + b"\x02\xff"),
])
def test_cobs_known_vectors(data, encoded):
    """The vectors of Cheshire and Baker's paper (and Wikipedia's list)."""
    assert cobs_encode(data) == encoded
    assert cobs_decode(encoded) == data


@given(st.binary(max_size=1200))
def test_cobs_round_trip_without_zeros(data):
    encoded = cobs_encode(data)
    assert 0 not in encoded
    assert len(encoded) <= len(data) + 1 + len(data) // 254
    assert cobs_decode(encoded) == data


@given(st.integers(0, 255), st.integers(0, 255), payloads)
def test_frame_round_trip(type_, seq, payload):
    wire = encode_frame(type_, seq, payload)
    assert wire.endswith(b"\x00") and 0 not in wire[:-1]
    assert len(wire) - 1 <= MAX_ENCODED
    frame = decode_frame(wire)
    assert (frame.type, frame.seq, frame.payload) == (type_, seq, payload)


@given(st.integers(0, 255), st.integers(0, 255), payloads, st.data())
def test_any_corrupted_byte_is_rejected(type_, seq, payload, data):
    """Every error burst of up to 16 bits (here: one byte changed) fails the CRC."""
    body = bytearray(frame_body(type_, seq, payload))
    index = data.draw(st.integers(0, len(body) - 1))
    body[index] ^= data.draw(st.integers(1, 255))
    with pytest.raises(InvalidInput):
        decode_frame(cobs_encode(bytes(body)))


@given(st.integers(0, 255), st.integers(0, 255), payloads, st.data())
def test_a_dropped_byte_is_rejected(type_, seq, payload, data):
    wire = bytearray(encode_frame(type_, seq, payload)[:-1])
    del wire[data.draw(st.integers(0, len(wire) - 1))]
    frames = list(FrameDecoder().feed(bytes(wire) + b"\x00"))
    assert all((f.type, f.seq, f.payload) != (type_, seq, payload) for f in frames)


@given(st.lists(st.tuples(st.integers(0, 255), st.integers(0, 255), payloads), max_size=8))
def test_decoder_splits_a_stream_into_its_frames(frames):
    decoder = FrameDecoder()
    stream = b"".join(encode_frame(*f) for f in frames)
    got = []
    for i in range(0, len(stream), 7):  # arbitrary read sizes
        got += list(decoder.feed(stream[i:i + 7]))
    assert [(f.type, f.seq, f.payload) for f in got] == frames
    assert decoder.errors == 0


@settings(max_examples=300)
@given(st.binary(max_size=3000))
def test_decoder_never_raises_on_random_bytes(data):
    decoder = FrameDecoder()
    frames = list(decoder.feed(data))
    for frame in frames:  # whatever it accepts is a well-formed frame
        assert len(frame.payload) <= MAX_PAYLOAD
    # and it resynchronises: a good frame after the garbage comes through
    good = list(decoder.feed(b"\x00" + encode_frame(0x07, 42)))
    assert [(f.type, f.seq) for f in good] == [(0x07, 42)]


def test_decoder_drops_overlong_frames():
    decoder = FrameDecoder()
    assert list(decoder.feed(b"\x01" * (MAX_ENCODED + 10) + b"\x00")) == []
    assert decoder.errors == 1


def test_frame_rejects_bad_arguments():
    with pytest.raises(InvalidInput):
        encode_frame(256, 0)
    with pytest.raises(InvalidInput):
        encode_frame(1, 0, bytes(MAX_PAYLOAD + 1))
    with pytest.raises(InvalidInput):
        decode_frame(b"\x02\x01\x00")  # too short


def test_protocol_doc_example():
    """docs/protocol.md, section 10 shows exactly these bytes."""
    from pathlib import Path

    body = frame_body(0x01, 0, bytes.fromhex("01785634126400"))
    wire = encode_frame(0x01, 0, bytes.fromhex("01785634126400"))
    doc = (Path(__file__).resolve().parents[1] / "docs" / "protocol.md").read_text()
    assert "HELLO body    " + body.hex(" ") in doc
    assert "on the wire   " + wire.hex(" ") in doc
