"""The seed search behind :func:`plan_grasp` and :func:`plan_grasps`: one engine for both.

A search runs starts ``0, 1, 2, ...`` of one seeded random stream (start 0 is the nominal
placement, :func:`~cyjplan.grasp.placement.perturbed`; a wrap of an elongated object has a
second nominal, :func:`~cyjplan.grasp.placement.nominal_placements`, taken after the first's
run of starts): each is backed off along the approach,
pulled onto the object by the QP loop (:class:`~cyjplan.grasp.synthesis.GraspSynthesis`), then
checked (:func:`~cyjplan.grasp.evaluation.evaluate`, cheap checks first); searching for one
grasp, a start the SMA wires cannot execute is first run again with the stalled coordinates at
rest (:func:`~cyjplan.grasp.reach_repair.repaired`). What is built per
(hand, object, posture) - convex parts, distance models, the syntheses, the support, the
nominal placement - is built once and kept (:func:`context`).
"""

from __future__ import annotations

import math
import time
from collections import OrderedDict
from collections.abc import Callable, Iterator
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..deadline import Deadline
from ..exceptions import NoSolutionFound
from ..hand import Hand
from ..objects import GraspObject, find_handle, on_mesh
from ..taxonomy import Posture
from .closing_contacts import closing_ranked
from .contact_geometry import HandObjectDistances
from .evaluation import Scene, grasp_problems, scene
from .grasp import Grasp
from .object_parts import convex_parts
from .opposition import opposed
from .placement import HANDLES, Handle, nominal_placements, perturbed
from .reach_repair import repaired
from .sma_reach import ReachChoice
from .support import support_of
from .synthesis import GraspSynthesis, SynthesisResult
from .synthesis_settings import SynthesisSettings, default_settings

BACKOFF_STEP = 0.004  # [m]
BACKOFF_LIMIT = 0.15  # [m]
Z_AXIS = np.array([0.0, 0.0, 1.0])
NOMINAL_RUN = 16  # starts per nominal in plan_grasps (plan_grasp's default seeds)
HOLD_MARGIN = 2.0  # a start that holds this many times the mass ends plan_grasp's search
#: Two grasps of a set differ by more than this wrist shift [m] ...
DISTINCT_SHIFT = 5e-3
#: ... or this wrist rotation [rad].
DISTINCT_TURN = math.radians(10.0)
_CONTEXTS: OrderedDict[tuple, Context] = OrderedDict()
_KEEP = 16  # contexts kept


class Context(NamedTuple):
    """Everything a search of one (hand, object, posture, settings, handle) reuses."""

    scene: Scene
    syntheses: tuple[GraspSynthesis, ...]
    q0: np.ndarray
    nominals: tuple[pin.SE3, ...]  # the starts taken in turn (the first is start 0)
    across: tuple[bool, ...]  # per nominal: the object's z axis lies across the palm
    direction: np.ndarray | None
    spin: bool
    keys: tuple  # the objects the cache key names (kept alive, so ids stay theirs)


def context(hand: Hand, obj: GraspObject, posture: Posture,
            settings: SynthesisSettings | None, handle: Handle | None) -> Context:
    """The (cached) :class:`Context` of a search."""
    key = (id(hand), id(obj), posture, settings, handle)  # the whole template, by value
    cached = _CONTEXTS.get(key)
    if cached is not None and cached.keys[0] is hand and cached.keys[1] is obj:
        _CONTEXTS.move_to_end(key)
        return cached
    if posture.approach == "hook":
        handle = handle or on_mesh(obj, HANDLES.get(obj.name)) or find_handle(obj)
    axis = int(np.argmax(np.abs(handle.axis))) if handle is not None else None
    parts = convex_parts(obj, axis=axis)
    support = support_of(obj, posture)
    variants = (settings,) if settings is not None else default_settings(posture)
    syntheses = tuple(GraspSynthesis(hand, parts, posture, v, support.parts())
                      for v in variants)
    q0 = hand.q_from_joints({k: v for k, v in posture.preshape.items() if k in hand.q_names})
    nominals, direction, across = nominal_placements(hand, obj, posture, q0, handle)
    made = Context(scene(hand, obj, posture, parts, support), syntheses, q0, nominals, across,
                   direction, posture.approach != "hook", (hand, obj))
    _CONTEXTS[key] = made
    while len(_CONTEXTS) > _KEEP:
        _CONTEXTS.popitem(last=False)
    return made


def back_off(distances: HandObjectDistances, q, pose: pin.SE3, direction) -> pin.SE3:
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


def margin(grasp: Grasp) -> float:
    """How many times the object's mass the actuators hold, up to :data:`HOLD_MARGIN`."""
    mass = grasp.allocation.mass
    return min(grasp.max_object_mass / mass, HOLD_MARGIN) if mass > 0 else HOLD_MARGIN


def score(grasp: Grasp, posture: Posture, friction: float) -> tuple:
    """Fewest problems, then opposed, then the mass margin, then epsilon (larger is better).

    Opposed: :func:`~cyjplan.grasp.opposition.opposed` at the object's ``friction``.
    """
    return (-len(grasp_problems(grasp, posture)), opposed(grasp, posture, friction),
            margin(grasp), grasp.quality.epsilon_l1)


def _near(pose: pin.SE3, kept: list[Grasp]) -> bool:
    """Whether a wrist (object pose in the palm frame) is within both bounds of a kept one's."""
    wrist = pose.inverse()
    for grasp in kept:
        other = np.asarray(grasp.wrist)
        turn = np.clip(0.5 * (np.trace(other[:3, :3].T @ wrist.rotation) - 1.0), -1.0, 1.0)
        if (np.linalg.norm(wrist.translation - other[:3, 3]) <= DISTINCT_SHIFT
                and float(np.arccos(turn)) <= DISTINCT_TURN):
            return True
    return False


class Outcome(NamedTuple):
    """What a search found: the grasps that pass every check, and the best attempt.

    ``verified`` holds, for a search without early stop, only grasps whose wrist differs
    from every earlier one's by more than :data:`DISTINCT_SHIFT` or :data:`DISTINCT_TURN`.
    """

    verified: list[Grasp]
    best: Grasp | None


class Attempt(NamedTuple):
    """One start that did not dead-end: its index and placement, synthesis, axis, result."""

    start: int
    placement: pin.SE3  # the object's start in the palm frame (backed off)
    synthesis: GraspSynthesis
    axis: np.ndarray | None
    result: SynthesisResult


def _attempts(ctx: Context, seed: int, count: int, run: int, deadline: Deadline,
              stop: Callable[[int], bool] = lambda family: False) -> Iterator[Attempt]:
    """Per start of ``count`` that does not dead-end, its :class:`Attempt`.

    The starts perturb the nominals in turn, ``run`` starts each (start ``i`` the nominal
    ``i // run``); the first of a run is its nominal itself. ``stop(nominal)`` is asked as
    each run opens: True ends the search there.
    """
    rng = np.random.default_rng(seed)
    first = ctx.syntheses[0]
    for index in range(count):
        deadline.check("grasp synthesis")
        family = min(index // run, len(ctx.nominals) - 1)
        opening = index == family * run
        if opening and stop(family):
            return
        start = perturbed(ctx.nominals[family], ctx.scene.obj, rng, 0 if opening else index,
                          spin=ctx.spin)
        start = back_off(first.distances, ctx.q0, start, ctx.direction)
        synthesis = ctx.syntheses[index % len(ctx.syntheses)]
        axis = Z_AXIS if ctx.across[family] else None
        try:
            result = synthesis.run(ctx.q0, start, deadline, axis)
        except NoSolutionFound:
            continue  # this start leads into a dead end; the others may not
        yield Attempt(index, start, synthesis, axis, result)


def search(ctx: Context, seed: int, count: int, deadline: Deadline,
           stop_early: bool) -> Outcome:
    """Run ``count`` starts of ``seed``'s stream and check each (:mod:`.evaluation`).

    With ``stop_early``, ``count`` starts per nominal start (:attr:`Context.nominals`), the
    later nominals' only when the earlier gave no grasp that passes; else ``count`` in all,
    :data:`NOMINAL_RUN` per nominal but the last, which takes the rest (so that start ``i``
    is the same start as :func:`plan_grasp`'s ``i`` with its default 16 seeds).

    A start is checked in full only while it can still beat the best so far (fewer problems
    or as few): the others stop at their first surplus problem. ``stop_early``: stop at the
    first grasp that passes and holds :data:`HOLD_MARGIN` times the mass (:func:`plan_grasp`),
    and, an opposed precision grasp, squeezes through the object
    (:func:`~cyjplan.grasp.opposition.opposed`), or at the end of a nominal's run of starts
    that gave one that passes; otherwise a start
    that lands next to a verified grasp (:func:`_near`) is not checked, as the set would not
    keep it.
    """
    from .evaluation import evaluate

    posture, mu = ctx.scene.posture, ctx.scene.obj.friction
    started = time.perf_counter()
    for synthesis in ctx.syntheses:
        synthesis.distances.reset()
    best: Grasp | None = None
    best_score: tuple = ()
    bar: int | None = None
    verified: list[Grasp] = []
    reach = ReachChoice(ctx.scene.hand, HOLD_MARGIN)  # prefers grasps the SMA wires execute

    def passed(family: int) -> bool:  # a later nominal is a fallback: not needed now
        return stop_early and family > 0 and bar == 0

    run = count if stop_early else NOMINAL_RUN
    total = count * len(ctx.nominals) if stop_early else count
    for attempt in _attempts(ctx, seed, total, run, deadline, passed):
        # searching for one grasp: first the start again with the SMA coordinates its wires cannot
        # bring there held at rest (:mod:`.reach_repair`), then as it came
        fixed = repaired(attempt.synthesis, attempt.result, ctx.q0, attempt.placement,
                         deadline, attempt.axis) if stop_early else None
        for result in (attempt.result,) if fixed is None else (fixed, attempt.result):
            deadline.check("grasp checks")
            if not stop_early and _near(result.object_pose, verified):
                continue
            grasp = evaluate(ctx.scene, result, attempt.start, started, bar)
            if grasp is None:
                continue
            grasp_score = score(grasp, posture, mu)  # (-problems, opposed, margin, epsilon)
            if stop_early and grasp_score[0] == 0:  # the contacts the closing makes must hold
                grasp_score = closing_ranked(ctx.scene, grasp, grasp_score)
            reach.offer(grasp, grasp_score)
            if grasp_score[0] == 0:
                verified.append(grasp)
            if best is None or grasp_score > best_score:
                best, best_score = grasp, grasp_score
                bar = -grasp_score[0]
            if stop_early and bar == 0 and best_score[1] and best_score[2] >= HOLD_MARGIN:
                if reach.settled(best):
                    return Outcome(verified, reach.choice(best, best_score))
    return Outcome(verified, reach.choice(best, best_score))
