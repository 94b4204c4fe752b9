r"""Whether the SMA wires can bring a grasp's SMA-driven coordinates to their angles and hold them.

A finger's ab/ad and the thumb's CMC ab/ad and rotation are moved by SMA modules alone
(:func:`~cyjplan.tendons.reach.sma_coordinates`). A wire latched at the contraction :math:`y`
the posture takes up (:meth:`~cyjplan.tendons.actuation.Actuation.slack`) pulls at most
:math:`F(y)` (:func:`~cyjplan.actuators.sma_hold.latched_force`, capped at the channel's
limit): 3-10 N at the 1-3 mm of an abduction. On its way from the open hand
(:math:`q = 0`, the schedule's start) to the grasp, coordinate :math:`i` moves towards its
planned angle :math:`q_i` (direction :math:`s = \mathrm{sign}(q_i)`) only while

.. math::

    \sum_j F_j \max(-s\, r_{ji}(q), 0) + s\,\tau^{spring}_i(q) \ge \tau^{fric}_i + s\, g_i(q),

the pulling wires' torque (moment arms :math:`r_{ji}`, negative where shortening the tendon
raises :math:`q_i`) and the return spring's against the joint's dry friction
(:func:`~cyjplan.tendons.held.held_friction`) and the weight of the digit with the wrist as the
grasp places it (:func:`~cyjplan.tendons.weight.gravity_torques`; the object's frame is the
world's). It is checked on the straight path :math:`t\, q` from the open hand, :math:`t \in
[0, 1]`, until the coordinate is within :data:`STALL_TOLERANCE` of its angle; there the wire
must also hold it (the friction then helps: left side :math:`+ \tau^{fric}_i \ge s\, g_i`).
The wires opposing the motion are taken as cold (slack). This is the physics of the
compiler's executed path (:func:`cyjplan.schedule.stalls.sma_stalls`), evaluated on that path
at a handful of postures instead of through the schedule.

Units: [rad], [N], [N m].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..actuators.sma_hold import STOP_TAKE_UP, latched_force
from ..exceptions import InvalidInput
from ..hand import Hand
from ..tendons.held import held_friction
from ..tendons.reach import sma_coordinates
from ..tendons.weight import gravity_torques
from .grasp import Grasp

STALL_TOLERANCE = math.radians(3.0)
"""A coordinate that gets this close to its planned angle has reached it [rad]; the
compiler's :func:`cyjplan.schedule.stalls.sma_stalls` lists those farther at the closing's
end."""
PATH_SAMPLES = 11
"""Postures checked on the path from the open hand to the grasp, both ends included."""


@dataclass(frozen=True)
class SmaShortfall:
    """One SMA-driven coordinate whose wires cannot bring it to its angle or hold it there.

    Attributes:
        coordinate: Its name (``hand.q_names``).
        planned: The grasp's angle [rad].
        at: The angle where the wires first fall short [rad] (``planned``: they cannot hold).
        torque: The pulling wires' and the spring's torque there, towards ``planned`` [N m].
        friction: The joint's dry friction [N m].
        weight: The weight's torque against the motion there [N m] (negative: it helps).
        pulls: The wires pulling towards ``planned`` and their pull [N].
    """

    coordinate: str
    planned: float
    at: float
    torque: float
    friction: float
    weight: float
    pulls: tuple[tuple[str, float], ...]

    @property
    def holding(self) -> bool:
        """Whether the wires fall short holding the angle (else: on the way to it)."""
        return self.at == self.planned

    def __str__(self) -> str:
        pulls = ", ".join(f"{name} {force:.2f} N" for name, force in self.pulls) or "no SMA"
        where = "cannot hold it" if self.holding else f"stalls at {math.degrees(self.at):.1f} deg"
        need = self.weight - self.friction if self.holding else self.friction + self.weight
        return (f"{self.coordinate} planned {math.degrees(self.planned):.1f} deg {where}: "
                f"{pulls} give {self.torque * 1e3:.1f} mN m, it needs {need * 1e3:.1f} "
                f"(friction {self.friction * 1e3:.1f}, weight {self.weight * 1e3:+.1f})")


def wire_pulls(hand: Hand, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per channel, the pull [N] an SMA latched at the take-up of posture ``q`` [rad] gives.

    :func:`~cyjplan.actuators.sma_hold.latched_force` of the channel's take-up, capped at its
    ``max_tension``; 0 for a motor channel, for an SMA the posture does not take up (not
    heated, :data:`~cyjplan.actuators.sma_hold.STOP_TAKE_UP`) and for an extensor (cold while
    a grasp closes and holds, :mod:`cyjplan.tendons.held`).
    """
    actuation = hand.actuation
    take_up = actuation.slack(q)
    out = np.zeros(len(hand.channels))
    for j in actuation.sma_index:
        if take_up[j] > STOP_TAKE_UP and actuation.channels[j].role != "extensor":
            force = latched_force(actuation.sma, float(take_up[j]))
            out[j] = min(force, hand.channels[j].max_tension)
    return out


def sma_shortfalls(hand: Hand, q: NDArray[np.float64], wrist: NDArray[np.float64] | None = None,
                   tolerance: float = STALL_TOLERANCE) -> tuple[SmaShortfall, ...]:
    """The SMA-driven coordinates of posture ``q`` the wires cannot reach or hold.

    Args:
        hand: The hand.
        q: The grasp posture [rad], (nq,).
        wrist: The wrist's pose in the world (4x4, or its 3x3 rotation; a grasp's ``wrist``),
            or None: the hand's frame is the world's.
        tolerance: How close to its angle a coordinate must get [rad], > 0.

    Returns:
        One :class:`SmaShortfall` per coordinate that falls short (module docstring), in
        ``hand.q_names`` order; empty when the wires can bring every one there.

    Raises:
        InvalidInput: ``q`` or ``wrist`` has the wrong shape or is not finite, or
            ``tolerance`` is not > 0.
    """
    q = np.asarray(q, dtype=float)
    if q.shape != (hand.nq,) or not np.all(np.isfinite(q)):
        raise InvalidInput(f"q must be {hand.nq} finite angles [rad], got shape {q.shape}")
    if not (math.isfinite(tolerance) and tolerance > 0.0):
        raise InvalidInput(f"tolerance must be > 0 [rad], got {tolerance}")
    moving = np.flatnonzero(sma_coordinates(hand) & (np.abs(q) > tolerance))
    if moving.size == 0:
        return ()
    pulls = wire_pulls(hand, q)
    friction = held_friction(hand.actuation)[moving]
    at = np.linspace(0.0, 1.0, PATH_SAMPLES)[:, None] * q
    arms, spring, weight = _path_torques(hand, at, wrist)
    side = np.where(q[moving] < 0.0, -1.0, 1.0)
    # per sample and coordinate: the pulling wires' pull times their moment arm [N m]
    wires = pulls * np.maximum(
        -side[:, None] * np.ascontiguousarray(arms[:, :, moving].transpose(0, 2, 1)), 0.0)
    torque = wires.sum(axis=2) + side * spring[:, moving]
    load = side * weight[:, moving]
    on_way = side * (q[moving] - at[:, moving]) > tolerance
    short = np.where(on_way, torque < friction + load, torque + friction < load)
    short &= on_way | (np.arange(PATH_SAMPLES) == PATH_SAMPLES - 1)[:, None]
    out = []
    for c in np.flatnonzero(short.any(axis=0)):
        k, i = int(np.argmax(short[:, c])), int(moving[c])
        names = tuple((hand.channels[j].name, float(pulls[j]))
                      for j in np.flatnonzero(wires[k, c] > 0.0))
        out.append(SmaShortfall(hand.q_names[i], float(q[i]),
                                float(at[k, i]) if on_way[k, c] else float(q[i]),
                                float(torque[k, c]), float(friction[c]), float(load[k, c]),
                                names))
    return tuple(out)


def _path_torques(hand: Hand, at: NDArray[np.float64], wrist: NDArray[np.float64] | None
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Moment arms (k, 32, nv) [m/rad], spring and weight torques (k, nq) [N m] at ``at``.

    ``at``: postures (k, nq) [rad]; the tendon tables are evaluated for all of them at once.
    """
    expansion = hand.coupling_matrix
    theta = np.array([expansion @ a for a in at])
    jacobians = hand.tendons.jacobian(theta)
    springs = hand.tendons.spring_torques(theta)
    arms = np.array([j @ expansion for j in jacobians])
    spring = np.array([expansion.T @ s for s in springs])
    weight = np.array([gravity_torques(hand, a, wrist) for a in at])
    return arms, spring, weight


def sma_reachable(hand: Hand, grasp: Grasp) -> bool:
    """Whether the SMA wires bring every SMA-driven coordinate of ``grasp`` to its angle.

    Args:
        hand: The hand.
        grasp: A :class:`~cyjplan.grasp.grasp.Grasp` (its ``q`` [rad] and ``wrist``).
    """
    return not sma_shortfalls(hand, np.asarray(grasp.q), np.asarray(grasp.wrist))



class ReachChoice:
    """A search's choice between its best grasp and its best one the SMA wires can execute.

    The search (:func:`cyjplan.grasp.search.search`) offers every checked grasp with its
    score ``(-problems, opposed, margin, epsilon)`` (larger is better; the hold margin is
    capped at the one that makes a grasp good enough). A grasp whose SMA-driven coordinates
    the wires reach and hold (:func:`sma_reachable`) is chosen before the search's best when
    it is as good in all but epsilon: as few problems, as opposed, as large a margin. A
    stall thus ranks after the holding terms, not before them (a reached grasp that holds
    half as much lost a pair the stalled one held in MuJoCo). With no such grasp the
    search's own choice stands: its best, or, searching until a grasp is good enough, the
    first that was (a stall the planner cannot avoid changes nothing).
    """

    def __init__(self, hand: Hand, margin: float):
        """``margin``: the hold margin (times the mass) that makes a grasp good enough."""
        self.hand = hand
        self.margin = margin
        self.reached: tuple[tuple, Grasp] | None = None
        self.fallback: Grasp | None = None

    def offer(self, grasp: Grasp, score: tuple) -> None:
        """Note a checked grasp and its score (class docstring)."""
        if (self.reached is None or score > self.reached[0]) and sma_reachable(self.hand, grasp):
            self.reached = (score, grasp)

    def settled(self, best: Grasp) -> bool:
        """Whether a search whose ``best`` is good enough may stop: a grasp the wires reach is."""
        self.fallback = self.fallback or best
        if self.reached is None:
            return False
        score = self.reached[0]
        return score[0] == 0 and bool(score[1]) and score[2] >= self.margin

    def choice(self, best: Grasp | None, best_score: tuple) -> Grasp | None:
        """The grasp the search returns (class docstring)."""
        if self.reached is not None and tuple(self.reached[0][:3]) == tuple(best_score[:3]):
            return self.reached[1]
        return self.fallback or best
