"""The Arduino Mega 2560 pin map of the 32 channels: :data:`PIN_MAP`.

The pins are the ``[pins]`` table of ``robots/cyj_hand0/actuation.toml``
(``hand.actuation.pin_map``; read when first used). One source for the schedule JSON (each
channel's ``"pins"``), the firmware's C header (``cyjplan.hardware.pinmap`` generates
``firmware/cyj_hand0/pinmap.h`` from it) and the docs (``docs/schedule-format.md``).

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
from typing import Any

from ..tendons.actuation_spec import LazyMapping, default_actuation_spec
from ..tendons.channels import channels

PIN_MAP: Mapping[str, Mapping[str, int]] = LazyMapping(lambda: default_actuation_spec().pin_map)
"""``{channel name: pins}`` in channel order: ``{"fwd", "rev"}`` for a motor, ``{"relay"}`` for
an SMA; Arduino Mega 2560 pin numbers (A0 = 54). Motor ``k`` uses ``MOTOR_FIRST_PIN + 2k``
(fwd) and ``MOTOR_FIRST_PIN + 2k + 1`` (rev); the SMAs use ``SMA_PINS`` in channel order."""

RESERVED_PINS: Mapping[int, str] = LazyMapping(lambda: default_actuation_spec().pins.reserved)
"""Pins no channel may use, and what they are for (``[pins.reserved]``)."""


def __getattr__(name: str) -> Any:
    """``MOTOR_FIRST_PIN`` and ``SMA_PINS`` (``[pins]``), read when asked."""
    if name == "MOTOR_FIRST_PIN":
        return default_actuation_spec().pins.motor_first
    if name == "SMA_PINS":
        return default_actuation_spec().pins.sma
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
