"""The hand's clocks: one per digit part, its motor-driven coordinates or its SMA-only ones.

Within a phase each clock may follow its part of the path on its own time
(:mod:`~cyjplan.schedule.timing`): a digit's flexion (its motors) and its ab/ad or the
thumb's CMC (SMAs only) move at their own actuators' pace. Clocks are named
``"<digit>.motor"`` and ``"<digit>.sma"``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..tendons.actuation import Actuation


@dataclass(frozen=True)
class Clocks:
    """The clocks of a hand (module docstring).

    Attributes:
        coordinates: Clock name -> the indices of its coordinates.
        digit: Clock name -> its digit.
        channel: Channel index -> the clock its actuator follows.
    """

    coordinates: dict[str, tuple[int, ...]]
    digit: dict[str, str]
    channel: dict[int, str]

    @property
    def names(self) -> list[str]:
        """The clocks' names, in order."""
        return list(self.coordinates)

    def of_digits(self, digits: set[str]) -> set[str]:
        """The clocks of some digits."""
        return {c for c in self.coordinates if self.digit[c] in digits}

    def moving(self, q: NDArray[np.float64]) -> list[str]:
        """The clocks whose coordinates change along the points ``q`` [rad]."""
        return [c for c, columns in self.coordinates.items()
                if np.abs(np.diff(q[:, list(columns)], axis=0)).max(initial=0.0) > 0.0]


def digit_clocks(act: Actuation) -> Clocks:
    """The clocks of the actuation's hand (module docstring)."""
    coordinates: dict[str, tuple[int, ...]] = {}
    digit: dict[str, str] = {}
    channel: dict[int, str] = {}
    for d in act.digits:
        motors = [c for c in act.digit_channels[d] if act.kinds[c] == "motor"]
        driven = {j for c in motors for j in act.channels[c].coordinates}
        parts = {
            f"{d}.motor": tuple(j for j in act.digit_coordinates[d] if j in driven),
            f"{d}.sma": tuple(j for j in act.digit_coordinates[d] if j not in driven),
        }
        for name, columns in parts.items():
            if columns:
                coordinates[name] = columns
                digit[name] = d
        for c in act.digit_channels[d]:
            on_motor_part = set(act.channels[c].coordinates) <= driven
            channel[c] = f"{d}.motor" if on_motor_part else f"{d}.sma"
    return Clocks(coordinates, digit, channel)
