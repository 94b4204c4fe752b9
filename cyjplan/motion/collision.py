"""Collision checks of a grasp's motion: :class:`MotionChecker`.

Samples are checked with the hand's coal capsules against the object's convex parts, against
what the object rests on (:mod:`cyjplan.grasp.support`) and against each other. The links
that touch the object at the grasp (its contact links, and any other link that meets the
convex parts there: they hull the mesh the grasp was planned on, so a link a fraction of a
millimetre off the mesh may overlap them) may touch it at any sample, overlapping at most
:data:`CONTACT_OVERLAP`; every other link keeps :data:`CLEARANCE`; no link may touch the
support. The checker also opens a configuration until it clears the object
(:meth:`MotionChecker.opened`) and finds the closing path of digits that stop where they
touch (:meth:`MotionChecker.closing_path`).

Units: [m], [rad].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..deadline import Deadline
from ..grasp import Grasp
from ..grasp.contact_geometry import HandObjectDistances, point_jacobian, self_distance_rows
from ..grasp.object_parts import convex_parts
from ..grasp.support import support_of
from ..hand import Hand
from ..ik import CollisionLimit, Configuration, ConfigurationLimit, PostureTask, converge
from ..objects import GraspObject
from ..taxonomy import posture as get_posture
from ..tendons.reach import reachable_bounds, sma_coordinates
from .clearance import Bounds, Clearance
from .phase import Phase
from .sweep import MARGIN, Sweep

CLEARANCE = 0.0  # [m] smallest hand-object distance away from intended contacts
CONTACT_OVERLAP = 1e-3  # [m] deepest overlap allowed at an intended contact (the grasp's own bound)
MAX_JOINT_STEP = np.radians(1.0)  # [rad] between collision-checked samples
STALLED = 1e-5  # [rad] the opening stops where its steps are smaller


class MotionChecker:
    """Collision checks of a grasp's motion samples against the object and the hand itself.

    Args:
        hand: The hand.
        obj: The object.
        grasp: The grasp the motion ends in.
        deadline: The motion's time bound; each check raises
            :class:`~cyjplan.exceptions.PlanningTimeout` (stage ``"motion"``) once it is up.
    """

    def __init__(self, hand: Hand, obj: GraspObject, grasp: Grasp,
                 deadline: Deadline | None = None):
        self.hand = hand
        self.grasp = grasp
        self.deadline = deadline or Deadline()
        self.distances = HandObjectDistances(hand, convex_parts(obj))
        parts = support_of(obj, get_posture(grasp.posture)).parts()
        self.support = HandObjectDistances(hand, parts) if parts else None
        # the grasp's contact links, and any other link that meets the convex parts at the
        # grasp itself: the motion ends there, so each may touch as a contact link does
        at_grasp = self.distances.links(np.array(grasp.q), pin.SE3(np.array(grasp.wrist)).inverse())
        self.touching = set(grasp.contact_links) | {
            link.name for link in at_grasp if link.distance < CLEARANCE}
        touching = np.array([name in self.touching for name in self.distances.names])
        # per link (distances.names order): how far it may come into the object [m], and
        # the distance below which a sample fails [m]
        self._allowance = np.where(touching, CONTACT_OVERLAP, -CLEARANCE)
        self._floors = np.where(touching, -CONTACT_OVERLAP, CLEARANCE - 1e-4)
        self._limits: dict[bytes, CollisionLimit] = {}
        self._sweep = Sweep(hand)
        # per obstacle: its clearance, bounds along the margin queries, offsets [m]
        self._margins: list[tuple[Clearance, Bounds, np.ndarray]] | None = None
        self._object = Clearance(self.distances, self._sweep)
        self._below = (Clearance(self.support, self._sweep) if self.support is not None
                       else None)

    def opened(self, q: np.ndarray, wrists: list[pin.SE3], clearance: float = 3e-3,
               fixed: np.ndarray | None = None):
        """Open ``q`` until every link clears the object, its support and the others.

        ``clearance`` [m] is the distance kept; the coordinates in the mask ``fixed`` stay.

        Gradient steps on the link-object distances (the rows of the distance rates), the
        wrist held, joints kept where the actuators hold them, at most 40, stopping once no
        joint moves by :data:`STALLED`; returns the configuration reached.
        """
        hand = self.hand
        q = q.copy()
        lower, upper = reachable_bounds(hand)
        poses = [wrist.inverse() for wrist in wrists]
        models = [m for m in (self._object, self._below) if m is not None]
        # per model, wrist pose and (link, part) pair: a lower bound [m] of the distance; a
        # pair bounded at the clearance or farther gives no row and is not measured
        bounds = [np.full((len(poses), *m.shape), -np.inf) for m in models]
        for _ in range(40):
            self.deadline.check("motion")
            pin.computeJointJacobians(hand.model, hand.data, q)
            rows, gaps = [], []
            unsure = [b < clearance + MARGIN for b in bounds]
            anything = [np.any(u, axis=(1, 2)) for u in unsure]
            for w, pose in enumerate(poses):
                for m, model in enumerate(models):  # the object's rows, then the support's
                    if not anything[m][w]:
                        continue
                    for link in model.near_links(q, pose, clearance, unsure[m][w], bounds[m][w]):
                        J = point_jacobian(hand, link.joint, link.point_hand)
                        rows.append(link.normal @ J)
                        gaps.append(clearance + 1e-3 - link.distance)
            moved = opening_step(self.distances, q, clearance, rows, gaps, fixed,
                                 (lower, upper))
            if moved is None:
                break
            reach = self._sweep.joints(moved - q)[:, None]
            for b in bounds:
                b -= reach
            q = moved
        return q

    def raised(self, wrist: pin.SE3, q: np.ndarray, clearance: float = 3e-3) -> pin.SE3:
        """``wrist`` moved up [m, world z] until the hand at ``q`` clears the support."""
        if self._below is None:
            return wrist
        low = self._below.nearest(q, wrist.inverse())[0]
        if low >= clearance:
            return wrist
        return pin.SE3(wrist.rotation, wrist.translation + [0.0, 0.0, clearance - low])

    def _collision_limit(self, wrist: pin.SE3) -> CollisionLimit:
        """The closing's collision limit with the object and its support at ``wrist``.

        Built once per wrist pose (each obstacle added rebuilds the limit's pairs, which cost
        more than the closing's QP steps) and reused by every closing from there.
        """
        key = wrist.homogeneous.tobytes()
        if key not in self._limits:
            limit = CollisionLimit(self.hand, safety_distance=-5e-4, influence_distance=0.01)
            object_pose = wrist.inverse()
            for i, part in enumerate(self.distances.parts):
                limit.add_obstacle(f"object_{i}", part.shape, object_pose * part.placement)
            for i, part in enumerate(self.support.parts if self.support is not None else ()):
                limit.add_obstacle(f"support_{i}", part.shape, object_pose * part.placement)
            self._limits[key] = limit
        return self._limits[key]

    def closing_path(self, q: np.ndarray, target: np.ndarray, wrist: pin.SE3):
        """Waypoints from ``q`` to ``target`` [rad] by QP-IK with hard collision limits.

        A posture task pulls towards ``target``; a :class:`~cyjplan.ik.CollisionLimit` keeps
        every link off the object and off the others, so the digit stops where it touches;
        the last waypoint is ``target`` itself (the grasp's contacts, within 0.5 mm).
        """
        self.deadline.check("motion")
        configuration = Configuration(self.hand, q)
        task = PostureTask(cost=1.0, gain=0.5)
        task.set_target(target)
        limit = self._collision_limit(wrist)
        # within what the actuators can hold; an SMA-only coordinate only between its start
        # and its target (never onto its return spring's side)
        bounds = ConfigurationLimit(self.hand)
        bounds.lower, bounds.upper = reachable_bounds(self.hand)
        sma = sma_coordinates(self.hand)
        bounds.lower[sma] = np.minimum(q, target)[sma]
        bounds.upper[sma] = np.maximum(q, target)[sma]
        # stops at the target, where a step is under 1e-5 rad (blocked: the digit touches)
        # or where the limits admit no step (as blocked)
        closed = converge(
            configuration, [task], 1.0, limits=[bounds, limit], max_steps=60,
            tolerance=1e-5, norm_ord=np.inf, apply_small_step=False,
            max_displacement=MAX_JOINT_STEP * 4, safety_break=False, record=True,
            goal=lambda c: bool(np.max(np.abs(target - c.q)) < np.radians(0.5)),
        )
        return [*closed.path[1:], target]

    def margin(self, q: np.ndarray, wrist: pin.SE3, above: float = -np.inf) -> float:
        """How far [m] the hand at ``q`` and ``wrist`` is from failing the object checks.

        The smallest of: each link's distance to the object beyond what it may overlap
        (:data:`CONTACT_OVERLAP` for the grasp's contact links, :data:`CLEARANCE` for the
        others) and each link's distance to the support; negative where
        :meth:`first_collision` fails the sample. Exact unless it is below ``above`` [m]:
        then some value below ``above`` (the search of a way out compares margins with the
        best so far, and with 0).
        """
        self.deadline.check("motion")
        pose = wrist.inverse()
        if self._margins is None:
            self._margins = [(self._object, Bounds(self._object), self._allowance)]
            if self._below is not None:
                self._margins.append((self._below, Bounds(self._below),
                                      np.full(len(self._below.names), -CLEARANCE)))
        out = np.inf
        for clearance, bounds, offsets in self._margins:
            bounds.move(q, wrist)
            out = min(out, clearance.lowest(q, pose, offsets, min(above, out), bounds))
        return float(out)

    def first_collision(self, samples) -> str | None:
        """Description of the first colliding sample, or None.

        In ``squeeze`` and ``lift`` the commanded flexion goes past the contacts; the hand
        itself stays at the grasp, so those samples are checked at the grasp configuration.
        """
        self.deadline.check("motion")
        hand = self.hand
        selves: dict[bytes, tuple] = {}  # the approach's samples share one configuration
        # lower bounds of the distances along the samples: a link bounded above its floor
        # is not measured
        below = Bounds(self._below) if self._below is not None else None
        against = Bounds(self._object)
        for q, wrist, phase, _ in samples:
            physical = self.grasp.q if phase.phase in (Phase.SQUEEZE, Phase.LIFT) else q
            key = np.asarray(physical).tobytes()
            if key not in selves:
                selves[key] = hand.min_self_distance(physical)
            self_distance, pair = selves[key]
            if self_distance < -1e-4:
                return f"self-collision {pair[0]}-{pair[1]} in phase {phase}"
            pose = wrist.inverse()
            if self._below is not None and below is not None:
                below.move(physical, wrist)
                low, name = self._below.nearest(physical, pose, below, CLEARANCE - 1e-4)
                if low < CLEARANCE - 1e-4:
                    return (f"{name} hits what the object rests on "
                            f"({low * 1e3:.1f} mm) in phase {phase}")
            against.move(physical, wrist)
            if phase.phase is Phase.LIFT:
                continue  # the object moves with the hand
            hit = self._object.first_below(physical, pose, self._floors, against)
            if hit is not None:
                return (f"{self.distances.names[hit[0]]} hits the object "
                        f"({hit[1] * 1e3:.1f} mm) in phase {phase}")
        return None


def opening_step(distances: HandObjectDistances, q: np.ndarray, clearance: float,
                 rows: list, gaps: list, fixed: np.ndarray | None,
                 bounds: tuple[np.ndarray, np.ndarray]) -> np.ndarray | None:
    """One gradient step of :meth:`MotionChecker.opened` [rad], or None where it stops.

    ``rows`` are the links' distance rates (d distance / d q), ``gaps`` [m] what each
    distance lacks of ``clearance`` + 1 mm; the hand's own pairs nearer than ``clearance``
    [m] are added (:func:`~cyjplan.grasp.contact_geometry.self_distance_rows`). The step is
    regularised least squares, at most 0.1 rad a coordinate, within ``bounds``; it stops with
    no row, no free joint moving a row, or a step under :data:`STALLED`.
    """
    for row, distance in self_distance_rows(distances, q, clearance):
        rows.append(row)
        gaps.append(clearance + 1e-3 - distance)
    if not rows:
        return None
    A, b = np.array(rows), np.array(gaps)
    if fixed is not None:
        A[:, fixed] = 0.0
    if not np.any(A):
        return None  # only links no free joint moves (the palm at the grasp) are close
    step = np.linalg.lstsq(A.T @ A + 1e-6 * np.eye(A.shape[1]), A.T @ b, rcond=None)[0]
    moved = np.clip(q + np.clip(step, -0.1, 0.1), *bounds)
    if np.max(np.abs(moved - q)) < STALLED:
        return None  # stalled (at the bounds, or only what cannot clear is left)
    return moved
