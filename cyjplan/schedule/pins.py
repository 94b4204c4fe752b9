"""The Arduino Mega 2560 pin map of the 32 channels: :data:`PIN_MAP`.

One source for the schedule JSON (each channel's ``"pins"``), the firmware's C header
(``cyjplan.hardware.pinmap`` generates ``firmware/cyj_hand0/pinmap.h`` from it) and the docs
(``docs/schedule-format.md``).

- **Motors** (15, channel order): each Tonkeys TKS-M8-P0 controller has two direction
  inputs, ``fwd`` (forward: the nut retracts, the flexor shortens) and ``rev`` (reverse: it
  pays out); both low = stop (the lead screw self-locks); both high is forbidden. Motor ``k``
  uses ``fwd = 22 + 2k``, ``rev = 23 + 2k``: pins D22..D51, the Mega's end header.
- **SMA relays** (17, channel order): one relay input each, high = heating current on:
  D2..D12, then A0..A5 (Arduino pins 54..59, used as digital outputs).

Left free on purpose: D0/D1 (UART0, the USB link to the host), D13 (the status LED), D14..D19
(Serial1-3), D20/D21 (I2C), D52/D53 (SPI SCK/SS) and A6..A15 (analog inputs for future
current or temperature sensing). D50/D51 are also the SPI MISO/MOSI lines: do not program the
board through the ICSP header with the motor drivers powered.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from ..tendons.channels import channels

MOTOR_FIRST_PIN = 22
"""Forward pin of motor 0; motor ``k`` uses ``22 + 2k`` (fwd) and ``23 + 2k`` (rev)."""

SMA_PINS: tuple[int, ...] = (*range(2, 13), *range(54, 60))
"""Relay pins of the 17 SMA channels, in channel order: D2..D12, A0..A5 (54..59)."""

RESERVED_PINS: Mapping[int, str] = MappingProxyType({
    0: "UART0 RX (host link)",
    1: "UART0 TX (host link)",
    13: "status LED",
})
"""Pins no channel may use."""


def _build() -> Mapping[str, Mapping[str, int]]:
    out: dict[str, Mapping[str, int]] = {}
    motor = sma = 0
    for channel in channels():
        if channel.kind == "motor":
            pins = {"fwd": MOTOR_FIRST_PIN + 2 * motor, "rev": MOTOR_FIRST_PIN + 2 * motor + 1}
            motor += 1
        else:
            pins = {"relay": SMA_PINS[sma]}
            sma += 1
        out[channel.name] = MappingProxyType(pins)
    return MappingProxyType(out)


PIN_MAP: Mapping[str, Mapping[str, int]] = _build()
"""``{channel name: pins}`` in channel order: ``{"fwd", "rev"}`` for a motor, ``{"relay"}`` for
an SMA; Arduino Mega 2560 pin numbers (A0 = 54)."""


def channel_records() -> list[dict[str, Any]]:
    """The ``"channels"`` list of the schedule JSON: ``{"name", "kind", "pins"}`` per channel.

    Returns:
        A new list of new dicts, in channel order (15 motors, then 17 SMAs).
    """
    return [
        {"name": channel.name, "kind": channel.kind, "pins": dict(PIN_MAP[channel.name])}
        for channel in channels()
    ]


def pin_label(pin: int) -> str:
    """Arduino name of a Mega pin number: ``"D22"``, ``"A0"`` (54)."""
    return f"A{pin - 54}" if pin >= 54 else f"D{pin}"
