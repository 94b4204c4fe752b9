r"""What a path may not ask of a joint that one SMA pulls against its return spring.

A *spring*-role SMA (each finger's ab/ad SMA, the thumb's CMC rotation) pulls its joint one
way only; its return spring takes it back. Two checks raise
:class:`~cyjplan.exceptions.Unreachable`, with the joint and the reason: the path must not
need such a joint on its spring's side of the rest (beyond :data:`UNREACHABLE_ANGLE`), and a
phase must not end where the joint is held by a contraction whose wire is weaker than the
spring's pull: the wire holds :math:`F_{max}(1 - \xi)`, so a small contraction (little
austenite) cannot hold it, and the spring takes the joint back.

Units: [rad], [m], [N].
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma import initial_state, max_tension
from ..exceptions import Unreachable
from ..hand import Hand
from ..motion.phase import PhaseLabel
from ..tendons.actuation import Actuation
from .sma_control import heat_target, holding_stroke, state_at

UNREACHABLE_ANGLE = np.radians(2.0)
"""A spring-held joint needed further than this beyond its rest raises ``Unreachable`` [rad]."""


def _spring_channels(act: Actuation) -> list[int]:
    return [int(e) for e in act.sma_index if act.channels[e].role == "spring"]


def check_reachable(hand: Hand, act: Actuation, q: NDArray[np.float64],
                    needed: NDArray[np.float64]) -> None:
    """Raise if the path ``q`` needs a spring-held joint beyond its rest, on the spring's side.

    Args:
        hand: The hand.
        act: Its actuation model.
        q: The path points [rad], (n, nq).
        needed: Each tendon's take-up with its holding stretch [m], (n, 32).
    """
    for e in _spring_channels(act):
        record = act.channels[e]
        worst = int(np.argmax(-needed[:, e]))
        shortfall = float(-needed[worst, e])
        arm = float(np.abs(hand.moment_arms(q[worst])[e]).max())
        if shortfall / max(arm, 1e-9) > UNREACHABLE_ANGLE:
            j = record.coordinates[0]
            raise Unreachable(
                f"the trajectory needs {hand.q_names[j]} = "
                f"{np.degrees(q[worst, j]):.1f} deg, on its return spring's side of "
                f"the rest ({np.degrees(act.q_open[j]):.1f} deg) where the cold "
                f"{record.name} module holds it: one SMA pulls this joint, one way only "
                "(docs/schedule-format.md); keep it between the rest and the SMA's side "
                "(cyjplan.tendons.reach.reachable_bounds)",
                shortfall,
            )


def check_holdable(hand: Hand, act: Actuation, q: NDArray[np.float64],
                   desired: NDArray[np.float64], tensions: NDArray[np.float64],
                   ends: Iterable[int], phase_of: Callable[[int], PhaseLabel]) -> None:
    """Raise if a phase ends where a spring-held joint's SMA is too weak to hold it.

    Args:
        hand: The hand.
        act: Its actuation model.
        q: The path points [rad], (n, nq).
        desired: The SMAs' wanted contractions [m], (n, 17).
        tensions: The holding tensions [N], (n, 32).
        ends: The points at which phases end.
        phase_of: The phase a point ends.
    """
    cold = initial_state(act.sma)
    ends = list(ends)
    for k, e in enumerate(act.sma_index):
        record = act.channels[e]
        if record.role != "spring":
            continue
        for j in ends:
            wanted, pull = float(desired[j, k]), float(tensions[j, e])
            if wanted <= 0.0 or pull <= 0.0:
                continue
            peak = heat_target(act.sma, cold, wanted, held=True)
            holds = max_tension(act.sma, state_at(act.sma, cold, peak))
            if holds >= pull:
                continue
            c = record.coordinates[0]
            if abs(q[j, c] - act.q_open[c]) <= UNREACHABLE_ANGLE:
                continue  # the spring takes it back to the rest: not far
            arm = max(float(np.abs(hand.moment_arms(q[j])[e]).max()), 1e-9)
            least = holding_stroke(act.sma, pull)
            raise Unreachable(
                f"{hand.q_names[c]} = {np.degrees(q[j, c]):.1f} deg at the end of phase "
                f"{phase_of(j)} needs {record.name} to contract only "
                f"{wanted * 1e3:.2f} mm, where its wire holds {holds:.2f} N, less than the "
                f"{pull:.2f} N of the return spring, which takes the joint back to its rest: "
                f"hold it at the rest or at least about {np.degrees(least / arm):.0f} deg "
                "from it",
                least - wanted,
            )
