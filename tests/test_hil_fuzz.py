"""Malformed input into the simulated firmware: no crash, no hang, no stray output.

Seeded random garbage and deliberately malformed frames (valid CRC, wrong everything else)
go straight into the simulated Mega's UART; afterwards the firmware must still answer, must
not have rebooted (its uptime keeps counting), must have refused each bad frame with the
right NACK, and no output pin may have moved.
"""

import os
import random
import struct
import time

from cyjplan.hardware import Controller, MessageType, NackReason
from cyjplan.hardware.frames import FrameDecoder, cobs_encode, encode_frame, frame_body
from cyjplan.hardware.messages import HelloAck, LoadBegin, Nack
from cyjplan.hardware.pinmap import N_MOTORS, hand_pin_map, pin_map_hash

PINS, _ = hand_pin_map()
HASH = pin_map_hash(PINS)


class RawPort:
    """Write bytes to the simulator's pty and read what comes back."""

    def __init__(self, path):
        import tty

        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.fd)
        os.set_blocking(self.fd, False)
        self.decoder = FrameDecoder()
        self.beat = False  # send HEARTBEATs while waiting (once connected)

    def write(self, data, pace=2000):
        for i in range(0, len(data), pace):  # about the line rate: never far ahead of it
            os.write(self.fd, data[i:i + pace])
            time.sleep(len(data[i:i + pace]) / 11000)

    def frames(self, wait=0.3, patience=0.0):
        """Frames received within ``wait`` [s].

        With ``patience`` [s]: if none has come by then, wait for the first up to ``patience``
        (a loaded machine slows simavr), and for ``wait`` more after a late first one.
        """
        out, start = [], time.monotonic()
        deadline = start + wait
        next_beat = start
        while True:
            now = time.monotonic()
            if now >= deadline and (out or now >= start + patience):
                return out
            if self.beat and now >= next_beat:
                os.write(self.fd, encode_frame(MessageType.HEARTBEAT, 0))
                next_beat += 0.05
            try:
                data = os.read(self.fd, 4096)
            except BlockingIOError:
                time.sleep(0.01)
                continue
            new = list(self.decoder.feed(data))
            if new and not out and now > deadline:
                deadline = now + wait
            out += new

    def close(self):
        os.close(self.fd)


def _hello(port, seq=0):
    port.write(b"\x00" + encode_frame(MessageType.HELLO, seq, struct.pack("<BIH", 1, HASH, 0)))
    port.beat = True
    acks = [f for f in port.frames() if f.type == MessageType.HELLO_ACK]
    assert acks, "no HELLO_ACK: the firmware hangs or crashed"
    return HelloAck.unpack(acks[-1].payload)


def _nacks(frames):
    return [Nack.unpack(f.payload) for f in frames if f.type == MessageType.NACK]


def test_random_bytes_change_nothing(mega):
    rng = random.Random(2024)
    port = RawPort(mega.port)
    before = _hello(port)
    garbage = bytes(rng.randrange(256) for _ in range(16000))
    port.write(garbage)
    answers = port.frames(1.0)
    after = _hello(port, seq=7)
    port.close()
    assert after.uptime > before.uptime + 1000  # no reboot: the clock kept counting
    assert after.reset_cause == before.reset_cause
    assert all(f.type in (MessageType.NACK, MessageType.ACK, MessageType.STATUS,
                          MessageType.HELLO_ACK) for f in answers)
    assert any(n.reason == NackReason.BAD_FRAME for n in _nacks(answers))
    log = mega.log()
    assert not log.changes, f"outputs moved: {log.changes[:5]}"
    assert not log.crashed()


def _malformed_frames(rng):
    """Frames with a valid CRC and something else wrong, with the NACK each must get."""
    begin = LoadBegin(1, 2, 255, False, 0, (0,) * N_MOTORS).pack()
    cases = []
    for type_, size in [(0x01, 7), (0x03, 43), (0x05, 0), (0x07, 0), (0x08, 30)]:
        for wrong in {0, 1, size - 1, size + 1, rng.randrange(60, 190)} - {size}:
            if wrong >= 0:
                cases.append((type_, 1, bytes(rng.randrange(256) for _ in range(wrong)),
                              NackReason.BAD_LENGTH))
    for type_ in (0x00, 0x09, 0x42, 0x81, 0x84, 0xFF):
        cases.append((type_, 1, b"", NackReason.UNKNOWN_TYPE))
    cases += [
        (0x07, 9, b"", NackReason.BAD_SEQ),
        (0x05, 1, b"", NackReason.BAD_STATE),  # START with nothing loaded
        (0x04, 1, struct.pack("<I", 0) + b"\x00\x20", NackReason.BAD_STATE),
        (0x03, 1, begin[:8] + struct.pack("<H", 5) + begin[10:], NackReason.BAD_PARAMS),
        (0x03, 1, begin[:10] + b"\x02" + begin[11:], NackReason.BAD_PARAMS),
        (0x03, 1, struct.pack("<II", 5, 1) + begin[8:], NackReason.BAD_PARAMS),
    ]
    return cases, begin


def test_malformed_frames_are_refused_one_by_one(mega):
    rng = random.Random(7)
    port = RawPort(mega.port)
    _hello(port, seq=0)
    cases, begin = _malformed_frames(rng)
    heartbeat = encode_frame(MessageType.HEARTBEAT, 0)
    for type_, seq, payload, reason in cases:
        port.write(heartbeat + encode_frame(type_, seq, payload))
        nacks = _nacks(port.frames(0.08, patience=2.0))
        assert [n.reason for n in nacks] == [reason], (type_, seq, payload.hex(), nacks)
    # a stream announced, then chunks with bad events: each refused, nothing stored
    port.write(heartbeat + encode_frame(0x03, 1, begin))
    assert [f.type for f in port.frames(0.08)] == [MessageType.ACK]
    for data in (b"\x00\x3f",  # channel 31 (an SMA) told FWD
                 b"\x00\x60\x07",  # ON on a motor
                 b"\x00\x6f\x00",  # ON with duty 0
                 b"\x80\x80\x80\x00\x00",  # a 4-byte dt
                 b"\x00"):  # no op byte
        port.write(heartbeat + encode_frame(0x04, 2, struct.pack("<I", 0) + data))
        nacks = _nacks(port.frames(0.08))
        assert [n.reason for n in nacks] in ([NackReason.BAD_EVENTS],
                                             [NackReason.STREAM_OVERRUN]), (data.hex(), nacks)
    # broken COBS and an overlong frame
    body = frame_body(0x07, 2)
    port.write(heartbeat + b"\x09" + body + b"\x00")
    port.write(heartbeat + b"\x01" * 400 + b"\x00")
    nacks = _nacks(port.frames(0.15))
    assert [n.reason for n in nacks] == [NackReason.BAD_FRAME] * 2
    port.close()
    log = mega.log()
    assert not log.changes and not log.crashed()


def test_fuzzed_frames_after_a_handshake_cause_no_output(mega):
    """Random frames with valid CRCs (random types, sequence numbers and payloads) while
    connected: the firmware answers, never moves an output, never reboots."""
    rng = random.Random(99)
    port = RawPort(mega.port)
    before = _hello(port, seq=0)
    frames = bytearray()
    for _ in range(600):
        type_ = rng.choice([0x02, 0x03, 0x04, 0x05, 0x07, 0x08, rng.randrange(256)])
        payload = bytes(rng.randrange(256) for _ in range(rng.randrange(0, 60)))
        frames += encode_frame(type_, rng.randrange(256), payload)
        if rng.random() < 0.2:  # and some broken ones in between
            frames += cobs_encode(bytes(rng.randrange(256) for _ in range(20))) + b"\x00"
    port.write(bytes(frames))
    port.frames(0.5)
    with Controller.open(mega.port, HASH) as controller:
        after = controller.hello()
    port.close()
    assert after.uptime > before.uptime and after.reset_cause == before.reset_cause
    log = mega.log()
    assert not log.changes, f"outputs moved: {log.changes[:5]}"
    assert not log.crashed()
