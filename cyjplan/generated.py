"""Files generated from a source of truth, with a ``--check`` that they are up to date."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path


def stale(files: dict[Path, str]) -> list[Path]:
    """The paths whose committed text differs from ``files`` (``{path: fresh text}``)."""
    return [path for path, text in files.items() if not path.exists() or path.read_text() != text]


def run(generate: Callable[[], dict[Path, str]], argv: list[str] | None = None) -> int:
    """Write the generated files, or with ``--check`` report the stale ones (exit status 1).

    Args:
        generate: Returns ``{path: fresh text}``.
        argv: Command-line arguments (default: the process's).
    """
    argv = sys.argv[1:] if argv is None else argv
    files = generate()
    if "--check" in argv:
        for path in stale(files):
            print(f"stale: {path}")
        return 1 if stale(files) else 0
    for path, text in files.items():
        path.write_text(text)
        print(f"wrote {path}")
    return 0
