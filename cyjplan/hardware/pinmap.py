"""The Arduino Mega 2560 pin map the firmware drives, its hash, and its C header.

The channel-to-pin assignment is the schedule side's (``cyjplan.schedule.pins.PIN_MAP``, in
the hand's channel order: 15 motors, then 17 SMAs). This module adds what the hardware link
needs on top: the ATmega2560 port and bit behind every Arduino pin number
(:data:`MEGA_PINS`, the Arduino core's ``variants/mega/pins_arduino.h``), the pin-map hash
that HELLO exchanges (docs/protocol.md, section 8), and ``firmware/cyj_hand0/pinmap.h``.

Pins 0 and 1 (UART0, the link to the host) and 13 (the status LED) are reserved
(:data:`~cyjplan.schedule.pins.RESERVED_PINS`, ``actuation.toml`` ``[pins.reserved]``).
"""

from __future__ import annotations

import zlib
from collections.abc import Iterable, Mapping
from typing import Any, Literal, NamedTuple

from ..exceptions import InvalidInput
from ..schedule.pins import RESERVED_PINS, channel_records

N_MOTORS = 15
N_SMA = 17
N_CHANNELS = N_MOTORS + N_SMA
NO_PIN = 0xFF

# Arduino Mega 2560 digital pin -> (port, bit): pins 0..69 (54..69 are A0..A15).
_PORTS = (
    "E0 E1 E4 E5 G5 E3 H3 H4 H5 H6 B4 B5 B6 B7 J1 J0 H1 H0 D3 D2 D1 D0 "
    "A0 A1 A2 A3 A4 A5 A6 A7 C7 C6 C5 C4 C3 C2 C1 C0 D7 G2 G1 G0 "
    "L7 L6 L5 L4 L3 L2 L1 L0 B3 B2 B1 B0 "
    "F0 F1 F2 F3 F4 F5 F6 F7 K0 K1 K2 K3 K4 K5 K6 K7"
).split()
MEGA_PINS: Mapping[int, tuple[str, int]] = {
    pin: (code[0], int(code[1])) for pin, code in enumerate(_PORTS)
}
PORT_LETTERS = "ABCDEFGHJKL"


class ChannelPins(NamedTuple):
    """The output pins of one channel.

    Attributes:
        number: Channel index on the link (0..14 motors, 15..31 SMAs).
        name: Channel name (``cyjplan.tendons.channels`` order).
        kind: ``"motor"`` or ``"sma"``.
        pins: Arduino pin numbers: ``(forward, reverse)`` for a motor, ``(relay,)`` for an SMA.
    """

    number: int
    name: str
    kind: Literal["motor", "sma"]
    pins: tuple[int, ...]


def _motor_pins(name: str, pins: Mapping[str, Any]) -> tuple[int, int]:
    if set(pins) != {"fwd", "rev"}:
        raise InvalidInput(f"motor channel {name!r}: pins {dict(pins)} must be exactly "
                           "{'fwd': pin, 'rev': pin}")
    return int(pins["fwd"]), int(pins["rev"])


def _sma_pin(name: str, pins: Mapping[str, Any]) -> int:
    if set(pins) != {"relay"}:
        raise InvalidInput(f"SMA channel {name!r}: pins {dict(pins)} must be exactly "
                           "{'relay': pin}")
    return int(pins["relay"])


def channel_pins(channels: Iterable[Mapping[str, Any]]) -> tuple[ChannelPins, ...]:
    """Check a pin map and put it in link order.

    Args:
        channels: ``{"name", "kind", "pins"}`` mappings as in the schedule JSON, motors first,
            in the hand's channel order.

    Returns:
        One :class:`ChannelPins` per channel, index = position.

    Raises:
        InvalidInput: Not 15 motors then 17 SMAs, a pin that is not a Mega pin, a reserved
            pin, or a pin used twice.
    """
    result: list[ChannelPins] = []
    used: dict[int, str] = {}
    for index, channel in enumerate(channels):
        name, kind, pins = str(channel["name"]), channel["kind"], channel["pins"]
        if kind not in ("motor", "sma"):
            raise InvalidInput(f"channel {name!r}: kind {kind!r} is neither 'motor' nor 'sma'")
        numbers = _motor_pins(name, pins) if kind == "motor" else (_sma_pin(name, pins),)
        for pin in numbers:
            if pin not in MEGA_PINS:
                raise InvalidInput(f"channel {name!r}: pin {pin} is not an Arduino Mega pin "
                                   f"(0..{max(MEGA_PINS)})")
            if pin in RESERVED_PINS:
                raise InvalidInput(f"channel {name!r}: pin {pin} is reserved for "
                                   f"{RESERVED_PINS[pin]}")
            if pin in used:
                raise InvalidInput(f"channel {name!r}: pin {pin} is already used by "
                                   f"{used[pin]!r}")
            used[pin] = name
        result.append(ChannelPins(index, name, kind, tuple(numbers)))
    kinds = [c.kind for c in result]
    if kinds != ["motor"] * N_MOTORS + ["sma"] * N_SMA:
        raise InvalidInput(
            f"the pin map must list {N_MOTORS} motors then {N_SMA} SMAs, got "
            f"{kinds.count('motor')} motors and {kinds.count('sma')} SMAs in the order {kinds}"
        )
    return tuple(result)


def hash_bytes(pins: Iterable[ChannelPins]) -> bytes:
    """The 64 bytes the pin-map hash covers: two pin numbers per channel (0xFF pads SMAs)."""
    out = bytearray()
    for channel in pins:
        out += bytes(channel.pins) if channel.kind == "motor" else bytes((channel.pins[0],
                                                                         NO_PIN))
    return bytes(out)


def pin_map_hash(pins: Iterable[ChannelPins]) -> int:
    """CRC-32 (``zlib.crc32``) of :func:`hash_bytes`: the HELLO pin-map hash."""
    return zlib.crc32(hash_bytes(pins)) & 0xFFFFFFFF


def _c_pin(pin: int) -> str:
    port, bit = MEGA_PINS[pin]
    return f"{{{pin}, CYJ_PORT_{port}, {bit}}}"


def pin_header(pins: tuple[ChannelPins, ...], source: str) -> str:
    """The text of ``firmware/cyj_hand0/pinmap.h``.

    Args:
        pins: The checked pin map (:func:`channel_pins`).
        source: Where the pin map came from, for the header's comment.
    """
    lines = [
        "/* Generated by `python -m cyjplan.hardware.generate` from " + source + ".",
        " * Do not edit: regenerate. `--check` proves this file is up to date. */",
        "#ifndef CYJ_PINMAP_H",
        "#define CYJ_PINMAP_H",
        "",
        '#include "pins.h"',
        "",
        f"#define CYJ_N_MOTORS {N_MOTORS}",
        f"#define CYJ_N_SMA {N_SMA}",
        f"#define CYJ_N_CHANNELS {N_CHANNELS}",
        f"#define CYJ_PIN_MAP_HASH 0x{pin_map_hash(pins):08X}UL",
        "",
        "/* {Arduino pin, port, bit}: forward, reverse */",
        "#define CYJ_MOTOR_PINS { \\",
    ]
    for channel in pins[:N_MOTORS]:
        forward, reverse = channel.pins
        lines.append(f"    {{{_c_pin(forward)}, {_c_pin(reverse)}}}, "
                     f"/* {channel.number:2d} {channel.name} */ \\")
    lines += ["}", "", "/* {Arduino pin, port, bit}: relay */", "#define CYJ_SMA_PINS { \\"]
    for channel in pins[N_MOTORS:]:
        lines.append(f"    {_c_pin(channel.pins[0])}, /* {channel.number:2d} {channel.name} */ \\")
    lines += ["}", "", "#endif", ""]
    return "\n".join(lines)


def hand_pin_map() -> tuple[tuple[ChannelPins, ...], str]:
    """The hand's pin map in link order (``cyjplan.schedule.pins.PIN_MAP``), and its source."""
    return channel_pins(channel_records()), "cyjplan.schedule.pins.PIN_MAP"
