"""End-to-end grasp tasks of this version against a git revision, in one run, alternating.

Each task is one ``cyjplan bench`` grasp task (``cyjplan.bench.pipeline.run_task``: grasp ->
motion -> schedule -> MuJoCo, the canonical object of each posture, seed 0 unless
``--seeds``). The revision's virtualenv is built once (``bench_grasp_baseline.baseline_python``:
a clone checked out at REV, ``venv --system-site-packages``, ``pip install --no-deps -e``); one
worker process per version loads the hand once and runs the tasks it is sent; the two get the
same tasks in turn, alternating which goes first, so that both see the same machine load.

Prints per version the median and p95 of the task time, the successes, and per stage (grasp,
motion, schedule, sim) the median and the sum over the tasks; then the ratios and the tasks
whose outcome differs. ``--json FILE`` keeps every record. Run:
``python benchmarks/bench_e2e_baseline.py --baseline a9664fd [--postures ID ...]
[--seeds 1] [--quick]``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_grasp_baseline import (  # noqa: E402
    alternate,
    arguments_or_serve,
    start_workers,
    version_arguments,
)

STAGES = ("grasp", "motion", "schedule", "sim")


def _worker() -> None:
    """Answer one JSON task (``{"id": ...}``) per stdin line with one JSON result line."""
    import warnings

    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.bench.pipeline import run_task
    from cyjplan.bench.suite import build_suite

    tasks = {t.id: t for t in build_suite(kinds=["grasp"], seeds=[0, 1, 2])}
    hand = cyjplan.load_hand()
    print(json.dumps({"ready": cyjplan.__file__}), flush=True)
    for line in sys.stdin:
        task = tasks[json.loads(line)["id"]]
        started = time.perf_counter()
        record = run_task(task, hand)
        print(json.dumps({"seconds": time.perf_counter() - started, "success": record.success,
                          "stage": record.stage, "failure": record.failure[:160],
                          "timings": record.timings}), flush=True)


def task_ids(postures: list[str] | None, seeds: int) -> list[str]:
    """The grasp tasks' ids of this version's suite (the canonical object of each posture)."""
    from cyjplan.bench.suite import build_suite

    tasks = build_suite(kinds=["grasp"], postures=postures or None, seeds=list(range(seeds)))
    return [t.id for t in tasks]


def _row(name: str, results: list[dict]) -> str:
    t = np.array([r["seconds"] for r in results])
    cells = [f"{name:10s}", f"{np.median(t):8.2f}", f"{np.percentile(t, 95):8.2f}",
             f"{sum(r['success'] for r in results):4d}/{len(results):<3d}", f"{t.sum():8.1f}"]
    for stage in STAGES:
        s = np.array([r["timings"].get(stage, 0.0) for r in results])
        cells.append(f"{np.median(s):7.2f} {s.sum():7.1f}")
    return " ".join(cells)


def report(baseline: str, base: list[dict], this: list[dict]) -> None:
    """Print the table, the ratios and the tasks whose outcome differs."""
    header = [f"{'version':10s}", f"{'median':>8s}", f"{'p95':>8s}", f"{'ok':>8s}",
              f"{'sum [s]':>8s}"] + [f"{s + ' med/sum':>15s}" for s in STAGES]
    print(" ".join(header))
    print(_row(baseline, base))
    print(_row("this", this))
    t0 = np.array([r["seconds"] for r in base])
    t1 = np.array([r["seconds"] for r in this])
    print(f"this / {baseline}: median task {np.median(t0) / np.median(t1):.2f}x faster, p95 "
          f"{np.percentile(t0, 95) / np.percentile(t1, 95):.2f}x, sum {t0.sum() / t1.sum():.2f}x")
    for stage in STAGES:
        s0 = sum(r["timings"].get(stage, 0.0) for r in base)
        s1 = sum(r["timings"].get(stage, 0.0) for r in this)
        ratio = s0 / s1 if s1 else float("nan")
        print(f"  {stage:8s} sum {s0:7.1f} s -> {s1:7.1f} s ({ratio:.2f}x)")
    for a, b in zip(base, this, strict=True):
        if a["success"] != b["success"]:
            print(f"  outcome differs: {a['id']}: {baseline} {a['stage']} {a['failure']!r}, "
                  f"this {b['stage']} {b['failure']!r}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="a9664fd", help="git revision to compare with")
    parser.add_argument("--postures", nargs="*", default=None, help="default: all 22")
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--json", type=Path, default=None, help="write every record here")
    version_arguments(parser, "one task")
    args = arguments_or_serve(parser, _worker, {"postures": ["cutkosky/14-tripod"], "seeds": 1})
    if args is None:
        return
    ids = task_ids(args.postures, args.seeds)
    base, this = start_workers(args.baseline, args.home, Path(__file__))
    load = os.getloadavg()

    def show(i: int, task: dict) -> None:
        cells = [f"{w.results[-1]['seconds']:6.1f} s "
                 f"{'ok' if w.results[-1]['success'] else 'FAIL at ' + w.results[-1]['stage']:14s}"
                 for w in (base, this)]
        print(f"[{i + 1}/{len(ids)}] {task['id']:56s} {cells[0]} -> {cells[1]}", flush=True)

    alternate(base, this, [{"id": task} for task in ids], show)
    print(f"load average {load[0]:.2f} at the start, {os.getloadavg()[0]:.2f} at the end "
          f"({os.cpu_count()} cores)")
    report(args.baseline, base.results, this.results)
    if args.json:
        args.json.write_text(json.dumps({"baseline": args.baseline, "load": load,
                                         "base": base.results, "this": this.results}, indent=1))


if __name__ == "__main__":
    main()
