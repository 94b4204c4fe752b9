"""Grasp and motion planning that keeps the first candidate MuJoCo says holds.

:func:`plan_grasp_motion` with ``validate=False`` is :func:`cyjplan.motion.plan_grasp_motion`
(the first grasp seed with a collision-free motion). With ``validate=True`` it plans several
candidate grasps, orders them by their robustness (:func:`cyjplan.grasp.robustness.robustness`),
and for each in that order plans the motion, compiles the actuator schedule, checks it against
the hardware rules and plays it in MuJoCo (:func:`cyjplan.sim.validate`: lift, hold, the six
gravity directions); the first that holds is returned as a :class:`ValidatedGrasp`, with how
many candidates were tried.

Candidate ``k`` is :func:`cyjplan.plan_grasp` with seed ``k`` from the template's pre-shape
moved by a small deterministic offset (:func:`preshape_variant`; candidate 0 is the template
itself, today's choice): otherwise every seed whose nominal start already satisfies the
template returns the same grasp.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from ..deadline import Deadline
from ..exceptions import CyjplanError, NoSolutionFound, PlanningTimeout
from ..grasp import Grasp, plan_grasp, problems
from ..grasp.robustness import Robustness, robustness
from ..hand import Hand
from ..motion import Plan, Trajectory, plan_motion
from ..motion import plan_grasp_motion as plan_first_motion
from ..objects import GraspObject, load
from ..schedule import Schedule, compile_schedule, reconstruct, validate_schedule
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .report import SimReport
from .settings import SimSettings

PRESHAPE_OFFSET = np.radians(10.0)
"""Size of a candidate's pre-shape offset [rad]."""

_THUMB_JOINTS = ("thumb_cmc_abd", "thumb_cmc_rot")


@dataclass(frozen=True)
class Candidate:
    """One candidate grasp and its robustness."""

    index: int
    grasp: Grasp
    robustness: Robustness


@dataclass(frozen=True)
class ValidatedGrasp:
    """A grasp whose schedule held the object in MuJoCo.

    Attributes:
        grasp: The grasp.
        plan: Its motion.
        schedule: The compiled actuator schedule that was simulated.
        report: MuJoCo's verdict (``report.success`` is True).
        robustness: The grasp's robustness score.
        tried: How many candidates were planned, compiled and simulated (this one included).
        candidates: How many distinct candidates satisfied the template.
        failures: Why each candidate tried before this one failed, in order.
    """

    grasp: Grasp
    plan: Plan
    schedule: Schedule
    report: SimReport
    robustness: Robustness
    tried: int
    candidates: int
    failures: tuple[str, ...] = ()


def preshape_variant(hand: Hand, template: Posture, index: int) -> Posture:
    """The template with candidate ``index``'s pre-shape (index 0: the template itself).

    Indices 1, 2 close (+) and open (-) the fingers' flexion joints the pre-shape names by
    :data:`PRESHAPE_OFFSET` [rad]; 3, 4 move the thumb's abduction and rotation instead; from
    5 on the same again, closing by twice the offset and opening by half of it (a pre-shape
    opened by the full offset often sits on the joints' stops already), and so on. Angles are
    clipped to the joints' ranges.
    """
    if index == 0:
        return template
    sign = 1.0 if index % 2 else -1.0
    rounds = 1 + (index - 1) // 4
    size = PRESHAPE_OFFSET * (rounds if sign > 0 else 1.0 / rounds)
    thumb = (index - 1) // 2 % 2 == 1
    preshape = dict(template.preshape)
    for name, value in template.preshape.items():
        moved = name in _THUMB_JOINTS if thumb else _flexion(name)
        if moved and name in hand.q_names:
            i = hand.q_names.index(name)
            preshape[name] = float(np.clip(value + sign * size, hand.lower[i], hand.upper[i]))
    return replace(template, preshape=MappingProxyType(preshape))


def _flexion(joint: str) -> bool:
    return not joint.startswith("thumb") and joint.endswith(("_mcp", "_pip"))


def _distinct(grasp: Grasp, kept: list[Candidate]) -> bool:
    return not any(np.allclose(grasp.q, c.grasp.q, atol=1e-4)
                   and np.allclose(grasp.wrist, c.grasp.wrist, atol=1e-5) for c in kept)


def candidates(hand: Hand, obj: GraspObject, template: Posture, count: int,
               deadline: Deadline, failures: list[str]) -> list[Candidate]:
    """Distinct candidates satisfying the template, most robust first (module docstring).

    A candidate that does not satisfy its template is left out and its problems appended to
    ``failures``.
    """
    kept: list[Candidate] = []
    for index in range(count):
        deadline.check(f"grasp candidate {index}")
        variant = preshape_variant(hand, template, index)
        try:
            grasp = plan_grasp(hand, obj, variant, seed=index, raise_on_failure=False)
        except PlanningTimeout:
            raise
        except CyjplanError as error:
            failures.append(f"candidate {index}: grasp: {error}")
            continue
        issues = problems(grasp, template)
        if issues:
            failures.append(f"candidate {index}: grasp: {'; '.join(issues)}")
        elif _distinct(grasp, kept):
            kept.append(Candidate(index, grasp, robustness(hand, obj, grasp, template)))
    return sorted(kept, key=lambda c: (-c.robustness.score, c.index))


def _validated(hand: Hand, obj: GraspObject, template: Posture, candidate: Candidate,
               settings: SimSettings | None, seed: int) -> tuple[Plan, Schedule, SimReport]:
    """Motion -> schedule -> hardware rules -> MuJoCo for one candidate (raises on failure)."""
    from .validation import validate

    plan = plan_motion(hand, obj, candidate.grasp)
    schedule = compile_schedule(hand, Trajectory.from_samples(plan))
    violations = validate_schedule(hand, schedule, executed=reconstruct(hand, schedule))
    if violations:
        rules = ", ".join(sorted({v.rule for v in violations}))
        raise NoSolutionFound(f"schedule: unsafe: {len(violations)} violation(s) of {rules}")
    report = validate(hand, obj, schedule, posture=template, settings=settings, seed=seed)
    if not report.success:
        raise NoSolutionFound(f"MuJoCo: {report.failure}")
    return plan, schedule, report


def _search(hand: Hand, obj: GraspObject, template: Posture, attempts: int,
            settings: SimSettings | None, seed: int, deadline: Deadline) -> ValidatedGrasp:
    failures: list[str] = []
    found = candidates(hand, obj, template, attempts, deadline, failures)
    for tried, candidate in enumerate(found, start=1):
        deadline.check(f"validation of candidate {candidate.index}")
        try:
            plan, schedule, report = _validated(hand, obj, template, candidate, settings, seed)
        except PlanningTimeout:
            raise
        except CyjplanError as error:
            failures.append(f"candidate {candidate.index} (robustness "
                            f"{candidate.robustness.score:.2f}): {error}")
            continue
        return ValidatedGrasp(candidate.grasp, plan, schedule, report, candidate.robustness,
                              tried, len(found), tuple(failures))
    raise NoSolutionFound(
        f"no candidate of {template.id} on {obj.name} held in MuJoCo ({len(found)} of "
        f"{attempts} candidates satisfied the template): " + "; ".join(failures))


def plan_grasp_motion(
    hand: Hand,
    obj: GraspObject | str,
    posture: Posture | str,
    attempts: int = 4,
    validate: bool = False,
    *,
    sim_settings: SimSettings | None = None,
    sim_seed: int = 0,
    timeout: float | Deadline | None = None,
) -> Any:
    """Plan a grasp and its motion; with ``validate=True``, one that holds in MuJoCo.

    Args:
        hand: The hand (coupled model).
        obj: The object (catalog name or :class:`~cyjplan.objects.GraspObject`).
        posture: The posture (a :class:`~cyjplan.taxonomy.Posture` or its id).
        attempts: Grasp seeds tried (``validate=False``), or candidates planned
            (``validate=True``; module docstring).
        validate: Simulate the candidates, most robust first, and keep the first that holds.
        sim_settings: MuJoCo's physics and test numbers (``validate=True``).
        sim_seed: Seed of the object's placement noise in MuJoCo (``validate=True``).
        timeout: Time bound [s] (or a :class:`~cyjplan.deadline.Deadline`), checked between
            candidates and stages.

    Returns:
        ``(grasp, plan)`` with ``validate=False``; a :class:`ValidatedGrasp` with
        ``validate=True``.

    Raises:
        NoSolutionFound: No candidate gave a collision-free motion (``validate=False``) or
            held in MuJoCo (``validate=True``); the message lists each candidate's failure.
        PlanningTimeout: The time ran out (its stage says where).
    """
    deadline = Deadline.of(timeout)
    if not validate:
        extra = ({"timeout": deadline} if "timeout" in inspect.signature(plan_first_motion)
                 .parameters else {})
        return plan_first_motion(hand, obj, posture if isinstance(posture, str) else posture.id,
                                 attempts, **extra)
    obj = load(obj) if isinstance(obj, str) else obj
    return _search(hand, obj, get_posture(posture), attempts, sim_settings, sim_seed, deadline)
