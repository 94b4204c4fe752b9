"""A broken rule of a schedule: :class:`Violation`, and finding the first time a rule breaks."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Violation(NamedTuple):
    """One broken rule.

    Attributes:
        rule: The rule's name (:data:`~cyjplan.schedule.validator.RULES`).
        channel: The channel concerned, or None.
        time: When [s], or None (structure).
        message: What is wrong.
    """

    rule: str
    channel: str | None
    time: float | None
    message: str

    def __str__(self) -> str:
        where = self.channel or "-"
        when = f"{self.time:.3f} s" if self.time is not None else "-"
        return f"[{self.rule}] {where} at {when}: {self.message}"


def first_time(times: np.ndarray, mask: np.ndarray) -> float | None:
    """The first of ``times`` [s] where ``mask`` holds, or None."""
    index = np.flatnonzero(mask)
    return float(times[index[0]]) if len(index) else None
