"""``cyjplan bench --set real``: its suite, task timeouts, failure causes, the summary."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cyjplan.bench import Record, Task, build_suite, pipeline, run_suite, runner
from cyjplan.bench.causes import cause, histogram, outcome_json, outcome_section, pair_rows
from cyjplan.bench.suite import QUICK_REAL
from cyjplan.bench.timeout import DEFAULT_TIMEOUT, alarm, timed_out
from cyjplan.deadline import Deadline
from cyjplan.exceptions import InvalidInput, PlanningTimeout, UnknownName
from cyjplan.objects.real_set import real_objects

ROOT = Path(__file__).resolve().parents[1]


# --- the suite ------------------------------------------------------------------------------


def test_the_real_suite_is_every_object_with_each_of_its_postures():
    suite = build_suite(object_set="real")
    expected = [(o.name, p) for o in real_objects() for p in o.postures]
    assert [(t.object, t.name) for t in suite] == expected
    assert all(t.kind == "grasp" and t.object_set == "real" and t.seed == 0 for t in suite)
    assert suite[0].id == f"real/{expected[0][0]}/{expected[0][1]}/seed0"
    assert len({t.id for t in suite}) == len(suite)


def test_the_quick_real_suite_is_two_or_three_pairs_of_the_set():
    quick = build_suite(object_set="real", quick=True)
    assert 2 <= len(quick) <= 3 and [(t.object, t.name) for t in quick] == list(QUICK_REAL)
    natural = {(o.name, p) for o in real_objects() for p in o.postures}
    assert set(QUICK_REAL) <= natural


def test_real_filters_and_bad_input():
    only = build_suite(object_set="real", objects=["lemon"])
    assert [t.name for t in only] == list(next(o for o in real_objects()
                                               if o.name == "lemon").postures)
    tried = build_suite(object_set="real", objects=["can"], postures=["schlesinger/hook"],
                        seeds=[0, 1])
    assert [(t.object, t.name, t.seed) for t in tried] == [("can", "schlesinger/hook", 0),
                                                           ("can", "schlesinger/hook", 1)]
    with pytest.raises(UnknownName, match="lemon"):
        build_suite(object_set="real", objects=["lemmon"])
    with pytest.raises(UnknownName, match="canonical, real"):
        build_suite(object_set="household")
    with pytest.raises(InvalidInput, match="only grasp tasks"):
        build_suite(object_set="real", kinds=["gesture"])
    with pytest.raises(InvalidInput, match="fixed subset"):
        build_suite(object_set="real", quick=True, objects=["can"])
    with pytest.raises(InvalidInput, match="empty"):
        build_suite(object_set="real", objects=["can"][:0] or None,
                    postures=["cutkosky/16-lateral-pinch"])
    with pytest.raises(InvalidInput, match="no object set"):
        Task("gesture", "00000", object_set="real")


def test_a_canonical_and_a_real_object_of_one_name_are_two_tasks():
    canonical = Task("grasp", "schlesinger/hook", "mug", 0)
    real = Task("grasp", "schlesinger/hook", "mug", 0, object_set="real")
    assert canonical.id != real.id
    assert pipeline.load_object(real).volume != pipeline.load_object(canonical).volume


# --- timeouts -------------------------------------------------------------------------------


def test_the_alarm_names_the_running_stage_and_is_disarmed_after():
    stage = ["setup"]
    started = time.perf_counter()
    with pytest.raises(PlanningTimeout) as caught, alarm(Deadline.of(0.2), lambda: stage[0]):
        stage[0] = "motion"
        while time.perf_counter() - started < 10.0:
            pass
    assert caught.value.stage == "motion" and caught.value.seconds == 0.2
    assert 0.2 <= time.perf_counter() - started < 5.0
    assert timed_out(f"PlanningTimeout: {caught.value}")
    with alarm(Deadline.of(None), lambda: "x"):  # unbounded: nothing armed
        time.sleep(0.3)
    time.sleep(0.3)  # a timer left armed would ring here


def _stuck(hand, task, run):
    with run.step("ik"):
        time.sleep(60.0)  # the alarm is off: only the executor's kill ends it
    return ""


def test_the_process_executor_kills_an_overdue_worker_and_records_its_stage(tmp_path,
                                                                            monkeypatch):
    from contextlib import nullcontext

    monkeypatch.setattr(pipeline, "alarm", lambda deadline, stage: nullcontext())
    monkeypatch.setitem(pipeline.PIPELINES, "kapandji", _stuck)
    monkeypatch.setattr(runner, "GRACE", 0.5)
    monkeypatch.setattr(runner, "_POLL", 0.2)
    tasks = [Task("kapandji", "1"), Task("gesture", "00000")]
    started = time.perf_counter()
    records = run_suite(tasks, tmp_path, jobs=2, mp_context="fork", timeout=5.0)
    assert time.perf_counter() - started < 40.0
    stuck, other = records
    assert not stuck.success and not stuck.crashed and stuck.stage == "ik"
    assert stuck.failure.startswith("PlanningTimeout: ik ran past its 5 s timeout")
    assert cause(stuck) == "timeout in ik"
    assert other.success and not other.crashed  # run again after the pool went down


# --- causes and the summary -----------------------------------------------------------------


def _record(stage, failure="", **fields):
    return Record(id=f"real/x/{stage}{failure}", kind="grasp", name="schlesinger/spherical",
                  object="x", seed=0, success=not failure, stage=stage, failure=failure,
                  object_set="real", timings={"total": 2.0}, **fields)


def _sim(lifted, passed=(), failure=""):
    directions = [{"required": True, "passed": p} for p in passed]
    return {"lifted": lifted, "directions": directions, "failure": failure}


def test_each_failure_has_its_stage_and_reason():
    cases = {
        "": _record("done"),
        "no grasp: actuators too weak": _record("grasp", "GraspNotFound: no x grasp",
                                                grasp_failure="actuators too weak"),
        "no motion: NoSolutionFound": _record("motion", "NoSolutionFound: no path"),
        "schedule refused: tension": _record("schedule", "unsafe schedule: 1 violation(s)",
                                             schedule={"violations": ["tension"]}),
        "MuJoCo: not lifted": _record("sim", "MuJoCo: not lifted (rose 0 mm of 80)",
                                      sim=_sim(False, failure="not lifted (rose 0 mm of 80)")),
        "MuJoCo: dropped during the lift": _record(
            "sim", "MuJoCo: lost", sim=_sim(False, failure="lost during the lift (rose 30 mm)")),
        "MuJoCo: slipped in 2 of 6 directions": _record(
            "sim", "MuJoCo: slipped under gravity +x, -y",
            sim=_sim(True, (True, False, True, False, True, True))),
        "timeout in motion": _record("motion", "PlanningTimeout: motion ran past its 5 s"),
        "crash in grasp": _record("grasp", "crashed: ValueError: x", crashed=True),
    }
    for expected, record in cases.items():
        assert cause(record) == expected
    records = list(cases.values()) + [cases["timeout in motion"]]
    assert histogram(records)[0] == ("timeout in motion", 2)
    assert sum(n for _, n in histogram(records)) == len(records) - 1
    rows = pair_rows(records)
    assert len(rows) == len(records) and {r.result for r in rows} == {"ok", "FAIL", "CRASH"}
    lines = "\n".join(outcome_section(records))
    assert "| object | posture | seed | result | cause | time [s] |" in lines
    assert "| MuJoCo: slipped in 2 of 6 directions | 1 |" in lines
    document = outcome_json(records)
    assert document["tasks"] == len(records) and document["succeeded"] == 1
    assert json.loads(json.dumps(document)) == document


def test_the_cli_default_timeout_is_the_bench_default():
    from cyjplan.cli import bench

    assert bench.DEFAULT_TIMEOUT == DEFAULT_TIMEOUT


# --- the executable -------------------------------------------------------------------------


def _bench(tmp_path, *args, timeout=600):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MUJOCO_GL": "egl", "COLUMNS": "200"}
    done = subprocess.run([sys.executable, "-m", "cyjplan.cli", "bench", "--out",
                           str(tmp_path / "out"), *args], capture_output=True, text=True,
                          env=env, timeout=timeout, cwd=tmp_path)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output
    assert "Traceback" not in output
    summary = (tmp_path / "out" / "summary.md").read_text()
    assert "| object | posture | seed | result | cause | time [s] |" in summary
    document = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert "grasps per object" in output
    return output, summary, document


def test_the_executable_runs_a_real_pair_under_a_timeout(tmp_path):
    # 4 s is too short for the motion of this grasp: the timeout path, end to end.
    output, summary, document = _bench(
        tmp_path, "--set", "real", "--objects", "foam_die", "--postures",
        "cutkosky/6-thumb-4-finger", "--task-timeout", "4", "--jobs", "1")
    (pair,) = document["pairs"]
    assert pair["object"] == "foam_die" and pair["posture"] == "cutkosky/6-thumb-4-finger"
    if pair["result"] != "ok":
        assert "### Failure causes" in summary and document["causes"] == {pair["cause"]: 1}
        assert "failure causes" in output
    assert pair["time"] < 4.0 + 30.0


@pytest.mark.slow
def test_the_executable_runs_the_quick_real_set(tmp_path):
    output, summary, document = _bench(tmp_path, "--set", "real", "--quick", "--jobs", "2",
                                       "--task-timeout", "120", timeout=1200)
    assert document["tasks"] == len(QUICK_REAL) and document["object_sets"] == ["real"]
    assert sum(document["causes"].values()) == document["tasks"] - document["succeeded"]
    assert "## Per object (real set)" in summary


def test_the_time_bound_is_not_part_of_the_outcome():
    bounded = _record("done", timeout=300.0)
    assert bounded.outcome() == _record("done").outcome()
    assert Record.from_dict(bounded.as_dict()).timeout == 300.0


def _wrapped(hand, task, run):
    with run.step("ik"):
        try:
            raise PlanningTimeout("ik", 1.0, 1.5)
        except PlanningTimeout as error:
            raise RuntimeError("a library wrapped it") from error


def test_a_timeout_wrapped_by_another_error_is_still_a_timeout(monkeypatch):
    monkeypatch.setitem(pipeline.PIPELINES, "kapandji", _wrapped)
    record = pipeline.run_task(Task("kapandji", "1"), hand=object())
    assert not record.crashed and record.stage == "ik"
    assert record.failure == "PlanningTimeout: ik ran past its 1 s timeout (stopped after 1.5 s)"
    assert cause(record) == "timeout in ik"
