"""How far the hand's lift raised the object: the rise of the point the hand holds it by.

A prehensile grasp's rise is that of its object's origin; a non-prehensile one's (hook,
platform), that of the object's mesh vertex nearest the palm centre where the plan starts to
lift (a mug hanging from a hook turns under its handle, and its centre rises less than the
hand).

Units: [m].
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..hand import Hand
from ..motion.phase import Phase, PhaseLabel
from ..objects import GraspObject


def lift_point(hand: Hand, obj: GraspObject, posture: Any, wrist: np.ndarray,
               phases: Sequence[PhaseLabel], rest: np.ndarray) -> np.ndarray:
    """The point (object frame) [m] whose rise measures the lift (module docstring).

    Args:
        hand: The hand.
        obj: The object.
        posture: The posture (None: prehensile).
        wrist: The plan's wrist poses (n, 4, 4) [m], world.
        phases: The plan's phase per sample.
        rest: The object's settled pose (4x4) [m], world.
    """
    kinds = [label.phase for label in phases]
    if posture is None or getattr(posture, "prehensile", True) or Phase.LIFT not in kinds:
        return np.zeros(3)
    # a hook lets its object hang: it is lifted where the hand holds it
    palm = hand.frame_placement(hand.neutral(), "palm_center").homogeneous
    at_palm = wrist[kinds.index(Phase.LIFT)] @ palm
    centre = (np.linalg.inv(rest) @ at_palm)[:3, 3]
    vertices = np.asarray(obj.mesh.vertices)
    return vertices[np.argmin(np.linalg.norm(vertices - centre, axis=1))]


def lift_height(rest: np.ndarray, held: np.ndarray, point: np.ndarray) -> float:
    """How far ``point`` (object frame) [m] rose between the poses ``rest`` and ``held`` [m]."""
    return float((held[:3, :3] @ point + held[:3, 3])[2]
                 - (rest[:3, :3] @ point + rest[:3, 3])[2])
