"""The host's link rules (docs/protocol.md, 7.2) against a scripted device, no simulator."""

import time

import pytest
from link_helpers import ScriptedPort

from cyjplan.exceptions import DeviceRefused, LinkError
from cyjplan.hardware.frames import encode_frame
from cyjplan.hardware.link import Link
from cyjplan.hardware.messages import (
    BriefStatus,
    DeviceState,
    Flag,
    MessageType,
    Nack,
    NackReason,
    Outcome,
)


def ack(frame):
    status = BriefStatus(frame.type, DeviceState.IDLE, Outcome.NONE, Flag(0), 4096, 0, 0, 0)
    return encode_frame(MessageType.ACK, frame.seq, status.pack())


def nack(frame, reason, detail=0, seq=None, type_=None):
    payload = Nack(frame.type if type_ is None else type_, reason, detail).pack()
    return encode_frame(MessageType.NACK, frame.seq if seq is None else seq, payload)


def make_link(script, **options):
    options.setdefault("heartbeat_period", 0)
    options.setdefault("extra_timeout", 0.02)
    port = ScriptedPort(script)
    return Link(port, **options), port


def test_an_acknowledged_request_advances_the_sequence():
    link, port = make_link(lambda f, n: [ack(f)])
    with link:
        for seq in range(3):
            frame, attempts = link.request(MessageType.QUERY)
            assert (frame.seq, attempts) == (seq, 1)
    assert link.seq == 3 and link.stats.retransmits == 0 and port.closed


def test_a_lost_frame_is_retransmitted_identically():
    link, port = make_link(lambda f, n: [] if n == 1 else [ack(f)])
    with link:
        frame, attempts = link.request(MessageType.START)
    assert attempts == 2 and link.stats.retransmits == 1 and link.stats.timeouts == 1
    assert port.seen[(MessageType.START, 0)] == 2  # same type and seq both times
    assert link.seq == 1


def test_bad_frame_nack_triggers_an_immediate_retransmission():
    link, _ = make_link(lambda f, n: [nack(f, NackReason.BAD_FRAME, seq=0, type_=0)]
                        if n == 1 else [ack(f)], extra_timeout=5.0)
    started = time.monotonic()
    with link:
        _, attempts = link.request(MessageType.QUERY)
    assert attempts == 2 and link.stats.bad_frame_nacks == 1
    assert time.monotonic() - started < 1.0  # did not wait for the 5 s timeout


def test_stale_answers_are_ignored():
    def script(frame, n):
        wrong_seq = encode_frame(MessageType.ACK, (frame.seq + 7) & 0xFF, BriefStatus(
            frame.type, DeviceState.IDLE, Outcome.NONE, Flag(0), 0, 0, 0, 0).pack())
        wrong_type = encode_frame(MessageType.ACK, frame.seq, BriefStatus(
            MessageType.START, DeviceState.IDLE, Outcome.NONE, Flag(0), 0, 0, 0, 0).pack())
        return [wrong_seq, wrong_type, b"\x05garbage\x00", ack(frame)]

    link, _ = make_link(script)
    with link:
        frame, attempts = link.request(MessageType.QUERY)
    assert attempts == 1 and BriefStatus.unpack(frame.payload).acked_type == MessageType.QUERY
    assert link.stats.stale == 2 and link.stats.rx_errors == 1


def test_a_refusal_raises_with_its_reason_and_frees_the_sequence_number():
    link, _ = make_link(lambda f, n: [nack(f, NackReason.BUFFER_FULL, 12)])
    with link, pytest.raises(DeviceRefused) as refused:
        link.request(MessageType.LOAD, b"\x00" * 6)
    assert refused.value.reason == "BUFFER_FULL" and refused.value.detail == 12
    assert link.seq == 0  # a NACK had no effect: the same seq is used again


def test_silence_raises_link_error_after_every_attempt():
    link, port = make_link(lambda f, n: [], max_attempts=3, extra_timeout=0.005)
    with link, pytest.raises(LinkError, match="3 transmissions"):
        link.request(MessageType.QUERY)
    assert port.seen[(MessageType.QUERY, 0)] == 3


def test_heartbeats_run_on_their_own_clock():
    link, port = make_link(lambda f, n: [], heartbeat_period=0.01)
    with link:
        link.heartbeats(True)
        time.sleep(0.3)
        link.heartbeats(False)
        count = port.heartbeats
        time.sleep(0.1)
    assert 10 <= count <= 40 and port.heartbeats <= count + 1
    assert link.stats.max_heartbeat_gap < 0.2
