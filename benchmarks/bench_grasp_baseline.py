"""Grasp synthesis of this version against a git revision, in one run, alternating.

Builds a virtualenv of ``--baseline REV`` once (a local clone checked out at REV,
``python -m venv --system-site-packages``, ``pip install --no-deps -e``), starts one worker
process per version (the hand loaded once each) and sends them the same tasks in turn,
alternating which goes first, so that both see the same machine load. Tasks: for each
posture (its canonical object) and seed, ``plan_grasp(hand, obj, posture, seed=s,
raise_on_failure=False)``; a grasp is verified when ``problems`` is empty (force closure or
load resistance, tendon feasibility, no collision). With ``--batch N`` this version also runs
``plan_grasps(..., n=N, seed=s)`` per task and counts its distinct verified grasps; with
``--batch-baseline`` the baseline too (a revision that has ``plan_grasps``), alternating.

Prints per version the median and p95 time per call, verified grasps per second, and the
ratios. Run: ``python benchmarks/bench_grasp_baseline.py --baseline a9664fd
[--postures ID ...] [--seeds 2] [--batch 16] [--quick]``
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_POSTURES = ("cutkosky/1-large-diameter", "schlesinger/three-finger-pinch",
                    "cutkosky/16-lateral-pinch", "schlesinger/hook",
                    "schlesinger/cylindrical", "cutkosky/14-tripod")


def _worker() -> None:
    """Answer one JSON task per stdin line with one JSON result line."""
    import warnings

    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.grasp import planner
    from cyjplan.taxonomy import posture

    hand = cyjplan.load_hand()
    print(json.dumps({"ready": cyjplan.__file__}), flush=True)
    for line in sys.stdin:
        task = json.loads(line)
        template = posture(task["posture"])
        started = time.perf_counter()
        if task.get("batch"):
            try:
                found = len(planner.plan_grasps(hand, template.object, template,
                                                n=task["batch"], seed=task["seed"]))
            except cyjplan.GraspNotFound:
                found = 0
        else:
            grasp = planner.plan_grasp(hand, template.object, template, seed=task["seed"],
                                       raise_on_failure=False)
            found = int(not planner.problems(grasp, template))
        print(json.dumps({"seconds": time.perf_counter() - started, "verified": found}),
              flush=True)


def baseline_python(rev: str, home: Path) -> tuple[Path, Path]:
    """The interpreter and source tree of a virtualenv of ``rev`` (built once under home)."""
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", rev],
                            check=True, capture_output=True, text=True).stdout.strip()
    tree, env = home / f"src-{commit}", home / f"venv-{commit}"
    if not tree.exists():
        subprocess.run(["git", "clone", "-q", "--no-checkout", str(ROOT), str(tree)], check=True)
        subprocess.run(["git", "-C", str(tree), "checkout", "-q", commit], check=True)
    python = env / "bin" / "python"
    if not python.exists():
        subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(env)],
                       check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", "-e",
                        str(tree)], check=True)
    return python, tree


class Worker:
    """A worker process of one version: ``script --worker`` run in the version's tree."""

    def __init__(self, name: str, python: Path, tree: Path, script: Path | None = None):
        env = {**os.environ, "PYTHONPATH": str(tree), "MUJOCO_GL": "egl"}
        self.name = name
        self.process = subprocess.Popen(
            [str(python), str((script or Path(__file__)).resolve()), "--worker"],
            cwd=str(tree), env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        ready = json.loads(self._line())
        if not str(Path(ready["ready"]).resolve()).startswith(str(tree.resolve())):
            raise RuntimeError(f"{name} imported {ready['ready']}, not {tree}")
        self.results: list[dict] = []

    def _line(self) -> str:
        assert self.process.stdout is not None
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"worker {self.name} stopped")
        return line

    def run(self, task: dict) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write(json.dumps(task) + "\n")
        self.process.stdin.flush()
        self.results.append({**task, **json.loads(self._line())})

    def close(self) -> None:
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait(timeout=60)


def start_workers(baseline: str, home: Path, script: Path | None = None) -> tuple[Worker, Worker]:
    """A worker of the revision ``baseline`` (its virtualenv under ``home``) and one of this
    version, both running ``script --worker`` (default: this file)."""
    python, tree = baseline_python(baseline, home)
    return (Worker(baseline, python, tree, script),
            Worker("this", Path(sys.executable), ROOT, script))


def alternate(base: Worker, this: Worker, tasks: list[dict],
              after: Callable[[int, dict], None] | None = None) -> None:
    """Send every task to both workers, alternating which goes first, then close them.

    ``after(i, task)`` is called once both have answered task ``i`` (their last results).
    """
    for i, task in enumerate(tasks):
        for worker in (base, this) if i % 2 == 0 else (this, base):
            worker.run(task)
        if after is not None:
            after(i, task)
    for worker in (base, this):
        worker.close()


def _summary(results: list[dict]) -> tuple[float, float, float, int, float]:
    t = np.array([r["seconds"] for r in results])
    verified = int(sum(r["verified"] for r in results))
    return float(np.median(t)), float(np.percentile(t, 95)), verified / t.sum(), verified, t.sum()


def version_arguments(parser: argparse.ArgumentParser, quick: str) -> None:
    """The options every baseline benchmark has: ``--home``, ``--quick`` (what it runs), and
    the workers' ``--worker``."""
    parser.add_argument("--home", type=Path, default=Path("/tmp/cyjplan-baseline"),
                        help="where the revision's clone and virtualenv are built")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--quick", action="store_true",
                        help=f"{quick} (checks the two-venv run end to end)")


def arguments_or_serve(parser: argparse.ArgumentParser, worker: Callable[[], None],
                       quick: dict) -> argparse.Namespace | None:
    """The parsed arguments (with ``--quick``, those of ``quick`` instead), or None once
    ``worker`` has served (run with ``--worker``)."""
    args = parser.parse_args()
    if args.worker:
        worker()
        return None
    if args.quick:
        vars(args).update(quick)
    return args


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="a9664fd", help="git revision to compare with")
    parser.add_argument("--postures", nargs="*", default=list(DEFAULT_POSTURES))
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--batch", type=int, default=0,
                        help="also time plan_grasps(n=BATCH) on this version")
    parser.add_argument("--batch-baseline", action="store_true",
                        help="time plan_grasps(n=BATCH) on the baseline too (it must have it)")
    version_arguments(parser, "one posture, one seed")
    args = arguments_or_serve(parser, _worker,
                              {"postures": ["schlesinger/three-finger-pinch"], "seeds": 1})
    if args is None:
        return
    base, this = start_workers(args.baseline, args.home)
    load = os.getloadavg()[0]
    for i, (p, seed) in enumerate((p, s) for p in args.postures for s in range(args.seeds)):
        order = (base, this) if i % 2 == 0 else (this, base)
        for worker in order:
            worker.run({"posture": p, "seed": seed})
        if args.batch:
            for worker in order if args.batch_baseline else (this,):
                worker.run({"posture": p, "seed": seed, "batch": args.batch})
    for worker in (base, this):
        worker.close()
    single = [r for r in this.results if not r.get("batch")]
    batch = [r for r in this.results if r.get("batch")]
    base_single = [r for r in base.results if not r.get("batch")]
    base_batch = [r for r in base.results if r.get("batch")]
    rows = [(args.baseline, base_single), ("this: plan_grasp", single)]
    if batch:
        rows.append((f"this: plan_grasps(n={args.batch})", batch))
    print(f"load average {load:.2f} at the start, {os.getloadavg()[0]:.2f} at the end "
          f"({os.cpu_count()} cores)")
    print(f"{'version':28s} {'median [s]':>10s} {'p95 [s]':>8s} {'verified':>8s} "
          f"{'time [s]':>8s} {'verified/s':>10s}")
    if base_batch:
        rows.append((f"{args.baseline}: plan_grasps(n={args.batch})", base_batch))
    for name, results in rows:
        median, p95, rate, verified, total = _summary(results)
        print(f"{name:28s} {median:10.3f} {p95:8.3f} {verified:8d} {total:8.1f} {rate:10.3f}")
    pairs = [(name, results, base_single) for name, results in rows[1:3]]
    if base_batch:
        pairs.append((rows[2][0], batch, base_batch))
    for name, results, against in pairs:
        reference = _summary(against)
        median, p95, rate, _, _ = _summary(results)
        label = args.baseline + (" plan_grasps" if against is base_batch else "")
        print(f"{name} / {label}: median {reference[0] / median:.2f}x faster, p95 "
              f"{reference[1] / p95:.2f}x, verified grasps/s {rate / reference[2]:.2f}x")


if __name__ == "__main__":
    main()
