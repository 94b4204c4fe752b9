"""What the commands share: the console, a table with its columns, a JSON file written."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

console = Console()
error_console = Console(stderr=True)


def titled_table(title: str, columns: Iterable[str]) -> Table:
    """A table with this title and these column headers."""
    table = Table(title=title)
    for column in columns:
        table.add_column(column)
    return table


def write_json(path: Path, document: Any) -> None:
    """Write ``document`` as indented JSON (making the folder) and say so."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(document, indent=2))
    console.print(f"wrote {path}")
