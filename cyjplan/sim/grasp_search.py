"""Grasp and motion planning that keeps the first candidate MuJoCo says holds.

:func:`plan_grasp_motion` with ``validate=False`` is :func:`cyjplan.motion.plan_grasp_motion`
(the first grasp seed with a collision-free motion). With ``validate=True`` it tries candidate
grasps (:func:`search`): for each it plans the motion, compiles the actuator schedule, checks
it against the hardware rules and plays it in MuJoCo (:func:`cyjplan.sim.validate`: lift, hold,
the six gravity directions); the first that holds is returned as a :class:`ValidatedGrasp`,
with how many candidates were tried.

The order: ``"lazy"`` (the default) plans candidate 0, tries it, and only then plans the next;
``"robust"`` plans them all and tries them most robust first
(:func:`cyjplan.grasp.robustness.robustness`). On the real set (``cyjplan bench --set real
--candidates 4``, ``docs/bench.md``) the score hardly predicted which candidate held in MuJoCo
(AUC about 0.6 pooled; within a task too few pairs to tell) and candidate 0 was the one that
held in most tasks where one did, so the cheaper order is the default. A candidate's motion gets
its share of the time left, at least :data:`MOTION_BUDGET` (:func:`motion_budget`; when
:func:`cyjplan.plan_motion` takes a time bound): one whose motion is hard to find is left for
the next. The MuJoCo scenes of one object are compiled once for all candidates
(:mod:`cyjplan.sim.scene_cache`).

The candidates, planned on demand, are those of :mod:`cyjplan.sim.grasp_candidates`:
candidate 0 is :func:`cyjplan.plan_grasp`'s grasp, the later ones distinct grasps of
:func:`cyjplan.plan_grasps`.
"""

from __future__ import annotations

import inspect
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from ..deadline import Deadline
from ..deadline import timeout_argument as bounded
from ..exceptions import (
    CyjplanError,
    InvalidInput,
    NoSolutionFound,
    PlanningTimeout,
    UnknownName,
)
from ..grasp import Grasp
from ..grasp.robustness import Robustness
from ..hand import Hand
from ..motion import Plan, Trajectory, plan_motion
from ..motion import plan_grasp_motion as plan_first_motion
from ..objects import GraspObject, load
from ..schedule import Schedule, compile_schedule, reconstruct, validate_schedule
from ..taxonomy import Posture
from ..taxonomy import posture as get_posture
from .grasp_candidates import (
    Candidate,
    CandidateSource,
)
from .report import SimReport
from .settings import SimSettings

MOTION_BUDGET = 60.0
"""Least time one candidate's motion planning is given [s] (:func:`motion_budget`)."""

ORDERS = ("lazy", "robust")
"""The orders in which :func:`search` tries candidates (module docstring)."""

STAGES = ("grasp", "motion", "schedule", "sim")
"""A candidate's stages, in order."""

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


@dataclass(frozen=True)
class Attempt:
    """What became of one candidate.

    Attributes:
        index: The candidate's index.
        stage: ``"done"`` (it held), or the stage it stopped at (:data:`STAGES`).
        reason: Why it stopped (``""`` when it held).
        robustness: Its robustness score (None: no grasp satisfied the template).
        seconds: Wall time spent on it [s].
        report: MuJoCo's report, when it got that far.
    """

    index: int
    stage: str
    reason: str
    robustness: float | None
    seconds: float
    report: SimReport | None = None

    def progress(self) -> tuple[int, int, int]:
        """How far it got: the stage, then lifted, then the gravity directions passed."""
        rank = len(STAGES) if self.stage == "done" else STAGES.index(self.stage)
        report = self.report
        if report is None:
            return rank, 0, 0
        return rank, int(report.lifted), sum(bool(d.passed) for d in report.directions)


@dataclass(frozen=True)
class Search:
    """What :func:`search` found.

    Attributes:
        found: The candidate that held, or None.
        attempts: Each candidate planned, in the order it was planned or tried.
        order: ``"lazy"`` or ``"robust"``.
        count: The candidates allowed.
    """

    found: ValidatedGrasp | None
    attempts: tuple[Attempt, ...]
    order: str
    count: int

    @property
    def satisfied(self) -> int:
        """Candidates whose grasp satisfied the template (distinct ones)."""
        return sum(a.robustness is not None for a in self.attempts)

    @property
    def tried(self) -> int:
        """Candidates whose motion, schedule and MuJoCo run were tried."""
        return sum(a.stage != "grasp" for a in self.attempts)

    def best_failure(self) -> Attempt | None:
        """The failed candidate that got furthest (:meth:`Attempt.progress`; first of equals)."""
        failed = [a for a in self.attempts if a.stage != "done"]
        return max(failed, key=Attempt.progress) if failed else None


def motion_budget(deadline: Deadline, left: int) -> Deadline:
    """The time bound of one candidate's motion planning, with ``left`` candidates to go.

    Its share of the time left (``remaining / left``), at least :data:`MOTION_BUDGET` [s],
    never past ``deadline``; :data:`MOTION_BUDGET` when the search is unbounded.
    """
    remaining = deadline.remaining
    if not math.isfinite(remaining):
        return Deadline(MOTION_BUDGET)
    share = max(MOTION_BUDGET, remaining / max(left, 1))
    return Deadline(max(min(share, remaining), 1e-3))


def _try(hand: Hand, obj: GraspObject, template: Posture, candidate: Candidate,
         settings: SimSettings | None, seed: int, deadline: Deadline,
         on_stage: Callable[[str], None], left: int) -> tuple[Attempt, ValidatedGrasp | None]:
    """Motion -> schedule -> hardware rules -> MuJoCo for one candidate."""
    from .validation import validate

    started = time.perf_counter()
    stage, report = "motion", None
    on_stage(stage)
    budget = motion_budget(deadline, left)
    try:
        plan = plan_motion(hand, obj, candidate.grasp, **bounded(plan_motion, budget))
        stage = "schedule"
        on_stage(stage)
        schedule = compile_schedule(hand, Trajectory.from_samples(plan),
                                    **bounded(compile_schedule, deadline))
        violations = validate_schedule(hand, schedule, executed=reconstruct(hand, schedule))
        if violations:
            rules = ", ".join(sorted({v.rule for v in violations}))
            raise NoSolutionFound(f"unsafe: {len(violations)} violation(s) of {rules}")
        stage = "sim"
        on_stage(stage)
        deadline.check(f"validation of candidate {candidate.index}")
        report = validate(hand, obj, schedule, posture=template, settings=settings, seed=seed,
                          **bounded(validate, deadline))
    except PlanningTimeout as error:
        if deadline.expired or stage != "motion":
            raise
        reason = f"motion: over its {budget.seconds:.0f} s budget ({error})"
    except CyjplanError as error:
        reason = f"{stage}: {error}"
    else:
        reason = "" if report.success else f"MuJoCo: {report.failure}"
    attempt = Attempt(candidate.index, "done" if not reason else stage, reason,
                      candidate.robustness.score, time.perf_counter() - started, report)
    if reason or report is None:
        return attempt, None
    return attempt, ValidatedGrasp(candidate.grasp, plan, schedule, report,
                                   candidate.robustness, 0, 0)


def search(hand: Hand, obj: GraspObject, template: Posture, count: int = 4, *,
           order: str = "lazy", settings: SimSettings | None = None, sim_seed: int = 0,
           grasp_seed: int = 0, timeout: float | Deadline | None = None,
           on_stage: Callable[[str], None] | None = None,
           on_attempt: Callable[[Attempt], None] | None = None) -> Search:
    """Try up to ``count`` candidates until one holds in MuJoCo; what became of each.

    Args:
        hand: The hand (coupled model).
        obj: The object.
        template: The posture.
        count: Candidates planned, at most.
        order: ``"lazy"`` (plan a candidate, try it, then plan the next: index order) or
            ``"robust"`` (plan all ``count``, try them most robust first).
        settings: MuJoCo's physics and test numbers.
        sim_seed: Seed of the object's placement noise in MuJoCo.
        grasp_seed: Candidate ``k`` plans its grasp with seed ``grasp_seed + k``.
        timeout: Time bound [s] of the whole search (or a :class:`Deadline`); a candidate's
            motion gets :func:`motion_budget` of it.
        on_stage: Called with each stage (:data:`STAGES`) as a candidate enters it.
        on_attempt: Called with each :class:`Attempt` as it ends (a caller whose time runs
            out keeps what was tried).

    Raises:
        InvalidInput: ``count`` < 1 or an unknown ``order``.
        PlanningTimeout: The time ran out (its stage says where).
    """
    if order not in ORDERS:
        raise UnknownName("candidate order", order, ORDERS)
    if count < 1:
        raise InvalidInput(f"the candidate count must be >= 1, got {count}")
    deadline = Deadline.of(timeout)
    attempts: list[Attempt] = []
    source = CandidateSource(hand, obj, template, grasp_seed, deadline)
    stage = on_stage or (lambda _: None)
    ended = on_attempt or (lambda _: None)

    def run(candidate: Candidate, left: int) -> ValidatedGrasp | None:
        attempt, found = _try(hand, obj, template, candidate, settings, sim_seed, deadline,
                              stage, left)
        attempts.append(attempt)
        ended(attempt)
        return found

    def planned(index: int) -> Candidate | None:
        stage("grasp")
        started = time.perf_counter()
        found = source.plan(index)
        if isinstance(found, str):
            attempts.append(Attempt(index, "grasp", found, None, time.perf_counter() - started))
            ended(attempts[-1])
            return None
        return found

    found = None
    if order == "lazy":
        for index in range(count):
            candidate = planned(index)
            if candidate is not None and (found := run(candidate, count - index)) is not None:
                break
    else:
        for index in range(count):
            planned(index)
        ranked = sorted(source.kept, key=lambda c: (-c.robustness.score, c.index))
        for position, candidate in enumerate(ranked):
            if (found := run(candidate, len(ranked) - position)) is not None:
                break
    result = Search(None, tuple(attempts), order, count)
    if found is not None:
        failures = tuple(f"candidate {a.index}: {a.reason}" for a in attempts if a.reason)
        found = replace(found, tried=result.tried, candidates=result.satisfied,
                        failures=failures)
    return replace(result, found=found)


def _search(hand: Hand, obj: GraspObject, template: Posture, attempts: int,
            settings: SimSettings | None, seed: int, deadline: Deadline,
            order: str) -> ValidatedGrasp:
    result = search(hand, obj, template, attempts, order=order, settings=settings,
                    sim_seed=seed, timeout=deadline)
    if result.found is not None:
        return result.found
    reasons = "; ".join(f"candidate {a.index}: {a.reason}" for a in result.attempts)
    raise NoSolutionFound(
        f"no candidate of {template.id} on {obj.name} held in MuJoCo ({result.satisfied} of "
        f"{attempts} candidates satisfied the template): {reasons}")

def plan_grasp_motion(
    hand: Hand,
    obj: GraspObject | str,
    posture: Posture | str,
    attempts: int = 4,
    validate: bool = False,
    *,
    sim_settings: SimSettings | None = None,
    sim_seed: int = 0,
    order: str = "lazy",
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
        order: ``"lazy"`` or ``"robust"`` (``validate=True``; :func:`search`).
        timeout: Time bound [s] (or a :class:`~cyjplan.deadline.Deadline`), checked between
            candidates and stages.

    Returns:
        ``(grasp, plan)`` with ``validate=False``; a :class:`ValidatedGrasp` with
        ``validate=True``.

    Raises:
        InvalidInput: ``attempts`` < 1; UnknownName: an unknown ``order``.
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
    return _search(hand, obj, get_posture(posture), attempts, sim_settings, sim_seed, deadline,
                   order)
