"""Message types and payload layouts of the serial protocol (docs/protocol.md, 3-5).

Every payload is a small immutable dataclass with ``pack() -> bytes`` and
``unpack(bytes) -> instance``; multi-byte fields are little-endian.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass, fields
from enum import IntEnum, IntFlag
from typing import Any, ClassVar, Self

from ..exceptions import InvalidInput
from .pinmap import N_CHANNELS, N_MOTORS, N_SMA

PROTOCOL_VERSION = 1


class MessageType(IntEnum):
    """Frame types: host -> device below 0x80, device -> host from 0x81."""

    HELLO = 0x01
    HEARTBEAT = 0x02
    LOAD_BEGIN = 0x03
    LOAD = 0x04
    START = 0x05
    STOP = 0x06
    QUERY = 0x07
    SET_POSITIONS = 0x08
    HELLO_ACK = 0x81
    ACK = 0x82
    NACK = 0x83
    STATUS = 0x84


class NackReason(IntEnum):
    """Why the device refused a frame (a NACK means the frame had no effect)."""

    BAD_FRAME = 1
    UNKNOWN_TYPE = 2
    BAD_LENGTH = 3
    NOT_CONNECTED = 4
    BAD_SEQ = 5
    BAD_STATE = 6
    BAD_OFFSET = 7
    BUFFER_FULL = 8
    BAD_EVENTS = 9
    BAD_PARAMS = 10
    POSITION_MISMATCH = 11
    STREAM_OVERRUN = 12


class DeviceState(IntEnum):
    """The device's state machine (docs/protocol.md, 6.1)."""

    DISCONNECTED = 0
    IDLE = 1
    LOADING = 2
    RUNNING = 3


class Outcome(IntEnum):
    """How the last schedule went."""

    NONE = 0
    RUNNING = 1
    COMPLETED = 2
    STOPPED = 3
    WATCHDOG = 4
    UNDERRUN = 5
    FAULT = 6


class Flag(IntFlag):
    """Latched device flags (cleared by HELLO and LOAD_BEGIN)."""

    MOTOR_LIMIT = 1 << 0
    SMA_LOCKOUT = 1 << 1
    RX_OVERFLOW = 1 << 2
    FRAME_ERROR = 1 << 3
    WATCHDOG = 1 << 4
    REFUSED_EVENT = 1 << 5
    MOTOR_RUN = 1 << 6
    MOTOR_ADVANCE = 1 << 7
    SMA_BUDGET = 1 << 8


FAULT_FLAGS = Flag.MOTOR_RUN | Flag.MOTOR_ADVANCE | Flag.SMA_BUDGET
"""The flags of the firmware's faults: each ends the run with :attr:`Outcome.FAULT`."""


class HelloResult(IntEnum):
    """HELLO_ACK's verdict on the host's HELLO."""

    OK = 0
    VERSION_MISMATCH = 1
    PIN_MAP_MISMATCH = 2


def _unpack(fmt: str, payload: bytes, name: str) -> tuple:
    size = struct.calcsize(fmt)
    if len(payload) != size:
        raise InvalidInput(f"{name} payload has {len(payload)} bytes, expected {size}")
    return struct.unpack(fmt, payload)


class _FlatPayload:
    """A fixed-size payload of one ``FORMAT`` field per dataclass field, in their order."""

    FORMAT: ClassVar[str]
    NAME: ClassVar[str]  # the message, for errors
    __dataclass_fields__: ClassVar[dict[str, Any]]  # set by @dataclass on each payload

    def pack(self) -> bytes:
        """The payload bytes."""
        return struct.pack(self.FORMAT, *(getattr(self, f.name) for f in fields(self)))

    @classmethod
    def unpack(cls, payload: bytes) -> Self:
        """Parse a payload."""
        return cls(*_unpack(cls.FORMAT, payload, cls.NAME))


@dataclass(frozen=True)
class Hello(_FlatPayload):
    """HELLO: the host's protocol version, pin-map hash and telemetry period [ms]."""

    version: int
    pin_map_hash: int
    telemetry_period: int = 100

    FORMAT = "<BIH"
    NAME = "HELLO"


@dataclass(frozen=True)
class HelloAck:
    """HELLO_ACK: the device's identity, capacities and limits (units as in the protocol)."""

    result: int
    version: int
    pin_map_hash: int
    n_motors: int
    n_sma: int
    buffer_capacity: int
    max_payload: int
    watchdog_timeout: int
    reset_cause: int
    uptime: int
    motor_speed: int
    travel_min: int
    travel_max: int
    sma_trip_heat: int
    sma_release_heat: int
    sma_time_constant: int
    firmware: str

    FORMAT = "<BBIBBHBHBIHhhHHH8s"

    def pack(self) -> bytes:
        """The payload bytes."""
        values = [getattr(self, name) for name in self.__dataclass_fields__]
        values[-1] = self.firmware.encode("ascii")
        return struct.pack(self.FORMAT, *values)

    @classmethod
    def unpack(cls, payload: bytes) -> HelloAck:
        """Parse a payload."""
        values = list(_unpack(cls.FORMAT, payload, "HELLO_ACK"))
        values[-1] = values[-1].rstrip(b"\x00").decode("ascii", "replace")
        return cls(*values)


@dataclass(frozen=True)
class LoadBegin:
    """LOAD_BEGIN: the stream's size, the SMA PWM period [ms] and the start positions [um]."""

    n_events: int
    n_bytes: int
    pwm_period: int
    check_positions: bool
    position_tolerance: int
    start_positions: tuple[int, ...]

    FORMAT = f"<IIHBH{N_MOTORS}h"

    def pack(self) -> bytes:
        """The payload bytes."""
        if len(self.start_positions) != N_MOTORS:
            raise InvalidInput(f"start_positions needs {N_MOTORS} values [um]")
        return struct.pack(self.FORMAT, self.n_events, self.n_bytes, self.pwm_period,
                           int(self.check_positions), self.position_tolerance,
                           *self.start_positions)

    @classmethod
    def unpack(cls, payload: bytes) -> LoadBegin:
        """Parse a payload."""
        n_events, n_bytes, period, flags, tolerance, *positions = _unpack(
            cls.FORMAT, payload, "LOAD_BEGIN")
        return cls(n_events, n_bytes, period, bool(flags & 1), tolerance, tuple(positions))


@dataclass(frozen=True)
class Load:
    """LOAD: a chunk of whole events at a stream offset."""

    offset: int
    data: bytes

    def pack(self) -> bytes:
        """The payload bytes."""
        return struct.pack("<I", self.offset) + self.data

    @classmethod
    def unpack(cls, payload: bytes) -> Load:
        """Parse a payload."""
        if len(payload) < 5:
            raise InvalidInput(f"LOAD payload has {len(payload)} bytes, expected >= 5")
        return cls(struct.unpack_from("<I", payload)[0], bytes(payload[4:]))


@dataclass(frozen=True)
class SetPositions:
    """SET_POSITIONS: replace the motors' dead-reckoned positions [um]."""

    positions: tuple[int, ...]

    FORMAT = f"<{N_MOTORS}h"

    def pack(self) -> bytes:
        """The payload bytes."""
        return struct.pack(self.FORMAT, *self.positions)

    @classmethod
    def unpack(cls, payload: bytes) -> SetPositions:
        """Parse a payload."""
        return cls(tuple(_unpack(cls.FORMAT, payload, "SET_POSITIONS")))


@dataclass(frozen=True)
class BriefStatus(_FlatPayload):
    """ACK: what was acknowledged and where the device is."""

    acked_type: int
    state: DeviceState
    outcome: Outcome
    flags: Flag
    free: int
    received: int
    executed: int
    schedule_time: int  # [ms]

    FORMAT = "<BBBHHIII"
    NAME = "ACK"

    @classmethod
    def unpack(cls, payload: bytes) -> BriefStatus:
        """Parse a payload."""
        acked, state, outcome, flags, free, received, executed, time = _unpack(
            cls.FORMAT, payload, cls.NAME)
        return cls(acked, _enum(DeviceState, state), _enum(Outcome, outcome), Flag(flags), free,
                   received, executed, time)


@dataclass(frozen=True)
class Nack(_FlatPayload):
    """NACK: the refused type, the reason and a reason-specific detail."""

    nacked_type: int
    reason: int
    detail: int

    FORMAT = "<BBH"
    NAME = "NACK"

    @property
    def reason_name(self) -> str:
        """The reason's name, or its number if unknown."""
        try:
            return NackReason(self.reason).name
        except ValueError:
            return str(self.reason)


@dataclass(frozen=True)
class Telemetry:
    """STATUS: the device's full state (units: [ms], [um], duty 0..255).

    ``channel_state`` is per channel: bits 0-1 the command (0 stop/off, 1 fwd/on, 2 rev), bit
    2 an output pin high now, bit 3 held by a limit or a lockout.
    """

    uptime: int
    schedule_time: int
    state: DeviceState
    outcome: Outcome
    flags: Flag
    executed: int
    received: int
    free: int
    frame_errors: int
    channel_state: tuple[int, ...]
    motor_position: tuple[int, ...]
    sma_duty: tuple[int, ...]
    sma_on_time: tuple[int, ...]
    sma_heat: tuple[int, ...]

    FORMAT = f"<IIBBHIIHH{N_CHANNELS}B{N_MOTORS}h{N_SMA}B{N_SMA}H{N_SMA}H"

    def pack(self) -> bytes:
        """The payload bytes."""
        return struct.pack(self.FORMAT, self.uptime, self.schedule_time, self.state,
                           self.outcome, self.flags, self.executed, self.received, self.free,
                           self.frame_errors, *self.channel_state, *self.motor_position,
                           *self.sma_duty, *self.sma_on_time, *self.sma_heat)

    @classmethod
    def unpack(cls, payload: bytes) -> Telemetry:
        """Parse a payload."""
        values = _unpack(cls.FORMAT, payload, "STATUS")
        head, rest = values[:9], values[9:]
        cuts = [N_CHANNELS, N_MOTORS, N_SMA, N_SMA, N_SMA]
        groups = []
        for size in cuts:
            groups.append(tuple(rest[:size]))
            rest = rest[size:]
        uptime, time, state, outcome, flags, executed, received, free, errors = head
        return cls(uptime, time, _enum(DeviceState, state), _enum(Outcome, outcome),
                   Flag(flags), executed, received, free, errors, *groups)


def _enum(kind, value):  # noqa: ANN001, ANN202 - an unknown value stays an int
    try:
        return kind(value)
    except ValueError:
        return value
