"""``plan_grasp`` and ``plan_grasps``: seeds -> QP synthesis -> independent checks.

Both run the one search of :mod:`cyjplan.grasp.search`: :func:`plan_grasp` stops at the first
start that satisfies the template with a mass margin and returns the best :class:`Grasp`;
:func:`plan_grasps` runs every start and returns the distinct verified grasps as a
:class:`~cyjplan.grasp.grasp_set.GraspSet`.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..deadline import Deadline
from ..exceptions import GraspFailure, GraspNotFound, InvalidInput
from ..hand import Hand
from ..objects import GraspObject, load
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .evaluation import CONTACT_DISTANCE, MAX_PENETRATION, grasp_problems
from .grasp import Grasp
from .grasp_set import GraspSet
from .placement import Handle
from .retry import retried
from .search import DISTINCT_SHIFT, DISTINCT_TURN, HOLD_MARGIN, Outcome, context, search
from .synthesis_settings import SynthesisSettings

__all__ = ["CONTACT_DISTANCE", "DISTINCT_SHIFT", "DISTINCT_TURN", "HOLD_MARGIN",
           "MAX_PENETRATION", "plan_grasp", "plan_grasps", "problems", "verified_grasps"]

def problems(grasp: Grasp, posture: Posture) -> list[str]:
    """Why a grasp does not satisfy its template (empty when it does).

    Each entry reads ``"<reason>: <detail>"``, the reason a :class:`GraspFailure` value.
    """
    return [str(problem) for problem in grasp_problems(grasp, posture)]


def _check_arguments(obj: object, posture: object, seed: object, seeds: object,
                     count: str = "seeds") -> None:
    """Raise InvalidInput for arguments of the planners of the wrong type or range."""
    if not isinstance(obj, (GraspObject, str)):
        raise InvalidInput(f"obj must be a GraspObject or a catalog name, got "
                           f"{type(obj).__name__} {obj!r}")
    if not isinstance(posture, (Posture, str)):
        raise InvalidInput(f"posture must be a Posture or its id, got {type(posture).__name__} "
                           f"{posture!r}")
    for name, value, low in (("seed", seed, 0), (count, seeds, 1)):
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
    timeout: float | Deadline | None = None,
) -> Grasp:
    """Synthesise a grasp of ``obj`` in ``posture``.

    Args:
        hand: The hand (coupled model).
        obj: A :class:`~cyjplan.objects.GraspObject` or a catalog name.
        posture: A :class:`~cyjplan.taxonomy.Posture` or its id.
        seed: Random seed of the perturbed starts (same seed, same grasp).
        seeds: Number of starts tried per nominal start (the first is the nominal one); the
            search stops at the first grasp that satisfies the template and holds
            :data:`HOLD_MARGIN` times the object's mass, else the best is kept (fewest
            problems, then the mass margin, then epsilon). The wrap of an elongated object
            has a second nominal, a steeper crossing of the palm
            (:data:`~cyjplan.grasp.placement.WRAP_CROSSINGS`), whose starts run only when
            the first's give no grasp that satisfies the template. A start whose SMA wires
            cannot bring an SMA-only coordinate to its angle
            (:func:`~cyjplan.grasp.sma_reach.sma_shortfalls`) is run again with that coordinate
            at rest (:mod:`~cyjplan.grasp.reach_repair`) and checked before the start as it
            came. Where no start passes every check, up to
            :data:`~cyjplan.grasp.retry.RETRIES` further streams of ``seeds`` starts run
            (:func:`~cyjplan.grasp.retry.retried`), all within ``timeout``.
        settings: Numbers of the QP loop (default: the seeds take the posture's
            :func:`default_settings` in turn).
        handle: The bar to hook, for hook postures on a non-catalog object.
        raise_on_failure: Raise :class:`~cyjplan.exceptions.GraspNotFound` when no start
            gives a grasp that satisfies the template (with the reason and the best attempt);
            with False, return the best attempt anyway (check it with :func:`problems`).
        timeout: Time bound [s] (or a :class:`~cyjplan.deadline.Deadline`); None: none.

    Returns:
        The best :class:`Grasp` found.

    Raises:
        GraspNotFound: As ``raise_on_failure`` says.
        PlanningTimeout: ``timeout`` passed.
    """
    deadline = Deadline.of(timeout)  # one bound over every seed stream (grasp.retry)
    return _best(retried(lambda s: _run(hand, obj, posture, s, seeds, settings, handle, deadline,
                                        True), seed, hand, settings, handle), raise_on_failure)


def _run(hand, obj, posture, seed, count, settings, handle, timeout, stop_early):
    """Check the arguments, then search (:func:`cyjplan.grasp.search.search`)."""
    started = time.perf_counter()
    _check_arguments(obj, posture, seed, count, "seeds" if stop_early else "n")
    deadline = Deadline.of(timeout)
    obj = load(obj) if isinstance(obj, str) else obj
    template = get_posture(posture)
    ctx = context(hand, obj, template, settings, handle)
    outcome = search(ctx, seed, count, deadline, stop_early)
    if outcome.best is None:
        raise GraspNotFound(template.id, obj.name, GraspFailure.COLLISION,
                            ["every start's QP became infeasible"])
    best = replace(outcome.best, solve_time=time.perf_counter() - started)
    return template, obj, Outcome(outcome.verified, best)


def _best(run, raise_on_failure: bool) -> Grasp:
    template, obj, outcome = run
    issues = grasp_problems(outcome.best, template)
    if issues and raise_on_failure:
        raise GraspNotFound(template.id, obj.name, issues[0].reason, map(str, issues),
                            outcome.best)
    return outcome.best


def plan_grasps(
    hand: Hand,
    obj: GraspObject | str,
    posture: Posture | str,
    n: int = 64,
    seed: int = 0,
    settings: SynthesisSettings | None = None,
    handle: Handle | None = None,
    timeout: float | Deadline | None = None,
) -> GraspSet:
    """Many grasps of ``obj`` in ``posture``: every one of ``n`` starts, verified.

    The starts are those :func:`plan_grasp` tries with the same ``seed`` and its default 16
    seeds (start 0 nominal, then the seeded perturbations; a second nominal from start 16
    on where there is one), without its early stop and as they came (without its runs again
    with stalled SMA coordinates at rest). A start's grasp is kept when it
    passes every check (:func:`problems` empty: penetration, self-collision, the support,
    contacts, force closure or load resistance, tendon feasibility) and its wrist differs from
    every earlier kept one's by more than :data:`DISTINCT_SHIFT` [m] or
    :data:`DISTINCT_TURN` [rad].

    Args:
        hand: The hand (coupled model).
        obj: A :class:`~cyjplan.objects.GraspObject` or a catalog name.
        posture: A :class:`~cyjplan.taxonomy.Posture` or its id.
        n: Number of starts.
        seed: Random seed of the perturbed starts (same seed, same set).
        settings: Numbers of the QP loop (default: the posture's variants in turn).
        handle: The bar to hook, for hook postures on a non-catalog object.
        timeout: Time bound [s] (or a :class:`~cyjplan.deadline.Deadline`); None: none.

    Returns:
        The :class:`~cyjplan.grasp.grasp_set.GraspSet` of the distinct verified grasps, in
        start order.

    Raises:
        GraspNotFound: No start passes every check (with the reason and the best attempt).
        PlanningTimeout: ``timeout`` passed.
    """
    template, target, outcome = _run(hand, obj, posture, seed, n, settings, handle, timeout,
                                     False)
    if not outcome.verified:
        _best((template, target, outcome), True)
    return GraspSet.from_grasps(outcome.verified, hand.q_names, target)


def verified_grasps(hand: Hand, obj: GraspObject | str, posture: Posture | str, n: int = 64,
                    seed: int = 0, timeout: float | Deadline | None = None) -> tuple[Grasp, ...]:
    """The grasps of :func:`plan_grasps` as :class:`Grasp` objects.

    Same arguments (the default settings, a catalog object's handle), same order: the
    distinct verified grasps, in start order.

    Raises:
        GraspNotFound: No start passes every check (with the reason and the best attempt).
        PlanningTimeout: ``timeout`` passed.
    """
    template, target, outcome = _run(hand, obj, posture, seed, n, None, None, timeout, False)
    if not outcome.verified:
        _best((template, target, outcome), True)
    return tuple(outcome.verified)
