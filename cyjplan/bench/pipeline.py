"""One task through the pipeline: :func:`run_task` turns a :class:`Task` into a :class:`Record`.

The stages, each timed:

- **grasp** task: ``grasp`` (:func:`cyjplan.plan_grasp` with the task's seed) -> ``motion``
  (:func:`cyjplan.plan_motion`, one try: a collision on the way is the task's failure) ->
  ``schedule`` (:func:`cyjplan.compile_schedule`, then :func:`cyjplan.validate_schedule` on
  the reconstructed executed path and :func:`cyjplan.schedule.verify_executed`; an unsafe
  schedule stops here) -> ``sim`` (:func:`cyjplan.sim.validate` with the task's seed: lift,
  hold, six gravity directions; it decides success);
- **gesture** task: ``motion`` (:func:`cyjplan.gesture_trajectory`) -> ``schedule`` (compile,
  validate, executed path; success when the schedule is safe and its executed path ends at
  the gesture within tolerance, collision-free). No MuJoCo run: :func:`cyjplan.sim.validate`
  judges a grasped object, and a gesture has none;
- **kapandji** task: ``ik`` (:func:`cyjplan.kapandji.solve_position`; success when the
  position passes the test's criteria).

A :class:`~cyjplan.exceptions.CyjplanError` raised by a stage is the task's failure, in the
record with the stage; any other error is a crash (a bug): recorded with its traceback, the
run goes on. Same task, same record, but for the timings.
"""

from __future__ import annotations

import math
import time
import traceback
import warnings
from collections.abc import Callable, Mapping
from functools import cache

from ..deadline import Deadline
from ..deadline import timeout_argument as bounded
from ..exceptions import CyjplanError, GraspNotFound, InvalidInput, PlanningTimeout
from ..hand import Hand, load_hand
from .candidates import run_candidates
from .records import Record
from .stages import Run, compile_checked, grasp_fields, load_object, sim_fields
from .suite import Task
from .timeout import alarm

MAX_WARNINGS = 20
"""Most warnings kept per record."""


@cache
def _hand() -> Hand:
    """The hand, loaded once per process."""
    return load_hand()


def run_grasp(hand: Hand, task: Task, run: Run) -> str:
    """Grasp -> motion -> schedule -> MuJoCo; returns the failure ("" on success).

    A task with more than one candidate is :func:`cyjplan.bench.candidates.run_candidates`.
    """
    if task.candidates > 1:
        return run_candidates(hand, task, run)
    from ..grasp import plan_grasp
    from ..motion import Trajectory, plan_motion
    from ..motion.collision import MotionChecker
    from ..taxonomy import posture as get_posture

    if task.object is None or task.seed is None:
        raise InvalidInput(f"grasp task {task.id} without an object or a seed")
    obj = load_object(task)
    posture = get_posture(task.name)
    with run.step("grasp"):
        try:
            grasp = plan_grasp(hand, obj, posture, seed=task.seed,
                               **bounded(plan_grasp, run.deadline))
        except GraspNotFound as error:
            run.fields["grasp_failure"] = str(error.reason)
            if error.best is not None:
                run.fields.update(grasp_fields(error.best))
            raise
    run.fields.update(grasp_fields(grasp))
    with run.step("motion"):
        motion = plan_motion(hand, obj, grasp, **bounded(plan_motion, run.deadline))
    checker = MotionChecker(hand, obj, grasp)
    compiled = compile_checked(hand, Trajectory.from_samples(motion), run, checker)
    if compiled.unsafe:
        return compiled.failure
    from ..sim import validate

    with run.step("sim"):
        report = validate(hand, obj, compiled.schedule, posture=posture, seed=task.seed,
                          **bounded(validate, run.deadline))
    run.fields["sim"] = sim_fields(report, run)
    return "" if report.success else f"MuJoCo: {report.failure}"


def run_gesture(hand: Hand, task: Task, run: Run) -> str:
    """Gesture motion -> schedule -> executed path; returns the failure ("" on success)."""
    from ..motion import gesture_trajectory

    with run.step("motion"):
        trajectory = gesture_trajectory(hand, task.name)
    return compile_checked(hand, trajectory, run).failure


def run_kapandji(hand: Hand, task: Task, run: Run) -> str:
    """One Kapandji position; returns the failure ("" on success)."""
    from ..kapandji import MAX_PENETRATION, PAD_TOLERANCE, solve_position

    with run.step("ik"):
        result = solve_position(hand, int(task.name))
    run.fields["kapandji"] = {
        "target": result.target,
        "pad_distance": result.pad_distance,
        "normal_angle": result.normal_angle,
        "min_distance": result.min_distance,
        "closest_pair": list(result.closest_pair),
        "within_limits": result.within_limits,
    }
    if result.passed:
        return ""
    return (
        f"not reached: pad {result.pad_distance * 1e3:.2f} mm from {result.target} (<= "
        f"{PAD_TOLERANCE * 1e3:.0f} mm), overlap {max(-result.min_distance, 0.0) * 1e3:.2f} mm "
        f"(< {MAX_PENETRATION * 1e3:.0f} mm), within ranges {result.within_limits}"
    )


PIPELINES: Mapping[str, Callable[[Hand, Task, Run], str]] = {
    "grasp": run_grasp,
    "gesture": run_gesture,
    "kapandji": run_kapandji,
}
"""The pipeline of each task kind."""


def _messages(caught: list[warnings.WarningMessage]) -> tuple[str, ...]:
    unique = dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught)
    return tuple(unique)[:MAX_WARNINGS]


def _timeout_in(error: BaseException) -> PlanningTimeout | None:
    """The :class:`PlanningTimeout` that caused ``error`` (itself, or up its chain), or None."""
    seen: set[int] = set()
    current: BaseException | None = error
    while current is not None and id(current) not in seen:
        if isinstance(current, PlanningTimeout):
            return current
        seen.add(id(current))
        current = current.__cause__ or current.__context__
    return None


def run_task(task: Task, hand: Hand | None = None, timeout: float | None = None,
             on_stage: Callable[[str], None] | None = None) -> Record:
    """Run one task and record what it found; never raises but for ``KeyboardInterrupt``.

    Args:
        task: The task.
        hand: The hand (default: loaded once per process).
        timeout: Wall-time bound of the task [s] (None: unbounded); past it the task fails
            with a :class:`~cyjplan.exceptions.PlanningTimeout` naming its stage
            (:mod:`cyjplan.bench.timeout`).
        on_stage: Called with each stage's name as it starts.

    Returns:
        Its :class:`Record`; a crash (an error that is not a ``CyjplanError``) is a failed
        record with ``crashed`` set and the traceback.
    """
    started = time.perf_counter()
    run = Run(Deadline.of(timeout), on_stage)
    crash = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            with alarm(run.deadline, lambda: run.stage):
                failure = PIPELINES[task.kind](hand or _hand(), task, run)
        except CyjplanError as error:
            error = _timeout_in(error) or error
            failure = f"{type(error).__name__}: {error}"
        except Exception as error:
            timeout_error = _timeout_in(error)
            if timeout_error is not None:  # the alarm rang in code that wrapped it
                failure = f"{type(timeout_error).__name__}: {timeout_error}"
            else:
                failure = f"crashed: {type(error).__name__}: {error}"
                crash = traceback.format_exc()
    timings = {**run.timings, "total": time.perf_counter() - started}
    record = Record(
        id=task.id, kind=task.kind, name=task.name, object=task.object, seed=task.seed,
        object_set=task.object_set, timeout=timeout,
        success=not failure, stage=run.stage if failure else "done", failure=failure,
        crashed=crash is not None, traceback=crash, warnings=_messages(caught),
        timings={k: v for k, v in timings.items() if math.isfinite(v)}, **run.fields,
    )
    return Record.from_dict(record.as_dict())  # as results.json gives it back


def crash_record(task: Task, message: str, details: str | None = None) -> Record:
    """The record of a task whose worker died (no traceback from inside it)."""
    return Record(
        id=task.id, kind=task.kind, name=task.name, object=task.object, seed=task.seed,
        object_set=task.object_set, success=False, stage="worker",
        failure=f"crashed: {message}", crashed=True, traceback=details or message,
    )


def timeout_record(task: Task, stage: str, timeout: float, elapsed: float) -> Record:
    """The record of a task whose worker was killed past its bound, in ``stage``."""
    from ..exceptions import PlanningTimeout

    error = PlanningTimeout(stage, timeout, elapsed)
    return Record(
        id=task.id, kind=task.kind, name=task.name, object=task.object, seed=task.seed,
        object_set=task.object_set, timeout=timeout, success=False, stage=stage,
        failure=f"{type(error).__name__}: {error} (its worker was killed)",
        timings={"total": elapsed},
    )
