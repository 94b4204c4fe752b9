"""Reading and freezing the JSON values of a schedule document (structure only).

Every reader raises :class:`~cyjplan.exceptions.ScheduleFormatError` naming the field
(``where``, e.g. ``events[3].t``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any

from ..exceptions import ScheduleFormatError

MAX_DEPTH = 64
"""Deepest nesting of a JSON value read."""


def freeze(value: Any, where: str, depth: int = 0) -> Any:
    """A read-only copy of a JSON value (dicts -> mappingproxy, lists -> tuples)."""
    if depth > MAX_DEPTH:
        raise ScheduleFormatError(where, f"nested deeper than {MAX_DEPTH} levels")
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            raise ScheduleFormatError(where, f"{value} is not a JSON number (finite values only)")
        return value
    if isinstance(value, Mapping):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise ScheduleFormatError(where, f"object keys must be strings, got {key!r}")
            out[key] = freeze(item, f"{where}.{key}", depth + 1)
        return MappingProxyType(out)
    if isinstance(value, (list, tuple)):
        return tuple(freeze(item, f"{where}[{i}]", depth + 1) for i, item in enumerate(value))
    raise ScheduleFormatError(where, f"{type(value).__name__} is not a JSON value")


def thaw(value: Any) -> Any:
    """A plain (mutable) JSON copy of a frozen value."""
    if isinstance(value, Mapping):
        return {key: thaw(item) for key, item in value.items()}
    if isinstance(value, tuple):
        return [thaw(item) for item in value]
    return value


def number(value: Any, where: str) -> float:
    """A finite JSON number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScheduleFormatError(where, f"expected a number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise ScheduleFormatError(where, f"expected a finite number, got an integer of "
                                         f"{len(str(value))} digits") from None
    if not math.isfinite(number):
        raise ScheduleFormatError(where, f"expected a finite number, got {value!r}")
    return number


def string(value: Any, where: str) -> str:
    """A non-empty JSON string."""
    if not isinstance(value, str) or not value:
        raise ScheduleFormatError(where, f"expected a non-empty string, got {value!r}")
    return value


def record(value: Any, where: str, required: Sequence[str], optional: Sequence[str] = ()
            ) -> Mapping[str, Any]:
    """A JSON object with the ``required`` keys and no others than the ``optional`` ones."""
    if not isinstance(value, Mapping):
        raise ScheduleFormatError(where, f"expected an object, got {type(value).__name__}")
    missing = [key for key in required if key not in value]
    if missing:
        raise ScheduleFormatError(where, f"missing {', '.join(repr(k) for k in missing)}")
    extra = [key for key in value if key not in (*required, *optional)]
    if extra:
        raise ScheduleFormatError(
            where, f"unknown field(s) {', '.join(repr(str(k)) for k in extra)}; the fields are "
            f"{', '.join(repr(k) for k in (*required, *optional))}"
        )
    return value


def bounded(value: Any, where: str, low: float, high: float, unit: str) -> float:
    """A finite JSON number in ``[low, high]`` (``unit`` names its unit in the message)."""
    out = number(value, where)
    if not low <= out <= high:
        raise ScheduleFormatError(where, f"{out!r} {unit} is outside the allowed "
                                         f"{low:g}..{high:g} {unit}")
    return out


def number_list(value: Any, where: str) -> list[float]:
    """A list of finite numbers."""
    if not isinstance(value, (list, tuple)):
        raise ScheduleFormatError(where, "expected a list of numbers")
    return [number(item, f"{where}[{i}]") for i, item in enumerate(value)]


def string_list(value: Any, where: str) -> list[str]:
    """A list of non-empty strings."""
    if not isinstance(value, (list, tuple)):
        raise ScheduleFormatError(where, "expected a list of strings")
    return [string(item, f"{where}[{i}]") for i, item in enumerate(value)]


def number_rows(value: Any, where: str, width: int | None = None) -> list[list[float]]:
    """A list of equally long lists of finite numbers (``width`` each, if given)."""
    if not isinstance(value, (list, tuple)):
        raise ScheduleFormatError(where, "expected a list of rows of numbers")
    rows = [number_list(row, f"{where}[{i}]") for i, row in enumerate(value)]
    widths = {len(row) for row in rows} | ({width} if width is not None and rows else set())
    if len(widths) > 1:
        raise ScheduleFormatError(where, f"rows of different lengths {sorted(widths)}")
    return rows


def boolean(value: Any, where: str) -> bool:
    """A JSON boolean."""
    if not isinstance(value, bool):
        raise ScheduleFormatError(where, f"expected true or false, got {value!r}")
    return value
