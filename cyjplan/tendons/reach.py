r"""Which joint values the actuators can hold: SMA-only joints reach one side of rest only.

A coordinate that no motor's tendon crosses is moved only by SMAs (which only pull) against
return springs: from the open hand it can go only the way some SMA pulls it. A finger's
ab/ad with its single lateral SMA, for one, reaches one side of straight ahead.

Nor can it go only a little way: a wire contracted by :math:`y` of its full stroke
:math:`y_{max}` pulls at most :math:`F_{max}\, y / y_{max}`
(:func:`cyjplan.actuators.sma.max_tension`), so near rest it cannot hold its return spring.
:func:`held_angles` gives, per coordinate, the smallest deflection at which the pulling
wires hold :data:`SPRING_MARGIN` times the spring's torque.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from .actuation import Actuation, HandLike


class Hand(HandLike, Protocol):
    """A hand with its actuation model (:class:`cyjplan.hand.Hand` is one)."""

    @property
    def nv(self) -> int: ...  # noqa: D102
    @property
    def actuation(self) -> Actuation: ...  # noqa: D102
    def __hash__(self) -> int: ...  # noqa: D105

SPRING_MARGIN = 2.0
"""A held SMA-only coordinate's wires pull with at least this many times its spring's torque."""
ANGLE_STEP = np.radians(0.5)  # [rad] resolution of held_angles


def _pulls(hand: Hand, kind: str) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Per coordinate, whether a ``kind`` channel pulls it up / down (mid-range arms)."""
    arms = np.asarray(hand.moment_arms(0.5 * (hand.lower + hand.upper)))
    rows = arms[[i for i, c in enumerate(hand.channels) if c.kind == kind]]
    return np.any(rows < -1e-9, axis=0), np.any(rows > 1e-9, axis=0)


def sma_coordinates(hand: Hand) -> NDArray[np.bool_]:
    """Mask of the coordinates no motor channel crosses (only SMAs and springs move them)."""
    up, down = _pulls(hand, "motor")
    return ~(up | down)


def sma_pair_coordinates(hand: Hand) -> NDArray[np.bool_]:
    """Mask of the SMA-only coordinates that SMAs pull both ways (no spring returns them).

    Such a coordinate should move one way only in a motion: turning back takes a small
    contraction of the other wire, which pulls with a few newtons and cannot beat the joint's
    routing friction.
    """
    up, down = _pulls(hand, "sma")
    return sma_coordinates(hand) & up & down


def reachable_bounds(hand: Hand) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Joint bounds [rad] the actuators can reach and hold from the open hand.

    An SMA-only coordinate is bounded to the side of the open hand (all joints 0) towards
    which some SMA's tendon shortens; the other coordinates keep their ranges.
    """
    up, down = _pulls(hand, "sma")
    lower, upper = hand.lower.copy(), hand.upper.copy()
    rest = hand.neutral()
    for j in np.flatnonzero(sma_coordinates(hand)):
        if up[j] and not down[j]:
            lower[j] = max(lower[j], rest[j])
        elif down[j] and not up[j]:
            upper[j] = min(upper[j], rest[j])
    return lower, upper


def held_angles(hand: Hand) -> NDArray[np.float64]:
    """Per coordinate, the smallest deflection from rest [rad] its SMAs hold (0 if any).

    For an SMA-only coordinate, the smallest angle (a multiple of 0.5 deg, on the side its
    wires pull, the other joints at rest) at which the pulling wires, contracted as far as
    that angle needs, hold :data:`SPRING_MARGIN` times the return spring's torque; the range's
    end if none does. 0 for the other coordinates and for those without a spring (the
    thumb's CMC ab/ad, pulled both ways).
    """
    return _held_angles(hand).copy()


@lru_cache(maxsize=4)
def _held_angles(hand: Hand) -> NDArray[np.float64]:
    actuation = hand.actuation
    params = actuation.sma
    zero = actuation.zero_length
    smas = [i for i, c in enumerate(hand.channels) if c.kind == "sma"]
    limits = np.array([c.max_tension for c in hand.channels])
    lower, upper = reachable_bounds(hand)
    out = np.zeros(hand.nv)
    for j in np.flatnonzero(sma_coordinates(hand) & ~sma_pair_coordinates(hand)):
        side = 1.0 if upper[j] > 1e-9 else -1.0
        end = upper[j] if side > 0 else -lower[j]
        out[j] = side * end
        for angle in np.arange(ANGLE_STEP, end + 1e-9, ANGLE_STEP):
            q = hand.neutral()
            q[j] = side * angle
            arms = np.asarray(hand.moment_arms(q))[smas, j]
            stroke = np.maximum(zero[smas] - hand.tendon_lengths(q)[smas], 0.0)
            pull = np.minimum(params.max_force * stroke / params.stroke, limits[smas])
            wire = float(np.sum(pull * np.maximum(-side * arms, 0.0)))
            torques = hand.tendons.spring_torques(hand.joint_angles(q))
            spring = abs(float((hand.coupling_matrix.T @ torques)[j]))
            if wire >= SPRING_MARGIN * spring:
                out[j] = side * angle
                break
    return out
