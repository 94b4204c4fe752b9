r"""Which joint values the actuators can hold: SMA-only joints reach one side of rest only.

A coordinate that no motor's tendon crosses is moved only by SMAs (which only pull) against
return springs: from the open hand it can go only the way some SMA pulls it. A finger's
ab/ad with its single lateral SMA, for one, reaches one side of straight ahead.

Nor can it go only a little way: a wire contracted by :math:`y` of its full stroke
:math:`y_{max}` pulls at most :math:`F_{max}\, y / y_{max}`
(:func:`cyjplan.actuators.sma.max_tension`), so near rest it cannot hold its return spring.
:func:`held_angles` gives, per coordinate, the smallest deflection at which the pulling
wires hold :data:`HOLD_MARGIN` times the spring's torque.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..hand import Hand

HOLD_MARGIN = 2.0
"""A held SMA-only coordinate's wires pull with at least this many times its spring's torque."""
ANGLE_STEP = np.radians(0.5)  # [rad] resolution of held_angles


def sma_coordinates(hand: Hand) -> NDArray[np.bool_]:
    """Mask of the coordinates no motor channel crosses (only SMAs and springs move them)."""
    arms = np.asarray(hand.moment_arms(0.5 * (hand.lower + hand.upper)))
    motors = [i for i, c in enumerate(hand.channels) if c.kind == "motor"]
    return ~np.any(np.abs(arms[motors]) > 1e-9, axis=0)


def sma_pair_coordinates(hand: Hand) -> NDArray[np.bool_]:
    """Mask of the SMA-only coordinates that SMAs pull both ways (no spring returns them).

    Such a coordinate should move one way only in a motion: turning back takes a small
    contraction of the other wire, which pulls with a few newtons and cannot beat the joint's
    routing friction.
    """
    arms = np.asarray(hand.moment_arms(0.5 * (hand.lower + hand.upper)))
    smas = [i for i, c in enumerate(hand.channels) if c.kind == "sma"]
    both = np.any(arms[smas] < -1e-9, axis=0) & np.any(arms[smas] > 1e-9, axis=0)
    return sma_coordinates(hand) & both


def reachable_bounds(hand: Hand) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Joint bounds [rad] the actuators can reach and hold from the open hand.

    An SMA-only coordinate is bounded to the side of the open hand (all joints 0) towards
    which some SMA's tendon shortens; the other coordinates keep their ranges.
    """
    arms = np.asarray(hand.moment_arms(0.5 * (hand.lower + hand.upper)))
    smas = [i for i, c in enumerate(hand.channels) if c.kind == "sma"]
    lower, upper = hand.lower.copy(), hand.upper.copy()
    rest = hand.neutral()
    for j in np.flatnonzero(sma_coordinates(hand)):
        pulls_up = bool(np.any(arms[smas, j] < -1e-9))
        pulls_down = bool(np.any(arms[smas, j] > 1e-9))
        if pulls_up and not pulls_down:
            lower[j] = max(lower[j], rest[j])
        elif pulls_down and not pulls_up:
            upper[j] = min(upper[j], rest[j])
    return lower, upper


def held_angles(hand: Hand) -> NDArray[np.float64]:
    """Per coordinate, the smallest deflection from rest [rad] its SMAs hold (0 if any).

    For an SMA-only coordinate, the smallest angle (a multiple of 0.5 deg, on the side its
    wires pull, the other joints at rest) at which the pulling wires, contracted as far as
    that angle needs, hold :data:`HOLD_MARGIN` times the return spring's torque; the range's
    end if none does. 0 for the other coordinates and for those without a spring (the
    thumb's CMC ab/ad, pulled both ways).
    """
    key = id(hand)
    if key not in _HELD:
        _HELD[key] = (hand, _held_angles(hand))
    return _HELD[key][1].copy()


_HELD: dict[int, tuple[Hand, NDArray[np.float64]]] = {}


def _held_angles(hand: Hand) -> NDArray[np.float64]:
    from ..actuators.sma import SmaParams
    from ..schedule.actuation import Actuation
    from .channels import spring_torques

    params = SmaParams()
    zero = Actuation(hand).zero_length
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
            spring = abs(float((hand.coupling_matrix.T @ spring_torques(hand.joint_angles(q)))[j]))
            if wire >= HOLD_MARGIN * spring:
                out[j] = side * angle
                break
    return out
