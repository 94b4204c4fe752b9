r"""The SMA-driven coordinates a schedule leaves off its plan at the end of the closing.

A finger's ab/ad and the thumb's CMC ab/ad and rotation are moved by SMA modules alone, whose
pull is :math:`F_{max}(1 - \xi)`: at the 1-3 mm of contraction an abduction needs, 3-10 N,
against a return spring, the joint's dry friction and the digit's weight (0.01-0.02 N m on an
abduction with the hand on its side). The executed path with friction and weight
(:func:`~cyjplan.schedule.executed.reconstruct` with ``friction=True, gravity=True``) says where
such a coordinate is when the closing ends; :func:`sma_stalls` lists those more than
``tolerance`` from the plan, with the wires' pull and the weight there, for the grasp's owner:
a plan that needs an abduction the wire cannot hold (or the spring cannot keep) is the
grasp's, not the schedule's.

Units: [rad], [N], [N m], [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import InvalidInput
from ..grasp.sma_reach import STALL_TOLERANCE
from ..hand import Hand
from ..motion.phase import Phase
from ..tendons.reach import sma_coordinates
from .executed import reconstruct
from .format import Schedule
from .gravity import gravity_torques


@dataclass(frozen=True)
class Stall:
    """One SMA-driven coordinate off its plan at the end of the closing.

    Attributes:
        coordinate: Its name (``hand.q_names``).
        time: The end of the closing [s] (schedule clock).
        planned: The plan's angle there [rad].
        predicted: The executed path's (friction and weight) [rad].
        weight: The digit's weight on it there [N m] (the torque that holds it still; its
            sign is the coordinate's).
        pulls: The SMA channels on it and their tensions there [N].
    """

    coordinate: str
    time: float
    planned: float
    predicted: float
    weight: float
    pulls: tuple[tuple[str, float], ...]

    def __str__(self) -> str:
        pulls = ", ".join(f"{name} {tension:.1f} N" for name, tension in self.pulls)
        return (f"{self.coordinate} planned {math.degrees(self.planned):.1f} deg, ends at "
                f"{math.degrees(self.predicted):.1f} deg at t = {self.time:.2f} s "
                f"(weight {self.weight * 1e3:+.1f} mN m; {pulls or 'no SMA pulling'})")


def sma_stalls(hand: Hand, schedule: Schedule, tolerance: float = STALL_TOLERANCE
               ) -> tuple[Stall, ...]:
    """The SMA-driven coordinates off their plan at the end of the closing (module docstring).

    Raises:
        InvalidInput: The schedule has no plan, or ``tolerance`` is not > 0.
    """
    plan = schedule.plan
    if plan is None:
        raise InvalidInput("the schedule has no plan: nothing to compare the path with")
    if not (math.isfinite(tolerance) and tolerance > 0.0):
        raise InvalidInput(f"tolerance must be > 0 [rad], got {tolerance}")
    closing = [i for i, label in enumerate(plan.phases) if label.phase is Phase.CLOSE]
    last = closing[-1] if closing else plan.n - 1
    end = float(plan.times[last])
    path = reconstruct(hand, schedule, collisions=False, friction=True, gravity=True)
    i = min(int(np.searchsorted(path.times, end - 1e-9)), len(path.times) - 1)
    planned = plan.q[last]  # the sample the simulation's report compares with
    rotation = plan.wrist_at(end)
    weight = gravity_torques(hand, path.q[i], rotation)
    out = []
    weak = sma_coordinates(hand)
    E = np.asarray(hand.coupling_matrix) != 0.0
    rows = {name: r for r, name in enumerate(hand.joint_names)}
    for c, name in enumerate(hand.q_names):
        if not weak[c] or abs(path.q[i, c] - planned[c]) <= tolerance:
            continue
        pulls = tuple((ch.name, float(path.tensions[i, j])) for j, ch in enumerate(hand.channels)
                      if any(E[rows[joint], c] for joint in ch.joints))
        out.append(Stall(name, float(path.times[i]), float(planned[c]), float(path.q[i, c]),
                         float(weight[c]), pulls))
    return tuple(out)
