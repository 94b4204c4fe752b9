"""More starts where the first ones found nothing: :func:`plan_grasp`'s further seed streams.

A start is a random perturbation of a nominal placement (up to 10 deg of tilt, 5 mm of shift,
any turn about the object's axis), and on an awkward object only a few starts in a hundred lead
the QP into a basin that holds: a 60 x 60 x 21 mm stone in a precision disk, a flat toy in a
thumb-4-finger grasp. Sixteen starts of one stream then often hold none, where another
stream's sixteen hold two or three times the object's mass. So a search that found no grasp
that passes every check runs again on up to :data:`RETRIES` further streams, each seeded
:data:`RETRY_STRIDE` apart (far from the seeds a benchmark or a user takes in turn), and keeps
the first that finds one whose closing holds :data:`~cyjplan.grasp.search.HOLD_MARGIN` times
the mass, else the one whose closing holds most (:func:`retried`). A search whose first stream
finds a grasp is untouched, so is its grasp.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

from ..hand import Hand
from .closing_contacts import closing_margin
from .evaluation import grasp_problems
from .search import HOLD_MARGIN, context

RETRIES = 7
"""Further seed streams a search that found no grasp runs, at most, in turn: eight streams in
all, 128 starts per nominal (twice :func:`plan_grasps`' 64). Where a first stream finds none,
grasps that pass come every second stream or so and ones whose closing holds are rarer: the
60 mm stone's precision disk has its first in its seventh stream (it holds in MuJoCo), of
eight streams five pass and one closes."""

RETRY_STRIDE = 1_000_003
"""Seed ``seed + k * RETRY_STRIDE`` is the ``k``-th further stream of a search of ``seed``."""


def passes(run: tuple) -> bool:
    """Whether a search's result ``(template, object, outcome)`` has a grasp that passes."""
    template, _, outcome = run
    return not grasp_problems(outcome.best, template)


def closing(hand: Hand, run: tuple, settings, handle) -> float:
    """How many times the object's mass the contacts the closing makes hold, of a passing ``run``.

    :func:`~cyjplan.grasp.closing_contacts.closing_margin`: the contacts the digits keep once
    they close from the plan (the check the search ranks by).
    """
    template, obj, outcome = run
    scene = context(hand, obj, template, settings, handle).scene
    return closing_margin(hand, obj, scene.distances, outcome.best, template)


def retried(search: Callable[[int], tuple], seed: int, hand: Hand, settings=None,
            handle=None) -> tuple:
    """``search(seed)``; where it has no grasp that passes, a further stream's that has.

    A further stream is taken only where its grasp passes, and the first is kept whose
    closing (:func:`closing`) holds :data:`~cyjplan.grasp.search.HOLD_MARGIN` times the
    mass, the margin the search asks of the planned contacts: a grasp the first stream does
    not find is not also one whose digits lose their contacts as they close (a stone's
    precision disk: predicted 0.79 of its mass, two of five pads kept in MuJoCo, and it
    slipped; another predicted 1.66 times, held 0.52 kg as planned, and slipped in two
    directions, where one predicted 5.3 times held). The prediction is the LP over
    quasi-static contacts, off by tens of per cent against MuJoCo's
    (:mod:`~cyjplan.grasp.closing_contacts`), so a closing that holds barely is no better
    than a planned grasp that does. Without such a stream, the passing grasp whose closing
    holds most (the first of equals); without one that passes, the first stream's result.

    Args:
        search: Runs the whole search of one seed stream and returns ``(template, object,
            outcome)`` (:func:`cyjplan.grasp.planner` ``_run``); its time bound must be one
            :class:`~cyjplan.deadline.Deadline` over every call.
        seed: The first stream's seed.
        hand: The hand.
        settings: The search's synthesis settings (for its cached context).
        handle: The search's handle (for its cached context).

    Returns:
        The result kept, its grasp's ``solve_time`` [s] counting every stream run.
    """
    started = time.perf_counter()
    first = search(seed)
    if passes(first):
        return first
    fallback, most = None, -1.0
    for k in range(1, RETRIES + 1):
        run = search(seed + k * RETRY_STRIDE)
        if not passes(run):
            continue
        held = closing(hand, run, settings, handle)
        if held > most:
            fallback, most = run, held
        if held >= HOLD_MARGIN:
            break
    if fallback is None:
        return first
    template, obj, outcome = fallback
    best = replace(outcome.best, solve_time=time.perf_counter() - started)
    return template, obj, outcome._replace(best=best)
