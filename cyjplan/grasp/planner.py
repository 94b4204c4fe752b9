"""``plan_grasp``: seeds -> QP synthesis -> independent checks -> the best :class:`Grasp`."""

from __future__ import annotations

import time
from typing import NamedTuple

import coal
import numpy as np
import pinocchio as pin

from ..exceptions import GraspFailure, GraspNotFound, InvalidInput, NoSolutionFound
from ..hand import Hand
from ..objects import GraspObject, find_handle, load
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .contact_geometry import HandObjectDistances
from .grasp import Contact, Grasp
from .holding import DIRECTIONS, ContactSet, holding_allocation, max_object_mass
from .object_parts import convex_parts
from .placement import HANDLES, Handle, nominal_placement, perturbed
from .quality import grasp_quality, gravity_wrench, resists_wrench
from .support import Support, support_of
from .synthesis import GraspSynthesis, SynthesisSettings, default_settings
from .verify import penetrations

CONTACT_DISTANCE = 1e-3  # [m] a link within this of the object touches it
MAX_PENETRATION = 1e-3  # [m]
BACKOFF_STEP = 0.004  # [m]
BACKOFF_LIMIT = 0.15  # [m]
HOLD_MARGIN = 2.0  # a start that holds this many times the mass ends the search
PATCH_SAMPLES = 5  # points along a touching capsule's axis
PATCH_SPACING = 0.004  # [m] smallest distance between two contacts of one link


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.flags.writeable = False
    return array


def _back_off(distances: HandObjectDistances, q, pose: pin.SE3, direction) -> pin.SE3:
    """Move the object along ``direction`` until no hand shape is within 2 mm of it."""
    if direction is None:
        return pose
    travelled = 0.0
    while travelled <= BACKOFF_LIMIT:
        if min(p.distance for p in distances.links(q, pose)) > 0.002:
            return pose
        pose = pin.SE3(pose.rotation, pose.translation + BACKOFF_STEP * np.asarray(direction))
        travelled += BACKOFF_STEP
    return pose


def _patch_points(distances: HandObjectDistances, near) -> list[tuple[str, np.ndarray, float]]:
    """Points of each touching capsule's axis (palm frame) and the capsule's radius [m].

    A soft pad lying along a surface touches it along a line, not at one point: the axis is
    sampled at :data:`PATCH_SAMPLES` points (the witness point's own projection included),
    each of which becomes a contact where the capsule's surface is within 1 mm of the object.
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


def _contacts(obj: GraspObject, distances: HandObjectDistances, links,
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


def _lift_direction(posture: Posture, object_pose: pin.SE3):
    """Gravity directions (object frame) the grasp must hold against."""
    if posture.lift is None:
        return DIRECTIONS
    down = -object_pose.rotation.T @ np.asarray(posture.lift)
    return (tuple(float(v) for v in down),)


def _evaluate(hand: Hand, obj: GraspObject, posture: Posture, result, seed: int, started, parts,
              support: Support, below: HandObjectDistances | None):
    pose = result.object_pose
    support_clearance = min((p.distance for p in below.links(result.q, pose)),
                            default=float("inf")) if below is not None else float("inf")
    distances = HandObjectDistances(hand, parts)
    links = distances.links(result.q, pose)
    contacts = _contacts(obj, distances, links, pose)
    positions = np.array([c.position for c in contacts]).reshape(-1, 3)
    normals = np.array([c.normal for c in contacts]).reshape(-1, 3)
    scale = obj.characteristic_length
    if len(contacts):
        quality = grasp_quality(positions, normals, obj.friction, torque_scale=scale, linf=False)
    else:
        quality = grasp_quality(np.zeros((1, 3)), np.array([[0.0, 0, 1]]), obj.friction,
                                torque_scale=scale, linf=False)
    contact_set = ContactSet(positions, normals, tuple(c.link for c in contacts))
    directions = _lift_direction(posture, pose)
    resists = len(contacts) > 0 and all(
        resists_wrench(positions, normals, obj.friction,
                       gravity_wrench(obj.mass, np.array(d)), torque_scale=scale).resisted
        for d in directions
    )
    holding_mass = max_object_mass(hand, result.q, pose, contact_set, obj.friction, scale,
                                   directions) if contacts else 0.0
    allocation = holding_allocation(hand, result.q, pose, contact_set, obj.friction, scale,
                                    obj.mass, directions)
    depth = max(penetrations(hand, result.q, obj, pose).values())
    self_distance, _ = hand.min_self_distance(result.q)
    return Grasp(
        posture=posture.id,
        object=obj.name,
        q=_frozen(result.q),
        wrist=_frozen(pose.inverse().homogeneous),
        contacts=contacts,
        quality=quality,
        force_closure=quality.force_closure,
        resists_load=resists,
        allocation=allocation,
        feasible=allocation.all_feasible,
        max_object_mass=holding_mass,
        penetration=float(depth),
        self_distance=float(self_distance),
        support=support.kind,
        support_clearance=float(support_clearance),
        solve_time=time.perf_counter() - started,
        seed=seed,
    )


class _Problem(NamedTuple):
    """One way a grasp fails its template: the typed reason and the numbers, in words."""

    reason: GraspFailure
    detail: str

    def __str__(self) -> str:
        return f"{self.reason}: {self.detail}"


def _problems(grasp: Grasp, posture: Posture) -> list[_Problem]:
    """Why a grasp does not satisfy its template (empty when it does), most serious first."""
    out = []
    if grasp.penetration > MAX_PENETRATION:
        out.append(_Problem(GraspFailure.COLLISION,
                           f"penetration {grasp.penetration * 1e3:.2f} mm > 1 mm"))
    if grasp.self_distance < 0.0:
        out.append(_Problem(GraspFailure.COLLISION,
                           f"hand self-collision {grasp.self_distance * 1e3:.2f} mm"))
    if grasp.support_clearance < 0.0:
        out.append(_Problem(GraspFailure.COLLISION,
                           f"the hand hits the {grasp.support} the object rests on "
                           f"({grasp.support_clearance * 1e3:.2f} mm)"))
    if not grasp.contacts:
        out.append(_Problem(GraspFailure.UNREACHABLE_CONTACT, "no link touches the object"))
    if posture.prehensile and not grasp.force_closure:
        out.append(_Problem(GraspFailure.NO_CLOSURE, "the contacts do not reach force closure"))
    if not posture.prehensile and not grasp.resists_load:
        out.append(_Problem(GraspFailure.NO_CLOSURE,
                           "the contacts do not hold the weight in the lifting direction"))
    if not grasp.feasible:
        out.append(_Problem(GraspFailure.ACTUATORS_TOO_WEAK,
                           f"hold {grasp.max_object_mass:.3f} kg, object "
                           f"{grasp.allocation.mass:.3f} kg"))
    return out


def problems(grasp: Grasp, posture: Posture) -> list[str]:
    """Why a grasp does not satisfy its template (empty when it does).

    Each entry reads ``"<reason>: <detail>"``, the reason a :class:`GraspFailure` value.
    """
    return [str(problem) for problem in _problems(grasp, posture)]


def _margin(grasp: Grasp) -> float:
    """How many times the object's mass the actuators hold, up to :data:`HOLD_MARGIN`."""
    mass = grasp.allocation.mass
    return min(grasp.max_object_mass / mass, HOLD_MARGIN) if mass > 0 else HOLD_MARGIN


def _score(grasp: Grasp, posture: Posture) -> tuple:
    return (-len(_problems(grasp, posture)), _margin(grasp), grasp.quality.epsilon_l1)


def _check_arguments(obj: object, posture: object, seed: object, seeds: object) -> None:
    """Raise InvalidInput for arguments of :func:`plan_grasp` of the wrong type or range."""
    if not isinstance(obj, (GraspObject, str)):
        raise InvalidInput(f"obj must be a GraspObject or a catalog name, got "
                           f"{type(obj).__name__} {obj!r}")
    if not isinstance(posture, (Posture, str)):
        raise InvalidInput(f"posture must be a Posture or its id, got {type(posture).__name__} "
                           f"{posture!r}")
    for name, value, low in (("seed", seed, 0), ("seeds", seeds, 1)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
            raise InvalidInput(f"{name} must be an integer >= {low}, got {value!r}")


def plan_grasp(
    hand: Hand,
    obj: GraspObject | str,
    posture: Posture | str,
    seed: int = 0,
    seeds: int = 16,
    settings: SynthesisSettings | None = None,
    handle: Handle | None = None,
    raise_on_failure: bool = True,
) -> Grasp:
    """Synthesise a grasp of ``obj`` in ``posture``.

    Args:
        hand: The hand (coupled model).
        obj: A :class:`~cyjplan.objects.GraspObject` or a catalog name.
        posture: A :class:`~cyjplan.taxonomy.Posture` or its id.
        seed: Random seed of the perturbed starts (same seed, same grasp).
        seeds: Number of starts tried (the first is the nominal one); the search stops at
            the first grasp that satisfies the template and holds :data:`HOLD_MARGIN` times
            the object's mass, else the best is kept (fewest problems, then the mass margin,
            then epsilon).
        settings: Numbers of the QP loop (default: the seeds take the posture's
            :func:`default_settings` in turn).
        handle: The bar to hook, for hook postures on a non-catalog object.
        raise_on_failure: Raise :class:`~cyjplan.exceptions.GraspNotFound` when no start
            gives a grasp that satisfies the template (with the reason and the best attempt);
            with False, return the best attempt anyway (check it with :func:`problems`).

    Returns:
        The best :class:`Grasp` found.
    """
    started = time.perf_counter()
    _check_arguments(obj, posture, seed, seeds)
    obj = load(obj) if isinstance(obj, str) else obj
    template = get_posture(posture)
    if template.approach == "hook":
        handle = handle or HANDLES.get(obj.name) or find_handle(obj)
    axis = int(np.argmax(np.abs(handle.axis))) if handle is not None else None
    parts = convex_parts(obj, axis=axis)
    support = support_of(obj, template)
    support_parts = support.parts()
    below = HandObjectDistances(hand, support_parts) if support_parts else None
    variants = (settings,) if settings is not None else default_settings(template)
    syntheses = [GraspSynthesis(hand, parts, template, v, support_parts) for v in variants]
    synthesis = syntheses[0]
    q0 = hand.q_from_joints({k: v for k, v in template.preshape.items() if k in hand.q_names})
    nominal, direction = nominal_placement(hand, obj, template, q0, handle)
    rng = np.random.default_rng(seed)
    best: Grasp | None = None
    for index in range(seeds):
        start = perturbed(nominal, obj, rng, index, spin=template.approach != "hook")
        start = _back_off(synthesis.distances, q0, start, direction)
        try:
            result = syntheses[index % len(syntheses)].run(q0, start)
        except NoSolutionFound:
            continue  # this start leads into a dead end; the others may not
        grasp = _evaluate(hand, obj, template, result, index, started, parts, support, below)
        if best is None or _score(grasp, template) > _score(best, template):
            best = grasp
        if not _problems(best, template) and _margin(best) >= HOLD_MARGIN:
            break
    if best is None:
        raise GraspNotFound(template.id, obj.name, GraspFailure.COLLISION,
                            ["every start's QP became infeasible"])
    best = _with_time(best, time.perf_counter() - started)
    issues = _problems(best, template)
    if issues and raise_on_failure:
        raise GraspNotFound(template.id, obj.name, issues[0].reason, map(str, issues), best)
    return best


def _with_time(grasp: Grasp, seconds: float) -> Grasp:
    from dataclasses import replace

    return replace(grasp, solve_time=seconds)
