"""The candidate grasps :func:`cyjplan.sim.grasp_search.search` tries, planned on demand.

Candidate 0 is :func:`cyjplan.plan_grasp` on the template, today's choice. The later ones
come from the distinct verified grasps of :func:`cyjplan.plan_grasps` (:data:`POOL_STARTS`
starts, planned once, when candidate 1 is first asked for): each the next in start order
whose wrist is apart from every candidate's so far (more than
:data:`~cyjplan.grasp.planner.DISTINCT_SHIFT` or
:data:`~cyjplan.grasp.planner.DISTINCT_TURN`). Only when
that pool is used up does a candidate come from :func:`plan_grasp` on the template with its
pre-shape moved by a small deterministic offset (:func:`preshape_variant`), which often gives
the same grasp again: on the real set 24 of 63 such candidates were an earlier one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from ..deadline import Deadline
from ..deadline import timeout_argument as bounded
from ..exceptions import CyjplanError, GraspNotFound, PlanningTimeout
from ..grasp import Grasp, plan_grasp, problems
from ..grasp.planner import DISTINCT_SHIFT, DISTINCT_TURN, verified_grasps
from ..grasp.robustness import Robustness, robustness
from ..hand import Hand
from ..objects import GraspObject
from ..taxonomy import Posture

PRESHAPE_OFFSET = np.radians(10.0)
"""Size of a candidate's pre-shape offset [rad]."""

POOL_STARTS = 16
"""Starts of the :func:`cyjplan.plan_grasps` run the later candidates come from."""

_THUMB_JOINTS = ("thumb_cmc_abd", "thumb_cmc_rot")


@dataclass(frozen=True)
class Candidate:
    """One candidate grasp and its robustness."""

    index: int
    grasp: Grasp
    robustness: Robustness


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


def apart(grasp: Grasp, other: Grasp) -> bool:
    """Whether two grasps' wrists differ by more than the distinct bounds (shift or turn)."""
    a, b = np.asarray(grasp.wrist), np.asarray(other.wrist)
    turn = np.clip(0.5 * (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0), -1.0, 1.0)
    return bool(np.linalg.norm(a[:3, 3] - b[:3, 3]) > DISTINCT_SHIFT
                or float(np.arccos(turn)) > DISTINCT_TURN)


class CandidateSource:
    """The candidates of one (hand, object, template), each planned when asked for.

    Args:
        hand: The hand.
        obj: The object.
        template: The posture.
        seed: Grasp seed of candidate 0 and of the pool; a pre-shape variant ``k`` plans
            with ``seed + k``.
        deadline: The search's time bound.
    """

    def __init__(self, hand: Hand, obj: GraspObject, template: Posture, seed: int,
                 deadline: Deadline):
        self.hand, self.obj, self.template = hand, obj, template
        self.seed, self.deadline = seed, deadline
        self.kept: list[Candidate] = []
        self._pool: list[Grasp] | None = None

    def plan(self, index: int) -> Candidate | str:
        """Candidate ``index`` (its grasp and robustness), or why there is none."""
        self.deadline.check(f"grasp candidate {index}")
        try:
            grasp = self._pooled() if index else None
            if grasp is None:
                variant = preshape_variant(self.hand, self.template, index)
                grasp = plan_grasp(self.hand, self.obj, variant, seed=self.seed + index,
                                   raise_on_failure=False,
                                   **bounded(plan_grasp, self.deadline))
        except PlanningTimeout:
            raise
        except CyjplanError as error:
            return f"grasp: {error}"
        issues = problems(grasp, self.template)
        if issues:
            return f"grasp: {'; '.join(issues)}"
        same = next((c.index for c in self.kept if not apart(grasp, c.grasp)), None)
        if same is not None:
            return f"grasp: the same grasp as candidate {same}"
        found = Candidate(index, grasp, robustness(self.hand, self.obj, grasp, self.template))
        self.kept.append(found)
        return found

    def _pooled(self) -> Grasp | None:
        """The pool's next grasp apart from every candidate's, or None when it is used up."""
        if self._pool is None:
            try:
                self._pool = list(verified_grasps(
                    self.hand, self.obj, self.template, POOL_STARTS, self.seed,
                    **bounded(verified_grasps, self.deadline)))
            except GraspNotFound:
                self._pool = []
        while self._pool:
            grasp = self._pool.pop(0)
            if all(apart(grasp, c.grasp) for c in self.kept):
                return grasp
        return None


def candidates(hand: Hand, obj: GraspObject, template: Posture, count: int,
               deadline: Deadline, failures: list[str], seed: int = 0) -> list[Candidate]:
    """``count`` candidates planned (module docstring), most robust first.

    A candidate that does not satisfy its template is left out and its problems appended to
    ``failures``.
    """
    source = CandidateSource(hand, obj, template, seed, deadline)
    for index in range(count):
        found = source.plan(index)
        if isinstance(found, str):
            failures.append(f"candidate {index}: {found}")
    return sorted(source.kept, key=lambda c: (-c.robustness.score, c.index))
