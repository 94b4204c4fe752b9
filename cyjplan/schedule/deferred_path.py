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

from ..hand import Hand
from ..motion.plan import Plan
from ..motion.sweep import MARGIN, Sweep

OBJECT_STEP = 0.05
"""Time between object checks of the planned path while a deferred digit moves [s]."""

DEFER_CLEARANCE = 3e-3
"""Each link of a digit still doing its deferred pre-shape keeps this far from the object and
its support [m] (or no nearer than its pre-shape's end, module docstring): the hardware (and
MuJoCo) follow the planned path only within a few degrees (3 deg at the 60 mm of a finger is
3 mm), and a digit that pushes a light object while the others close on it moves it away
from the grasp."""


SAME_DISTANCE = 1e-7
"""Two distances this close are the same one [m]: a link whose nearest point does not move
with the deferred joints (a middle phalanx nearest at its PIP) is measured again at its
pre-shape's end with rounding noise only."""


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


class PathCheck:
    """An object check that remembers what it measured and skips what is surely clear.

    The distances depend only on the configuration and the wrist pose, so each pair measured
    is kept (the search re-checks the same samples). With the hand's :class:`Sweep`, a
    sample need not be measured when every link still checked, its last measured distance
    less how far it can have moved since (and :data:`~cyjplan.motion.sweep.MARGIN`), is at
    :data:`DEFER_CLEARANCE` or farther: such a link is not near, whatever its distance.

    Args:
        check: The object check.
        hand: The hand (its :class:`Sweep`); None measures every sample.
    """

    def __init__(self, check: ObjectCheck, hand: Hand | None = None):
        self.check = check
        self.sweep = Sweep(hand) if hand is not None else None
        self._memo: dict[bytes, dict[str, float]] = {}
        self._names: list[str] = []
        self._rows: dict[str, list[int]] = {}  # each digit's links (collision shape order)
        if hand is not None:
            self._names = [g.name.removesuffix("_collision")
                           for g in hand.collision_model.geometryObjects]
            for i, name in enumerate(self._names):
                self._rows.setdefault(name.split("_")[0], []).append(i)

    def distances(self, q: NDArray[np.float64], pose: pin.SE3) -> dict[str, float]:
        """:func:`link_distances` at ``q`` [rad] and ``pose``, measured once."""
        key = np.asarray(q, dtype=float).tobytes() + np.asarray(pose.homogeneous).tobytes()
        if key not in self._memo:
            self._memo[key] = link_distances(self.check, q, pose)
        return self._memo[key]

    def clear(self, last: tuple[NDArray[np.float64], pin.SE3, dict[str, float]],
              q: NDArray[np.float64], wrist: pin.SE3, digits: set[str]) -> bool:
        """Whether the ``digits``' links are surely clear at ``q``, ``wrist`` (class docstring).

        ``last`` is the last sample measured: its configuration, wrist and distances.
        """
        if self.sweep is None or any(d not in self._rows for d in digits):
            return False
        q0, wrist0, measured = last
        moved = self.sweep.relative(np.asarray(q, dtype=float) - q0, wrist0, wrist)
        for digit in digits:
            for i in self._rows[digit]:
                bound = measured.get(self._names[i], -np.inf) - moved[i] - MARGIN
                if not bound >= DEFER_CLEARANCE:
                    return False
        return True


def _near_digits(check: PathCheck, q: Any, pose: pin.SE3, measured: dict[str, float],
                 digits: set[str], deferred: Deferred) -> set[str]:
    """The ``digits`` with a link nearer to the object than it may come (module docstring)."""
    near: set[str] = set()
    ends: dict[str, dict[str, float]] = {}  # each digit's links with its pre-shape done [m]
    for name, distance in measured.items():
        digit = name.split("_")[0]
        if digit in digits and digit not in near and distance < DEFER_CLEARANCE:
            if digit not in ends:
                ends[digit] = check.distances(deferred.as_done(q, digit), pose)
            if distance < min(DEFER_CLEARANCE, ends[digit][name] - SAME_DISTANCE):
                near.add(digit)
    return near


def colliding_digits(check: ObjectCheck | PathCheck, plan: Plan, deferred: Deferred) -> set[str]:
    """The digits that come near the object while still pre-shaping (module docstring).

    The other digits are where they would be without the cut, at the same wrist pose (their
    pre-shape done during the approach, their closing after it): the motion checked them.
    A :class:`PathCheck` gives the same digits with fewer distance queries.
    """
    path = check if isinstance(check, PathCheck) else PathCheck(check)
    start, end = deferred.window[0] * 1e-3, deferred.window[1] * 1e-3
    near: set[str] = set()
    last: tuple[NDArray[np.float64], pin.SE3, dict[str, float]] | None = None
    for t in np.append(np.arange(start, end, OBJECT_STEP), end):
        digits = {d for d, until in deferred.done.items() if until > t * 1e3} - near
        if not digits:
            continue
        wrist = pin.SE3(np.asarray(plan.wrist_at(float(t))))
        q = np.asarray(plan.at(float(t)), dtype=float)
        if last is not None and path.clear(last, q, wrist, digits):
            continue
        pose = wrist.inverse()
        measured = path.distances(q, pose)
        last = (q, wrist, measured)
        near |= _near_digits(path, q, pose, measured, digits, deferred)
    return near
