"""A time bound shared by the stages of one planning call: :class:`Deadline`.

A call given ``timeout=`` [s] makes one ``Deadline`` and passes it down; each stage calls
:meth:`Deadline.check` between units of work (a seed, an approach, a sample), which raises
:class:`~cyjplan.exceptions.PlanningTimeout` naming the stage once the time is up. ``None``
means no bound.
"""

from __future__ import annotations

import inspect
import math
import time
from dataclasses import dataclass, field
from typing import Any

from .exceptions import InvalidInput, PlanningTimeout


@dataclass(frozen=True)
class Deadline:
    """The wall-clock limit of a call.

    Attributes:
        seconds: The time allowed [s] (``inf``: unbounded).
        start: ``time.perf_counter()`` when the call started [s].
    """

    seconds: float = math.inf
    start: float = field(default_factory=time.perf_counter)

    def __post_init__(self) -> None:
        if not (isinstance(self.seconds, (int, float)) and self.seconds > 0.0):
            raise InvalidInput(f"timeout must be a positive number of seconds, got "
                               f"{self.seconds!r}")

    @classmethod
    def of(cls, timeout: float | Deadline | None) -> Deadline:
        """The deadline of a ``timeout=`` argument: seconds [s], a Deadline, or None."""
        if isinstance(timeout, Deadline):
            return timeout
        return cls(math.inf if timeout is None else timeout)

    @property
    def elapsed(self) -> float:
        """Time since the start [s]."""
        return time.perf_counter() - self.start

    @property
    def remaining(self) -> float:
        """Time left [s] (negative once past)."""
        return self.seconds - self.elapsed

    @property
    def expired(self) -> bool:
        """True once the time is up."""
        return self.remaining <= 0.0

    def check(self, stage: str) -> None:
        """Raise :class:`PlanningTimeout` for ``stage`` if the time is up."""
        if self.expired:
            raise PlanningTimeout(stage, self.seconds, self.elapsed)


def timeout_argument(function: Any, deadline: Deadline) -> dict[str, Any]:
    """``{"timeout": deadline}`` if ``function`` takes ``timeout=`` and the bound is finite."""
    if not math.isfinite(deadline.seconds):
        return {}
    try:
        parameters = inspect.signature(function).parameters
    except (TypeError, ValueError):
        return {}
    return {"timeout": deadline} if "timeout" in parameters else {}
