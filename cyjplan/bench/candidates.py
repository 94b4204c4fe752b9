"""A grasp task with K candidates: :func:`cyjplan.plan_grasp_motion` with ``validate=True``.

``cyjplan bench --candidates K`` (K > 1) runs each grasp task as a user of
``plan_grasp_motion(hand, obj, posture, attempts=K, validate=True)`` gets it
(:func:`cyjplan.sim.grasp_search.search`): candidates are planned and tried in turn, each
through motion, schedule, hardware rules and the planner's own MuJoCo check, until one holds.
The planner's check places the object with the seed :func:`planner_seed` (``1000 + seed``);
the schedule it returns is then **judged** by :func:`cyjplan.sim.validate` on the task's own
seed, as the single-shot pipeline is, and the judge decides the record's success. So the
figure is not the planner grading itself: a schedule that held only at the planner's
placement fails (``search.judge_failed``).

A search that finds nothing fails at the stage of the candidate that got furthest
(:meth:`~cyjplan.sim.grasp_search.Search.best_failure`; its MuJoCo report, from the
planner's seed, is the record's ``sim``), with every candidate's reason in
``search.attempts``. The stages' timings add up over the candidates (``grasp``, ``motion``,
``schedule``, ``sim``: the planner's checks) and ``judge`` is the judge's run.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from ..deadline import timeout_argument as bounded
from ..exceptions import GraspFailure
from ..hand import Hand
from .stages import Run, check_schedule, grasp_fields, load_object, sim_fields
from .suite import Task

if TYPE_CHECKING:
    from ..sim.grasp_search import Attempt, Search

PLANNER_SEED_OFFSET = 1000
"""The planner's MuJoCo checks use placement seed ``PLANNER_SEED_OFFSET + task seed``."""


def planner_seed(seed: int) -> int:
    """The placement-noise seed of the planner's own MuJoCo checks for a task's ``seed``."""
    return PLANNER_SEED_OFFSET + seed


def _planner_sim(report: Any) -> dict[str, Any] | None:
    if report is None:
        return None
    return {"success": report.success, "lifted": report.lifted, "failure": report.failure,
            "directions_passed": sum(bool(d.passed) for d in report.directions),
            "seed": report.seed}


def _attempt(attempt: Attempt) -> dict[str, Any]:
    return {"index": attempt.index, "stage": attempt.stage, "reason": attempt.reason,
            "robustness": attempt.robustness, "seconds": attempt.seconds,
            "planner_sim": _planner_sim(attempt.report)}


def _fields(task: Task, result: Search) -> dict[str, Any]:
    """The record's ``search`` field (``judge_failed`` is set once the judge has run)."""
    assert task.seed is not None
    return {
        "candidates": task.candidates, "order": result.order,
        "planner_sim_seed": planner_seed(task.seed), "planned": len(result.attempts),
        "satisfied": result.satisfied, "tried": result.tried,
        "planner_held": result.found is not None, "judge_failed": False,
        "chosen": next((a.index for a in result.attempts if a.stage == "done"), None),
        "attempts": [_attempt(a) for a in result.attempts],
    }


def _grasp_failure(reason: str) -> str | None:
    """The :class:`GraspFailure` a grasp-stage reason starts with, or None."""
    head = reason.removeprefix("grasp: ").split(":", 1)[0].strip()
    return head if head in {f.value for f in GraspFailure} else None


class _Clock:
    """Turns the search's stage calls into the run's stage and timings."""

    def __init__(self, run: Run) -> None:
        self.run = run
        self.stage: str | None = None
        self.since = time.perf_counter()

    def __call__(self, stage: str | None) -> None:
        now = time.perf_counter()
        if self.stage is not None:
            self.run.spent(self.stage, now - self.since)
        self.stage, self.since = stage, now
        if stage is not None:
            self.run.enter(stage)


def run_candidates(hand: Hand, task: Task, run: Run) -> str:
    """Search K candidates, then judge the one found on the task's seed (module docstring).

    Returns:
        The failure (``""`` when the judge's MuJoCo run succeeded).
    """
    from ..sim import validate
    from ..sim.grasp_search import Search, search
    from ..taxonomy import posture as get_posture

    assert task.seed is not None
    obj = load_object(task)
    posture = get_posture(task.name)
    clock = _Clock(run)
    ended: list[Attempt] = []
    try:
        result = search(hand, obj, posture, task.candidates, sim_seed=planner_seed(task.seed),
                        grasp_seed=task.seed, timeout=run.deadline, on_stage=clock,
                        on_attempt=ended.append)
    except BaseException:  # a timeout: the record keeps the candidates that ended
        run.fields["search"] = _fields(task, Search(None, tuple(ended), "lazy", task.candidates))
        raise
    finally:
        clock(None)
    found, best = result.found, result.best_failure()
    run.fields["search"] = _fields(task, result)
    if found is None:
        assert best is not None
        run.enter(best.stage)
        if best.stage == "grasp":
            run.fields["grasp_failure"] = _grasp_failure(best.reason)
        if best.report is not None:
            run.fields["sim"] = sim_fields(best.report, run)
        reasons = "; ".join(f"candidate {a.index}: {a.reason}" for a in result.attempts)
        return (f"NoSolutionFound: no candidate of {task.name} held: {result.satisfied} of "
                f"{task.candidates} satisfied the template, {result.tried} went through "
                f"motion, schedule and the planner's MuJoCo check: {reasons}")
    run.fields.update(grasp_fields(found.grasp))
    with run.step("schedule"):
        check_schedule(hand, found.schedule, run)
    with run.step("sim", timing="judge"):
        report = validate(hand, obj, found.schedule, posture=posture, seed=task.seed,
                          **bounded(validate, run.deadline))
    run.fields["sim"] = sim_fields(report, run)
    run.fields["search"]["judge_failed"] = not report.success
    if report.success:
        return ""
    return (f"MuJoCo (judge, seed {task.seed}): {report.failure} (candidate "
            f"{run.fields['search']['chosen']} held in the planner's check, seed "
            f"{planner_seed(task.seed)})")
