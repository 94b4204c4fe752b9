"""A wrap's contacts on an elongated object's side, not on its rims, end faces or roof.

Where the surface normal under a pad tilts along the object's axis, a squeeze there pushes
the object along the axis, and the friction of the other contacts on the side must carry
that push besides the weight: a thumb pressing on a can's top rim or a carton's sloped roof
makes the hand slide up the object instead of lifting it. :func:`tilted` finds such shapes;
:func:`slide_rows` are the synthesis rows that slide them along the axis onto the side.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..hand import Hand
from .contact_geometry import Proximity, rate_rows

LATERAL_WEIGHT = 1.0
"""Weight of a wrap's side-surface rows (``SynthesisSettings.lateral_weight``)."""

LATERAL_TILT = 0.3
"""Largest axial component of the object normal under a wrap's shape (about 17 deg): more is
a rim, an end face or a roof."""

LATERAL_PULL = 5e-3
"""Slide [m] asked per iteration (times the contact gain) of a shape whose normal is fully
axial (less, in proportion to the excess tilt)."""

NEAR = 0.01
"""Shapes farther than this from the object [m] are not slid."""


def tilted(axis: np.ndarray, proximities: list[Proximity]) -> list[tuple[Proximity, float]]:
    """Per shape within :data:`NEAR` on a rim or end face: it, and its normal's excess tilt.

    Args:
        axis: The object's axis, unit, in the frame of the proximities (palm frame).
        proximities: Pads and links against the object; the palm is left where it is (the
            wrist carries its load, not the tendons).

    Returns:
        Pairs ``(p, |axis . n| - LATERAL_TILT)``, ``p`` the :class:`Proximity` with its normal
        replaced by the unit axis pointing from that face towards the object's side: its rate
        row (:func:`~cyjplan.grasp.contact_geometry.rate_rows`) is then the shape's slide
        along the axis relative to the object [m/s per unit step].
    """
    out = []
    for p in proximities:
        tilt = float(axis @ p.normal)
        if p.name != "palm" and p.distance < NEAR and abs(tilt) > LATERAL_TILT:
            out.append((replace(p, normal=-np.sign(tilt) * axis), abs(tilt) - LATERAL_TILT))
    return out


def slide_rows(hand: Hand, tilts: list[tuple[Proximity, float]],
               gain: float) -> tuple[list[np.ndarray], list[float]]:
    """Least-squares rows and targets [m] sliding each tilted shape onto the side.

    ``gain``: the fraction of an error closed per iteration (the synthesis' contact gain).
    Needs ``pinocchio.computeJointJacobians`` for the current configuration.
    """
    if not tilts:
        return [], []
    rows = rate_rows(hand, [p for p, _ in tilts])
    scale = gain * LATERAL_PULL / (1.0 - LATERAL_TILT)
    return list(rows), [scale * excess for _, excess in tilts]


def tilt_errors(tilts: list[tuple[Proximity, float]], tolerance: float) -> list[float]:
    """Misalignment-like errors of the tilted shapes (unitless).

    An excess tilt of 0.15 past :data:`LATERAL_TILT` (about 9 deg) counts as ``tolerance``,
    the synthesis' alignment tolerance.
    """
    return [excess * tolerance / 0.15 for _, excess in tilts]
