"""Tension limits of a held grasp: motors locked, SMAs latched at their posture's take-up.

While a grasp holds, a flexor motor's self-locking lead screw keeps its tendon at any tension up
to the channel's limit (``Channel.max_tension``). An SMA does not: held at its hold temperature
it keeps only the force its latched contraction gives
(:func:`~cyjplan.actuators.sma_hold.held_tension`), and that contraction is what the posture
takes up, :math:`l^0 - l(q)` (:meth:`~cyjplan.tendons.actuation.Actuation.slack`), plus the
tendon's stretch under the tension. A tendon the posture does not take up (taut or stretched
with the module at its zero) rests the module's slider on its end stop, which holds it up to
the channel's limit. Units: [N], [m], [rad].

An *extensor* SMA (a motor flexor is its antagonist) holds nothing in a grasp unless its tendon
rests on the stop: a schedule heats an extensor only while its joint extends and switches it
off after (:mod:`cyjplan.schedule.targets`), so at the end of a closing it is cold and its
tendon slack by the posture's take-up (in MuJoCo: 0 N, 25 degC, on every grasp of the real
set).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma_hold import STOP_TAKE_UP, held_tension
from .actuation import Actuation


def held_tension_limits(actuation: Actuation, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Largest tension [N] each of the 32 channels keeps while the grasp at ``q`` [rad] holds.

    Args:
        actuation: The hand's actuation model (``hand.actuation``).
        q: The grasp posture [rad], shape (nq,).

    Returns:
        Per channel, in channel order: a motor's ``max_tension``; an SMA's
        :func:`~cyjplan.actuators.sma_hold.held_tension` at the posture's take-up, capped at
        its ``max_tension`` (the ``max_tension`` itself where the module rests on its stop);
        0 for an extensor whose tendon the posture leaves slack (module docstring).
    """
    limits = np.array([c.max_tension for c in actuation.hand.channels], dtype=float)
    take_up = actuation.slack(q)
    for e in actuation.sma_index:
        if actuation.channels[e].role == "extensor" and take_up[e] > STOP_TAKE_UP:
            limits[e] = 0.0  # cold in the hold: slack
            continue
        wire = held_tension(actuation.sma, float(take_up[e]), actuation.tendon_stiffness)
        limits[e] = min(limits[e], wire)
    return limits


JOINT_FRICTION = 0.03
"""Dry friction [N m] of a flexion joint and of the thumb's CMC ab/ad (the routing friction
of greased holes and tubes; MuJoCo's ``SimSettings.joint_friction``)."""

LATERAL_FRICTION = 0.005
"""Dry friction [N m] of the joints a return spring holds against an SMA (the fingers' ab/ad,
the thumb's CMC rotation; MuJoCo's ``SimSettings.lateral_friction``)."""


def held_friction(actuation: Actuation) -> NDArray[np.float64]:
    r"""Dry friction [N m] each coordinate resists with, either way, while a grasp holds.

    A held joint does not move, so its dry friction takes up to :math:`\tau_i = \sum_j
    |E_{ji}| \tau_j` of any torque on coordinate :math:`q_i` (the DIP's share with its PIP,
    :math:`E` the coupling matrix), :data:`JOINT_FRICTION` or :data:`LATERAL_FRICTION` per
    joint. Shape (nq,).
    """
    hand = actuation.hand
    per_joint = np.array([LATERAL_FRICTION if name.endswith("_mcp_abd") or name == "thumb_cmc_rot"
                          else JOINT_FRICTION for name in hand.joint_names])
    return np.abs(np.asarray(hand.coupling_matrix)).T @ per_joint


def unturned(actuation: Actuation, q: NDArray[np.float64], coordinate: int, sign: float,
             limits: NDArray[np.float64]) -> str:
    """Why no tension turns coordinate ``coordinate`` the way ``sign`` asks, in words (or "").

    A tension :math:`t_c` turns coordinate :math:`j` by :math:`-R_{cj} t_c` (``R`` the
    moment arms at ``q`` [rad]). Where no channel turns it toward ``sign`` (+1: larger
    angles), only its return spring and dry friction can; where the channels that do have no
    tension to give in the hold (``limits`` [N], :func:`held_tension_limits`: cold
    extensors), they are named. "" when some channel can pull that way.
    """
    arms = -np.asarray(actuation.hand.moment_arms(q))[:, coordinate] * sign
    turning = np.flatnonzero(arms > 1e-9)
    if len(turning) == 0:
        return "no tendon turns it that way: only its return spring and dry friction"
    if np.all(limits[turning] <= 0.0):
        names = ", ".join(actuation.hand.channels[c].name for c in turning)
        return f"only {names} turn it that way, and they give 0 N in the hold"
    return ""
