"""A task's wall-time bound: :func:`alarm` and :data:`GRACE`.

Two layers bound a benchmark task. Inside its process, :func:`alarm` raises
:class:`~cyjplan.exceptions.PlanningTimeout` naming the stage that was running once the task's
:class:`~cyjplan.deadline.Deadline` passes (a ``SIGALRM`` timer: Python code, MuJoCo's step
loop and the planners' loops are interrupted between two bytecodes; the pipeline also hands
the deadline to every stage that takes ``timeout=``). A stage stuck in one long C call, or
code that swallows the error, is the second layer's: the process executor kills a worker
still running :data:`GRACE` seconds after its bound and records the stage it last reported.
"""

from __future__ import annotations

import math
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from ..deadline import Deadline
from ..exceptions import PlanningTimeout

DEFAULT_TIMEOUT = 300.0
"""Default wall-time bound of one task [s] (``cyjplan bench --task-timeout``)."""

GRACE = 30.0
"""How long past its bound [s] the process executor lets a task's worker live."""

REPEAT = 5.0
"""Interval [s] at which the alarm rings again if a stage swallowed it."""


@contextmanager
def alarm(deadline: Deadline, stage: Callable[[], str]) -> Iterator[None]:
    """Raise :class:`PlanningTimeout` in this thread when ``deadline`` passes.

    Args:
        deadline: The task's bound (unbounded: no alarm).
        stage: Gives the stage running when it rings (the error names it).

    Only the main thread of a process can take signals: elsewhere (or without
    ``setitimer``) this does nothing and the stages' own ``timeout=`` checks remain.
    """
    usable = (math.isfinite(deadline.seconds) and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def ring(signum: int, frame: Any) -> None:
        raise PlanningTimeout(stage(), deadline.seconds, deadline.elapsed)

    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, max(deadline.remaining, 1e-3), REPEAT)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def timed_out(failure: str) -> bool:
    """Whether a record's failure text is a timeout."""
    return failure.startswith(PlanningTimeout.__name__)
