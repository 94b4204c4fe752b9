"""Why each grasp task failed, in a few words: :func:`cause`, the per-object table and histogram.

A cause is the stage and its reason, comparable across tasks (the record keeps the full text):

- ``no grasp: <GraspFailure>`` (``unreachable contact``, ``collision``, ``no closure``,
  ``actuators too weak``), or ``no grasp: <error>`` for another error of the grasp stage;
- ``no motion: <error>``; ``schedule refused: <rules>``;
- ``MuJoCo: not lifted``, ``MuJoCo: knocked off``, ``MuJoCo: dropped during the lift``,
  ``MuJoCo: slipped in k of n directions``, ``MuJoCo: <error>``;
- ``timeout in <stage>``; ``crash in <stage>``.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import Any, NamedTuple

from .ordering import prediction_line, robustness_prediction
from .records import Record
from .timeout import timed_out

SUMMARY_JSON = "summary.json"
"""The machine-readable summary's file name: the per-pair table and the cause histogram."""


def _error_name(failure: str) -> str:
    head = failure.split(":", 1)[0].strip()
    return head if head.isidentifier() else "error"


def _sim_cause(record: Record) -> str:
    sim = record.sim or {}
    if not sim:
        return f"MuJoCo: {_error_name(record.failure)}"
    failure = str(sim.get("failure", ""))
    if not sim.get("lifted", False):
        if failure.startswith("lost"):
            return "MuJoCo: dropped during the lift"
        if "knocked off" in failure:
            return "MuJoCo: knocked off"
        return "MuJoCo: not lifted"
    required = [d for d in sim.get("directions") or [] if d.get("required")]
    slipped = sum(not d.get("passed") for d in required)
    if slipped:
        return f"MuJoCo: slipped in {slipped} of {len(required)} directions"
    return "MuJoCo: " + (failure.split("(")[0].strip() or "failed")


def cause(record: Record) -> str:
    """The cause of a failed task (module docstring); ``""`` for a success."""
    if record.success:
        return ""
    if timed_out(record.failure):
        return f"timeout in {record.stage}"
    if record.crashed:
        return f"crash in {record.stage}"
    if record.stage == "grasp":
        return f"no grasp: {record.grasp_failure or _error_name(record.failure)}"
    if record.stage == "motion":
        return f"no motion: {_error_name(record.failure)}"
    if record.stage == "schedule":
        rules = (record.schedule or {}).get("violations") or []
        return "schedule refused" + (f": {', '.join(rules)}" if rules else "")
    if record.stage == "sim":
        return _sim_cause(record)
    return f"failed at {record.stage}: {_error_name(record.failure)}"


class PairRow(NamedTuple):
    """One grasp task in the per-object table.

    Attributes:
        object: The object's name (``real/`` set objects keep their plain name).
        posture: The posture id.
        seed: The seed.
        result: ``"ok"``, ``"FAIL"`` or ``"CRASH"``.
        cause: :func:`cause` (``""`` on success).
        time: The task's wall time [s].
        tried: Candidates tried (``--candidates`` K > 1), else None.
    """

    object: str
    posture: str
    seed: int | None
    result: str
    cause: str
    time: float
    tried: int | None = None

    def as_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return self._asdict()


def pair_rows(records: Sequence[Record]) -> list[PairRow]:
    """The grasp tasks, by object then posture."""
    grasps = sorted((r for r in records if r.kind == "grasp"),
                    key=lambda r: (str(r.object), r.name, r.seed or 0))
    return [PairRow(str(r.object), r.name, r.seed,
                    "ok" if r.success else "CRASH" if r.crashed else "FAIL", cause(r),
                    float(r.timings.get("total", 0.0)),
                    None if r.search is None else int(r.search["tried"])) for r in grasps]


def candidates_of(record: Record) -> int:
    """A grasp record's ``--candidates`` K: its ``search``, else its id's ``/kK``, else 1.

    A task stopped before its search ended (its worker killed) has an id but no ``search``.
    """
    if record.search is not None:
        return int(record.search["candidates"])
    last = record.id.rsplit("/", 1)[-1]
    return int(last[1:]) if last[:1] == "k" and last[1:].isdigit() else 1


def candidate_counts(records: Sequence[Record]) -> list[int]:
    """The distinct ``--candidates`` values of the grasp records, smallest first."""
    return sorted({candidates_of(r) for r in records if r.kind == "grasp"})


def mode(records: Sequence[Record]) -> str:
    """The grasp tasks' mode in words: single-shot, or K candidates judged on their seed."""
    counts = candidate_counts(records)
    if not counts or counts == [1]:
        return "single-shot: one grasp, one motion, one MuJoCo run (--candidates 1)"
    ks = "/".join(str(k) for k in counts)
    return (f"--candidates {ks}: plan_grasp_motion(validate=True) with its own MuJoCo checks "
            f"on seed 1000 + seed, the schedule it returns judged on the task's seed")


def _search_line(records: Sequence[Record]) -> list[str]:
    searched = [r.search for r in records if r.kind == "grasp" and r.search is not None]
    if not searched:
        return []
    tried = sorted(int(s["tried"]) for s in searched)
    held = sum(bool(s["planner_held"]) for s in searched)
    judged_out = sum(bool(s["judge_failed"]) for s in searched)
    return [f"Candidates tried per task: median {tried[len(tried) // 2]}, mean "
            f"{sum(tried) / len(tried):.2f}, max {tried[-1]}; the planner's MuJoCo check held "
            f"in {held} tasks, of which the judge (the task's seed) failed {judged_out}.", ""]


def histogram(records: Sequence[Record]) -> list[tuple[str, int]]:
    """(cause, failed grasp tasks) pairs, most frequent first."""
    counts = Counter(cause(r) for r in records if r.kind == "grasp" and not r.success)
    return sorted(counts.items(), key=lambda item: (-item[1], item[0]))


def object_sets(records: Sequence[Record]) -> list[str]:
    """The object sets of the grasp records, in first-seen order."""
    return list(dict.fromkeys(r.object_set for r in records if r.kind == "grasp"))


def outcome_section(records: Sequence[Record]) -> list[str]:
    """Markdown: the per-object table and the failure-cause histogram of the grasps."""
    rows = pair_rows(records)
    if not rows:
        return []
    succeeded = sum(r.result == "ok" for r in rows)
    times = sorted(r.time for r in rows)
    searched = any(r.tried is not None for r in rows)
    lines = ["", f"## Per object ({' + '.join(object_sets(records))} set)", "",
             f"Mode: {mode(records)}.", "",
             f"{succeeded} of {len(rows)} (object, posture) tasks succeeded in MuJoCo "
             f"({100.0 * succeeded / len(rows):.0f} %); time per task: median "
             f"{times[len(times) // 2]:.1f} s, p95 {_quantile(times, 0.95):.1f} s, max "
             f"{times[-1]:.1f} s.", "", *_search_line(records), *prediction_line(records)]
    tried = " tried |" if searched else ""
    lines += [f"| object | posture | seed | result | cause |{tried} time [s] |",
              "|---|---|---|---|---|" + ("---|" if searched else "") + "---|"]
    lines += [f"| {r.object} | {r.posture} | {r.seed} | {r.result} | {r.cause} |"
              + (f" {'' if r.tried is None else r.tried} |" if searched else "")
              + f" {r.time:.1f} |" for r in rows]
    causes = histogram(records)
    if causes:
        lines += ["", "### Failure causes", "", "| cause | tasks |", "|---|---|"]
        lines += [f"| {name} | {count} |" for name, count in causes]
    return lines


def _quantile(values: Sequence[float], q: float) -> float:
    """The ``q`` quantile of sorted ``values`` (nearest rank)."""
    return values[min(len(values) - 1, max(0, math.ceil(q * len(values)) - 1))]


def outcome_json(records: Sequence[Record]) -> dict[str, Any]:
    """The per-pair table and the histogram as a JSON-ready mapping (``summary.json``)."""
    rows = pair_rows(records)
    return {
        "object_sets": object_sets(records),
        "candidates": candidate_counts(records),
        "robustness_prediction": (None if (found := robustness_prediction(records)) is None
                                  else found.as_dict()),
        "succeeded": sum(r.result == "ok" for r in rows),
        "tasks": len(rows),
        "pairs": [r.as_dict() for r in rows],
        "causes": dict(histogram(records)),
        "units": "time in s",
    }
