r"""How robust is a grasp? Holding under pose, mass and friction errors; pinch antipodality.

A grasp that holds its object exactly where the planner put it may still drop it in the
simulator or on the real hand: the object sits a few millimetres off, weighs more than its
label says, is more slippery. :func:`robustness` scores a :class:`~cyjplan.grasp.Grasp` for
that:

- **holding under perturbations**: for each of a small deterministic set of object pose
  errors (:func:`pose_perturbations`: the nominal pose, +-3 mm along each object axis,
  +-5 deg about each), the hand's contact points, fixed in the palm frame, are carried into
  the moved object's frame and projected onto its surface (the contact slides on the
  surface, its normal tilts with it), and the tendon LP of :mod:`cyjplan.grasp.holding` asks
  whether the actuators hold :data:`MASS_FACTOR` times the object's mass (the tendons, springs
  and stops only: the joints' dry friction is a reserve of the nominal check, not a margin),
  at each friction coefficient of :data:`FRICTIONS` (the range 0.3-0.7; the low end binds,
  as a larger coefficient only widens the cones, but a grasp holding at 0.5 and 0.7 is better
  than one holding nowhere);
- **antipodality** of two-digit pinches (:func:`antipodal_margin`): the angle between the
  pinch line and each pad's inward normal must stay inside the friction cone,
  :math:`\arctan\mu`;
- **a palm contact** in power grasps;
- **the contacts the closing makes** (:mod:`cyjplan.grasp.closing_contacts`: each digit stops
  on the object where its first link touches; links a touch leaves short of the object do
  not count): the tendon LP over those must hold the object's mass, as MuJoCo keeps only
  those.

The score (:class:`Robustness`) orders candidate grasps; the reasons say what falls short.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..exceptions import InvalidInput
from ..hand import Hand
from ..objects import GraspObject
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .closing_contacts import closing_margin, digit_of
from .contact_geometry import HandObjectDistances
from .grasp import Grasp
from .holding import DIRECTIONS, ContactSet, Statics, max_object_mass
from .object_parts import collided_normal_error, convex_parts

POSE_SHIFT = 3e-3
"""Object position error tested along each object axis [m]."""

POSE_TILT = math.radians(5.0)
"""Object orientation error tested about each object axis [rad]."""

MASS_FACTOR = 1.3
"""The mass held, as a multiple of the object's mass (+30 %)."""

FRICTIONS = (0.3, 0.5, 0.7)
"""Coulomb friction coefficients the grasp is tested at (the range 0.3-0.7)."""

MARGIN_CAP = 2.0
"""A holding margin above this counts as this much in the score."""


@dataclass(frozen=True)
class Robustness:
    """How robust a grasp is (:func:`robustness`).

    Attributes:
        score: In [-1, 1], higher is more robust: the mean of the hold fraction, the mean
            holding margin (each capped at :data:`MARGIN_CAP`, divided by it), for pinches the
            antipodal margin over the cone half-angle (clipped to [-1, 1]), for power grasps
            1 with a palm contact and 0 without, and the closing's margin (capped at
            :data:`MARGIN_CAP`, divided by it).
        holds_fraction: Fraction of the (perturbed pose, friction) pairs at which the
            tendons hold :data:`MASS_FACTOR` times the mass (dimensionless).
        worst_margin: Smallest, over those pairs, of the mass the tendons hold over the mass
            required (dimensionless; >= 1 holds everywhere).
        antipodal_margin_deg: For a two-digit pinch, the friction cone's half-angle minus the
            larger angle between the pinch line and a pad's inward normal, for the best pair
            of the two pads' contacts (:func:`pinch_margin`) [deg] (the object's friction;
            negative: outside the cone); None for other grasps.
        palm_contact: Whether the palm touches the object.
        reasons: What falls short, in words (empty when nothing does).
        closing_margin: The mass the contacts the closing makes hold over the object's
            mass (:func:`~cyjplan.grasp.closing_contacts.closing_margin`, dimensionless;
            below 1 the closing is predicted to let the object slip).
    """

    score: float
    holds_fraction: float
    worst_margin: float
    antipodal_margin_deg: float | None
    palm_contact: bool
    reasons: tuple[str, ...]
    closing_margin: float = math.inf

    @property
    def robust(self) -> bool:
        """Whether nothing falls short."""
        return not self.reasons


def pose_perturbations(shift: float = POSE_SHIFT, tilt: float = POSE_TILT) -> tuple[pin.SE3, ...]:
    """The object pose errors tested: identity, then +-shift along x, y, z, +-tilt about them.

    Args:
        shift: Position error [m].
        tilt: Orientation error [rad], about the object frame's origin.

    Returns:
        13 displacements of the object, expressed in its own frame (deterministic).
    """
    out = [pin.SE3.Identity()]
    for axis in np.eye(3):
        for sign in (1.0, -1.0):
            out.append(pin.SE3(np.eye(3), sign * shift * axis))
    for axis in np.eye(3):
        for sign in (1.0, -1.0):
            out.append(pin.SE3(pin.exp3(sign * tilt * axis), np.zeros(3)))
    return tuple(out)


def perturbed_contacts(obj: GraspObject, contacts: ContactSet, error: pin.SE3) -> ContactSet:
    """The contacts once the object is displaced by ``error`` while the hand stays put.

    A contact point fixed to the hand is, in the moved object's frame, at
    :math:`E^{-1} p`; it is projected onto the object's surface, which gives the new contact
    point and its outward normal.

    Args:
        obj: The object.
        contacts: The grasp's contacts, object frame [m].
        error: The object's displacement in its own frame (:func:`pose_perturbations`).
    """
    inverse = error.inverse()
    moved = np.array([inverse.act(p) for p in contacts.positions]).reshape(-1, 3)
    surface = obj.closest_points(moved)
    return ContactSet(np.asarray(surface.points, dtype=float),
                      np.asarray(surface.normals, dtype=float), contacts.links)


def pinch_angles(positions: np.ndarray, normals: np.ndarray) -> tuple[float, float]:
    r"""Each of two pads' angle [rad] between its push and the pinch line.

    .. math::

        u = \frac{p_2 - p_1}{\lVert p_2 - p_1 \rVert}, \quad
        \alpha_1 = \angle(n_1, u), \quad \alpha_2 = \angle(n_2, -u)

    with ``n`` the direction each pad pushes in (a pad's outward normal, or the object's
    inward normal at the contact). Both are 0 for an antipodal pinch; the pinch holds
    without slipping only while both are under the friction cone's half-angle.

    Args:
        positions: (2, 3) the pads' points [m].
        normals: (2, 3) their push directions (any length > 0).
    """
    positions = np.asarray(positions, dtype=float)
    normals = np.asarray(normals, dtype=float)
    if positions.shape != (2, 3) or normals.shape != (2, 3):
        raise InvalidInput(f"a pinch has 2 points and 2 normals, got {positions.shape} and "
                           f"{normals.shape}")
    line = positions[1] - positions[0]
    length = float(np.linalg.norm(line))
    if length < 1e-9:
        raise InvalidInput("the two pinch points coincide: no pinch line")
    line /= length
    unit = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    return (math.acos(float(np.clip(unit[0] @ line, -1.0, 1.0))),
            math.acos(float(np.clip(-unit[1] @ line, -1.0, 1.0))))


def antipodal_margin(positions: np.ndarray, normals: np.ndarray, mu: float) -> float:
    r"""Friction-cone half-angle minus the worst pad's angle off the pinch line [rad].

    .. math::

        u = \frac{p_2 - p_1}{\lVert p_2 - p_1 \rVert}, \quad
        \alpha_1 = \angle(u, -n_1), \quad \alpha_2 = \angle(-u, -n_2), \quad
        m = \arctan\mu - \max(\alpha_1, \alpha_2)

    Args:
        positions: (2, 3) the two pads' contact points [m].
        normals: (2, 3) the object's outward normals there (unit).
        mu: Coulomb friction coefficient.

    Returns:
        The margin [rad]: ``atan(mu)`` for an ideal antipodal pinch, negative when a pad's
        force cannot act along the pinch line.
    """
    if not mu > 0.0:
        raise InvalidInput(f"friction coefficient must be > 0, got {mu!r}")
    return math.atan(mu) - max(pinch_angles(positions, -np.asarray(normals, dtype=float)))


def pinch_margin(grasp: Grasp, mu: float) -> float | None:
    """Antipodal margin [rad] of a two-digit grasp, None unless exactly two digits touch.

    Each digit touches along a patch (several contacts); the pad's force can act anywhere on
    it, so the margin is the best over pairs of one contact from each digit
    (:func:`antipodal_margin`).
    """
    digits: dict[str, list] = {}
    for contact in grasp.contacts:
        if contact.link != "palm":
            digits.setdefault(digit_of(contact.link), []).append(contact)
    if len(digits) != 2:
        return None
    first, second = digits.values()
    margins = [antipodal_margin(np.array([a.position, b.position]),
                                np.array([a.normal, b.normal]), mu)
               for a in first for b in second
               if np.linalg.norm(a.position - b.position) > 1e-9]
    return max(margins) if margins else None


def _directions(posture: Posture, object_pose: pin.SE3,
                error: pin.SE3) -> Sequence[Sequence[float]]:
    """Gravity directions in the displaced object's frame (unit).

    A pose error turns the object, not the world: the directions stay those of the planned
    object frame.
    """
    if posture.lift is None:
        return tuple(tuple(error.rotation.T @ np.asarray(d)) for d in DIRECTIONS)
    return (tuple(-object_pose.rotation.T @ np.asarray(posture.lift)),)


def holding_margins(hand: Hand, obj: GraspObject, grasp: Grasp,
                    posture: Posture | str | None = None) -> np.ndarray:
    """Held mass over the required mass per perturbed pose and friction (dimensionless).

    The required mass is :data:`MASS_FACTOR` times ``obj.mass``; the gravity directions are
    the six of :data:`~cyjplan.grasp.holding.DIRECTIONS`, or a non-prehensile posture's
    lifting one.

    Returns:
        (13, 3): one row per :func:`pose_perturbations` entry, one column per
        :data:`FRICTIONS` entry.
    """
    posture = get_posture(posture if posture is not None else grasp.posture)
    object_pose = pin.SE3(grasp.wrist).inverse()
    contacts = ContactSet(np.array([c.position for c in grasp.contacts]).reshape(-1, 3),
                          np.array([c.normal for c in grasp.contacts]).reshape(-1, 3),
                          tuple(c.link for c in grasp.contacts))
    required = MASS_FACTOR * obj.mass
    margins = np.zeros((len(pose_perturbations()), len(FRICTIONS)))
    normal_error = collided_normal_error(obj)
    for i, error in enumerate(pose_perturbations()):
        moved = perturbed_contacts(obj, contacts, error)
        pose = object_pose * error  # the object moved by `error` in its own frame
        for j, mu in enumerate(FRICTIONS):
            statics = Statics(hand, grasp.q, pose, moved, mu, obj.characteristic_length,
                              normal_error)
            held = max_object_mass(hand, grasp.q, pose, moved, mu, obj.characteristic_length,
                                   _directions(posture, pose, error), statics, reserves=False)
            margins[i, j] = max(held, 0.0) / required if required > 0 else MARGIN_CAP
    return margins


def robustness(hand: Hand, obj: GraspObject, grasp: Grasp,
               posture: Posture | str | None = None) -> Robustness:
    """Score a grasp for robustness (module docstring).

    Args:
        hand: The hand (coupled model).
        obj: The object the grasp holds.
        grasp: The grasp.
        posture: Its template (default: ``grasp.posture``).

    Returns:
        The :class:`Robustness`.
    """
    template = get_posture(posture if posture is not None else grasp.posture)
    if not grasp.contacts:
        return Robustness(0.0, 0.0, 0.0, None, False, ("no contact",))
    margins = holding_margins(hand, obj, grasp, template)
    holds = float(np.mean(margins >= 1.0))
    worst = float(margins.min())
    reasons = []
    if holds < 1.0:
        reasons.append(f"holds {MASS_FACTOR:.1f}x the mass at {holds:.0%} of the perturbed "
                       f"(pose, friction) pairs (worst {worst:.2f}x)")
    terms = [holds, float(np.mean(np.minimum(margins, MARGIN_CAP))) / MARGIN_CAP]
    antipodal = None
    if template.prehensile and len(template.digits) == 2:
        margin = pinch_margin(grasp, obj.friction)
        if margin is None:
            reasons.append("the pinch does not touch with exactly two digits")
            terms.append(-1.0)
        else:
            antipodal = math.degrees(margin)
            terms.append(float(np.clip(margin / math.atan(obj.friction), -1.0, 1.0)))
            if margin <= 0.0:
                reasons.append(f"pinch {-antipodal:.1f} deg outside the friction cone")
    palm = any(c.link == "palm" for c in grasp.contacts)
    if template.kind == "power":
        terms.append(1.0 if palm else 0.0)
        if not palm:
            reasons.append("power grasp without a palm contact")
    made = closing_margin(hand, obj, HandObjectDistances(hand, convex_parts(obj)), grasp,
                          template)
    terms.append(min(made, MARGIN_CAP) / MARGIN_CAP)
    if made < 1.0:
        reasons.append(f"the contacts the closing makes hold {made:.2f}x the mass")
    return Robustness(float(np.mean(terms)), holds, worst, antipodal, palm, tuple(reasons),
                      made)
