"""Which joint values the actuators can hold: SMA-only joints reach one side of rest only.

A coordinate that no motor's tendon crosses is moved only by SMAs (which only pull) against
return springs: from the open hand it can go only the way some SMA pulls it. A finger's
ab/ad with its single lateral SMA, for one, reaches one side of straight ahead.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..hand import Hand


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
