"""One benchmark run per output folder: :func:`folder_lock`, an advisory lock on ``OUT/.lock``.

Two runs writing one ``results.json`` would each rewrite it from their own records and lose
the other's, and would wipe each other's markers of running tasks. The lock is an operating
system lock on an open file (``fcntl.flock``, ``msvcrt.locking`` on Windows): it goes away
with the process that holds it, however that process ends, so a killed run leaves no stale
lock behind. The file holds the holder's pid, for the message of the run that is refused.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

from ..exceptions import InvalidInput

LOCK = ".lock"
"""The lock file's name in the output folder."""

_held: dict[Path, int] = {}  # folders this process has locked, and how many times


@contextmanager
def folder_lock(out: str | Path) -> Iterator[Path]:
    """Hold the lock of the output folder ``out`` (made if missing) inside the ``with``.

    Re-entrant within one process: :func:`cyjplan.bench.run_suite` takes it, and so does
    ``cyjplan bench`` around the run and its summary.

    Raises:
        InvalidInput: Another process holds it (the message names its pid).
    """
    folder = Path(out).resolve()
    if folder in _held:
        _held[folder] += 1
        try:
            yield folder / LOCK
        finally:
            _held[folder] -= 1
        return
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK
    handle = open(path, "a+")  # noqa: SIM115 - held open for the lock's lifetime
    try:
        if not _try_lock(handle):
            handle.seek(0)
            holder = handle.read().strip() or "unknown"
            raise InvalidInput(
                f"{out} is in use by another cyjplan bench run (pid {holder}); wait for it "
                "to end, or choose another --out folder")
        handle.seek(0)
        handle.truncate()
        handle.write(str(os.getpid()))
        handle.flush()
        _held[folder] = 1
        try:
            yield path
        finally:
            del _held[folder]
    finally:
        handle.close()  # closing the file releases the lock


def _try_lock(handle: IO[str]) -> bool:
    """Take the exclusive lock of an open file without waiting; False if another holds it."""
    if sys.platform == "win32":  # pragma: no cover
        import msvcrt

        try:
            msvcrt.locking(handle.fileno(), msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True
    import fcntl

    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True
