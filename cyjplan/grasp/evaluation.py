"""Checking a synthesised pose: contacts on the real mesh, closure, collisions, tendons.

A synthesis result becomes a :class:`~cyjplan.grasp.grasp.Grasp` with every check's figure
(:func:`evaluate`), and :func:`grasp_problems` says which checks it fails. The checks cost very
different amounts (a distance call, a linear program, a 6-D convex hull, twelve tendon
programs), so :func:`evaluate` runs the cheap ones first and stops once a candidate already
has more problems than ``bar``: a search that keeps the best candidate never needs the rest
of such a one (its score cannot beat the best's). The figures of a completed grasp, and so
every verdict, are the same as checking everything.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import GraspFailure
from ..hand import Hand
from ..objects import GraspObject
from ..taxonomy import Posture, untouched
from .contact_geometry import HandObjectDistances, ObjectPart
from .contact_model import primitive_sets
from .grasp import Contact, Grasp
from .holding import (
    DIRECTIONS,
    ContactSet,
    Statics,
    holding_allocation,
    holding_masses,
    weakest_direction,
)
from .object_parts import collided_normal_error
from .quality import GraspQuality, grasp_quality, gravity_wrench, resists_wrench
from .support import Support
from .verify import deepest_penetration
from .wrench_space import positive_span_margin

CONTACT_DISTANCE = 1e-3  # [m] a link within this of the object touches it
MAX_PENETRATION = 1e-3  # [m]
PATCH_SAMPLES = 5  # points along a touching capsule's axis
PATCH_SPACING = 0.004  # [m] smallest distance between two contacts of one link
HOPELESS = 0.999  # a direction whose LP mass is under this fraction of the mass is infeasible


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.flags.writeable = False
    return array


def _patch_points(distances: HandObjectDistances, near) -> list[tuple[str, np.ndarray, float]]:
    """Points of each touching capsule's axis (palm frame) and the capsule's radius [m].

    A soft pad lying along a surface touches it along a line, not at one point: the axis is
    sampled at :data:`PATCH_SAMPLES` points (the witness point's own projection included),
    each of which becomes a contact where the capsule's surface is within 1 mm of the object.
    Needs ``distances``' placements at the pose (after :meth:`HandObjectDistances.links`).
    """
    geometry = distances.hand.collision_model.geometryObjects
    index = {g.name.removesuffix("_collision"): i for i, g in enumerate(geometry)}
    out = []
    for p in near:
        i = index.get(p.name)
        shape = geometry[i].geometry if i is not None else None
        if not isinstance(shape, coal.Capsule):
            out.append((p.name, p.point_hand, 0.0))
            continue
        placement = distances.geometry_data.oMg[i]
        axis = placement.rotation[:, 2]
        for s in np.linspace(-shape.halfLength, shape.halfLength, PATCH_SAMPLES):
            out.append((p.name, placement.translation + s * axis, float(shape.radius)))
    return out


def contacts_on_mesh(obj: GraspObject, distances: HandObjectDistances, links,
                     object_pose: pin.SE3) -> tuple[Contact, ...]:
    """Contacts on the real mesh: where a link's surface comes within 1 mm of it.

    Links within 1 mm of the object's convex parts are sampled along their axes
    (:func:`_patch_points`); each sample is projected onto the mesh (exact closest point) and
    is a contact where the link's surface is within 1 mm of it. Samples of one link closer
    than :data:`PATCH_SPACING` to a kept one are dropped.
    """
    near = [p for p in links if p.distance <= CONTACT_DISTANCE]
    if not near:
        return ()
    samples = _patch_points(distances, near)
    inverse = object_pose.inverse()
    points = np.array([inverse.act(point) for _, point, _ in samples])
    surface = obj.closest_points(points)
    kept: list[Contact] = []
    for i, (name, _, radius) in enumerate(samples):
        gap = float(surface.distances[i]) - radius
        if abs(gap) > CONTACT_DISTANCE:
            continue
        position = surface.points[i]
        if any(c.link == name and np.linalg.norm(c.position - position) < PATCH_SPACING
               for c in kept):
            continue
        kept.append(Contact(name, _frozen(position), _frozen(surface.normals[i]), gap))
    return tuple(kept)


def lift_directions(posture: Posture, object_pose: pin.SE3):
    """Gravity directions (object frame) the grasp must hold against."""
    if posture.lift is None:
        return DIRECTIONS
    down = -object_pose.rotation.T @ np.asarray(posture.lift)
    return (tuple(float(v) for v in down),)


class Problem(NamedTuple):
    """One way a grasp fails its template: the typed reason and the numbers, in words."""

    reason: GraspFailure
    detail: str

    def __str__(self) -> str:
        return f"{self.reason}: {self.detail}"


def _collisions(penetration: float, self_distance: float, clearance: float,
                support: str) -> list[Problem]:
    out = []
    if penetration > MAX_PENETRATION:
        out.append(Problem(GraspFailure.COLLISION,
                           f"penetration {penetration * 1e3:.2f} mm > 1 mm"))
    if self_distance < 0.0:
        out.append(Problem(GraspFailure.COLLISION,
                           f"hand self-collision {self_distance * 1e3:.2f} mm"))
    if clearance < 0.0:
        out.append(Problem(GraspFailure.COLLISION, f"the hand hits the {support} the object "
                                                   f"rests on ({clearance * 1e3:.2f} mm)"))
    return out


def _holding_problems(contacts, closure: bool, resists: bool, posture: Posture) -> list[Problem]:
    out = []
    if not contacts:
        out.append(Problem(GraspFailure.UNREACHABLE_CONTACT, "no link touches the object"))
    if posture.prehensile and not closure:
        out.append(Problem(GraspFailure.NO_CLOSURE, "the contacts do not reach force closure"
                           + untouched(posture, (c.link for c in contacts))))
    if not posture.prehensile and not resists:
        out.append(Problem(GraspFailure.NO_CLOSURE,
                           "the contacts do not hold the weight in the lifting direction"
                           + untouched(posture, (c.link for c in contacts))))
    return out


def grasp_problems(grasp: Grasp, posture: Posture) -> list[Problem]:
    """Why a grasp does not satisfy its template (empty when it does), most serious first."""
    out = _collisions(grasp.penetration, grasp.self_distance, grasp.support_clearance,
                      grasp.support)
    out += _holding_problems(grasp.contacts, grasp.force_closure, grasp.resists_load, posture)
    if not grasp.feasible:
        weakest = f"; {grasp.allocation.weakest}" if grasp.allocation.weakest else ""
        out.append(Problem(GraspFailure.ACTUATORS_TOO_WEAK,
                           f"hold {max(grasp.max_object_mass, 0.0):.3f} kg, object "
                           f"{grasp.allocation.mass:.3f} kg{weakest}"))
    return out


class Scene(NamedTuple):
    """What the checks of one (hand, object, posture) share, built once per search."""

    hand: Hand
    obj: GraspObject
    posture: Posture
    distances: HandObjectDistances
    support: Support
    below: HandObjectDistances | None


def scene(hand: Hand, obj: GraspObject, posture: Posture, parts: tuple[ObjectPart, ...],
          support: Support) -> Scene:
    """The shared part of the checks (distance models of the object and its support)."""
    below_parts = support.parts()
    below = HandObjectDistances(hand, below_parts) if below_parts else None
    return Scene(hand, obj, posture, HandObjectDistances(hand, parts), support, below)


def _quality(positions, normals, mu: float, scale: float, closure: bool) -> GraspQuality:
    """The hull's epsilon where the linear program finds closure; none (0) elsewhere."""
    if closure:
        return grasp_quality(positions, normals, mu, torque_scale=scale, linf=False)
    model = primitive_sets(positions, normals, mu, torque_scale=scale)
    return GraspQuality(False, 0.0, None, float(mu), model.edges, model.soft,
                        model.torque_scale, model.torsion)


def _masses_until_hopeless(hand: Hand, statics: Statics, mass: float, directions,
                           stop: bool) -> list[float] | None:
    """:func:`holding_masses` [kg] per direction; with ``stop``, None at the first hopeless one.

    A direction's program does not depend on the others', so stopping there (when one more
    problem rejects the candidate) leaves every other answer as it was.
    """
    if not stop:
        return holding_masses(hand, statics, mass, directions)
    out: list[float] = []
    for direction in directions:
        out += holding_masses(hand, statics, mass, (direction,))
        if out[-1] < HOPELESS * mass:
            return None
    return out


def evaluate(sc: Scene, result, seed: int, started: float,
             bar: int | None = None) -> Grasp | None:
    """The :class:`Grasp` of a synthesis result, or None once it has more than ``bar`` problems.

    Args:
        sc: The shared :class:`Scene`.
        result: A :class:`~cyjplan.grasp.synthesis.SynthesisResult`.
        seed: The start's index.
        started: ``time.perf_counter()`` when the search started [s].
        bar: Most problems a candidate may have and still matter (None: check everything).
    """
    hand, obj, posture = sc.hand, sc.obj, sc.posture
    q, pose = result.q, result.object_pose
    over = (lambda count: False) if bar is None else (lambda count: count > bar)
    clearance = min((p.distance for p in sc.below.links(q, pose)),
                    default=float("inf")) if sc.below is not None else float("inf")
    self_distance = float(hand.min_self_distance(q)[0])
    found = len(_collisions(0.0, self_distance, clearance, sc.support.kind))
    links = sc.distances.links(q, pose)  # even so: the model keeps GJK guesses for the next
    if over(found):
        return None
    contacts = contacts_on_mesh(obj, sc.distances, links, pose)
    positions = np.array([c.position for c in contacts]).reshape(-1, 3)
    normals = np.array([c.normal for c in contacts]).reshape(-1, 3)
    scale, mu = obj.characteristic_length, obj.friction
    closure = bool(contacts) and positive_span_margin(
        primitive_sets(positions, normals, mu, torque_scale=scale).wrenches.reshape(-1, 6)) > 0
    directions = lift_directions(posture, pose)

    def holds() -> bool:
        return bool(contacts) and all(
            resists_wrench(positions, normals, mu, gravity_wrench(obj.mass, np.array(d)),
                           torque_scale=scale).resisted for d in directions)

    # force closure balances every wrench, the weight too; a prehensile template asks only
    # for closure, so its load test waits until the grasp is kept
    resists = True if closure else holds() if not posture.prehensile else None
    found += len(_holding_problems(contacts, closure, bool(resists), posture))
    if over(found):
        return None
    depth = deepest_penetration(hand, q, obj, pose)
    found += depth > MAX_PENETRATION
    if over(found):
        return None
    contact_set = ContactSet(positions, normals, tuple(c.link for c in contacts))
    statics = Statics(hand, q, pose, contact_set, mu, scale, collided_normal_error(obj))
    masses = _masses_until_hopeless(hand, statics, obj.mass, directions, over(found + 1))
    if masses is None:
        return None
    # the LP's bounds are looser than the QP's: below the mass (with a margin for the LP's
    # tolerance) no tensions exist; at or above it, or unsolved (NaN), the QP decides
    hopeless = [m < HOPELESS * obj.mass for m in masses]
    holding_mass = float(np.nan_to_num(min(masses))) if contacts else 0.0
    allocation = holding_allocation(hand, q, pose, contact_set, mu, scale, obj.mass,
                                    directions, statics=statics, hopeless=hopeless)
    # the hull (the dearest check) can only add a problem: closure there is the LP's or none
    if over(found + (not allocation.all_feasible)):
        return None
    if contacts:
        quality = _quality(positions, normals, mu, scale, closure)
    else:
        quality = _quality(np.zeros((1, 3)), np.array([[0.0, 0, 1]]), mu, scale, False)
    resists = holds() if resists is None else resists
    if not allocation.all_feasible and contacts:
        allocation = replace(allocation,
                             weakest=weakest_direction(hand, statics, directions, masses))
    return Grasp(
        posture=posture.id, object=obj.name, q=_frozen(q),
        wrist=_frozen(pose.inverse().homogeneous),
        contacts=contacts, quality=quality, force_closure=quality.force_closure,
        resists_load=resists, allocation=allocation, feasible=allocation.all_feasible,
        max_object_mass=holding_mass, penetration=depth, self_distance=self_distance,
        support=sc.support.kind, support_clearance=float(clearance),
        solve_time=time.perf_counter() - started, seed=seed,
    )
