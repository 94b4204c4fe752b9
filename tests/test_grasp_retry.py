"""Further seed streams of a search that found nothing (cyjplan.grasp.retry)."""

from typing import NamedTuple

import pytest

from cyjplan.grasp import retry
from cyjplan.grasp.closing_contacts import closing_margin
from cyjplan.grasp.evaluation import grasp_problems
from cyjplan.grasp.planner import plan_grasp
from cyjplan.grasp.retry import RETRIES, RETRY_STRIDE, retried
from cyjplan.grasp.search import HOLD_MARGIN, context
from cyjplan.objects.real_set import load_real
from cyjplan.taxonomy import posture


class _Outcome(NamedTuple):
    verified: list
    best: object


class _Best(NamedTuple):
    seed: int
    ok: bool
    held: float
    solve_time: float = 0.0


def _streams(monkeypatch, passing: set[int], closing: dict[int, float] | None = None):
    """A fake search passing on ``passing``'s seeds, its closing holding ``closing[seed]``
    times the mass (0 where not given); and its calls."""
    asked: list[int] = []
    closing = closing or {}
    monkeypatch.setattr(retry, "passes", lambda run: run[2].best.ok)
    monkeypatch.setattr(retry, "closing", lambda hand, run, settings, handle: run[2].best.held)
    monkeypatch.setattr(retry, "replace", lambda best, solve_time: best._replace(
        solve_time=solve_time))

    def search(seed: int):
        asked.append(seed)
        return "template", "object", _Outcome([], _Best(seed, seed in passing,
                                                         closing.get(seed, 0.0)))
    return search, asked


def _seeds(seed: int, count: int) -> list[int]:
    return [seed + k * RETRY_STRIDE for k in range(count)]


def test_a_search_that_passes_is_not_run_again(monkeypatch):
    search, asked = _streams(monkeypatch, {7})
    assert retried(search, 7, None)[2].best.seed == 7
    assert asked == [7]


def test_the_first_further_stream_whose_closing_holds_the_margin_is_kept(monkeypatch):
    seeds = _seeds(7, RETRIES + 1)
    held = {seeds[1]: 1.66, seeds[3]: HOLD_MARGIN, seeds[4]: 5.3}
    search, asked = _streams(monkeypatch, {seeds[1], seeds[3], seeds[4]}, held)
    best = retried(search, 7, None)[2].best
    assert best.seed == seeds[3] and best.solve_time > 0.0
    assert asked == seeds[:4]


def test_without_one_the_passing_stream_whose_closing_holds_most(monkeypatch):
    seeds = _seeds(7, RETRIES + 1)
    held = {seeds[1]: 1.2, seeds[2]: 1.7, seeds[3]: 1.7, seeds[5]: 9.0}
    search, asked = _streams(monkeypatch, {seeds[1], seeds[2], seeds[3]}, held)
    assert retried(search, 7, None)[2].best.seed == seeds[2]
    assert asked == seeds


def test_without_a_closing_one_the_first_further_stream_that_passes(monkeypatch):
    seeds = _seeds(7, RETRIES + 1)
    search, asked = _streams(monkeypatch, {seeds[2], seeds[3]})
    assert retried(search, 7, None)[2].best.seed == seeds[2]
    assert asked == seeds


def test_where_no_stream_passes_the_first_streams_result_is_returned(monkeypatch):
    search, asked = _streams(monkeypatch, set())
    result = retried(search, 3, None)
    assert result[2].best.seed == 3 and not result[2].best.ok
    assert asked == _seeds(3, RETRIES + 1)


@pytest.mark.slow
def test_flat_stone_precision_disk_found_on_a_further_stream(hand):
    stone, disk = load_real("flat_stone"), posture("cutkosky/12-precision-disk")
    first = plan_grasp(hand, stone, disk, seed=0, seeds=16, raise_on_failure=False)
    assert grasp_problems(first, disk) == []
    assert first.max_object_mass >= stone.mass
    context_ = context(hand, stone, disk, None, None)
    assert closing_margin(hand, stone, context_.scene.distances, first, disk) >= HOLD_MARGIN
