"""The actuator modules' parameters as the data file gives them: ``actuation.toml``.

The ``[motor]`` and ``[sma]`` tables of ``robots/cyj_hand0/actuation.toml`` hold every
default of :class:`~cyjplan.actuators.motor.MotorParams` and
:class:`~cyjplan.actuators.sma_params.SmaParams`, with the unit in each key's name (SI
already: [m], [s], [N], [V], [A], [ohm/m], [Pa], temperatures in [degC]). The defaults are read
on the first call (never at import) and once.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import field
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..exceptions import ModelError
from ..paths import robot_dir

ACTUATION_FILE = "actuation.toml"
"""Name of the actuation data file in a robot's folder (beside ``hand.toml``)."""

MOTOR_KEYS: Mapping[str, str] = MappingProxyType({
    "stroke": "stroke_m",
    "rated_force": "rated_force_n",
    "overload_tension": "overload_tension_n",
    "voltage": "voltage_v",
    "current": "current_a",
})
"""``MotorParams`` field -> key of the ``[motor]`` table (``speed`` is derived)."""

SMA_KEYS: Mapping[str, str] = MappingProxyType({
    "wire_diameter": "wire_diameter_m",
    "wire_length": "wire_length_m",
    "wire_count": "wire_count",
    "branches": "branches",
    "density": "density_kg_per_m3",
    "specific_heat": "specific_heat_j_per_kg_k",
    "thermal_conductivity": "thermal_conductivity_w_per_m_k",
    "expansion_martensite": "expansion_martensite_per_k",
    "expansion_austenite": "expansion_austenite_per_k",
    "resistance_per_length": "resistance_per_length_ohm_per_m",
    "current": "current_a",
    "heat_transfer_coefficient": "heat_transfer_coefficient_w_per_m2_k",
    "ambient_temperature": "ambient_temperature_degc",
    "austenite_start": "austenite_start_degc",
    "austenite_finish": "austenite_finish_degc",
    "martensite_start": "martensite_start_degc",
    "martensite_finish": "martensite_finish_degc",
    "stroke": "stroke_m",
    "amplification": "amplification",
    "recovery_stress": "recovery_stress_pa",
    "max_safe_temperature": "max_safe_temperature_degc",
})
"""``SmaParams`` field -> key of the ``[sma]`` table."""


def read_actuation_file(path: Path | None = None) -> Mapping[str, Any]:
    """The parsed ``actuation.toml`` (default: the CYJ Hand-0's), read now.

    Raises:
        ModelError: The file is missing or not TOML.
    """
    path = path if path is not None else robot_dir() / ACTUATION_FILE
    try:
        return MappingProxyType(tomllib.loads(path.read_text()))
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ModelError(f"cannot read actuation spec {path}: {e}") from e


def _fields(table: Mapping[str, Any], keys: Mapping[str, str], what: str) -> dict[str, Any]:
    missing = sorted(key for key in keys.values() if key not in table)
    if missing:
        raise ModelError(f"actuation spec [{what}] lacks {missing}")
    return {name: table[key] for name, key in keys.items()}


def motor_fields(table: Mapping[str, Any]) -> dict[str, Any]:
    """``MotorParams`` keyword arguments from a ``[motor]`` table.

    The nut speed [m/s] is the screw's turns per second times its pitch:
    ``speed_rpm / 60 * screw_pitch_m``.
    """
    fields = _fields(table, MOTOR_KEYS, "motor")
    fields["speed"] = table["speed_rpm"] / 60.0 * table["screw_pitch_m"]
    return fields


def sma_fields(table: Mapping[str, Any]) -> dict[str, Any]:
    """``SmaParams`` keyword arguments from an ``[sma]`` table."""
    return _fields(table, SMA_KEYS, "sma")


@lru_cache(maxsize=2)
def _defaults(kind: str) -> Mapping[str, Any]:
    table = read_actuation_file().get(kind, {})
    return MappingProxyType(motor_fields(table) if kind == "motor" else sma_fields(table))


def from_file(kind: str, name: str) -> Any:
    """A dataclass field whose default is the file's value of ``name`` of the ``kind`` module.

    The value is looked up when an instance is built without it (``default_factory``).

    Args:
        kind: ``"motor"`` or ``"sma"``.
        name: A field of ``MotorParams`` / ``SmaParams``.
    """
    return field(default_factory=lambda: _defaults(kind)[name])
