"""What the commands share: the consoles, the hand, a table with its columns, a JSON file.

The command modules import only this, typer, rich and numpy when ``cyjplan --help`` runs;
everything else is imported inside the commands.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

if TYPE_CHECKING:
    from ..hand import Hand

console = Console()
error_console = Console(stderr=True)


def load_hand() -> Hand:
    """The hand model (:func:`cyjplan.hand.load_hand`), imported when a command needs it."""
    from ..hand import load_hand as load

    return load()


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
