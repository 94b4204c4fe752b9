"""``plan_grasp``: seeds -> QP synthesis -> independent checks -> the best :class:`Grasp`."""

from __future__ import annotations

import time

import numpy as np
import pinocchio as pin

from ..exceptions import GraspNotFound, NoSolutionFound
from ..hand import Hand
from ..objects import GraspObject, load
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .contact_geometry import HandObjectDistances
from .grasp import Contact, Grasp
from .holding import DIRECTIONS, ContactSet, holding_allocation, max_object_mass
from .object_parts import convex_parts
from .placement import HANDLES, Handle, nominal_placement, perturbed
from .quality import grasp_quality, gravity_wrench, resists_wrench
from .synthesis import GraspSynthesis, SynthesisSettings, default_settings
from .verify import penetrations

CONTACT_DISTANCE = 1e-3  # [m] a link within this of the object touches it
MAX_PENETRATION = 1e-3  # [m]
BACKOFF_STEP = 0.004  # [m]
BACKOFF_LIMIT = 0.15  # [m]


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


def _contacts(obj: GraspObject, links, object_pose: pin.SE3) -> tuple[Contact, ...]:
    """Contacts on the real mesh: links whose surface comes within 1 mm of it.

    The optimiser's witness point on each link near the object's convex parts is projected
    onto the mesh (exact closest point); the link touches where that gap is within 1 mm.
    """
    near = [p for p in links if p.distance <= CONTACT_DISTANCE]
    if not near:
        return ()
    inverse = object_pose.inverse()
    points = np.array([inverse.act(p.point_hand) for p in near])
    surface = obj.closest_points(points)
    return tuple(
        Contact(p.name, _frozen(surface.points[i]), _frozen(surface.normals[i]),
                float(surface.distances[i]))
        for i, p in enumerate(near)
        if abs(surface.distances[i]) <= CONTACT_DISTANCE
    )


def _lift_direction(posture: Posture, object_pose: pin.SE3):
    """Gravity directions (object frame) the grasp must hold against."""
    if posture.lift is None:
        return DIRECTIONS
    down = -object_pose.rotation.T @ np.asarray(posture.lift)
    return (tuple(float(v) for v in down),)


def _evaluate(hand: Hand, obj: GraspObject, posture: Posture, result, seed: int, started, parts):
    pose = result.object_pose
    links = HandObjectDistances(hand, parts).links(result.q, pose)
    contacts = _contacts(obj, links, pose)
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
        solve_time=time.perf_counter() - started,
        seed=seed,
    )


def problems(grasp: Grasp, posture: Posture) -> list[str]:
    """Why a grasp does not satisfy its template (empty when it does)."""
    out = []
    if grasp.penetration > MAX_PENETRATION:
        out.append(f"collision: penetration {grasp.penetration * 1e3:.2f} mm > 1 mm")
    if grasp.self_distance < 0.0:
        out.append(f"collision: hand self-collision {grasp.self_distance * 1e3:.2f} mm")
    if not grasp.contacts:
        out.append("unreachable contact: no link touches the object")
    if posture.prehensile and not grasp.force_closure:
        out.append("no closure: the contacts do not reach force closure")
    if not posture.prehensile and not grasp.resists_load:
        out.append("no closure: the contacts do not hold the weight in the lifting direction")
    if not grasp.feasible:
        out.append(
            f"actuators too weak: hold {grasp.max_object_mass:.3f} kg, object "
            f"{grasp.allocation.mass:.3f} kg"
        )
    return out


def _score(grasp: Grasp, posture: Posture) -> tuple:
    return (-len(problems(grasp, posture)), grasp.quality.epsilon_l1, grasp.max_object_mass)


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
        seeds: Number of starts tried (the first is the nominal one); the best is kept.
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
    obj = load(obj) if isinstance(obj, str) else obj
    template = get_posture(posture)
    handle = handle or (HANDLES.get(obj.name) if template.approach == "hook" else None)
    axis = int(np.argmax(np.abs(handle.axis))) if handle is not None else None
    parts = convex_parts(obj, axis=axis)
    variants = (settings,) if settings is not None else default_settings(template)
    syntheses = [GraspSynthesis(hand, parts, template, v) for v in variants]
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
        grasp = _evaluate(hand, obj, template, result, index, started, parts)
        if best is None or _score(grasp, template) > _score(best, template):
            best = grasp
        if not problems(best, template):
            break
    if best is None:
        raise GraspNotFound(
            f"no {template.id} grasp of {obj.name}: every start's QP became infeasible",
            "collision",
        )
    best = _with_time(best, time.perf_counter() - started)
    issues = problems(best, template)
    if issues and raise_on_failure:
        reason = issues[0].split(":")[0]
        raise GraspNotFound(
            f"no {template.id} grasp of {obj.name}: " + "; ".join(issues), reason, best
        )
    return best


def _with_time(grasp: Grasp, seconds: float) -> Grasp:
    from dataclasses import replace

    return replace(grasp, solve_time=seconds)
