r"""Where a deferred pre-shape passes: the digits still pre-shaping against the object.

A digit whose pre-shape is deferred past the approach (:mod:`~cyjplan.schedule.deferral`)
finishes it at the grasp's wrist pose, next to the object. Each of its links keeps
:data:`DEFER_CLEARANCE` from the object and its support, or, where the planned pre-shape's end
is nearer than that at the same wrist pose (a finger curled out of the way beside the object:
the schedule without the cut holds it there through the closing), comes no nearer than that
end. Checked every :data:`OBJECT_STEP` on the compiled plan, while the digit is not done.

Times in [ms] (``OBJECT_STEP`` in [s]); distances in [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ..motion.plan import Plan

OBJECT_STEP = 0.05
"""Time between object checks of the planned path while a deferred digit moves [s]."""

DEFER_CLEARANCE = 3e-3
"""Each link of a digit still doing its deferred pre-shape keeps this far from the object and
its support [m] (or no nearer than its pre-shape's end, module docstring): the hardware (and
MuJoCo) follow the planned path only within a few degrees (3 deg at the 60 mm of a finger is
3 mm), and a digit that pushes a light object while the others close on it moves it away
from the grasp."""


class ObjectCheck(Protocol):
    """The grasp's object as the motion checks it (``MotionChecker``).

    Its ``distances`` to the object and to the ``support`` (None when nothing supports it),
    each with ``links(q, object_pose)`` giving every link's ``name`` and ``distance`` [m].
    """

    distances: Any
    support: Any


@dataclass(frozen=True)
class Deferred:
    """What a cut defers, as the object check needs it.

    Attributes:
        window: From the approach's start to when the last deferred digit is done [ms].
        done: When each digit is done with its pre-shape [ms].
        q_done: The configuration at the pre-shape's end [rad].
        columns: Each digit's coordinates (indices into ``q_done``).
    """

    window: tuple[int, int]
    done: dict[str, int]
    q_done: NDArray[np.float64]
    columns: dict[str, list[int]]

    def as_done(self, q: NDArray[np.float64], digit: str) -> NDArray[np.float64]:
        """``q`` [rad] with ``digit`` where its pre-shape ends."""
        out = np.array(q, dtype=float)
        out[self.columns[digit]] = self.q_done[self.columns[digit]]
        return out


def link_distances(check: ObjectCheck, q: Any, pose: pin.SE3) -> dict[str, float]:
    """Each link's distance to the object or its support, the nearer [m]."""
    out: dict[str, float] = {}
    for distances in (check.distances, check.support):
        if distances is not None:
            for link in distances.links(q, pose):
                out[link.name] = min(out.get(link.name, np.inf), float(link.distance))
    return out


def _near_digits(check: ObjectCheck, q: Any, pose: pin.SE3, digits: set[str],
                 deferred: Deferred) -> set[str]:
    """The ``digits`` with a link nearer to the object than it may come (module docstring)."""
    near: set[str] = set()
    ends: dict[str, dict[str, float]] = {}  # each digit's links with its pre-shape done [m]
    for name, distance in link_distances(check, q, pose).items():
        digit = name.split("_")[0]
        if digit in digits and digit not in near and distance < DEFER_CLEARANCE:
            if digit not in ends:
                ends[digit] = link_distances(check, deferred.as_done(q, digit), pose)
            if distance < min(DEFER_CLEARANCE, ends[digit][name]):
                near.add(digit)
    return near


def colliding_digits(check: ObjectCheck, plan: Plan, deferred: Deferred) -> set[str]:
    """The digits that come near the object while still pre-shaping (module docstring).

    The other digits are where they would be without the cut, at the same wrist pose (their
    pre-shape done during the approach, their closing after it): the motion checked them.
    """
    start, end = deferred.window[0] * 1e-3, deferred.window[1] * 1e-3
    near: set[str] = set()
    for t in np.append(np.arange(start, end, OBJECT_STEP), end):
        digits = {d for d, until in deferred.done.items() if until > t * 1e3} - near
        if not digits:
            continue
        pose = pin.SE3(np.asarray(plan.wrist_at(float(t)))).inverse()
        near |= _near_digits(check, plan.at(float(t)), pose, digits, deferred)
    return near
