"""The hand's controller: serial protocol, firmware build, simulated Mega, ``send``.

``cyjplan.hardware.send(schedule, port)`` validates a schedule and runs it on the Arduino Mega
2560 that drives the hand (docs/protocol.md). pyserial is imported only when a port is
opened (the ``hardware`` extra).
"""

from .controller import Controller, open_port
from .events import Action, Event, EventStream, decode_events, encode_events
from .firmware import build as build_firmware
from .frames import Frame, FrameDecoder, cobs_decode, cobs_encode, crc16, decode_frame, encode_frame
from .limits import DeviceLimits, device_limits
from .link import Link, LinkStats
from .messages import DeviceState, Flag, MessageType, NackReason, Outcome, Telemetry
from .pinmap import ChannelPins, hand_pin_map, pin_map_hash
from .sender import Progress, SendResult, prepare, send
from .simulator import PinLog, SimulatedMega, expected_pin_changes

__all__ = [
    "Action",
    "ChannelPins",
    "Controller",
    "DeviceLimits",
    "DeviceState",
    "Event",
    "EventStream",
    "Flag",
    "Frame",
    "FrameDecoder",
    "Link",
    "LinkStats",
    "MessageType",
    "NackReason",
    "Outcome",
    "PinLog",
    "Progress",
    "SendResult",
    "SimulatedMega",
    "Telemetry",
    "build_firmware",
    "cobs_decode",
    "cobs_encode",
    "crc16",
    "decode_events",
    "decode_frame",
    "device_limits",
    "encode_events",
    "encode_frame",
    "expected_pin_changes",
    "hand_pin_map",
    "open_port",
    "pin_map_hash",
    "prepare",
    "send",
]
