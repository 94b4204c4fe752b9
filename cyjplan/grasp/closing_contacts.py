r"""Which contacts the closing really makes: the digits pulled onto the object until they stop.

A planned grasp lists every link within 1 mm of the object as a contact
(:func:`~cyjplan.grasp.evaluation.contacts_on_mesh`), but the hand does not close to the plan
and stop there: its flexors go on pulling (the motion's squeeze), and each digit turns until
its links stop on the object. What stops where follows from the digit's chain: the first link
of a digit to touch blocks every joint proximal to it (turning one of them would push that
link into the object), and the joints distal to it go on until a link of theirs touches, or
their range ends, or the squeeze's travel (:data:`CLOSING_TRAVEL`) is used up. The coupled
DIP turns with its PIP (one coordinate). A link the plan left a fraction of a millimetre clear
whose proximal joint is blocked by a more distal touch never reaches the object: in MuJoCo
the jar lid's power disk planned 15 contacts and made 2.

:func:`predict_closing` plays that closing quasi-statically on the object's convex parts (the
object held where the plan put it, :func:`close_digits`), then lets the object give way to
the squeeze (:func:`~cyjplan.grasp.squeeze_equilibrium.squeeze_equilibrium`: in MuJoCo the
object moved 0.2-3 mm in the palm there, and links that touched at the plan but pressed
least lifted off), and returns where the hand and the object end and the contacts of the
links that press (:class:`ClosingPrediction`); :func:`closing_masses` is the holding LP
(:mod:`cyjplan.grasp.holding`) over them, and :func:`closing_ranked` ranks a search's grasps
by it (over the static closing: :func:`closing_margin`). Checked against MuJoCo's contacts at
the lift's start on 15 grasps (``benchmarks/closing_contacts_check.py``): the LP over MuJoCo's
contacts held at most 1.3x the mass on the 6 that slipped or were not lifted and at least 1.16x
on the 9 that held; the prediction's LP gave 0-5.1x (below 1 on 3 of the 6) and 0.96-25x (below
1 on 1 of the 9), the static closing's alone 0-2.5x (below 1 on 2) and 0.67-29x (below 1 on 1).

A contact's normal is the direction from its surface point to the link pressing there
(:func:`contact_normal`), not the normal of whichever face the projection onto the mesh picked:
on an edge or a corner the two differ. Rechecked on 16 grasps (the 5 MuJoCo lost: cereal box
adducted thumb, mug cylindrical, wood cube thumb-4-finger, jar lid power disk, 40 mm ball
precision sphere; 11 that held): against the normal of MuJoCo's nearest contact of the same
link (98 contacts), the static closing's normals were off by 1.8 deg on average, 5.0 at the
90th percentile, 28 at most (face normals: 7.6, 23, 90; 20 of 98 over 10 deg, now 3). Its LP
gave 0.40-2.88x on the 5 (below 1 on 2; with face normals 0.27-2.48x, below 1 on 1: the jar
lid's went from 1.88x to 0.40x, MuJoCo's own contacts 0x) and 1.42-42x on the 11 (none below
1; with face normals the rubber duck's thumb-4-finger was 0x).

Units: [m], [rad], [kg].
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from ..hand import Hand
from ..objects import GraspObject
from ..taxonomy import Posture
from .contact_geometry import HandObjectDistances
from .evaluation import Scene, lift_directions
from .grasp import Grasp
from .holding import DIRECTIONS, ContactSet, Statics, holding_masses
from .object_parts import collided_normal_error
from .squeeze_equilibrium import squeeze_equilibrium

CLOSING_TRAVEL = math.radians(20.0)
"""Farthest [rad] a flexion coordinate turns past the plan while the flexors press: the
motion's squeeze commands at most this much extra flexion of a joint."""

TOUCH = 2e-5
"""A link this close [m] to the object (or overlapping it) has stopped on it."""

CONTACT_BAND = 2e-4
"""After the closing, a link within this [m] of the object presses on it. A soft contact sinks
into the object under the squeeze (MuJoCo's hand-object overlaps reach 0.3-0.7 mm at the
tensions of a hold), so a link this close to a touching neighbour is pressed there too."""

STEP_LEVER = 0.11
"""[m] Farthest a link point lies from a digit's base joint (a finger's tip from its MCP):
a turn of ``gap / STEP_LEVER`` moves no link by more than ``gap``."""

STEPS = (math.radians(0.02), math.radians(1.0))
"""Smallest and largest step [rad] of the closing's coordinates."""

PATCH_SAMPLES = 5
"""Points sampled along a touching capsule's axis (each a contact where within the band)."""

PATCH_SPACING = 4e-3
"""[m] Closest two contacts of one link are kept."""


@dataclass(frozen=True)
class ClosingPrediction:
    """Where the closing stops and what it touches.

    Attributes:
        q: The configuration where every closing coordinate has stopped [rad].
        contacts: The contacts made there (object frame), :data:`CONTACT_BAND`.
        stopped_by: Per closing digit that touched, the links that stopped it, in the order
            they touched.
        travel: Per coordinate, how far it turned past the plan [rad].
        object_pose: Where the object ends, in the palm frame.
    """

    q: np.ndarray
    contacts: ContactSet
    stopped_by: dict[str, tuple[str, ...]]
    travel: np.ndarray
    object_pose: pin.SE3

    @property
    def links(self) -> tuple[str, ...]:
        """The links in contact (each once, in contact order)."""
        return tuple(dict.fromkeys(self.contacts.links))


def digit_of(name: str) -> str:
    """The digit a link or a coordinate belongs to (``"palm"`` for the palm)."""
    return name.split("_")[0]


def flexor_coordinates(hand: Hand, q: np.ndarray, digits: Iterable[str]) -> np.ndarray:
    """Mask of the coordinates the motor flexors of ``digits`` turn (their closing joints)."""
    wanted = set(digits)
    R = hand.moment_arms(np.asarray(q, dtype=float))
    motors = [i for i, c in enumerate(hand.channels)
              if c.kind == "motor" and digit_of(c.name) in wanted]
    pulled = np.any(R[motors] < -1e-6, axis=0) if motors else np.zeros(hand.nq, dtype=bool)
    return np.array([bool(pulled[j]) and digit_of(n) in wanted
                     for j, n in enumerate(hand.q_names)])


def link_chains(hand: Hand, q: np.ndarray, names: Sequence[str]) -> dict[str, np.ndarray]:
    """Per link, the mask of the coordinates that move it (its frame Jacobian's columns)."""
    pin.computeJointJacobians(hand.model, hand.data, np.asarray(q, dtype=float))
    pin.updateFramePlacements(hand.model, hand.data)
    out = {}
    for name in names:
        J = pin.getFrameJacobian(hand.model, hand.data, hand.frame_id(name), pin.LOCAL)
        out[name] = np.any(np.abs(J) > 1e-9, axis=0)
    return out


def _distances(distances: HandObjectDistances, q: np.ndarray, pose: pin.SE3) -> dict[str, float]:
    return {p.name: p.distance for p in distances.links(q, pose)}


def close_digits(hand: Hand, distances: HandObjectDistances, q: np.ndarray, object_pose: pin.SE3,
                 digits: Iterable[str], travel: float = CLOSING_TRAVEL
                 ) -> tuple[np.ndarray, dict[str, tuple[str, ...]]]:
    """Close ``digits`` from ``q`` until their links stop on the object (module docstring).

    Every free closing coordinate turns towards flexion at one rate, in steps that move no
    link by more than its gap to the object; a link within :data:`TOUCH` [m] blocks the
    coordinates of its chain. Returns the configuration reached [rad] and, per digit, the
    links that stopped it.
    """
    digits = tuple(digits)
    q = np.array(q, dtype=float)
    start = q.copy()
    moving = flexor_coordinates(hand, q, digits)
    names = [n for n in distances.names if n != "palm" and digit_of(n) in digits]
    chains = link_chains(hand, q, names)
    names = [n for n in names if np.any(chains[n] & moving)]
    stopped: dict[str, list[str]] = {}
    free = moving.copy()
    while True:
        gaps = _distances(distances, q, object_pose)
        for name in names:
            if gaps[name] <= TOUCH and np.any(chains[name] & free):
                free &= ~chains[name]
                stopped.setdefault(digit_of(name), []).append(name)
        free &= (q < hand.upper - 1e-9) & (q - start < travel - 1e-9)
        if not free.any():
            break
        open_gaps = [gaps[n] for n in names if np.any(chains[n] & free)]
        step = float(np.clip(min(open_gaps, default=1.0) / STEP_LEVER, *STEPS))
        q[free] = np.minimum(np.minimum(q[free] + step, hand.upper[free]),
                             start[free] + travel)
    return q, {d: tuple(v) for d, v in stopped.items()}


def _frozen(array) -> np.ndarray:
    out = np.array(array, dtype=float)
    out.flags.writeable = False
    return out


def contact_normal(point: np.ndarray, face: np.ndarray, centre: np.ndarray | None = None,
                   witness: np.ndarray | None = None) -> np.ndarray:
    """The normal of a contact at the surface ``point`` (object frame, outward, unit).

    A face's normal (``face``, the mesh's there) is the contact's only inside a face: on an
    edge or a corner the hand's surface touches along the line from its closest point to
    the hand. ``centre``: the centre [m] of a sphere swept by the touching link (a capsule's
    axis point), which pushes along ``centre - point``; ``witness``: the unit normal of the
    convex parts' distance there (object to hand). Either is kept where it points out of
    the object (positive along ``face``), else ``face``.
    """
    face = np.asarray(face, dtype=float)
    if centre is not None:
        direction = np.asarray(centre, dtype=float) - point
        length = float(np.linalg.norm(direction))
        if length > 1e-9 and float(direction @ face) > 0.0:
            return direction / length
    elif witness is not None and float(witness @ face) > 0.0:
        return witness / float(np.linalg.norm(witness))
    return face


def touching_contacts(obj: GraspObject, distances: HandObjectDistances, q: np.ndarray,
                      object_pose: pin.SE3, band: float = CONTACT_BAND,
                      only: Iterable[str] | None = None) -> ContactSet:
    """The contacts (object frame) of the links within ``band`` [m] of the object at ``q``.

    ``only``: the links that touch (their witness points are contacts whatever their gap);
    None: those within ``band``.

    Each such link's witness point, and for a capsule the points of its axis
    (:data:`PATCH_SAMPLES`) whose surface is within ``band`` of the real mesh, projected onto
    the mesh (its outward normal there); a link's points closer than :data:`PATCH_SPACING`
    to a kept one are dropped.
    """
    wanted = None if only is None else set(only)
    links = [p for p in distances.links(q, object_pose)
             if (p.distance <= band if wanted is None else p.name in wanted)]
    geometry = distances.hand.collision_model.geometryObjects
    index = {g.name.removesuffix("_collision"): i for i, g in enumerate(geometry)}
    inverse = object_pose.inverse()
    samples: list[tuple[str, np.ndarray, float, np.ndarray | None]] = []
    for p in links:
        samples.append((p.name, inverse.act(p.point_object), 0.0,
                        inverse.rotation @ np.asarray(p.normal, dtype=float)))
        shape = geometry[index[p.name]].geometry if p.name in index else None
        if isinstance(shape, coal.Capsule):
            placement = distances.geometry_data.oMg[index[p.name]]
            axis = placement.rotation[:, 2]
            for s in np.linspace(-shape.halfLength, shape.halfLength, PATCH_SAMPLES):
                point = placement.translation + s * axis
                samples.append((p.name, inverse.act(point), float(shape.radius), None))
    if not samples:
        return ContactSet(np.zeros((0, 3)), np.zeros((0, 3)), ())
    surface = obj.closest_points(np.array([s[1] for s in samples]))
    positions: list[np.ndarray] = []
    normals: list[np.ndarray] = []
    names: list[str] = []
    for i, (name, centre, radius, witness) in enumerate(samples):
        if radius > 0.0 and float(surface.distances[i]) - radius > band:
            continue
        point = surface.points[i]
        if any(n == name and np.linalg.norm(p - point) < PATCH_SPACING
               for n, p in zip(names, positions, strict=True)):
            continue
        positions.append(point)
        normals.append(contact_normal(point, surface.normals[i],
                                      centre if witness is None else None, witness))
        names.append(name)
    return ContactSet(_frozen(np.reshape(positions, (-1, 3))),
                      _frozen(np.reshape(normals, (-1, 3))), tuple(names))


def predict_closing(hand: Hand, obj: GraspObject, distances: HandObjectDistances,
                    q: np.ndarray, object_pose: pin.SE3, digits: Iterable[str],
                    travel: float = CLOSING_TRAVEL, equilibrium: bool = True
                    ) -> ClosingPrediction:
    """The closing of ``digits`` from the plan ``q`` and the contacts it makes.

    Args:
        hand: The hand.
        obj: The object (its real mesh gives the contact points and normals).
        distances: Distances to the object's convex parts (the search's).
        q: The planned grasp [rad].
        object_pose: The object's placement in the palm frame.
        digits: The digits whose flexors close (the grasping ones).
        travel: The squeeze's largest extra flexion of a coordinate [rad].
        equilibrium: Let the object give way to the squeeze
            (:func:`~cyjplan.grasp.squeeze_equilibrium.squeeze_equilibrium`); False: the
            object stays put and every link within :data:`CONTACT_BAND` touches.
    """
    digits = tuple(digits)
    closed, stopped = close_digits(hand, distances, q, object_pose, digits, travel)
    if not equilibrium:
        contacts = touching_contacts(obj, distances, closed, object_pose)
        return ClosingPrediction(_frozen(closed), contacts, stopped,
                                 _frozen(closed - np.asarray(q, dtype=float)), object_pose)
    squeezed = squeeze_equilibrium(hand, distances, closed, object_pose,
                                   flexor_coordinates(hand, closed, digits))
    contacts = touching_contacts(obj, distances, squeezed.q, squeezed.object_pose,
                                 only=squeezed.pressing)
    return ClosingPrediction(_frozen(squeezed.q), contacts, stopped,
                             _frozen(squeezed.q - np.asarray(q, dtype=float)),
                             squeezed.object_pose)


def closing_masses(hand: Hand, obj: GraspObject, prediction: ClosingPrediction,
                   directions: Sequence[Sequence[float]] = DIRECTIONS) -> list[float]:
    """The holding LP's mass [kg] per gravity direction over the predicted contacts.

    :func:`~cyjplan.grasp.holding.holding_masses` at the predicted configuration (the
    tendons alone where they hold ``obj.mass``, else with the joints' friction and near
    stops); 0 in every direction without contacts.
    """
    if not prediction.contacts.links:
        return [0.0] * len(directions)
    statics = Statics(hand, prediction.q, prediction.object_pose, prediction.contacts,
                      obj.friction,
                      obj.characteristic_length, collided_normal_error(obj))
    return holding_masses(hand, statics, obj.mass, directions)


def closing_digits(posture: Posture, links: Iterable[str]) -> tuple[str, ...]:
    """The digits whose flexors close and press: the template's and every touching one's."""
    touching = {digit_of(link) for link in links if link != "palm"}
    return tuple(sorted(set(posture.digits) | touching))


def closing_margin(hand: Hand, obj: GraspObject, distances: HandObjectDistances,
                   grasp: Grasp, posture: Posture, equilibrium: bool = False) -> float:
    """The mass held over the contacts the closing makes over ``obj.mass`` (dimensionless).

    :func:`closing_masses` of :func:`predict_closing` in the directions the posture holds
    (:func:`~cyjplan.grasp.evaluation.lift_directions`), the smallest; infinite for a
    massless object. ``equilibrium``: let the object give way to the squeeze; by default
    not: on the pen's two-finger pinch, the 0.8 mm the equilibrium moved the pen left its
    two pads holding nothing, where MuJoCo held it. The static closing can be wrong on a
    pinch too: the pen's three-pad pinch (thumb, index and middle tips on one side of a thin
    cylinder) gets 0 with the edge normals (MuJoCo's own normals give the LP 0 as well), yet
    holds in MuJoCo on two soft pads with the pen slid 7.5 mm along its axis.
    """
    pose = grasp.object_pose
    prediction = predict_closing(hand, obj, distances, grasp.q, pose,
                                 closing_digits(posture, grasp.contact_links),
                                 equilibrium=equilibrium)
    held = closing_masses(hand, obj, prediction, lift_directions(posture, pose))
    least = float(min(np.nan_to_num(held, nan=0.0)))
    return least / obj.mass if obj.mass > 0 else math.inf


def closing_ranked(scene: Scene, grasp: Grasp, score: tuple) -> tuple:
    """A search score (``(-problems, opposed, margin, epsilon)``) ranked by the closing.

    Where the contacts the closing makes hold the object (:func:`closing_margin` at least
    1), the score as it is; else it counts as not opposed and its mass margin becomes that
    closing margin (below 1), so that the grasp ranks after every one with as few problems
    whose closing holds, and a search does not stop at it.
    """
    made = closing_margin(scene.hand, scene.obj, scene.distances, grasp, scene.posture)
    if made >= 1.0:
        return score
    return (score[0], False, min(score[2], made), *score[3:])
