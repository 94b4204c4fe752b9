"""A second host, written from docs/protocol.md alone, runs a schedule on the simulated Mega.

Nothing here comes from ``cyjplan.hardware``'s protocol code: CRC, COBS, LEB128, the payload
layouts and the rules are re-implemented from the document (the worked example of its
section 10), so that the document and the firmware are checked against each other.
"""

import os
import struct
import time
import tty
import zlib

import pytest

from cyjplan.schedule.pins import PIN_MAP


def crc16(data):  # section 2: CRC-16/CCITT-FALSE
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def cobs(data):
    out, block = bytearray(), bytearray()
    for byte in data + b"\x00":
        if byte == 0 or len(block) == 254:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
            if byte != 0:
                block.append(byte)
        else:
            block.append(byte)
    return bytes(out)


def uncobs(data):
    out, i = bytearray(), 0
    while i < len(data):
        code = data[i]
        out += data[i + 1:i + code]
        i += code
        if code != 0xFF and i < len(data):
            out.append(0)
    return bytes(out)


def frame(type_, seq, payload=b""):
    body = bytes([type_, seq]) + payload
    return cobs(body + struct.pack("<H", crc16(body))) + b"\x00"


class Host:
    def __init__(self, path):
        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.fd)
        os.set_blocking(self.fd, False)
        self.buffer = bytearray()
        self.seq = 0
        self.last_beat = 0.0

    def beat(self):  # section 4.2: HEARTBEAT every 25 ms
        if time.monotonic() - self.last_beat > 0.025:
            os.write(self.fd, frame(0x02, 0))
            self.last_beat = time.monotonic()

    def answer(self, type_, seq, timeout=0.5):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.beat()
            try:
                self.buffer += os.read(self.fd, 4096)
            except BlockingIOError:
                time.sleep(0.002)
            while b"\x00" in self.buffer:
                raw, _, rest = bytes(self.buffer).partition(b"\x00")
                self.buffer = bytearray(rest)
                body = uncobs(raw) if raw else b""
                if len(body) < 4 or crc16(body[:-2]) != struct.unpack("<H", body[-2:])[0]:
                    continue
                kind, got, payload = body[0], body[1], body[2:-2]
                if got == seq and kind in (0x81, 0x82, 0x83):
                    if kind == 0x83 or kind == 0x81 or payload[0] == type_:
                        return kind, payload
        return None, b""

    def request(self, type_, payload=b""):  # section 7.2, stop and wait
        for _ in range(10):
            os.write(self.fd, frame(type_, self.seq, payload))
            kind, answer = self.answer(type_, self.seq)
            if kind == 0x82:
                self.seq = (self.seq + 1) & 0xFF
                return answer
            assert kind is None, f"NACK {answer.hex()} for type {type_:#x}"
        raise AssertionError("no answer")


def pin_map_hash():  # section 8
    pairs = bytearray()
    for pins in PIN_MAP.values():
        pairs += bytes([pins["fwd"], pins["rev"]]) if "fwd" in pins else bytes([pins["relay"],
                                                                                0xFF])
    return zlib.crc32(bytes(pairs))


def test_a_host_written_from_the_document_runs_a_schedule(mega):
    host = Host(mega.port)
    os.write(host.fd, b"\x00" + frame(0x01, 0, struct.pack("<BIH", 1, pin_map_hash(), 0)))
    kind, hello_ack = host.answer(0x01, 0)
    assert kind == 0x81 and hello_ack[0] == 0, "HELLO_ACK result OK"
    assert struct.unpack_from("<I", hello_ack, 2)[0] == pin_map_hash()
    host.seq = 1
    # section 10: motor 0 forward at 0 ms, stop at 1500 ms
    stream = bytes.fromhex("00 20 dc 0b 00")
    begin = struct.pack("<IIHBH15h", 2, len(stream), 255, 1, 500, *([0] * 15))
    assert host.request(0x03, begin)[1] == 2  # LOADING
    ack = host.request(0x04, struct.pack("<I", 0) + stream)
    assert struct.unpack_from("<I", ack, 7)[0] == 5  # received
    host.request(0x05)
    while True:
        ack = host.request(0x07)
        state, outcome = ack[1], ack[2]
        if state != 3:
            break
        time.sleep(0.1)
    executed, at = struct.unpack_from("<II", ack, 11)
    os.close(host.fd)
    assert (state, outcome, executed, at) == (1, 2, 2, 1500)  # IDLE, COMPLETED
    forward = PIN_MAP["thumb_flex_proximal"]["fwd"]
    log = mega.log()
    changes = [c for c in log.changes if c.pin == forward]
    assert [c.value for c in changes] == [1, 0]
    assert (changes[1].cycle - changes[0].cycle) / 16000 == pytest.approx(1500, abs=0.2)
