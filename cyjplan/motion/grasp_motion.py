"""``plan_motion``: the motion of a grasp, open hand to lifted object.

Phases (labels on every sample): ``open`` (the open hand at a stand-off), ``preshape`` (the
template's pre-shape, still at the stand-off), ``approach`` (the wrist moves in along the
approach direction), ``close:<digits>`` (every digit at once, each stopping where it
touches; the fingers and then the thumb, or one by one, only where that collides),
``squeeze`` (the flexors take up a little more tendon so the contacts press), ``lift`` (the
wrist and the object rise 10 cm). The wrist is given in the object's initial frame (fixed to
the world; the object frame's z is up for objects standing on their base).

Collision checks are by sampling: the hand's coal capsules against the object's convex parts
and against each other at every sample, with samples no more than 2 mm of wrist travel or
1 deg of any joint apart (the motion is piecewise linear in the wrist position, wrist rotation
and the joint coordinates). The links that touch the object at the grasp (its contact links
and any other link meeting the convex parts there) may touch it at any sample, overlapping at
most 1 mm (the bound of the grasp itself); every other link must stay clear of it, and no link
may touch what the object rests on (:mod:`cyjplan.grasp.support`) at any sample
(:class:`~cyjplan.motion.collision.MotionChecker`). The grasp itself is checked first: if it
collides, no approach is tried.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.optimize import nnls

from ..deadline import Deadline
from ..exceptions import GraspNotFound, InvalidInput, NoSolutionFound
from ..grasp import Grasp
from ..grasp.placement import HANDLES, nominal_placement
from ..hand import Hand
from ..objects import GraspObject, find_handle, load, on_mesh
from ..taxonomy import posture as get_posture
from ..tendons.reach import (
    held_angles,
    reachable_bounds,
    sma_coordinates,
    sma_pair_coordinates,
)
from .collision import MAX_JOINT_STEP, MotionChecker
from .hook_entry import hook_entry
from .phase import Phase, PhaseLabel
from .plan import Plan

STANDOFF = 0.08  # [m] distance the wrist starts away from the grasp, along the approach
LIFT = 0.10  # [m]
WRIST_SPEED = 0.04  # [m/s] nominal; the schedule compiler re-times to the actuators
JOINT_SPEED = np.radians(30.0)  # [rad/s] nominal
MAX_WRIST_STEP = 0.002  # [m] between collision-checked samples
SQUEEZE_TENSION = (15.0, 40.0)  # [N] squeeze tension of a flexor, at least / at most
MAX_SQUEEZE = np.radians(20.0)  # [rad] largest extra flexion of a joint


MotionSamples = Plan
"""The motion's old type name: :func:`plan_motion` returns a :class:`~cyjplan.motion.Plan`."""


def _segment(q0, q1, w0: pin.SE3, w1: pin.SE3, phase: PhaseLabel):
    """Samples from (q0, w0) to (q1, w1), excluding the start, and their nominal duration."""
    travel = np.linalg.norm(w1.translation - w0.translation)
    angle = np.linalg.norm(pin.log3(w0.rotation.T @ w1.rotation))
    joint = np.max(np.abs(q1 - q0)) if len(q0) else 0.0
    count = max(1, int(np.ceil(max(travel / MAX_WRIST_STEP, angle / MAX_JOINT_STEP,
                                   joint / MAX_JOINT_STEP))))
    duration = max(travel / WRIST_SPEED, joint / JOINT_SPEED, angle / JOINT_SPEED, 0.05)
    out = []
    for i in range(1, count + 1):
        s = i / count
        wrist = pin.SE3.Interpolate(w0, w1, s)
        out.append((q0 + s * (q1 - q0), wrist, phase, duration / count))
    return out


def squeeze(hand: Hand, grasp: Grasp, digits) -> np.ndarray:
    """The configuration commanded past the contacts so that the flexors press [rad].

    Each closing digit's flexion joints go on (non-negative least squares on the moment arms)
    until its motor tendons have taken up ``tension / tendon_stiffness`` beyond contact: the
    tension is 1.5 times the largest holding tension of the grasp's allocation plus 5 N,
    within :data:`SQUEEZE_TENSION` (below the 60 N motor overload).
    """
    q = np.array(grasp.q)
    R = hand.moment_arms(q)
    held = np.nan_to_num(np.nanmax(np.array(grasp.allocation.tensions), axis=0), nan=0.0)
    wanted = np.clip(1.5 * held + 5.0, *SQUEEZE_TENSION) / hand.actuation.tendon_stiffness
    out = q.copy()
    for digit in digits:
        rows = [i for i, c in enumerate(hand.channels)
                if c.kind == "motor" and c.name.startswith(f"{digit}_")]
        cols = [j for j, name in enumerate(hand.q_names)
                if name.startswith(f"{digit}_") and np.any(R[rows, j] < -1e-6)]
        if not rows or not cols:
            continue
        step, _ = nnls(-R[np.ix_(rows, cols)], wanted[rows])
        out[cols] += np.minimum(step, MAX_SQUEEZE)
    lower, upper = reachable_bounds(hand)
    return np.clip(out, lower, upper)


def plan_motion(hand: Hand, obj: GraspObject | str, grasp: Grasp,
                timeout: float | Deadline | None = None) -> Plan:
    """Plan the grasp's motion (see the module docstring).

    The approach is made along the posture family's direction (or that direction tilted by 30
    deg either way, or coming down from above, halfway or straight), with the fingers between
    the grasp and the template's pre-shape (30, 60 or 100 % of the way, or the open hand), its
    SMA-only coordinates first at their grasp values and kept there, then opened by gradient
    steps until every link clears the object, and the others, by 3 mm along the whole
    approach, no flexion coordinate of a grasping digit past the grasp (else only the PIPs
    and the thumb IP, else none, where that collides: the closing only flexes, since nothing
    turns a flexed joint back against its friction while the digits close); the grasping
    digits then close by QP-IK with hard collision limits (a digit that takes no part in the
    grasp, neither the template's nor touching, stays as the way in leaves it), all together, or
    the fingers together and then the thumb, or one by one in the template's order or its
    reverse (:func:`closing_orders`), whichever is collision-free first. A hook, whose
    fingers end behind the bar, comes in by the way out found from the grasp
    (:mod:`~cyjplan.motion.hook_entry`) and curls while the wrist follows it.

    Args:
        hand: The hand.
        obj: The object (a catalog name or the :class:`~cyjplan.objects.GraspObject`).
        grasp: A grasp of it from :func:`cyjplan.plan_grasp`.
        timeout: Wall-time bound [s] or a :class:`~cyjplan.deadline.Deadline` (None: none).

    Returns:
        The motion: the collision-checked samples with nominal times [s], the wrist in the
        object's initial frame, a :class:`~cyjplan.motion.PhaseLabel` each.

    Raises:
        NoSolutionFound: No collision-free motion was found (the message says where), or
            the grasp itself collides (self-collision, the support, a contact overlapping by
            more than 1 mm), checked before any approach is tried.
        PlanningTimeout: Past ``timeout`` (stage ``"motion"``).
    """
    deadline = Deadline.of(timeout)
    obj = load(obj) if isinstance(obj, str) else obj
    template = get_posture(grasp.posture)
    q_grasp = np.array(grasp.q)
    q_pre = hand.q_from_joints({k: v for k, v in template.preshape.items() if k in hand.q_names})
    wrist_grasp = pin.SE3(np.array(grasp.wrist))
    _, direction = nominal_placement(hand, obj, template, q_pre)
    grasping = grasp_digits(hand, template, grasp.contact_links)
    checker = MotionChecker(hand, obj, grasp, deadline)
    failure = checker.first_collision([(q_grasp, wrist_grasp, PhaseLabel(Phase.CLOSE), 0.0)])
    if failure:
        raise NoSolutionFound(f"{grasp.posture} on {obj.name}: the grasp itself collides "
                              f"({failure.replace(' in phase close', '')})")
    if direction is None:
        approach, closing = _hook_approach(hand, obj, checker, template, q_grasp, wrist_grasp)
        unchecked = approach + closing
    else:  # the straight approach and its closing are checked as they are found
        approach, closing = _straight_approach(hand, obj, checker, template, q_grasp, q_pre,
                                               wrist_grasp, direction, grasping)
        unchecked = []
    lifted = pin.SE3(wrist_grasp.rotation, wrist_grasp.translation + [0.0, 0.0, LIFT])
    # a digit that takes no part in the grasp ends where the way in left it
    q_closed = closing[-1][0] if closing else q_grasp
    squeezed = np.where(grasping, squeeze(hand, grasp, template.digits), q_closed)
    tail = _segment(q_closed, squeezed, wrist_grasp, wrist_grasp, PhaseLabel(Phase.SQUEEZE))
    tail += _segment(squeezed, squeezed, wrist_grasp, lifted, PhaseLabel(Phase.LIFT))
    failure = checker.first_collision(unchecked + tail) or ""
    if failure:
        raise NoSolutionFound(f"{grasp.posture} on {obj.name}: {failure}")
    samples = approach + closing + tail
    times = np.cumsum([dt for *_, dt in samples])
    return Plan(
        times=times,
        q=np.array([s[0] for s in samples]),
        phases=tuple(s[2] for s in samples),
        wrist=np.array([s[1].homogeneous for s in samples]),
        q_names=hand.q_names,
    )


def _straight_approach(hand, obj, checker, template, q_grasp, q_pre, wrist_grasp, direction,
                       grasping):
    """The approach along the family's directions and the closing (see :func:`plan_motion`)."""
    wides = [(o, q_pre) for o in (0.3, 0.6, 1.0)] + [(1.0, hand.neutral())]
    # SMA-only coordinates first at the grasp's values from the pre-shape on, and kept there
    # while the hand opens to clear the object: the wires then make their whole stroke with
    # no load, not a small correction while the hand closes (a wire contracted by a
    # millimetre pulls with a few newtons), and no wire has to cool for its spring to turn a
    # joint back while the digit closes (too slow for its flexors)
    sma = sma_coordinates(hand)
    blends: list[tuple[float, np.ndarray, np.ndarray | None]] = [
        (o, np.where(sma, q_grasp, wide), sma) for o, wide in wides]
    blends += [(o, wide, None) for o, wide in wides]
    # world up in the palm frame: coming down from above keeps clear of the table
    down = -wrist_grasp.rotation.T @ np.array([0.0, 0.0, 1.0])
    # the closing only flexes: flexed past the grasp on the way in, a joint stays there (its
    # dry friction holds it, the flexors only pay out, the extensor SMAs are cold). So every
    # flexion coordinate of the digits that grasp first comes in at or below the grasp; then
    # only the PIPs and the thumb IP, then none (where the pre-shape flexes a PIP past the
    # grasp). A digit that takes no part in the grasp stays as the way in leaves it.
    curl, flexion = _flexor_only(hand), flexion_coordinates(hand) & grasping
    overflexed = any(np.any(wide[curl] > q_grasp[curl] + 1e-9) for _, wide, _ in blends)
    tried: set[bytes] = set()
    failures: list[str] = []
    for limit in (flexion, curl, None) if overflexed else (flexion, curl):
        for approach_direction in _approach_directions(direction, down):
            for blend in blends:
                result = _way_in(hand, checker, template, q_grasp, wrist_grasp,
                                 approach_direction, blend, limit, grasping, tried)
                if result is None:
                    continue  # a looser limit that changed nothing
                if isinstance(result, str):
                    failures.append(result)
                    continue
                return result
    raise NoSolutionFound(
        f"{template.id} on {obj.name}: {failures[0]} (and {len(failures) - 1} other "
        f"approaches failed, the last: {failures[-1]})"
    )


def _way_in(hand, checker, template, q_grasp, wrist_grasp, approach_direction, blend, limit,
            grasping, tried):
    """One approach and its closing (the first collision-free order), or why it collides.

    ``blend`` is ``(opening, wide, fixed)``: the hand comes in ``opening`` of the way from
    the grasp to ``wide``, the coordinates in ``fixed`` kept; the coordinates in ``limit``
    never past the grasp (None: no limit). The closing takes the coordinates in ``grasping``
    to the grasp. None if the way in is one already in ``tried`` (which it joins).
    """
    opening, wide, fixed = blend
    standoff = checker.raised(
        wrist_grasp * pin.SE3(np.eye(3), -STANDOFF * approach_direction), hand.neutral()
    )
    if limit is not None:
        wide = np.where(limit, np.minimum(wide, q_grasp), wide)
    q_open = _held_lateral(hand, checker.opened(
        (1.0 - opening) * q_grasp + opening * wide,
        [pin.SE3.Interpolate(standoff, wrist_grasp, s) for s in np.linspace(0, 1, 12)],
        fixed=fixed,
    ), q_grasp)
    if limit is not None:
        q_open = np.where(limit, np.minimum(q_open, q_grasp), q_open)
    key = q_open.tobytes() + standoff.translation.tobytes()
    if key in tried:
        return None
    tried.add(key)
    approach = [(hand.neutral(), standoff, PhaseLabel(Phase.OPEN), 0.0)]
    approach += _segment(hand.neutral(), q_open, standoff, standoff, PhaseLabel(Phase.PRESHAPE))
    approach += _segment(q_open, q_open, standoff, wrist_grasp, PhaseLabel(Phase.APPROACH))
    failure = checker.first_collision(approach) or ""
    if failure:
        return failure
    for order in closing_orders(template.close_order):
        closing, q = [], q_open.copy()
        for digits in order:
            group = (digits,) if isinstance(digits, str) else tuple(digits)
            mask = np.array([name.split("_")[0] in group for name in hand.q_names])
            target = np.where(mask & grasping, q_grasp, q)
            # a pinch's digits keep to the path together; a wrap's each to its own time
            label = PhaseLabel(Phase.CLOSE, group, lockstep=template.kind != "power")
            for step in checker.closing_path(q, target, wrist_grasp):
                closing += _segment(q, step, wrist_grasp, wrist_grasp, label)
                q = step
        failure = checker.first_collision(closing) or ""
        if not failure:
            return approach, closing
    return failure


def grasp_digits(hand: Hand, template, contact_links=()) -> np.ndarray:
    """Mask of the coordinates of the digits that grasp: the template's, and any touching."""
    digits = set(template.digits) | {link.split("_")[0] for link in contact_links}
    return np.array([name.split("_")[0] in digits for name in hand.q_names])


def flexion_coordinates(hand: Hand) -> np.ndarray:
    """Mask of the flexion coordinates: every one but the ab/ads and the thumb's CMC rotation."""
    return np.array([not name.endswith(("_abd", "_rot")) for name in hand.q_names])


def _flexor_only(hand: Hand) -> np.ndarray:
    """Mask of the coordinates only flexors turn back from extension: PIPs, the thumb IP."""
    return np.array([name.endswith("_pip") or name == "thumb_ip" for name in hand.q_names])


def _handle(obj):
    """The handle a hook grasp's search took (the name's if on this mesh, else its own) or None."""
    try:
        return on_mesh(obj, HANDLES.get(obj.name)) or find_handle(obj)
    except InvalidInput:
        return None


def _hook_approach(hand, obj, checker, template, q_grasp, wrist_grasp):
    """A hook's way in (:func:`~cyjplan.motion.hook_entry.hook_entry`), then its curl.

    The hand may leave through the handle's loop either way, back along the fingers, or
    upwards; it comes in from :data:`STANDOFF` along that line with the hook opened and the
    other digits already at the grasp (pre-shaped above the stand-off if the open hand would
    touch the support there), and curls while the wrist follows the way in.
    """
    hooked = [d for d in template.digits if d != "thumb"]
    flexion = np.array([name.split("_")[0] in hooked and not name.endswith("_abd")
                        for name in hand.q_names])
    exits = []
    handle = _handle(obj)
    if handle is not None:
        through = np.cross(handle.axis, handle.opening)
        exits += [through, -through]
    exits += [-wrist_grasp.rotation[:, 0], np.array([0.0, 0.0, 1.0])]
    path, way = hook_entry(checker, q_grasp, wrist_grasp, flexion, exits, STANDOFF)
    q_entry, entry = path[0]
    standoff = pin.SE3(entry.rotation, entry.translation + STANDOFF * way)
    above = checker.raised(standoff, hand.neutral())  # the open hand clear of the support
    approach = [(hand.neutral(), above, PhaseLabel(Phase.OPEN), 0.0)]
    approach += _segment(hand.neutral(), q_entry, above, above, PhaseLabel(Phase.PRESHAPE))
    approach += _segment(q_entry, q_entry, above, standoff, PhaseLabel(Phase.APPROACH))
    approach += _segment(q_entry, q_entry, standoff, entry, PhaseLabel(Phase.APPROACH))
    label = PhaseLabel(Phase.CLOSE, tuple(hooked))
    closing = []
    for (q0, w0), (q1, w1) in zip(path[:-1], path[1:], strict=True):
        closing += _segment(q0, q1, w0, w1, label)
    return approach, closing  # plan_motion checks every sample


def closing_orders(close_order: tuple[str, ...]) -> list[tuple]:
    """The digit orders the closing tries, first that all digits close at once.

    Each order is a sequence of groups (a digit name, or a tuple of digits closing together):
    every digit at once; the fingers together, then the thumb over them; the template's
    order one by one; the same reversed. All at once arrives at the object from every side
    together (a light object is not pushed off by the first digit) and takes as long as the
    slowest channel; the others are for geometry that needs an order (the thumb closing over
    a finger).
    """
    order = tuple(close_order)
    fingers = tuple(d for d in order if d != "thumb")
    out: list[tuple] = [(order,)]
    if "thumb" in order and len(fingers) > 0:
        out.append((fingers, "thumb"))
    out += [order, order[::-1]]
    return out


def _held_lateral(hand: Hand, q: np.ndarray, q_grasp: np.ndarray) -> np.ndarray:
    """``q`` with each SMA-only coordinate at rest or at least its held angle out.

    A barely heated wire cannot hold its return spring: a coordinate the blend leaves between
    the two takes the grasp's value (or rest, if the grasp leaves it at rest). A coordinate
    two SMAs pull both ways stays between rest and the grasp's value, so that it never turns
    back (:func:`~cyjplan.tendons.reach.sma_pair_coordinates`).
    """
    out = q.copy()
    held = np.abs(held_angles(hand))
    weak = sma_coordinates(hand) & (np.abs(q) < held) & (q != 0.0)
    out[weak] = np.where(np.abs(q_grasp[weak]) >= held[weak] - 1e-9, q_grasp[weak], 0.0)
    pair = sma_pair_coordinates(hand)
    out[pair] = np.clip(out[pair], np.minimum(q_grasp[pair], 0.0), np.maximum(q_grasp[pair], 0.0))
    return out


def _approach_directions(direction: np.ndarray, down: np.ndarray) -> list[np.ndarray]:
    """The family's approach direction, the same tilted by 30 deg either way, then from above.

    ``down`` is the world's downward direction in the palm frame: the last two candidates come
    down halfway and straight, clear of what the object rests on.
    """
    direction = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    out = [direction]
    helper = np.array([0.0, 1.0, 0.0]) if abs(direction[1]) < 0.9 else np.array([1.0, 0, 0])
    side = np.cross(direction, helper)
    side /= np.linalg.norm(side)
    for axis in (side, -side):
        out.append(pin.exp3(np.radians(30.0) * axis) @ direction)
    for candidate in (direction + down, down):
        norm = np.linalg.norm(candidate)
        if norm > 1e-6 and all(np.dot(candidate / norm, d) < 0.99 for d in out):
            out.append(candidate / norm)
    return out


def plan_grasp_motion(
    hand: Hand, obj: GraspObject | str, posture: str, attempts: int = 4,
    timeout: float | Deadline | None = None,
) -> tuple[Grasp, Plan]:
    """Plan a grasp and its motion, trying grasp seeds until the motion is collision-free.

    Args:
        hand: The hand.
        obj: The object (catalog name or :class:`~cyjplan.objects.GraspObject`).
        posture: The posture id.
        attempts: Number of grasp seeds tried (0, 1, ...).
        timeout: Wall-time bound [s] of the whole search or a
            :class:`~cyjplan.deadline.Deadline` (None: none).

    Raises:
        NoSolutionFound: No seed gave a grasp with a collision-free motion (the reasons: a
            seed without a grasp counts as one that failed).
        PlanningTimeout: Past ``timeout`` (its stage: grasp synthesis or motion).
    """
    from ..grasp import plan_grasp

    deadline = Deadline.of(timeout)
    obj = load(obj) if isinstance(obj, str) else obj
    reasons = []
    for seed in range(attempts):
        try:
            grasp = plan_grasp(hand, obj, posture, seed=seed, timeout=deadline)
            return grasp, plan_motion(hand, obj, grasp, timeout=deadline)
        except (NoSolutionFound, GraspNotFound) as failure:
            reasons.append(f"seed {seed}: {failure}")
    raise NoSolutionFound(f"no collision-free motion for {posture}: " + "; ".join(reasons))
