"""Where the hand descriptions and the object catalogue live (checkout or installed wheel)."""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Return the top-level data folder ``name`` ("robots" or "objects").

    A source checkout (editable install) uses the repository's folder; a wheel carries a copy
    under ``cyjplan/_data``.
    """
    for candidate in (_PACKAGE.parent / name, _PACKAGE / "_data" / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"cyjplan data folder {name!r} not found next to {_PACKAGE}")


def robot_dir(robot: str = "cyj_hand0") -> Path:
    """Return the folder of one robot description, e.g. ``robots/cyj_hand0``."""
    return data_dir("robots") / robot
