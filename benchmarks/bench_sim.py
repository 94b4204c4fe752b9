"""MuJoCo validation of the 22 posture grasps: success, real-time factor, wall time.

Two stages, each over a process pool of ``--jobs`` workers (2 cores on the project machine):

1. **plan**: grasp (:func:`cyjplan.plan_grasp`), motion (:func:`cyjplan.plan_motion`) and
   schedule (:func:`cyjplan.compile_schedule`) per posture on its canonical object; the
   schedules are saved under ``--cache`` (a later run with the same cache skips this stage;
   default: ``cyjplan/bench-sim`` in the user's cache folder, ``$XDG_CACHE_HOME`` or
   ``~/.cache``, never a fixed name in the shared temporary folder: another user could plant
   schedules there);
2. **validate**: :func:`cyjplan.sim.validate` on every schedule: the figure the issue asks
   for is this stage's wall time for all 22, and each run's real-time factor (simulated time
   over that run's wall time, scene building included).

Prints one row per grasp (outcome and cause, simulated time, wall time, real-time factor),
then the median and p95 of the per-run validation time and real-time factor (p95: the slowest
5 %), the overall real-time factor (all simulated time over all validation wall time), the
same over the process's CPU time (the figure that holds on a loaded machine) and both stages'
wall times.

``--baseline DIR`` also validates every schedule with the cyjplan source tree in ``DIR``
(another revision: ``git archive REV | tar -x -C DIR``), alternating the two trees run by
run (one worker each, so that both see the same load), and prints both rows, the same
statistics for each and the ratios: the before/after figure on a shared machine.

``--rule`` plays, instead of the compiler's schedule, the simple-rule schedule of
``tests/sim_helpers.py`` (motors at full speed to each sample, a fixed 1.2 mm squeeze
take-up, bang-bang SMA heating): a stand-in that measures the simulation where the compiler
refuses a motion, and shows what a firmer squeeze does. Its rows are not the pipeline's result.

``--quick`` plans and validates one grasp (three-finger pinch of the 40 mm sphere) in a
fresh temporary cache, removed after.

Run: ``nice python benchmarks/bench_sim.py [--jobs 2] [--cache DIR] [--quick]
[--baseline DIR] [--repeat N]``
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

_HAND = None


def _hand():
    global _HAND
    warnings.filterwarnings("ignore")
    if _HAND is None:
        import cyjplan

        _HAND = cyjplan.load_hand()
    return _HAND


def _plan(args: tuple[str, str, int, bool]) -> tuple[str, str, float]:
    """Plan one posture and save its schedule; returns (posture, error or "", seconds)."""
    posture_id, cache, seed, rule = args
    from cyjplan.exceptions import CyjplanError
    from cyjplan.motion import plan_grasp_motion
    from cyjplan.objects import load
    from cyjplan.schedule import compile_schedule
    from cyjplan.taxonomy import posture

    started = time.perf_counter()
    hand = _hand()
    try:
        template = posture(posture_id)  # an unknown id: a row, not a broken process pool
        obj = load(template.object)
        grasp, motion = plan_grasp_motion(hand, obj, template.id)
        if rule:
            document, timed = _rule_schedule(hand, motion)
            document["meta"]["trajectory"] = {
                "times": timed.times.tolist(), "q": timed.q.tolist(),
                "wrist": timed.wrist.tolist(), "phases": list(timed.phases)}
            _path(cache, posture_id).write_text(json.dumps(document))
        else:
            compile_schedule(hand, motion).save(_path(cache, posture_id))
    except CyjplanError as e:
        return posture_id, f"planning failed: {type(e).__name__}: {e}"[:160], 0.0
    info = {"max_object_mass": grasp.max_object_mass, "mass": obj.mass}
    _path(cache, posture_id).with_suffix(".grasp.json").write_text(json.dumps(info))
    return posture_id, "", time.perf_counter() - started


def _rule_schedule(hand, motion):
    import sys

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from sim_helpers import rule_schedule

    return rule_schedule(hand, motion)


def _validate(args: tuple[str, str, int, bool]) -> dict:
    posture_id, cache, seed, rule = args
    from types import SimpleNamespace

    from cyjplan.schedule import Schedule
    from cyjplan.sim import validate
    from cyjplan.taxonomy import posture

    template = posture(posture_id)
    trajectory = None
    if rule:
        schedule = json.loads(_path(cache, posture_id).read_text())
        saved = schedule["meta"].pop("trajectory")
        trajectory = SimpleNamespace(**{k: np.array(v) if k != "phases" else tuple(v)
                                        for k, v in saved.items()})
    else:
        schedule = Schedule.load(_path(cache, posture_id))
    hand = _hand()
    cpu = time.process_time()
    report = validate(hand, template.object, schedule, trajectory, posture=template,
                      seed=seed)
    cpu = time.process_time() - cpu
    return {
        "posture": posture_id, "object": template.object, "success": report.success,
        "failure": report.failure, "simulated": report.simulated_time,
        "wall": report.wall_time, "rtf": report.real_time_factor, "cpu": cpu,
        "penetration": report.max_penetration, "burned": report.burned_motors,
        "directions": [d.passed for d in report.directions],
        "lift": report.lift_height, "grasp_error": report.grasp_error,
        "displacements": [d.displacement for d in report.directions],
    }


def _use_tree(tree: str) -> None:
    """Worker initializer: import cyjplan from the source tree ``tree`` (baseline runs)."""
    import sys

    sys.path.insert(0, tree)


def stats(rows: list[dict]) -> str:
    """Median and p95 of the validation time, the real-time factors, in one line."""
    wall = np.array([r["wall"] for r in rows])
    rtf = np.array([r["rtf"] for r in rows])
    cpu = np.array([r["cpu"] for r in rows])
    simulated = sum(r["simulated"] for r in rows)
    return (f"validation time median {np.median(wall):.2f} s, p95 {np.percentile(wall, 95):.2f}"
            f" s; real-time factor median {np.median(rtf):.1f}, p95 (slowest 5 %) "
            f"{np.percentile(rtf, 5):.1f}, overall {simulated / wall.sum():.1f}; CPU time "
            f"median {np.median(cpu):.2f} s, simulated over CPU time {simulated / cpu.sum():.1f}")


QUICK_POSTURE = "schlesinger/three-finger-pinch"


def default_cache() -> Path:
    """This user's cache folder for the planned schedules."""
    root = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(root) / "cyjplan" / "bench-sim"


def _path(cache: str, posture_id: str) -> Path:
    return Path(cache) / (posture_id.replace("/", "__") + ".json")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--cache", default=None, help="Folder of the planned schedules "
                        "(default: cyjplan/bench-sim in the user's cache folder).")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--posture", action="append", help="Only these postures.")
    parser.add_argument("--json", help="Write the rows as JSON.")
    parser.add_argument("--rule", action="store_true",
                        help="Play the simple-rule schedule instead of the compiler's.")
    parser.add_argument("--baseline", help="Also validate with the cyjplan source tree in "
                        "this folder, alternating run by run, and print the ratios.")
    parser.add_argument("--repeat", type=int, default=1, help="Validate each schedule this "
                        "many times (more samples for the timing statistics).")
    parser.add_argument("--quick", action="store_true",
                        help=f"Only {QUICK_POSTURE}, one process, a fresh temporary cache.")
    args = parser.parse_args()
    if not args.quick:
        run(args)
        return
    args.posture, args.jobs = [QUICK_POSTURE], 1
    args.cache = tempfile.mkdtemp(prefix="cyjplan-bench-sim-")
    try:
        run(args)
    finally:
        shutil.rmtree(args.cache, ignore_errors=True)
        shutil.rmtree(args.cache + "-rule", ignore_errors=True)


def run(args: argparse.Namespace) -> None:
    """Plan (what the cache lacks), validate, print the rows."""
    from cyjplan.taxonomy import postures

    ids = args.posture or [p.id for p in postures()]
    args.cache = str(args.cache or default_cache())
    Path(args.cache).mkdir(parents=True, exist_ok=True)
    if args.rule:
        args.cache += "-rule"
    Path(args.cache).mkdir(parents=True, exist_ok=True)
    todo = [(i, args.cache, args.seed, args.rule) for i in ids
            if not _path(args.cache, i).exists()]
    started = time.perf_counter()
    failed: dict[str, str] = {}
    if todo:
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            for posture_id, error, _ in pool.map(_plan, todo):
                if error:
                    failed[posture_id] = error
    plan_wall = time.perf_counter() - started
    ready = [(i, args.cache, args.seed, args.rule) for i in ids if i not in failed]
    if args.baseline:
        _compare(args, ready)
        return
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        rows = list(pool.map(_validate, ready * args.repeat))
    wall = time.perf_counter() - started
    _print_rows(ids, failed, rows[:len(ready)], args)
    print(stats(rows))
    print(f"wall time, {args.jobs} processes: validation of {len(rows)} grasps {wall:.1f} s; "
          f"planning {plan_wall:.1f} s ({len(todo)} planned, the rest cached)")
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "failed": failed,
                                               "wall": wall, "plan_wall": plan_wall}, indent=2))


def _compare(args: argparse.Namespace, ready: list) -> None:
    """Each schedule validated by this tree and the baseline's, alternating; both rows."""
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    current: list[dict] = []
    baseline: list[dict] = []
    with ProcessPoolExecutor(1, mp_context=context) as mine, \
            ProcessPoolExecutor(1, mp_context=context, initializer=_use_tree,
                                initargs=(str(Path(args.baseline).resolve()),)) as theirs:
        for k, task in enumerate(ready * args.repeat):
            order = [(mine, current), (theirs, baseline)]
            for pool, rows in (order if k % 2 == 0 else order[::-1]):
                rows.append(pool.submit(_validate, task).result())
    print(f"{'posture':34s} {'':9s} {'result':8s} {'sim [s]':>7s} {'wall [s]':>8s} "
          f"{'RTF':>5s}  cause")
    for a, b in zip(current, baseline, strict=True):
        for label, r in (("this", a), ("baseline", b)):
            moved = " ".join(f"{1e3 * d:.1f}" for d in r["displacements"])
            print(f"{r['posture']:34s} {label:9s} {'ok' if r['success'] else 'FAIL':8s} "
                  f"{r['simulated']:7.1f} {r['wall']:8.2f} {r['rtf']:5.1f}  {r['failure']} "
                  f"(lift {1e3 * r['lift']:.1f} mm, test moves [mm] {moved})")
    print(f"this tree: {stats(current)}")
    print(f"baseline:  {stats(baseline)}")
    ratio = sum(r["wall"] for r in baseline) / sum(r["wall"] for r in current)
    cpu_ratio = sum(r["cpu"] for r in baseline) / sum(r["cpu"] for r in current)
    same = sum(a["success"] == b["success"] and a["failure"] == b["failure"]
               for a, b in zip(current, baseline, strict=True))
    print(f"validation time, baseline over this tree: wall {ratio:.2f}x, CPU {cpu_ratio:.2f}x; "
          f"same verdict and cause in {same}/{len(current)} runs")
    if args.json:
        Path(args.json).write_text(json.dumps({"this": current, "baseline": baseline},
                                              indent=2))


def _print_rows(ids: list[str], failed: dict[str, str], rows: list[dict],
                args: argparse.Namespace) -> None:
    print(f"{'posture':34s} {'object':14s} {'result':8s} {'sim [s]':>7s} {'wall [s]':>8s} "
          f"{'RTF':>5s}  cause")
    by_id = {r["posture"]: r for r in rows}
    for posture_id in ids:
        if posture_id in failed:
            print(f"{posture_id:34s} {'':14s} {'no plan':8s} {'':>7s} {'':>8s} {'':>5s}  "
                  f"{failed[posture_id]}")
            continue
        r = by_id[posture_id]
        print(f"{posture_id:34s} {r['object']:14s} {'ok' if r['success'] else 'FAIL':8s} "
              f"{r['simulated']:7.1f} {r['wall']:8.2f} {r['rtf']:5.1f}  {r['failure']}")
    success = sum(r["success"] for r in rows)
    kind = "simple-rule schedules (not the pipeline)" if args.rule else "compiled schedules"
    print(f"\nsuccess {success}/{len(ids)} ({kind})")


if __name__ == "__main__":
    main()
