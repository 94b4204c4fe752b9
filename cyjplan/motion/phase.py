"""The phases of a motion: :class:`Phase`, and :class:`PhaseLabel` (a phase and its digits).

A motion's samples each carry a :class:`PhaseLabel`: the phase of the motion that *arrives*
at the sample (see :class:`~cyjplan.motion.plan.Plan`). A closing phase names the digits that
close in it, every other phase none: ``close:thumb+index`` (JSON spelling) closes them in
lockstep along the motion's path, as a pinch must; ``close:index,middle,thumb`` closes them
each on its own time, all starting and arriving together (a wrap). The string
spelling is read and written only at the edges (:meth:`PhaseLabel.parse`, ``str(label)``).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple

from ..exceptions import InvalidInput


class Phase(Enum):
    """What the hand does in a part of a motion (the value is the JSON spelling)."""

    READY = "ready"  # the compiler's zero-length start, where SMAs may heat first
    OPEN = "open"
    MOVE = "move"
    PRESHAPE = "preshape"
    APPROACH = "approach"
    CLOSE = "close"
    SQUEEZE = "squeeze"
    LIFT = "lift"
    GESTURE = "gesture"
    HOLD = "hold"


@dataclass(frozen=True)
class PhaseLabel:
    """A sample's phase, with the digits that close in it for :attr:`Phase.CLOSE`.

    Attributes:
        phase: The phase.
        digits: The digits closing together (``("thumb", "index")``); empty for other phases.
        lockstep: Whether several closing digits keep to the motion's path in time (``+``)
            rather than each to its own time (``,``); True for a single digit.
    """

    phase: Phase
    digits: tuple[str, ...] = ()
    lockstep: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.phase, Phase):
            raise InvalidInput(f"phase must be a Phase, got {self.phase!r}")
        digits = tuple(self.digits)
        if self.phase is not Phase.CLOSE and digits:
            raise InvalidInput(f"only a closing phase names digits, not {self.phase.value}")
        if not all(isinstance(d, str) and d and d.isidentifier() for d in digits):
            raise InvalidInput(f"digits must be names such as 'index', got {digits!r}")
        object.__setattr__(self, "digits", digits)
        object.__setattr__(self, "lockstep", bool(self.lockstep) or len(digits) <= 1)

    @classmethod
    def parse(cls, value: PhaseLabel | Phase | str) -> PhaseLabel:
        """The label of ``value``: a label, a :class:`Phase`, or the JSON spelling.

        Raises:
            InvalidInput: Not a phase (the message lists them).
        """
        if isinstance(value, PhaseLabel):
            return value
        if isinstance(value, Phase):
            return cls(value)
        if not isinstance(value, str):
            raise InvalidInput(f"expected a phase, got {value!r}")
        name, _, digits = value.partition(":")
        try:
            phase = Phase(name)
        except ValueError:
            raise InvalidInput(
                f"unknown phase {value!r}; the phases: {', '.join(p.value for p in Phase)} "
                "(a closing phase may name its digits: 'close:thumb+index', "
                "'close:index,thumb')"
            ) from None
        if "+" in digits and "," in digits:
            raise InvalidInput(f"phase {value!r} mixes '+' (lockstep) and ',' (own times)")
        lockstep = "," not in digits
        return cls(phase, tuple(digits.split("+" if lockstep else ",")) if digits else (),
                   lockstep)

    @property
    def together(self) -> bool:
        """Whether several digits close together in this phase."""
        return len(self.digits) > 1

    def __str__(self) -> str:
        if self.digits:
            return f"{self.phase.value}:{('+' if self.lockstep else ',').join(self.digits)}"
        return self.phase.value


class PhaseSpan(NamedTuple):
    """A maximal run of samples with one phase label.

    Attributes:
        phase: The label.
        first: Index of the first sample of the run.
        last: Index of the last sample of the run (inclusive).
    """

    phase: PhaseLabel
    first: int
    last: int

    @property
    def start_sample(self) -> int:
        """Index of the sample the phase's motion starts from (``first - 1``, or 0)."""
        return max(self.first - 1, 0)


def phase_spans(labels: tuple[PhaseLabel, ...]) -> tuple[PhaseSpan, ...]:
    """The maximal runs of equal labels, in order."""
    spans: list[PhaseSpan] = []
    first = 0
    for i in range(1, len(labels) + 1):
        if i == len(labels) or labels[i] != labels[first]:
            spans.append(PhaseSpan(labels[first], first, i - 1))
            first = i
    return tuple(spans)
