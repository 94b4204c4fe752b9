"""More starts where the first ones found nothing: :func:`plan_grasp`'s further seed streams.

A start is a random perturbation of a nominal placement (up to 10 deg of tilt, 5 mm of shift,
any turn about the object's axis), and on an awkward object only a few starts in a hundred lead
the QP into a basin that holds: a 60 x 60 x 21 mm stone in a precision disk, a flat toy in a
thumb-4-finger grasp. Sixteen starts of one stream then often hold none, where another
stream's sixteen hold two or three times the object's mass. So a search that found no grasp
that passes every check runs again on :data:`RETRIES` further streams, each seeded
:data:`RETRY_STRIDE` apart (far from the seeds a benchmark or a user takes in turn), and keeps
the first that finds one. A search whose first stream finds a grasp is untouched, so is its
grasp.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

from .evaluation import grasp_problems

RETRIES = 2
"""Further seed streams a search that found no grasp runs, in turn."""

RETRY_STRIDE = 1_000_003
"""Seed ``seed + k * RETRY_STRIDE`` is the ``k``-th further stream of a search of ``seed``."""

def passes(run: tuple) -> bool:
    """Whether a search's result ``(template, object, outcome)`` has a grasp that passes."""
    template, _, outcome = run
    return not grasp_problems(outcome.best, template)


def retried(search: Callable[[int], tuple], seed: int) -> tuple:
    """``search(seed)``; where it has no grasp that passes, the first further stream's that has.

    Args:
        search: Runs the whole search of one seed stream and returns ``(template, object,
            outcome)`` (:func:`cyjplan.grasp.planner` ``_run``); its time bound must be one
            :class:`~cyjplan.deadline.Deadline` over every call.
        seed: The first stream's seed.

    Returns:
        The first result that :func:`passes`, its grasp's ``solve_time`` [s] counting every
        stream run; else the first stream's result (its best attempt and its reasons).
    """
    started = time.perf_counter()
    first = search(seed)
    if passes(first):
        return first
    for k in range(1, RETRIES + 1):
        template, obj, outcome = search(seed + k * RETRY_STRIDE)
        if passes((template, obj, outcome)):
            best = replace(outcome.best, solve_time=time.perf_counter() - started)
            return template, obj, outcome._replace(best=best)
    return first
