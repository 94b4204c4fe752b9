"""``cyjplan bench``: suites, resumable results, crash capture, the summary, process vs Ray."""

from __future__ import annotations

import json
import math
import os
import time

import pytest
from PIL import Image
from typer.testing import CliRunner

from cyjplan.bench import (
    Record,
    Results,
    Task,
    build_suite,
    parse_seeds,
    pipeline,
    run_suite,
    runner,
)
from cyjplan.bench.summary import comparison, markdown, single_finger_load, write_summary
from cyjplan.cli import app
from cyjplan.exceptions import InvalidInput, MissingExtra, NoSolutionFound, UnknownName
from cyjplan.gestures import COMBINATIONS
from cyjplan.objects import catalog_entry
from cyjplan.taxonomy import postures

cli = CliRunner()
# Tasks of a fraction of a second each: Kapandji positions the IK reaches from its first
# starts, and the open hand (nothing moves).
CHEAP = [Task("kapandji", "1"), Task("kapandji", "2"), Task("gesture", "00000")]


# --- suites -------------------------------------------------------------------------------


def test_the_full_suite_is_every_posture_the_32_gestures_and_kapandji():
    suite = build_suite()
    grasps = [t for t in suite if t.kind == "grasp"]
    assert [(t.name, t.object, t.seed) for t in grasps] == [(p.id, p.object, 0) for p in postures()]
    assert [t.name for t in suite if t.kind == "gesture"] == list(COMBINATIONS)
    assert [t.name for t in suite if t.kind == "kapandji"] == [str(p) for p in range(1, 11)]
    assert len(suite) == 22 + 32 + 10 == len({t.id for t in suite})
    assert suite[: len(grasps)] == grasps  # the long ones first


def test_seeds_multiply_the_grasps_only():
    suite = build_suite(seeds=parse_seeds("0,1"))
    grasps = [t for t in suite if t.kind == "grasp"]
    assert len(grasps) == 44 and {t.seed for t in grasps} == {0, 1}
    assert sum(t.kind == "gesture" for t in suite) == 32
    assert all(t.seed is None for t in suite if t.kind != "grasp")


def test_filters_restrict_the_grasps():
    only = build_suite(postures=["schlesinger/cylindrical", "cutkosky/16-lateral-pinch"])
    assert [t.id for t in only] == [
        "grasp/bottle_550ml/schlesinger/cylindrical/seed0",
        f"grasp/{[p for p in postures() if p.id == 'cutkosky/16-lateral-pinch'][0].object}"
        "/cutkosky/16-lateral-pinch/seed0",
    ]
    by_object = build_suite(objects=["bottle_550ml"])
    assert by_object and all(t.object == "bottle_550ml" for t in by_object)
    assert {t.name for t in by_object} == {p.id for p in postures() if p.object == "bottle_550ml"}
    cross = build_suite(objects=["bottle_550ml", "mug"], postures=["schlesinger/cylindrical",
                                                                  "schlesinger/hook"])
    assert {(t.object, t.name) for t in cross} == {
        (o, p) for o in ("bottle_550ml", "mug")
        for p in ("schlesinger/cylindrical", "schlesinger/hook")}
    with_kinds = build_suite(postures=["schlesinger/cylindrical"], kinds=["grasp", "kapandji"])
    assert [t.kind for t in with_kinds] == ["grasp"] + ["kapandji"] * 10
    assert {t.kind for t in build_suite(kinds=["gesture"])} == {"gesture"}


def test_the_quick_suite():
    quick = build_suite(quick=True)
    kinds = [t.kind for t in quick]
    assert kinds.count("grasp") == 1 and kinds.count("kapandji") == 10
    assert 1 <= kinds.count("gesture") <= 5
    assert quick[0].id == "grasp/sphere_40mm/schlesinger/three-finger-pinch/seed0"
    assert build_suite(quick=True, seeds=(3,))[0].seed == 3


def test_bad_names_and_values_say_what_is_valid():
    with pytest.raises(UnknownName, match="schlesinger/cylindrical"):
        build_suite(postures=["schlesinger/cylinder"])
    with pytest.raises(UnknownName, match="bottle_550ml"):
        build_suite(objects=["bottle"])
    with pytest.raises(UnknownName, match="kapandji"):
        build_suite(kinds=["gestures"])
    with pytest.raises(InvalidInput, match="--quick"):
        build_suite(quick=True, postures=["schlesinger/cylindrical"])
    for text in ("a", "1,-2", "3-1", ""):
        with pytest.raises(InvalidInput, match="seeds"):
            parse_seeds(text)
    assert parse_seeds("0-2,5,1") == (0, 1, 2, 5)
    with pytest.raises(InvalidInput):
        Task("grasp", "schlesinger/cylindrical")  # no object, no seed
    with pytest.raises(UnknownName, match="grasp"):
        Task("dance", "x")
    with pytest.raises(UnknownName, match="process"):
        run_suite(CHEAP, "unused", executor="threads")


def test_the_cli_refuses_an_unknown_posture(tmp_path):
    result = cli.invoke(app, ["bench", "--postures", "schlesinger/nope", "--out", str(tmp_path)])
    assert isinstance(result.exception, UnknownName)
    assert "schlesinger/cylindrical" in str(result.exception)
    assert not (tmp_path / "results.json").exists()


# --- running: resumable, crashes ----------------------------------------------------------


@pytest.fixture
def counted(monkeypatch):
    """Count the tasks the serial executor really runs."""
    ran = []
    real = runner.run_task

    def run(task, **options):
        ran.append(task.id)
        return real(task, **options)

    monkeypatch.setattr(runner, "run_task", run)
    return ran


def test_a_rerun_does_only_what_is_missing(tmp_path, counted):
    first = run_suite(CHEAP, tmp_path, executor="serial")
    assert sorted(counted) == sorted(t.id for t in CHEAP)
    assert [r.id for r in first] == [t.id for t in CHEAP] and all(r.success for r in first)
    counted.clear()
    again = run_suite(CHEAP, tmp_path, executor="serial")
    assert counted == [] and again == first  # timings included: the very same records

    path = tmp_path / "results.json"
    document = json.loads(path.read_text())
    document["records"] = [r for r in document["records"] if r["id"] != "kapandji/2"]
    path.write_text(json.dumps(document))
    third = run_suite(CHEAP, tmp_path, executor="serial")
    assert counted == ["kapandji/2"]
    assert [r.outcome() for r in third] == [r.outcome() for r in first]
    assert third[0] == first[0] and third[1].timings != first[1].timings  # only it re-ran


def test_the_results_file_names_the_package_version(tmp_path):
    import cyjplan

    results = Results(tmp_path / "results.json")
    results.save()
    assert json.loads(results.path.read_text())["cyjplan"] == cyjplan.__version__


def test_a_crashing_task_is_recorded_with_its_traceback_and_the_run_goes_on(tmp_path,
                                                                              monkeypatch):
    real = pipeline.PIPELINES["kapandji"]

    def broken(hand, task, run):
        if task.name == "1":
            with run.step("ik"):
                return {}["no such key"]  # a bug
        if task.name == "2":
            raise NoSolutionFound("an expected failure")
        return real(hand, task, run)

    monkeypatch.setitem(pipeline.PIPELINES, "kapandji", broken)
    records = run_suite(CHEAP, tmp_path, executor="serial")
    crash, failure, fine = records
    assert crash.crashed and not crash.success and crash.stage == "ik"
    assert crash.failure.startswith("crashed: KeyError")
    assert "Traceback" in crash.traceback and "in broken" in crash.traceback
    assert "KeyError: 'no such key'" in crash.traceback
    assert not failure.crashed and failure.traceback is None and failure.stage == "setup"
    assert failure.failure == "NoSolutionFound: an expected failure"
    assert fine.success
    stored = Results(tmp_path / "results.json")
    assert len(stored) == 3 and stored[crash.id].traceback == crash.traceback
    # a rerun keeps the crash; --retry-crashed runs it again (here, fixed)
    monkeypatch.setitem(pipeline.PIPELINES, "kapandji", real)
    assert run_suite(CHEAP, tmp_path, executor="serial")[0].crashed
    retried = run_suite(CHEAP, tmp_path, executor="serial", retry_crashed=True)
    assert retried[0].success and retried[1] == failure
    assert "## Crashes" in markdown(records) and "no such key" in markdown(records)


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_worker_that_dies_is_a_crash_of_its_task_only(tmp_path, monkeypatch, jobs):
    real = pipeline.PIPELINES["kapandji"]

    def dies(hand, task, run):
        if task.name == "2":
            time.sleep(0.3)  # with 2 jobs, position 3 is still running in the other worker
            os._exit(3)  # as a segfault would: no exception, no traceback
        return real(hand, task, run)

    monkeypatch.setitem(pipeline.PIPELINES, "kapandji", dies)
    tasks = [Task("kapandji", "3"), Task("kapandji", "2"), Task("gesture", "00000")]
    records = run_suite(tasks, tmp_path, executor="process", jobs=jobs, mp_context="fork")
    assert [r.success for r in records] == [True, False, True]
    assert records[1].crashed and "worker process died" in records[1].failure
    assert records[1].stage == "worker"
    assert records[0].kapandji["pad_distance"] <= 2e-3 and not records[0].crashed
    assert not (tmp_path / ".running").exists()  # no marker left


def test_the_ray_executor_without_ray_says_how_to_install_it(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(MissingExtra, match=r'pip install "cyjplan\[ray\]"'):
        run_suite(CHEAP, tmp_path, executor="ray")
    with pytest.raises(InvalidInput, match="--executor ray"):
        run_suite(CHEAP, tmp_path, address="auto")


def test_records_round_trip_and_a_foreign_file_is_refused(tmp_path):
    record = pipeline.run_task(Task("gesture", "00000"))
    assert record.success and record.schedule["violations"] == []
    assert record.makespan_ratio == pytest.approx(1.0)
    assert Record.from_dict(json.loads(json.dumps(record.as_dict()))) == record
    with pytest.raises(InvalidInput, match="unknown fields"):
        Record.from_dict({**record.as_dict(), "colour": "red"})
    (tmp_path / "results.json").write_text('{"rows": []}')
    with pytest.raises(InvalidInput, match="not a cyjplan bench results file"):
        run_suite(CHEAP, tmp_path, executor="serial")


# --- the summary --------------------------------------------------------------------------


def _record(task: Task, success: bool, stage: str = "done") -> Record:
    return Record(id=task.id, kind=task.kind, name=task.name, object=task.object,
                  seed=task.seed, success=success, stage=stage,
                  failure="" if success else f"failed at {stage}", timings={"total": 1.0})


def test_the_summary_puts_the_paper_table_next_to_ours(hand, tmp_path):
    schlesinger = [p for p in postures() if p.family == "schlesinger"]
    records = []
    for k, posture in enumerate(schlesinger):  # every posture; #1 fails at both seeds
        for seed in (0, 1):
            ok = k != 1 and not (k == 0 and seed == 0)
            records.append(_record(Task("grasp", posture.id, posture.object, seed), ok,
                                   "done" if ok else "motion"))
    cutkosky = [p for p in postures() if p.family == "cutkosky"][:3]
    records += [_record(Task("grasp", p.id, p.object, 0), k < 2) for k, p in
                enumerate(cutkosky)]
    # a posture on another object does not count for the paper's table
    records.append(_record(Task("grasp", cutkosky[2].id, "bottle_550ml", 0), True))
    records += [_record(Task("gesture", name), name != "11111") for name in COMBINATIONS]
    records += [_record(Task("kapandji", str(p)), True) for p in range(1, 11)]

    rows = {row.what: row for row in comparison(records, hand)}
    assert (rows["Kapandji test"].paper, rows["Kapandji test"].ours) == ("10/10", "10/10")
    gestures = rows["gestures (flexed/extended combinations)"]
    assert (gestures.paper, gestures.ours) == ("32/32", "31/32")
    assert (rows["Schlesinger grasps"].paper, rows["Schlesinger grasps"].ours) == ("5/6", "5/6")
    assert "9/12 (posture, seed) runs succeeded" in rows["Schlesinger grasps"].how
    assert rows["Cutkosky grasps"].paper == "9/16"
    assert rows["Cutkosky grasps"].ours == "2/3 run (of 16)"
    load = rows["single-finger load"]
    assert load.paper == "1.2 kgf"
    assert load.ours == f"{single_finger_load(hand) / 9.80665:.2f} kgf" == "1.50 kgf"

    written = write_summary(records, tmp_path, hand, wall_time=12.5)
    text = (tmp_path / "summary.md").read_text()
    assert written[0] == tmp_path / "summary.md"
    assert "| Schlesinger grasps | 5/6 | 5/6 |" in text
    assert "| Cutkosky grasps | 9/16 | 2/3 run (of 16) |" in text
    assert "| Kapandji test | 10/10 | 10/10 |" in text
    assert "| single-finger load | 1.2 kgf | 1.50 kgf |" in text
    assert "wall time 12.5 s" in text
    assert f"`{records[0].id}` (motion): failed at motion" in text
    assert written[1] == tmp_path / "summary.json"
    assert json.loads(written[1].read_text())["tasks"] == sum(r.kind == "grasp" for r in records)
    for png in written[2:]:
        assert png.suffix == ".png" and f"]({png.name})" in text
        assert Image.open(png).size[0] > 500


# --- the quick suite, end to end: process and Ray give the same records -------------------


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench-quick")
    result = cli.invoke(app, ["bench", "--quick", "--out", str(out), "--jobs", "2"])
    assert result.exit_code == 0, result.output
    return out, result.output


@pytest.mark.slow
def test_the_quick_run_writes_complete_records(quick_run):
    out, output = quick_run
    suite = build_suite(quick=True)
    records = {r.id: r for r in Results(out / "results.json")}
    assert set(records) == {t.id for t in suite}
    for record in records.values():
        assert record.crashed is False and record.traceback is None
        assert record.timings["total"] > 0.0
        assert record.success == (record.stage == "done") == (record.failure == "")
    for task in suite:
        record = records[task.id]
        assert (record.kind, record.name, record.object, record.seed) == (
            task.kind, task.name, task.object, task.seed)
        if task.kind == "gesture":
            assert record.success, record.failure
            assert record.schedule["executed_passed"] and record.makespan_ratio >= 0.99
        if task.kind == "kapandji":
            assert record.success and record.kapandji["pad_distance"] <= 2e-3
    grasp = records[suite[0].id]
    assert grasp.stage != "grasp", grasp.failure  # the bottle's grasp plans
    assert grasp.force_closure and 0.0 < grasp.quality and grasp.penetration <= 1e-3
    assert grasp.max_object_mass >= catalog_entry(grasp.object).mass  # it holds its object
    if grasp.stage in ("sim", "done"):
        # below 1 where a pre-shape goes on through the approach (schedule.records.Makespan)
        assert math.isfinite(grasp.makespan_ratio) and grasp.makespan_ratio > 0.0
        assert grasp.schedule["violations"] == []
        assert len(grasp.sim["directions"]) == (6 if grasp.sim["lifted"] else 0)
        assert "sim" in grasp.timings
        assert grasp.sim["success"] == grasp.success
    summary = (out / "summary.md").read_text()
    assert "| Kapandji test | 10/10 | 10/10 |" in summary
    assert (out / "timings.png").exists() and (out / "success_per_posture.png").exists()
    assert "14 tasks" in output and "Kapandji test" in output


@pytest.mark.slow
def test_ray_gives_the_same_records_as_the_process_executor(quick_run, tmp_path):
    pytest.importorskip("ray")
    out, _ = quick_run
    by_process = {r.id: r.outcome() for r in Results(out / "results.json")}
    records = run_suite(build_suite(quick=True), tmp_path, executor="ray", jobs=2)
    assert {r.id: r.outcome() for r in records} == by_process


@pytest.mark.slow
def test_reused_workers_give_the_records_fresh_ones_give(tmp_path):
    fresh = run_suite(CHEAP, tmp_path / "fresh", executor="process", jobs=1)
    reused = run_suite(CHEAP, tmp_path / "reused", executor="process", jobs=1,
                       reuse_workers=True)
    assert [r.outcome() for r in reused] == [r.outcome() for r in fresh]
    assert all(r.success for r in reused)


@pytest.mark.slow
def test_forkserver_workers_give_the_records_spawned_ones_give(tmp_path):
    # the default start: each task a fork of a server that imported everything and loaded
    # the hand once (cyjplan.bench.warm), still one task per worker
    warm = run_suite(CHEAP, tmp_path / "warm", executor="process", jobs=1)
    spawned = run_suite(CHEAP, tmp_path / "spawned", executor="process", jobs=1,
                        mp_context="spawn")
    assert [r.as_dict() | {"timings": None} for r in warm] == [
        r.as_dict() | {"timings": None} for r in spawned]
    assert all(r.success for r in warm)
