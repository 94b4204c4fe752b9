"""What the commands share: the consoles, the hand, a table with its columns, a JSON file.

The command modules import only this, typer, rich and numpy when ``cyjplan --help`` runs;
everything else is imported inside the commands.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

if TYPE_CHECKING:
    from ..hand import Hand

console = Console()
error_console = Console(stderr=True)


class UpAxis(StrEnum):
    """The values of ``--up``: ``cyjplan.objects.mesh_import.UP_CHOICES``.

    Not imported from there, so that ``--help`` does not load trimesh.
    """

    PLUS_Z = "+z"
    MINUS_Z = "-z"
    PLUS_Y = "+y"
    MINUS_Y = "-y"
    PLUS_X = "+x"
    MINUS_X = "-x"
    AUTO = "auto"


UP = typer.Option(UpAxis.PLUS_Z, "--up",
                  help="A mesh file's axis that points up (+y for a y-up file; write --up=-y"
                       " for a minus), or auto: its most probable stable resting pose.")
"""The ``--up`` option of the commands that read a mesh file."""


def load_hand() -> Hand:
    """The hand model (:func:`cyjplan.hand.load_hand`), imported when a command needs it."""
    from ..hand import load_hand as load

    return load()


def target_object(obj: str, mass: float, scale: float, up: str = "+z") -> Any:
    """The catalogue object ``obj``, or the mesh file ``obj`` (:func:`~cyjplan.objects.from_mesh`).

    A mesh file is read at ``mass`` [kg], ``scale`` (its unit in [m]) and ``up``.
    """
    from ..objects import from_mesh, load

    return from_mesh(obj, mass, scale=scale, up=str(up)) if Path(obj).suffix else load(obj)


def titled_table(title: str, columns: Iterable[str]) -> Table:
    """A table with this title and these column headers (shown as written: ``[mm]`` stays)."""
    table = Table(title=title)
    for column in columns:
        table.add_column(escape(column))  # "x [mm]": a unit, not rich markup
    return table


def write_json(path: Path, document: Any) -> None:
    """Write ``document`` as indented JSON (making the folder) and say so."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(document, indent=2))
    console.print(f"wrote {path}")
