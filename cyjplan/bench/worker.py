"""What every executor's worker shares: one BLAS thread, a marker while a task runs.

:func:`execute` is the function the process and Ray executors send to their workers;
:func:`environment` sets the variables the workers start with (:data:`THREAD_VARIABLES`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import NamedTuple

from .pipeline import run_task
from .records import Record
from .suite import Task

THREAD_VARIABLES = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}
"""Environment of every worker: one BLAS/OpenMP thread."""


class Marker(NamedTuple):
    """What a running task's marker says: its worker, when it started, its stage.

    Attributes:
        pid: The worker's process id.
        started: When the task started (``time.time()``, [s]).
        stage: The stage it last reported.
    """

    pid: int
    started: float
    stage: str

    @classmethod
    def read(cls, path: Path) -> Marker | None:
        """The marker in ``path``, or None (gone, or being written)."""
        try:
            pid, started, stage = path.read_text().split(" ", 2)
            return cls(int(pid), float(started), stage)
        except (OSError, ValueError):
            return None


def execute(task: Task, running: str | None = None, timeout: float | None = None) -> Record:
    """Run one task in a worker (:func:`run_task`), leaving a marker while it runs.

    Args:
        task: The task.
        running: Folder of the markers of running tasks (the process executor finds there
            which task a dead worker was running, since when and in which stage), or None.
        timeout: The task's wall-time bound [s], or None.
    """
    marker = Path(running) / marker_name(task) if running else None
    started = time.time()

    def report(stage: str) -> None:
        if marker is not None:
            temporary = marker.with_name(marker.name + ".tmp")
            temporary.write_text(f"{os.getpid()} {started!r} {stage}")
            os.replace(temporary, marker)

    report("setup")
    record = run_task(task, timeout=timeout, on_stage=report)
    if marker is not None:
        marker.unlink(missing_ok=True)
    return record


def marker_name(task: Task) -> str:
    """The file name of ``task``'s marker in the folder of running tasks."""
    return task.id.replace("/", "__")


@contextmanager
def environment(values: Mapping[str, str]) -> Iterator[None]:
    """Set environment variables for the processes started inside (restored after)."""
    saved = {name: os.environ.get(name) for name in values}
    os.environ.update(values)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
