"""Frames of the serial protocol: COBS framing and CRC-16/CCITT-FALSE (docs/protocol.md, 2).

A frame on the wire is ``COBS(body) 0x00`` with ``body = type | seq | payload | crc16`` (CRC
low byte first). :func:`encode_frame` builds one, :func:`decode_frame` checks and parses one,
and :class:`FrameDecoder` cuts a byte stream into frames, never raising on garbage.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import NamedTuple

from ..exceptions import InvalidInput

MAX_PAYLOAD = 200
MIN_BODY = 4
MAX_BODY = MAX_PAYLOAD + 4
MAX_ENCODED = MAX_BODY + 2  # COBS of the largest body, without the delimiter
DELIMITER = 0


def _crc_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
        table.append(crc & 0xFFFF)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc16(data: bytes | bytearray | memoryview) -> int:
    """CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final XOR.

    ``crc16(b"123456789") == 0x29B1``.
    """
    crc = 0xFFFF
    for byte in bytes(data):
        crc = ((crc << 8) & 0xFFFF) ^ _CRC_TABLE[(crc >> 8) ^ byte]
    return crc


def cobs_encode(data: bytes | bytearray) -> bytes:
    """Consistent Overhead Byte Stuffing: ``data`` without zero bytes (no delimiter added).

    Canonical form: a block of 254 non-zero bytes takes code 0xFF and no implied zero, and the
    encoding always ends with the block after the last (implied) zero.
    """
    out = bytearray([0])
    code_at, code = 0, 1
    for byte in bytes(data):
        if byte:
            out.append(byte)
            code += 1
        if not byte or code == 0xFF:
            out[code_at] = code
            code_at, code = len(out), 1
            out.append(0)
    out[code_at] = code
    return bytes(out)


def cobs_decode(data: bytes | bytearray) -> bytes:
    """Invert :func:`cobs_encode`.

    Raises:
        InvalidInput: A zero byte inside the data, or a code pointing past its end.
    """
    data = bytes(data)
    out = bytearray()
    index = 0
    while index < len(data):
        code = data[index]
        if code == 0:
            raise InvalidInput(f"COBS: zero byte at {index}")
        end = index + code
        if end > len(data):
            raise InvalidInput(f"COBS: block at {index} of length {code - 1} runs past the end")
        out += data[index + 1:end]
        index = end
        if code != 0xFF and index < len(data):
            out.append(0)
    return bytes(out)


class Frame(NamedTuple):
    """A checked frame.

    Attributes:
        type: Message type (``cyjplan.hardware.messages.MessageType``).
        seq: Sequence number, 0..255.
        payload: The payload bytes.
    """

    type: int
    seq: int
    payload: bytes


def frame_body(type_: int, seq: int, payload: bytes = b"") -> bytes:
    """``type | seq | payload | crc16`` (the body before COBS)."""
    if not (0 <= type_ <= 0xFF and 0 <= seq <= 0xFF):
        raise InvalidInput(f"frame type {type_} and seq {seq} must be bytes (0..255)")
    if len(payload) > MAX_PAYLOAD:
        raise InvalidInput(f"payload of {len(payload)} bytes exceeds {MAX_PAYLOAD}")
    head = bytes((type_, seq)) + bytes(payload)
    return head + crc16(head).to_bytes(2, "little")


def encode_frame(type_: int, seq: int, payload: bytes = b"") -> bytes:
    """A frame ready for the wire: ``COBS(body) 0x00``."""
    return cobs_encode(frame_body(type_, seq, payload)) + b"\x00"


def decode_body(body: bytes) -> Frame:
    """Check a decoded body's length and CRC.

    Raises:
        InvalidInput: Too short, too long, or a wrong CRC.
    """
    if not MIN_BODY <= len(body) <= MAX_BODY:
        raise InvalidInput(f"frame body of {len(body)} bytes is outside {MIN_BODY}..{MAX_BODY}")
    crc = int.from_bytes(body[-2:], "little")
    if crc16(body[:-2]) != crc:
        raise InvalidInput(f"frame CRC {crc:#06x} != computed {crc16(body[:-2]):#06x}")
    return Frame(body[0], body[1], bytes(body[2:-2]))


def decode_frame(encoded: bytes) -> Frame:
    """Decode one frame (its COBS bytes, with or without the trailing 0x00).

    Raises:
        InvalidInput: Bad COBS, bad length or bad CRC.
    """
    encoded = bytes(encoded)
    if encoded.endswith(b"\x00"):
        encoded = encoded[:-1]
    if len(encoded) > MAX_ENCODED:
        raise InvalidInput(f"encoded frame of {len(encoded)} bytes exceeds {MAX_ENCODED}")
    return decode_body(cobs_decode(encoded))


class FrameDecoder:
    """Cut a byte stream into frames: feed bytes, get the good frames, count the bad ones.

    Never raises on input: a malformed frame (bad COBS, length or CRC, or longer than
    :data:`MAX_ENCODED`) increments :attr:`errors` and is skipped, as on the device.
    """

    def __init__(self) -> None:
        self._buffer = bytearray()
        self._overlong = False
        self.errors = 0
        self.frames = 0

    def feed(self, data: bytes | bytearray) -> Iterator[Frame]:
        """Yield every frame completed by ``data``."""
        for byte in bytes(data):
            if byte != DELIMITER:
                if len(self._buffer) < MAX_ENCODED:
                    self._buffer.append(byte)
                else:
                    self._overlong = True
                continue
            encoded, overlong = bytes(self._buffer), self._overlong
            self._buffer.clear()
            self._overlong = False
            if overlong:
                self.errors += 1
                continue
            if not encoded:
                continue
            try:
                frame = decode_frame(encoded)
            except InvalidInput:
                self.errors += 1
                continue
            self.frames += 1
            yield frame
