"""Further seed streams of a search that found nothing (cyjplan.grasp.retry)."""

from typing import NamedTuple

import numpy as np
import pytest

from cyjplan.grasp import retry
from cyjplan.grasp.evaluation import grasp_problems
from cyjplan.grasp.planner import plan_grasp
from cyjplan.grasp.retry import RETRIES, RETRY_STRIDE, retried
from cyjplan.objects.real_set import load_real
from cyjplan.taxonomy import posture


class _Outcome(NamedTuple):
    verified: list
    best: object


class _Best(NamedTuple):
    ok: bool
    solve_time: float = 0.0


def _streams(monkeypatch, passing: set[int]):
    """A fake search that passes on the seeds in ``passing``; returns the seeds it was asked."""
    asked: list[int] = []
    monkeypatch.setattr(retry, "passes", lambda run: run[2].best.ok)
    monkeypatch.setattr(retry, "replace", lambda best, solve_time: best._replace(
        solve_time=solve_time))

    def search(seed: int):
        asked.append(seed)
        return "template", "object", _Outcome([], _Best(seed in passing))
    return search, asked


def test_a_search_that_passes_is_not_run_again(monkeypatch):
    search, asked = _streams(monkeypatch, {7})
    assert retried(search, 7)[2].best.ok
    assert asked == [7]


def test_the_first_further_stream_that_passes_is_kept(monkeypatch):
    search, asked = _streams(monkeypatch, {7 + 2 * RETRY_STRIDE})
    result = retried(search, 7)
    assert result[2].best.ok and result[2].best.solve_time > 0.0
    assert asked == [7, 7 + RETRY_STRIDE, 7 + 2 * RETRY_STRIDE]


def test_where_no_stream_passes_the_first_streams_result_is_returned(monkeypatch):
    search, asked = _streams(monkeypatch, set())
    result = retried(search, 3)
    assert not result[2].best.ok
    assert asked == [3 + k * RETRY_STRIDE for k in range(RETRIES + 1)]


@pytest.mark.slow
def test_flat_stone_precision_disk_found_on_a_further_stream(hand):
    stone, disk = load_real("flat_stone"), posture("cutkosky/12-precision-disk")
    first = plan_grasp(hand, stone, disk, seed=0, seeds=16, raise_on_failure=False)
    assert grasp_problems(first, disk) == []
    assert first.max_object_mass >= stone.mass
    again = plan_grasp(hand, stone, disk, seed=RETRY_STRIDE, raise_on_failure=False)
    np.testing.assert_array_equal(np.asarray(first.wrist), np.asarray(again.wrist))
