"""Side starts of a wrap round a compact object: the fallback when the top-down wrap holds none.

A wrap's first start of an object that is neither elongated nor flat comes down on its top
(:func:`~cyjplan.grasp.placement.nominal_placement`). On a body whose top is small or
sloped (a figurine lying on its side, 100 x 78 x 47 mm) the fingers then close round its
upper rim, where no finger gets below the bulge, and the tendons hold a tenth of its weight.
A person takes such a body from the side instead, the hand as in a handshake: the palm on its
flank, the fingers round it, the object's vertical axis across the palm. These starts do that.
They are taken only after the top-down starts gave no grasp that passes every check
(:func:`cyjplan.grasp.search.search` runs a later nominal only then), so every grasp found
from the top is kept as it was.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..taxonomy import Posture

SIDE_CROSSINGS = (0.0, -45.0)
"""Angles [deg] about the palm normal at which the object's vertical axis crosses the palm
in the side starts, in turn: 0 along the palm's width (a handshake), -45 from the
hypothenar to the index's base (as :data:`~cyjplan.grasp.placement.WRAP_CROSSINGS`)."""

CENTRE_X = 0.070  # [m] the object's centre along the palm (palm frame), as a wrap's side start
CENTRE_Y = -0.004  # [m]
CLEARANCE = 0.004  # [m] between the palm's surface and the object's widest flank


def side_starts(posture: Posture, shape: str, extents, palm_surface: float
                ) -> tuple[pin.SE3, ...]:
    """Object poses in the palm frame of a wrap from the side, one per :data:`SIDE_CROSSINGS`.

    Args:
        posture: The template; only a wrap (``approach == "wrap"``) gets side starts.
        shape: The object's shape class: ``"round"`` gets them; ``"elongated"`` has its own
            crossings already and ``"flat"`` lies too low on its support for a side wrap.
        extents: The object's bounding box (x, y, z) in its own frame [m].
        palm_surface: z of the palmar surface in the palm frame [m].

    Returns:
        The poses (object frame -> palm frame, translations in [m]), the object's z axis in
        the palm plane; empty where the template or shape gets none. The search moves each
        out along the approach until nothing touches.
    """
    if posture.approach != "wrap" or shape != "round":
        return ()
    centre = side_centre(extents, palm_surface)
    sideways = pin.rpy.rpyToMatrix(-0.5 * np.pi, 0.0, 0.0)  # object z -> palm y
    return tuple(pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, np.radians(angle)) @ sideways, centre)
                 for angle in SIDE_CROSSINGS)


def side_centre(extents, palm_surface: float) -> np.ndarray:
    """Where a round object's centre lies in the palm frame when taken from the side [m].

    Args:
        extents: The object's bounding box (x, y, z) in its own frame [m].
        palm_surface: z of the palmar surface in the palm frame [m].
    """
    ex, ey = float(extents[0]), float(extents[1])
    return np.array([CENTRE_X, CENTRE_Y, palm_surface - 0.5 * max(ex, ey) - CLEARANCE])
