"""What the grasp pipelines share: a task's run state (:class:`Run`), its schedule's checks.

:mod:`~cyjplan.bench.pipeline` (the single-shot grasp, gestures, Kapandji) and
:mod:`~cyjplan.bench.candidates` (a grasp with several candidates) both record into a
:class:`Run`: the stage it is in, each stage's wall time [s], the record's fields.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any, NamedTuple

from ..deadline import Deadline
from ..exceptions import InvalidInput
from ..hand import Hand
from .suite import Task


class Run:
    """The state of one task's run: the stage it is in, its timings, the fields found.

    Args:
        deadline: The task's time bound.
        on_stage: Called with each stage's name as it starts (a worker reports its progress).
    """

    def __init__(self, deadline: Deadline | None = None,
                 on_stage: Callable[[str], None] | None = None) -> None:
        self.stage = "setup"
        self.timings: dict[str, float] = {}
        self.fields: dict[str, Any] = {}
        self.deadline = deadline or Deadline()
        self.on_stage = on_stage

    def enter(self, stage: str) -> None:
        """Note that ``stage`` starts (and tell ``on_stage``)."""
        self.stage = stage
        if self.on_stage is not None:
            self.on_stage(stage)

    def spent(self, timing: str, seconds: float) -> None:
        """Add ``seconds`` [s] to the timing ``timing``."""
        self.timings[timing] = self.timings.get(timing, 0.0) + seconds

    @contextmanager
    def step(self, stage: str, timing: str | None = None) -> Iterator[None]:
        """Time ``stage`` into ``timing`` (default: its name; a stage run twice adds up).

        An error raised inside it is the task's, at this stage.
        """
        self.enter(stage)
        self.deadline.check(stage)
        started = time.perf_counter()
        try:
            yield
        finally:
            self.spent(timing or stage, time.perf_counter() - started)


def grasp_fields(grasp: Any) -> dict[str, Any]:
    """A grasp's record fields: its quality, closure, overlap and the mass it holds."""
    return {
        "quality": grasp.quality.epsilon_l1,
        "force_closure": bool(grasp.force_closure),
        "penetration": float(grasp.penetration),
        "max_object_mass": float(grasp.max_object_mass),
    }


class Compiled(NamedTuple):
    """A compiled schedule and its checks' verdict."""

    schedule: Any
    failure: str  # "" when it passed
    unsafe: bool  # it breaks a safety rule: it must not be run


def check_schedule(hand: Hand, schedule: Any, run: Run) -> Compiled:
    """Validate ``schedule`` on its executed path and verify it; the record's fields."""
    from ..schedule import reconstruct, validate_schedule, verify_executed

    makespan = schedule.makespan
    run.fields["makespan_ratio"] = makespan.ratio if makespan else None
    executed = reconstruct(hand, schedule)
    violations = validate_schedule(hand, schedule, executed=executed)
    report = verify_executed(hand, schedule, executed=executed)
    run.fields["schedule"] = {
        "events": len(schedule.events),
        "duration": schedule.duration,
        "lower_bound": makespan.lower_bound if makespan else None,
        "phase_ratio": makespan.phase_ratio if makespan else None,
        "violations": sorted({v.rule for v in violations}),
        "executed_passed": report.passed,
        "executed_error": report.max_error,
        "executed_worst_joint": report.worst_joint,
        "executed_min_distance": report.min_distance,
    }
    if violations:
        rules = ", ".join(sorted({v.rule for v in violations}))
        return Compiled(schedule, f"unsafe schedule: {len(violations)} violation(s) of {rules}",
                        True)
    return Compiled(schedule, "" if report.passed else str(report), False)


def compile_checked(hand: Hand, trajectory: Any, run: Run, object_check: Any = None) -> Compiled:
    """Compile, validate on the executed path, verify it (the ``schedule`` stage)."""
    from ..schedule import compile_schedule

    with run.step("schedule"):
        schedule = compile_schedule(hand, trajectory, object_check=object_check)
        return check_schedule(hand, schedule, run)


def sim_fields(report: Any, run: Run) -> dict[str, Any]:
    """A MuJoCo report as the record's ``sim`` field (its wall-clock figures in ``timings``)."""
    sim = report.as_dict()
    del sim["wall_time"]
    run.timings["sim_real_time_factor"] = sim.pop("real_time_factor")
    sim["hardware_safe"] = report.hardware_safe
    return dict(sim)


def load_object(task: Task) -> Any:
    """The :class:`~cyjplan.objects.GraspObject` of a grasp task, from its object set."""
    if task.object is None:
        raise InvalidInput(f"task {task.id} has no object")
    if task.object_set == "real":
        from ..objects.real_set import load_real

        return load_real(task.object)
    from ..objects import load

    return load(task.object)
