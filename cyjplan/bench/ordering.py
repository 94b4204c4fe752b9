"""Does the robustness score predict which candidate holds in MuJoCo? (``--candidates K``).

:func:`cyjplan.sim.grasp_search.search` can try candidates in index order (``"lazy"``: plan one,
try it, plan the next) or plan them all and try the most robust first (``"robust"``). The
second is worth its cost only if the score (:func:`cyjplan.grasp.robustness.robustness`)
predicts the planner's MuJoCo check. :func:`robustness_prediction` measures that on the
records of a ``--candidates`` run: among the candidates that satisfied their template, those
that held (``stage == "done"``) against those that did not (their motion, schedule or MuJoCo
check failed), compared by score

- **pooled**: the probability that a held candidate outscores a failed one, over all tasks
  (the area under the ROC curve; 0.5 is chance, ties count half);
- **within a task**: the same over the (held, failed) pairs of one task only (the question
  the ordering answers: which of *this* object's candidates first), with their count.

A lazy run stops at the first that holds, so the later candidates of a task are unseen; the
index order does not depend on the score, so the comparison is not biased by it.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple

from .records import Record


class Prediction(NamedTuple):
    """How well the robustness score separates held from failed candidates.

    Attributes:
        held: Candidates that held in the planner's MuJoCo check.
        failed: Candidates that satisfied the template and then failed (motion, schedule,
            MuJoCo).
        pooled_auc: P(score of a held one > score of a failed one), all tasks pooled [-]
            (None without both kinds).
        task_pairs: (held, failed) pairs within one task.
        task_auc: The same probability over those pairs [-] (None without any).
        first_held: Tasks whose candidate 0 held, of those where one held.
    """

    held: int
    failed: int
    pooled_auc: float | None
    task_pairs: int
    task_auc: float | None
    first_held: tuple[int, int]

    def as_dict(self) -> dict[str, Any]:
        """A JSON-ready mapping."""
        return self._asdict()


def _concordance(pairs: Iterable[tuple[float, float]]) -> tuple[int, float | None]:
    wins = count = 0.0
    for held, failed in pairs:
        count += 1
        wins += 1.0 if held > failed else 0.5 if held == failed else 0.0
    return int(count), (wins / count if count else None)


def robustness_prediction(records: Sequence[Record]) -> Prediction | None:
    """The :class:`Prediction` of the records' candidate searches (None: no search)."""
    searches = [r.search for r in records if r.kind == "grasp" and r.search is not None]
    if not searches:
        return None
    held_all: list[float] = []
    failed_all: list[float] = []
    within: list[tuple[float, float]] = []
    first = sum(s["chosen"] == 0 for s in searches)
    any_held = sum(s["chosen"] is not None for s in searches)
    for search in searches:
        scored = [a for a in search["attempts"] if a["robustness"] is not None]
        held = [a["robustness"] for a in scored if a["stage"] == "done"]
        failed = [a["robustness"] for a in scored if a["stage"] != "done"]
        held_all += held
        failed_all += failed
        within += [(h, f) for h in held for f in failed]
    _, pooled = _concordance((h, f) for h in held_all for f in failed_all)
    pairs, task_auc = _concordance(within)
    return Prediction(len(held_all), len(failed_all), pooled, pairs, task_auc, (first, any_held))


def prediction_line(records: Sequence[Record]) -> list[str]:
    """Markdown: the prediction in one sentence (nothing without a candidate search)."""
    found = robustness_prediction(records)
    if found is None:
        return []

    def auc(value: float | None) -> str:
        return "n/a" if value is None else f"{value:.2f}"

    return [f"Robustness vs the planner's MuJoCo check ({found.held} candidates held, "
            f"{found.failed} satisfied the template and failed): AUC {auc(found.pooled_auc)} "
            f"pooled, {auc(found.task_auc)} within a task ({found.task_pairs} pairs; 0.5 is "
            f"chance); candidate 0 was the one that held in {found.first_held[0]} of "
            f"{found.first_held[1]} tasks.", ""]
