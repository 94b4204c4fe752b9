"""The motion's distance checks of the hand against an object: :class:`Clearance`.

A check needs to know whether a link is nearer than some floor, and the link's distance where
it is: it reads coal's distances from the result arrays (witness points only where a check
uses them) and measures only the (link, part) pairs whose distance it does not already know
to be above the floor. :class:`Bounds` keeps a lower bound of every pair's distance along a
sequence of hand states: the last measured distance less how far the link can have moved
since (:class:`~cyjplan.motion.sweep.Sweep`), so a pair whose bound stays above the floor
with :data:`~cyjplan.motion.sweep.MARGIN` to spare cannot have come below it. Every answer is
the one measuring every pair gives, bit for bit (each pair starts from GJK's default guess,
so a measured value does not depend on what else was measured).

Units: [m], [rad].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput
from ..grasp.contact_geometry import HandObjectDistances, Proximity, witnesses
from .sweep import MARGIN, Sweep

READ_ALL = 0.25
"""Above this share of the pairs measured, every result is read in one pass."""

SELECT_PARTS = 2
"""From this many parts on, only the unsure pairs are measured; below, every pair of a state
with any unsure pair is (selecting them costs more than the few distances saved)."""


class Clearance:
    """Distances of the hand's links to one object (or what it rests on), for the checks.

    Args:
        distances: The hand-object distance model (without pads).
        sweep: The hand's displacement bounds.
    """

    def __init__(self, distances: HandObjectDistances, sweep: Sweep):
        if distances.pads:
            raise InvalidInput("the motion's clearance checks take a distance model without "
                               f"pads, got pads {distances.pads}")
        self.distances = distances
        self.sweep = sweep
        self.names = distances.names
        self.shape = (len(self.names), len(distances.parts))

    def table(self, q: np.ndarray, object_pose: pin.SE3, pairs: np.ndarray | None = None,
              measured: tuple[list, int] | None = None) -> tuple[np.ndarray, list, int]:
        """Each (link, part) pair's distance [m] (inf where not in the mask ``pairs``).

        Also returns coal's results and the index of the first nearest measured pair;
        ``measured``: those of every pair, measured already at this state.
        """
        if pairs is not None and self.shape[1] < SELECT_PARTS:
            pairs = None
        results, nearest = measured or self.distances.pair_distances(q, object_pose, pairs)
        count = self.shape[0] * self.shape[1]
        if pairs is None or np.count_nonzero(pairs) > READ_ALL * count:
            values = np.fromiter((r.min_distance for r in results), float, len(results))
            table = values[:count].reshape(self.shape)
            return (table if pairs is None else np.where(pairs, table, np.inf)), results, nearest
        table = np.full(self.shape, np.inf)
        index = np.flatnonzero(pairs)
        table.flat[index] = [results[int(k)].min_distance for k in index]
        return table, results, nearest

    def _measured(self, q: np.ndarray, object_pose: pin.SE3, pairs: np.ndarray | None,
                  learn: np.ndarray | None, enough: float
                  ) -> tuple[np.ndarray | None, list, int]:
        """:meth:`table`, the measured distances [m] copied into ``learn``.

        The table is None where the parts are few (every pair is measured) and the nearest
        pair is at ``enough`` [m] or farther: its distance then bounds every pair in ``learn``.
        """
        measured = None
        if self.shape[1] < SELECT_PARTS:
            measured = self.distances.pair_distances(q, object_pose)
            results, nearest = measured
            low = results[nearest].min_distance
            if low >= enough:
                if learn is not None:
                    learn[...] = low
                return None, results, nearest
        table, results, nearest = self.table(q, object_pose, pairs, measured)
        if learn is not None:
            known = np.isfinite(table)
            learn[known] = table[known]
        return table, results, nearest

    def shape_distances(self, q: np.ndarray, object_pose: pin.SE3) -> np.ndarray:
        """Each link's distance [m] to the object (smallest over the parts), names order."""
        return self.table(q, object_pose)[0].min(axis=1)

    def nearest(self, q: np.ndarray, object_pose: pin.SE3, bounds: Bounds | None = None,
                floor: float = -np.inf) -> tuple[float, str]:
        """The smallest link distance [m] and that link (the first nearest one).

        With ``bounds``, only the pairs that may be below ``floor`` [m] are measured: the
        answer is exact where it is below ``floor``, and otherwise at or above it.
        """
        pairs = None if bounds is None else bounds.unsure(floor)
        if pairs is not None and not pairs.any():
            return np.inf, self.names[0]
        _, results, k = self._measured(q, object_pose, pairs,
                                       None if bounds is None else bounds.values, np.inf)
        return float(results[k].min_distance), self.names[k // self.shape[1]]

    def first_below(self, q: np.ndarray, object_pose: pin.SE3, floors: np.ndarray,
                    bounds: Bounds | None = None) -> tuple[int, float] | None:
        """The first link (names index) nearer than its floor [m], and its distance [m]."""
        pairs = None if bounds is None else bounds.unsure(floors)
        if pairs is not None and not pairs.any():
            return None
        table, results, k = self._measured(q, object_pose, pairs,
                                           None if bounds is None else bounds.values,
                                           float(np.max(floors)))
        if table is None or results[k].min_distance >= np.max(floors):
            return None
        distances = table.min(axis=1)
        below = np.flatnonzero(distances < floors)
        return (int(below[0]), float(distances[below[0]])) if len(below) else None

    def lowest(self, q: np.ndarray, object_pose: pin.SE3, offsets: np.ndarray,
               above: float, bounds: Bounds) -> float:
        """The smallest link distance plus its offset [m] (one per link).

        Exact unless it is below ``above`` [m]: then some value below ``above``. The pairs
        that may be below ``above`` are measured first, then (if none is) those that may be
        below the smallest value found.
        """
        shift = offsets[:, None]
        low, done = np.inf, np.zeros(self.shape, dtype=bool)
        for phase in range(2):
            limit = above if phase == 0 else low
            pairs = (bounds.values + shift < limit + MARGIN) & ~done
            if not pairs.any():
                continue
            table, _, _ = self.table(q, object_pose, pairs)
            bounds.learn(table)
            done |= np.isfinite(table)
            low = min(low, float(np.min(table + shift)))
            if low < above:
                return low
        return low

    def near_links(self, q: np.ndarray, object_pose: pin.SE3, below: float,
                   pairs: np.ndarray | None = None, learn: np.ndarray | None = None
                   ) -> list[Proximity]:
        """The links nearer than ``below`` [m], names order, with their witness points.

        The values of :meth:`HandObjectDistances.links`, bit for bit, where every pair not
        in the mask ``pairs`` is known to be at ``below`` or farther (by
        :data:`~cyjplan.motion.sweep.MARGIN`). ``learn`` (an array like :attr:`Bounds.values`)
        takes the measured distances [m] (or a lower bound of them).
        """
        table, results, _ = self._measured(q, object_pose, pairs, learn, below)
        if table is None:
            return []
        best = table.argmin(axis=1)
        distances = table[np.arange(len(best)), best]
        count, joints = self.shape[1], self.distances.joints
        return [Proximity(self.names[i], *witnesses(results[i * count + int(best[i])]),
                          joints[i])
                for i in map(int, np.flatnonzero(distances < below))]


class Bounds:
    """Lower bounds [m] of every (link, part) distance of a :class:`Clearance`.

    Call :meth:`move` with each new hand state (configuration, wrist: the palm in the object
    frame) before asking; a measurement refines the bounds of the pairs it measured.
    """

    def __init__(self, clearance: Clearance):
        self.sweep = clearance.sweep
        self.values = np.full(clearance.shape, -np.inf)
        self._state: tuple[np.ndarray, pin.SE3] | None = None

    def move(self, q: np.ndarray, wrist: pin.SE3) -> None:
        """The hand is now at ``q`` [rad] with the wrist at ``wrist``."""
        if self._state is not None:
            q0, wrist0 = self._state
            self.values -= self.sweep.relative(q - q0, wrist0, wrist)[:, None]
        self._state = (np.array(q, dtype=float), wrist)

    def unsure(self, floors: float | np.ndarray) -> np.ndarray:
        """Mask of the pairs that may be below ``floors`` [m] (one per link, or one)."""
        return self.values < np.reshape(floors, (-1, 1)) + MARGIN

    def learn(self, table: np.ndarray) -> None:
        """Take the measured distances [m] (inf: not measured) as the pairs' bounds."""
        measured = np.isfinite(table)
        self.values[measured] = table[measured]
