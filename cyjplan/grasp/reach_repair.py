"""A start whose SMA wires cannot execute it, run again with those coordinates at rest.

The synthesis keeps an SMA-only coordinate (a finger's ab/ad, the thumb's CMC ab/ad and
rotation, :func:`~cyjplan.tendons.reach.sma_coordinates`) at rest or at least its held angle
from rest, on the side its pre-shape takes; it does not know whether the wire can pull the
coordinate there against the joint's friction and the digit's weight with the wrist where the
grasp places it (:func:`~cyjplan.grasp.sma_reach.sma_shortfalls`). Where it cannot, the
schedule's SMA stalls on the way and the hand closes with that coordinate near rest, not
where the plan put it; a search that wants an executable grasp then runs start after start
whose grasps all stall the same way (a large-diameter wrap's index ab/ad lifted against its
weight, an adducted thumb's CMC ab/ad against its friction).

:func:`rest_limits` holds each such coordinate at rest (0 rad; unheated, its spring holds it
there) and :func:`repaired` runs the start's synthesis again with those bounds: the hand the
wires can bring there, planned as it will close.

Units: [rad].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..deadline import Deadline
from ..exceptions import NoSolutionFound
from ..hand import Hand
from ..tendons.reach import reachable_bounds
from .sma_reach import sma_shortfalls
from .synthesis import GraspSynthesis, SynthesisResult


def rest_limits(hand: Hand, lower: np.ndarray, upper: np.ndarray, q: np.ndarray,
                wrist: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Joint bounds [rad] with the SMA coordinates the wires cannot execute held at rest.

    ``lower``, ``upper`` with every SMA coordinate of ``q`` [rad] the wires fall short of
    (:func:`~cyjplan.grasp.sma_reach.sma_shortfalls` at the palm pose ``wrist``, 4x4 in the
    world) at 0; None when there is none, or none can rest (0 outside the hand's reachable
    range).
    """
    low, high = reachable_bounds(hand)
    resting = [index for index in (hand.q_names.index(s.coordinate)
                                   for s in sma_shortfalls(hand, q, wrist))
               if low[index] <= 0.0 <= high[index]]
    if not resting:
        return None
    lower, upper = np.array(lower, dtype=float), np.array(upper, dtype=float)
    lower[resting] = upper[resting] = 0.0
    return lower, upper


def repaired(synthesis: GraspSynthesis, result: SynthesisResult, q0: np.ndarray,
             start: pin.SE3, deadline: Deadline | None,
             axis: np.ndarray | None = None) -> SynthesisResult | None:
    """The start ``(q0, start)`` that gave ``result`` run again with :func:`rest_limits`.

    From the start, not from ``result``: moved to rest there, a finger that lay against the
    object would start inside it. None when the wires reach every SMA coordinate of
    ``result`` (or none can rest), or the run dead-ends. ``axis``: as
    :meth:`GraspSynthesis.run`.

    Raises:
        PlanningTimeout: ``deadline`` passed.
    """
    limits = rest_limits(synthesis.hand, synthesis.lower, synthesis.upper, result.q,
                         result.object_pose.inverse().homogeneous)
    if limits is None:
        return None
    try:
        return synthesis.run(q0, start, deadline, axis, limits)
    except NoSolutionFound:
        return None
