"""``cyjplan bench --candidates K``: the candidate search judged on the task's own seed."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace

import pytest

from cyjplan.bench import Task, build_suite, pipeline
from cyjplan.bench.candidates import planner_seed
from cyjplan.bench.causes import cause, outcome_section
from cyjplan.exceptions import InvalidInput
from cyjplan.sim.grasp_search import Attempt, Search

ROOT = Path(__file__).resolve().parents[1]
PAIR = ("lemon", "cutkosky/14-tripod")


def _cli(tmp_path, *args, timeout=900):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MUJOCO_GL": "egl", "COLUMNS": "200"}
    done = subprocess.run([sys.executable, "-m", "cyjplan.cli", "bench", "--out",
                           str(tmp_path / "out"), *args], capture_output=True, text=True,
                          env=env, timeout=timeout, cwd=tmp_path)
    return done.returncode, done.stdout + done.stderr


# --- the mode's tasks -------------------------------------------------------------------------


def test_k_below_one_is_refused_with_the_option_named():
    for bad in (0, -2, True, 1.5):
        with pytest.raises(InvalidInput, match="--candidates.*>= 1"):
            build_suite(object_set="real", quick=True, candidates=bad)
    with pytest.raises(InvalidInput, match="--candidates"):
        Task("grasp", PAIR[1], PAIR[0], 0, object_set="real", candidates=0)
    with pytest.raises(InvalidInput, match="no grasp candidates"):
        Task("kapandji", "1", candidates=2)


def test_the_mode_keeps_its_records_apart_and_k1_is_todays_suite():
    today = build_suite(object_set="real", quick=True)
    assert build_suite(object_set="real", quick=True, candidates=1) == today
    four = build_suite(object_set="real", quick=True, candidates=4)
    assert [t.id for t in four] == [t.id + "/k4" for t in today]
    assert all(t.candidates == 4 for t in four)
    canonical = build_suite(postures=["schlesinger/cylindrical"], candidates=3)
    assert [t.id for t in canonical] == ["grasp/bottle_550ml/schlesinger/cylindrical/seed0/k3"]
    assert planner_seed(0) != 0 and planner_seed(7) == planner_seed(0) + 7


def test_a_single_shot_record_has_no_search_field():
    record = pipeline.run_task(Task("kapandji", "1"))
    assert "search" not in record.as_dict() and record.search is None


def _attempt(index, stage, lifted=False, passed=0):
    report = None
    if stage in ("sim", "done"):  # the two fields Attempt.progress reads
        directions = [SimpleNamespace(passed=k < passed) for k in range(6)]
        report = SimpleNamespace(lifted=lifted, directions=directions)
    return Attempt(index, stage, "" if stage == "done" else f"{stage}: failed", 0.5, 1.0, report)


def test_the_best_failure_is_the_candidate_that_got_furthest():
    grasp, motion, schedule = (_attempt(0, "grasp"), _attempt(1, "motion"),
                               _attempt(2, "schedule"))
    search = Search(None, (grasp, motion, schedule, replace(motion, index=3)), "lazy", 4)
    assert search.best_failure() is schedule
    assert search.satisfied == 4 and search.tried == 3
    tie = Search(None, (motion, replace(motion, index=3)), "lazy", 2)
    assert tie.best_failure() is motion  # the first of equals
    dropped, lifted, nearly = (_attempt(0, "sim"), _attempt(1, "sim", True, 2),
                               _attempt(2, "sim", True, 5))
    assert Search(None, (dropped, nearly, lifted), "lazy", 3).best_failure() is nearly
    held = Search(None, (motion, _attempt(1, "done", True, 6)), "lazy", 2)
    assert held.best_failure() is motion and held.tried == 2
    assert Search(None, (), "lazy", 1).best_failure() is None


# --- end to end ---------------------------------------------------------------------------------


@pytest.mark.slow
def test_the_executable_refuses_k_below_one_in_one_line(tmp_path):
    code, output = _cli(tmp_path, "--set", "real", "--quick", "--candidates", "0")
    assert code == 1, output
    assert "Traceback" not in output
    assert "--candidates" in output and ">= 1" in output
    assert not (tmp_path / "out" / "results.json").exists()


@pytest.mark.slow
def test_the_executable_runs_a_pair_with_candidates_and_reports_the_judge(tmp_path):
    code, output = _cli(tmp_path, "--set", "real", "--objects", PAIR[0], "--postures", PAIR[1],
                        "--candidates", "2", "--jobs", "1", "--task-timeout", "600")
    assert code == 0, output
    assert "Traceback" not in output and "tried" in output and "--candidates 2" in output
    (record,) = json.loads((tmp_path / "out" / "results.json").read_text())["records"]
    assert record["id"] == f"real/{PAIR[0]}/{PAIR[1]}/seed0/k2"
    search = record["search"]
    assert search["candidates"] == 2 and search["planner_sim_seed"] == planner_seed(0)
    assert 1 <= search["tried"] <= search["satisfied"] <= search["planned"] <= 2
    assert len(search["attempts"]) == search["planned"]
    assert all(a["stage"] in ("grasp", "motion", "schedule", "sim", "done")
               for a in search["attempts"])
    if search["planner_held"]:
        # the record's sim is the judge's run, on the task's seed, and it decides
        assert record["sim"]["seed"] == 0
        assert record["success"] == record["sim"]["success"] == (not search["judge_failed"])
        held = [a for a in search["attempts"] if a["stage"] == "done"]
        assert [a["index"] for a in held] == [search["chosen"]]
        assert held[0]["planner_sim"]["seed"] == planner_seed(0)
    else:
        assert not record["success"] and record["stage"] != "done"
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "| object | posture | seed | result | cause | tried | time [s] |" in summary
    assert "Mode: --candidates 2" in summary and "Candidates tried per task" in summary
    pairs = json.loads((tmp_path / "out" / "summary.json").read_text())["pairs"]
    assert pairs[0]["tried"] == search["tried"]


@pytest.mark.slow
def test_a_schedule_the_planner_held_but_the_judge_drops_is_a_failure(monkeypatch):
    import cyjplan.sim

    real = cyjplan.sim.validate
    judged = []

    def strict_judge(hand, obj, schedule, *args, seed=0, **kwargs):
        report = real(hand, obj, schedule, *args, seed=seed, **kwargs)
        if seed == 0:  # the judge's seed: it refuses whatever MuJoCo said
            judged.append(report)
            return replace(report, success=False, failure="the judge refused it")
        return report

    monkeypatch.setattr(cyjplan.sim, "validate", strict_judge)
    task = Task("grasp", PAIR[1], PAIR[0], 0, object_set="real", candidates=2)
    record = pipeline.run_task(task, timeout=600)
    search = record.search
    assert search is not None
    assert search["planner_held"], record.failure  # this pair holds at the planner's seed
    assert len(judged) == 1
    assert not record.success and record.stage == "sim" and search["judge_failed"]
    assert "judge" in record.failure and "the judge refused it" in record.failure
    assert cause(record).startswith("MuJoCo")
    assert record.timings["judge"] > 0 and record.timings["sim"] > 0
    lines = "\n".join(outcome_section([record]))
    assert "of which the judge (the task's seed) failed 1" in lines


@pytest.mark.slow
def test_the_search_stops_at_the_task_timeout():
    task = Task("grasp", PAIR[1], PAIR[0], 0, object_set="real", candidates=4)
    record = pipeline.run_task(task, timeout=2.0)
    assert not record.success and not record.crashed
    assert record.failure.startswith("PlanningTimeout")
    assert record.stage in ("setup", "grasp", "motion", "schedule", "sim")
    assert record.timings["total"] < 2.0 + 10.0
    # the candidates that ended before the bound are kept
    assert record.search is not None and record.search["candidates"] == 4
    assert record.search["planned"] == len(record.search["attempts"]) < 4


def _searched(name, attempts, chosen):
    from cyjplan.bench import Record

    search = {"candidates": 4, "order": "lazy", "planner_sim_seed": 1000,
              "planned": len(attempts), "satisfied": sum(r is not None for r, _ in attempts),
              "tried": sum(r is not None for r, _ in attempts),
              "planner_held": chosen is not None, "judge_failed": False, "chosen": chosen,
              "attempts": [{"index": i, "stage": stage, "reason": "", "robustness": r,
                            "seconds": 1.0, "planner_sim": None}
                           for i, (r, stage) in enumerate(attempts)]}
    return Record(id=f"real/{name}/p/seed0/k4", kind="grasp", name="p", object=name, seed=0,
                  success=chosen is not None, stage="done" if chosen is not None else "sim",
                  object_set="real", search=search)


def test_the_robustness_prediction_is_the_held_over_failed_concordance():
    from cyjplan.bench.ordering import robustness_prediction

    records = [_searched("a", [(None, "grasp"), (0.2, "motion"), (0.8, "done")], 2),
               _searched("b", [(0.9, "sim"), (0.5, "done")], 1),
               _searched("c", [(0.3, "sim"), (0.3, "sim")], None)]
    found = robustness_prediction(records)
    assert (found.held, found.failed) == (2, 4)
    # held {0.8, 0.5} against failed {0.2, 0.9, 0.3, 0.3}: 0.8 beats 3, 0.5 beats 3 of 4
    assert found.pooled_auc == pytest.approx(6 / 8)
    # within a task: a (0.8 > 0.2) and b (0.5 < 0.9); c has no held candidate
    assert found.task_pairs == 2 and found.task_auc == pytest.approx(0.5)
    assert found.first_held == (0, 2)
    tied = robustness_prediction([_searched("d", [(0.4, "motion"), (0.4, "done")], 1)])
    assert tied.task_auc == pytest.approx(0.5) and tied.pooled_auc == pytest.approx(0.5)
    assert robustness_prediction([replace(records[0], search=None)]) is None
    lines = "\n".join(outcome_section(records))
    assert "AUC 0.75 pooled, 0.50 within a task (2 pairs" in lines


def test_the_mode_of_a_record_without_its_search_is_read_from_its_id():
    from cyjplan.bench.causes import candidate_counts, mode

    searched = _searched("a", [(0.5, "done")], 0)
    killed = replace(searched, id="real/b/p/seed0/k4", search=None, success=False)
    single = replace(searched, id="real/c/p/seed0", search=None)
    assert candidate_counts([searched, killed]) == [4]
    assert mode([searched, killed]).startswith("--candidates 4:")
    assert candidate_counts([single]) == [1] and mode([single]).startswith("single-shot")
