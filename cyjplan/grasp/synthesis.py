"""Grasp synthesis: pull a posture template's pads onto an object with the QP engine.

Decision variables are the hand's joint coordinates and the object's pose in the palm frame
(equivalently the wrist pose in the object frame). Each iteration builds one QP in the step
``x = (dq, xi)`` (``xi`` the object twist at the palm origin, palm frame):

* objective: every template pad's signed distance to the object goes to zero, the palm's too
  for power grasps; small damping on both parts of the step;
* hard constraints: joint limits (narrowed to what the actuators can hold,
  :func:`cyjplan.tendons.reach.reachable_bounds`), a step bound, no hand shape closer than
  ``-penetration_slack`` to the object (velocity damper on coal signed distances), no two
  hand links closer than ``self_margin`` (same on the hand's own pairs), no hand shape
  closer than :data:`~cyjplan.grasp.support.TABLE_CLEARANCE` to what the object rests on
  (:mod:`cyjplan.grasp.support`; it moves with the object), and for precision grasps the
  palm kept clear.

A weaker alignment term turns each pad's outward normal against the object's surface normal
at its closest point (``n_pad + n_object = 0``), so that opposing pads face each other and
press along their normals (force closure needs opposed normals, not only touching pads).
A wrap of an elongated object also pulls the object's centre, along its axis, midway between
the outermost pads (``axial_weight``): otherwise the object slides along its axis until the
thumb meets an end face, and the hand holds one end of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..deadline import Deadline
from ..hand import Hand
from ..ik.terms import Bounds, Constraint, Objective
from ..taxonomy import Posture
from ..tendons.reach import held_angles, reachable_bounds, sma_coordinates
from .contact_geometry import (
    HandObjectDistances,
    JointJacobians,
    ObjectPart,
    Proximity,
    joint_jacobians,
    pad_normal,
    point_jacobian,
    rate_rows,
    self_distance_arrays,
    skews,
)
from .lateral import slide_rows, tilt_errors, tilted
from .opposition import (
    PadFrames,
    across_rows,
    antipodal_rows,
    opposition_rows,
    pad_frames,
    pad_link,
)
from .placement import ELONGATED
from .step_qp import least_squares, solve_step, step_box
from .support import TABLE_CLEARANCE
from .synthesis_settings import SynthesisSettings, default_settings

#: Least-squares rows of the synthesis objective: blocks of rows (each (k, nv + 6)), their
#: targets (k,) and weights (k,).
_Rows = tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray]]


@dataclass(frozen=True)
class SynthesisResult:
    """What one seed of the loop reached."""

    q: np.ndarray
    object_pose: pin.SE3
    pad_distances: dict[str, float]
    link_distances: dict[str, float]
    iterations: int
    converged: bool


class GraspSynthesis:
    """The iterative QP for one hand, object and posture."""

    def __init__(
        self,
        hand: Hand,
        parts: tuple[ObjectPart, ...],
        posture: Posture,
        settings: SynthesisSettings | None = None,
        support: tuple[ObjectPart, ...] = (),
    ):
        self.hand = hand
        self.posture = posture
        self.settings = settings or default_settings(posture)[0]
        self.pads = tuple(c for c in posture.contacts if c != "palm_center")
        self.distances = HandObjectDistances(hand, parts, self.pads)
        self.support = HandObjectDistances(hand, support) if support else None
        self._pad_normals = [pad_normal(hand, pad) for pad in self.pads]
        self._pad_links = [pad_link(hand, pad) for pad in self.pads]
        nv = hand.nv
        self._preshape = hand.q_from_joints(
            {k: v for k, v in posture.preshape.items() if k in hand.q_names}
        )
        closing = set(posture.digits)
        self._idle = np.array(
            [not any(name.startswith(d + "_") for d in closing) for name in hand.q_names]
        )
        spread = {k for k, v in posture.preshape.items() if k.endswith("_mcp_abd") and v != 0.0}
        # Joints move only where the actuators can hold them: an SMA-only joint stays on its
        # SMA's side, at rest if the pre-shape leaves it there, else at least its held angle
        # from rest (a barely heated wire cannot hold its return spring).
        self.lower, self.upper = reachable_bounds(hand)
        held = held_angles(hand)
        for j in np.flatnonzero(sma_coordinates(hand)):
            if self._preshape[j] == 0.0:
                self.lower[j] = self.upper[j] = 0.0
            elif self._preshape[j] > 0.0:
                self.lower[j] = max(self.lower[j], held[j])
            else:
                self.upper[j] = min(self.upper[j], held[j])
        self._lateral = np.array([name in spread for name in hand.q_names])
        self._jacobians: dict[int, np.ndarray] = {}  # frame Jacobians of the current q
        self._memo: dict[str, object] = {}  # this iteration's rows and errors (see _once)
        self._nv = nv
        points = np.vstack([np.asarray(part.shape.points()) for part in parts])
        extents = np.ptp(points, axis=0)
        longest = int(np.argmax(extents))
        self._long_axis = np.eye(3)[longest] if extents[longest] >= ELONGATED * np.delete(
            extents, longest).max() else None
        self._axis = self._long_axis

    def run(self, q0: np.ndarray, object_pose: pin.SE3, deadline: Deadline | None = None,
            axis: np.ndarray | None = None,
            limits: tuple[np.ndarray, np.ndarray] | None = None) -> SynthesisResult:
        """Iterate from ``q0`` [rad] and an object placement in the palm frame.

        ``axis``: the object's axis (object frame, unit) for a wrap's axial and side rows,
        where the object lies across the palm; None: its longest extent if elongated, else
        no such rows. ``limits``: this run's joint bounds (lower, upper) [rad], if not these.

        Raises:
            PlanningTimeout: ``deadline`` passed (checked every iteration).
        """
        s = self.settings
        hand = self.hand
        self._axis = self._long_axis if axis is None else np.asarray(axis, dtype=float)
        self._limits = (self.lower, self.upper) if limits is None else limits  # this run's
        q = np.clip(q0, *self._limits)
        pose = pin.SE3(object_pose)
        check = deadline.check if deadline is not None and math.isfinite(deadline.seconds) \
            else None
        converged = False
        steps = since = 0
        best = np.inf
        for iteration in range(1, s.iterations + 1):
            steps = iteration
            if check is not None:
                check("grasp synthesis")
            pin.computeJointJacobians(hand.model, hand.data, q)
            self._fresh()
            pin.updateFramePlacements(hand.model, hand.data)
            # shapes beyond the influence distance are neither constrained nor the deepest:
            # their distance to the object's hull (a lower bound) decides the same
            links, pads = self.distances.query(q, pose, within=s.influence)
            lowest, below = (self.support.within(q, pose, s.influence)
                             if self.support is not None else (np.inf, []))
            residual = max(abs(p.distance - s.target_distance) for p in pads) if pads else 0.0
            deepest = min(p.distance for p in links)
            clear = lowest > TABLE_CLEARANCE - 1e-4
            if (
                residual < s.tolerance
                and deepest > -s.penetration_slack - 1e-4
                and clear
                and self._misalignment(pose, pads, links) < s.alignment_tolerance
            ):
                converged = True
                break
            step = self._step(q, pose, links, pads, below)
            dq, xi = step[: self._nv], step[self._nv :]
            progress = residual + 2e-3 * self._misalignment(pose, pads, links)
            if progress < best - 5e-5:
                best, since = progress, 0
            else:
                since += 1
            if since >= s.patience and deepest > -s.penetration_slack - 1e-4 and clear:
                break  # no more progress: the pads that can touch do
            q = np.clip(q + dq, *self._limits)
            pose = pin.exp6(pin.Motion(xi[:3], xi[3:])) * pose
        pin.computeJointJacobians(hand.model, hand.data, q)
        self._fresh()
        pin.updateFramePlacements(hand.model, hand.data)
        links, pads = self.distances.query(q, pose)
        return SynthesisResult(
            q, pose, {p.name: p.distance for p in pads}, {p.name: p.distance for p in links},
            steps, converged,
        )

    def _fresh(self) -> None:
        """Forget the last iteration's Jacobians, rows and errors (a new ``q`` and pose)."""
        self._jacobians.clear()
        self._memo.clear()

    def _once(self, name: str, make):
        """``make()``, once per iteration.

        The rows and errors an iteration asks for twice (objective and misalignment) depend
        only on its ``q``, pose and distances.
        """
        if name not in self._memo:
            self._memo[name] = make()
        return self._memo[name]

    def _frame_jacobian(self, fid: int) -> np.ndarray:
        """A pad frame's Jacobian (6 x nv, LOCAL_WORLD_ALIGNED) at this iteration's ``q``."""
        J = self._jacobians.get(fid)
        if J is None:
            J = pin.getFrameJacobian(self.hand.model, self.hand.data, fid,
                                     pin.LOCAL_WORLD_ALIGNED)
            self._jacobians[fid] = J
        return J

    def _step(
        self, q, pose, links: list[Proximity], pads: list[Proximity], below: list[Proximity]
    ) -> np.ndarray:
        """One QP step ``x = (dq, xi)``: the objective, the constraints, the step's box."""
        shapes = [*pads, *links, *below]  # every distance rate of the iteration, in one go
        table = rate_rows(self.hand, shapes, self._joint_jacobians())
        self._memo["rates"] = (table, {id(p): k for k, p in enumerate(shapes)})
        objective = self._objective(q, *self._objective_rows(pose, links, pads))
        constraint = self._constraint(q, links, below)
        G, h = (None, None) if constraint is None else constraint
        bounds = self._step_bounds(q)
        return solve_step(objective.H, objective.c, G, h, bounds.lower, bounds.upper,
                          self.settings.solver)

    def _rate_rows(self, proximities: list[Proximity]) -> np.ndarray:
        """:func:`rate_rows` of ``proximities`` (k, nv + 6), from this iteration's table."""
        memo = self._memo.get("rates")
        if not isinstance(memo, tuple) or not all(id(p) in memo[1] for p in proximities):
            return rate_rows(self.hand, proximities, self._joint_jacobians())
        if not proximities:
            return np.zeros((0, self._nv + 6))
        table, index = memo
        return table[[index[id(p)] for p in proximities]]

    def _objective_rows(self, pose, links: list[Proximity], pads: list[Proximity]) -> _Rows:
        """Weighted least-squares rows: pads, opposition, across, antipodal, axial, side, palm."""
        s = self.settings
        n = self._nv + 6
        rows, targets, weights = self._pad_rows(pads)
        for more, target, weight in (
            (*self._opposition_rows(), s.alignment_weight),
            (*self._across_rows(), s.across_weight),
            (*self._antipodal_rows(links), s.antipodal_weight),
            (*self._axial_rows(pose, pads), s.axial_weight),
            (*slide_rows(self.hand, self._tilts(pose, pads + links), s.contact_gain),
             s.lateral_weight),
            (*self._palm_rows(links), 1.0),
        ):
            if len(target):
                rows.append(np.asarray(more).reshape(-1, n))
                targets.append(np.asarray(target, dtype=float))
                weights.append(np.full(len(target), float(weight)))
        return rows, targets, weights

    def _pad_rows(self, pads: list[Proximity]) -> _Rows:
        """Per pad: its distance to the object [m], then its normal against the object's."""
        s = self.settings
        if not pads:
            return [], [], []
        rates = self._rate_rows(pads)
        frames = self._frames()
        objects = np.array([pad.normal for pad in pads])
        # d(n_pad + u)/dt = w_link x n_pad + w_object x u
        blocks = np.concatenate([np.matmul(-skews(frames.normals), frames.angular),
                                 np.zeros((len(pads), 3, 3)), -skews(objects)], axis=2)
        errors = -s.contact_gain * (frames.normals + objects)
        distances = np.array([pad.distance for pad in pads])
        # per pad: its distance row, then its three alignment rows
        rows = np.concatenate([rates[:, None, :], blocks], axis=1).reshape(-1, self._nv + 6)
        targets = np.column_stack([-s.contact_gain * (distances - s.target_distance), errors])
        weights = np.tile([1.0, s.alignment_weight, s.alignment_weight, s.alignment_weight],
                          len(pads))
        return [rows], [targets.ravel()], [weights]

    def _axial_rows(self, pose, pads: list[Proximity]):
        """A wrap: the object's centre, along its axis, midway between the end pads [m]."""
        s = self.settings
        if not (s.axial_weight > 0.0 and self._axis is not None and pads):
            return [], []
        axis = pose.rotation @ self._axis
        centre = pose.translation
        along = [float(axis @ p.point_hand) for p in pads]
        middle = 0.5 * (min(along) + max(along))
        row = np.concatenate([np.zeros(self._nv), axis, np.cross(centre, axis)])
        return [row], [-s.contact_gain * (float(axis @ centre) - middle)]

    def _tilts(self, pose, shapes: list[Proximity]) -> list[tuple[Proximity, float]]:
        """:func:`~cyjplan.grasp.lateral.tilted` for a wrap of an elongated object, else []."""
        if not (self.settings.lateral_weight > 0.0 and self._axis is not None):
            return []
        return self._once("tilts", lambda: tilted(pose.rotation @ self._axis, shapes))

    def _palm_rows(self, links: list[Proximity]):
        """Power grasps with a palm contact: the palm's distance to the object [m]."""
        if not self.posture.palm_contact:
            return [], []
        s = self.settings
        palm = next(p for p in links if p.name == "palm")
        target = -s.contact_gain * (palm.distance - s.target_distance)
        return [self._rate_rows([palm])[0]], [target]

    def _objective(self, q, rows, targets, weights) -> Objective:
        """``H, c`` of the rows, the step damping and the holds on idle and spread joints."""
        s = self.settings
        nv, n = self._nv, self._nv + 6
        H, c = least_squares(rows, targets, weights, n)
        damping = np.concatenate([np.full(nv, s.damping_joint), np.full(6, s.damping_object)])
        # Digits that take no part in the grasp hold their pre-shape.
        hold = np.zeros(n)
        hold[:nv][self._idle] = 1e-2
        # A spread pre-shape's ab/ad joints keep it unless a contact needs them: a lateral load
        # is held by one SMA against a spring, or by the joint's stop when at a limit.
        hold[:nv][self._lateral & ~self._idle] = s.lateral_hold
        H += np.diag(damping + hold)
        c[:nv] -= hold[:nv] * (self._preshape - q)
        return Objective(H, c)

    def _constraint(
        self, q, links: list[Proximity], below: list[Proximity]
    ) -> Constraint | None:
        """Velocity dampers: hand-object, hand-support and hand-hand distances [m]."""
        s = self.settings
        jacobians = self._joint_jacobians()
        near = [link for link in links if link.distance <= s.influence]
        under = [link for link in below if link.distance <= s.influence]
        clearances = [s.palm_clearance if link.name == "palm" and self.posture.kind == "precision"
                      else -s.penetration_slack for link in near]
        own, own_distances = self_distance_arrays(self.distances, q, 0.01, jacobians)
        if not (near or under or len(own)):
            return None
        G = np.vstack([
            -self._rate_rows(near), -self._rate_rows(under),
            -np.hstack([own, np.zeros((len(own), 6))]),
        ])
        h = np.concatenate([
            0.5 * (np.array([link.distance for link in near]) - np.array(clearances)),
            0.5 * (np.array([link.distance for link in under]) - TABLE_CLEARANCE),
            0.5 * (own_distances - s.self_margin),
        ])
        return Constraint(G, h)

    def _step_bounds(self, q) -> Bounds:
        """Joints within their held ranges and step [rad]; the object's step [m, rad]."""
        s = self.settings
        lower, upper = self._limits
        return step_box(q, lower, upper, s.max_joint_step, s.max_object_step)

    def _misalignment(self, pose, pads: list[Proximity], links: list[Proximity]) -> float:
        """Largest |n_pad + n_object| over the pads, and the thumb's opposition error."""
        return self._once("misalignment", lambda: self._misalign(pose, pads, links))

    def _misalign(self, pose, pads: list[Proximity], links: list[Proximity]) -> float:
        normals = self._frames().normals if pads else np.zeros((0, 3))
        errors = [float(np.linalg.norm(n + p.normal)) for n, p in zip(normals, pads, strict=True)]
        errors.extend(tilt_errors(self._tilts(pose, pads + links),
                                  self.settings.alignment_tolerance))
        for _, error in (self._opposition_rows(), self._antipodal_rows(links)):
            if error:
                errors.append(float(np.linalg.norm(error)) / self.settings.contact_gain)
        if self.settings.across_weight > 0.0:
            _, across = self._across_rows()
            if across:  # 5 mm off the line counts as one unit of misalignment
                errors.append(float(np.linalg.norm(across)) / self.settings.contact_gain / 5e-3)
        return max(errors, default=0.0)

    def _frames(self) -> PadFrames:
        """The pads' placements and Jacobians at this iteration's ``q``."""
        return self._once("frames", lambda: pad_frames(self.hand, self.pads, self._pad_normals,
                                                       self._frame_jacobian))

    def _opposition_rows(self):
        """Precision grasps: the thumb pad faces the mean of the other pads (opposition)."""
        if self.posture.kind != "precision":
            return [], []
        return self._once("opposition", lambda: opposition_rows(
            self.pads, self._frames(), self.settings.contact_gain))

    def _across_rows(self):
        """Precision grasps: the thumb pad across from the other pads (:func:`across_rows`)."""
        if self.posture.kind != "precision":
            return [], []
        return self._once("across", lambda: across_rows(
            self.pads, self._frames(), self.settings.contact_gain))

    def _antipodal_rows(self, links: list[Proximity]):
        """A two-pad pinch: the object's normals under the pads' links along their line.

        The links' witness points, not the pad points: the capsules touch there.
        """
        return self._once("antipodal", lambda: self._antipodal(links))

    def _antipodal(self, links: list[Proximity]):
        if (self.posture.kind != "precision" or self.posture.thumb != "opposed"
                or self.settings.antipodal_weight <= 0.0 or len(self._pad_links) != 2):
            return [], []
        near = {p.name: p for p in links}
        pair = [near[name] for name in self._pad_links if name in near]
        if len(pair) != 2:
            return [], []
        linear = np.array([point_jacobian(self.hand, p.joint, p.point_hand) for p in pair])
        return antipodal_rows(np.array([p.point_hand for p in pair]),
                              np.array([p.normal for p in pair]), linear,
                              self.settings.contact_gain)

    def _joint_jacobians(self) -> JointJacobians:
        """Every joint's Jacobian at this iteration's ``q`` (read once)."""
        return self._once("joints", lambda: joint_jacobians(self.hand))
