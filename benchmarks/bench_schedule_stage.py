"""The bench's schedule stage of this version against a git revision, alternating, same inputs.

The stage is what ``cyjplan bench`` runs on a grasp's motion (``cyjplan.bench.pipeline``):
``compile_schedule``, ``reconstruct``, ``validate_schedule`` on that path and
``verify_executed``. The motions are planned once, by this version (``plan_grasp`` seed 0 and
``plan_motion`` on each posture's canonical object), and kept in ``--cache``; both versions'
workers (``bench_grasp_baseline``'s virtualenv of ``--baseline REV``) get the same motions in
turn, alternating which goes first. Each worker answers with its time and a digest of its
results (events, violations, executed path, verification); equal digests mean bit-identical
results.

Prints per task both times and whether the results are identical, then the median, p95 and
sum per version and the ratios. Run: ``python benchmarks/bench_schedule_stage.py --baseline
b46ef85 [--postures ID ...] [--gestures N] [--quick]``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pickle
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_grasp_baseline as versions  # noqa: E402


def _digest(schedule, violations, path, report) -> str:
    """A hash of everything the stage decides (bit for bit)."""
    parts = [schedule.to_json(), repr([tuple(v) for v in violations]), repr(path.pairs),
             repr(report)]
    arrays = [getattr(path, name) for name in ("times", "q", "motor_position", "tensions",
                                               "sma_temperature", "checked", "distances")]
    digest = hashlib.sha256("\n".join(parts).encode())
    for array in arrays:
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()[:16]


def _worker() -> None:
    """Answer one JSON task (``{"key", "cache"}``) per stdin line with one JSON result line."""
    import warnings

    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.schedule import compile_schedule, reconstruct, validate_schedule, verify_executed

    hand = cyjplan.load_hand()
    print(json.dumps({"ready": cyjplan.__file__}), flush=True)
    plans: dict = {}
    for line in sys.stdin:
        task = json.loads(line)
        if task["cache"] not in plans:
            plans[task["cache"]] = _read_plans(Path(task["cache"]))
        trajectory = plans[task["cache"]][task["key"]]
        started = time.perf_counter()
        schedule = compile_schedule(hand, trajectory)
        path = reconstruct(hand, schedule)
        violations = validate_schedule(hand, schedule, executed=path)
        report = verify_executed(hand, schedule, executed=path)
        seconds = time.perf_counter() - started
        print(json.dumps({"seconds": seconds, "events": len(schedule.events),
                          "violations": sorted({v.rule for v in violations}),
                          "digest": _digest(schedule, violations, path, str(report))}),
              flush=True)


def _read_plans(cache: Path) -> dict:
    """The plans of the cache file, as :class:`~cyjplan.motion.Plan` objects."""
    from cyjplan.motion.phase import PhaseLabel
    from cyjplan.motion.plan import Plan

    rows = pickle.loads(cache.read_bytes())
    return {key: Plan(t, q, tuple(PhaseLabel.parse(p) for p in phases), wrist, names, text)
            for key, (t, q, phases, wrist, names, text) in rows.items()}


def plan_motions(cache: Path, postures: list[str] | None, gestures: int) -> list[str]:
    """Plan (once) the grasp motions and gesture trajectories into ``cache``; their keys."""
    import warnings

    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.bench.pipeline import load_object
    from cyjplan.bench.suite import build_suite
    from cyjplan.gestures import GESTURE_NAMES
    from cyjplan.motion import gesture_trajectory, plan_motion
    from cyjplan.motion.plan import Plan
    from cyjplan.taxonomy import posture

    rows = pickle.loads(cache.read_bytes()) if cache.exists() else {}
    hand = cyjplan.load_hand()
    wanted = [t for t in build_suite(kinds=["grasp"], postures=postures or None, seeds=[0])]
    plans: dict = {}
    for task in wanted:
        if task.id in rows:
            continue
        try:
            obj = load_object(task)
            grasp = cyjplan.plan_grasp(hand, obj, posture(task.name), seed=0)
            plans[task.id] = Plan.from_samples(plan_motion(hand, obj, grasp))
        except cyjplan.CyjplanError as error:
            print(f"skipped {task.id}: {type(error).__name__}: {error}")
    names = list(GESTURE_NAMES)[::max(1, len(GESTURE_NAMES) // max(gestures, 1))][:gestures]
    for name in names:
        if f"gesture/{name}" not in rows:
            plans[f"gesture/{name}"] = gesture_trajectory(hand, name)
    for key, p in plans.items():
        rows[key] = (np.asarray(p.times), np.asarray(p.q), [str(x) for x in p.phases],
                     None if p.wrist is None else np.asarray(p.wrist), tuple(p.q_names),
                     p.description)
    cache.write_bytes(pickle.dumps(rows))
    return [t.id for t in wanted if t.id in rows] + [f"gesture/{n}" for n in names]


def _summary(results: list[dict]) -> tuple[float, float, float]:
    t = np.array([r["seconds"] for r in results])
    return float(np.median(t)), float(np.percentile(t, 95)), float(t.sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="b46ef85", help="git revision to compare with")
    parser.add_argument("--postures", nargs="*", default=None, help="default: all 22")
    parser.add_argument("--gestures", type=int, default=0, help="also this many gestures")
    parser.add_argument("--cache", type=Path, default=Path("/tmp/cyjplan-stage-motions.pickle"))
    versions.version_arguments(parser, "the tripod only")
    args = versions.arguments_or_serve(parser, _worker,
                                       {"postures": ["cutkosky/14-tripod"], "gestures": 0})
    if args is None:
        return
    keys = plan_motions(args.cache, args.postures, args.gestures)
    base, this = versions.start_workers(args.baseline, args.home, Path(__file__))
    load = os.getloadavg()[0]

    def show(i: int, task: dict) -> None:
        a, b = base.results[-1], this.results[-1]
        same = "identical" if a["digest"] == b["digest"] else "DIFFERENT"
        print(f"{task['key']:58s} {a['seconds']:7.2f} s -> {b['seconds']:7.2f} s "
              f"({a['seconds'] / b['seconds']:.2f}x) {same} {b['violations']}", flush=True)

    versions.alternate(base, this, [{"key": key, "cache": str(args.cache)} for key in keys], show)
    print(f"load average {load:.2f} at the start, {os.getloadavg()[0]:.2f} at the end "
          f"({os.cpu_count()} cores)")
    (m0, p0, s0), (m1, p1, s1) = _summary(base.results), _summary(this.results)
    print(f"{args.baseline}: median {m0:.2f} s, p95 {p0:.2f} s, sum {s0:.1f} s")
    print(f"this: median {m1:.2f} s, p95 {p1:.2f} s, sum {s1:.1f} s")
    same = sum(a["digest"] == b["digest"]
               for a, b in zip(base.results, this.results, strict=True))
    print(f"this / {args.baseline}: median {m0 / m1:.2f}x faster, p95 {p0 / p1:.2f}x, sum "
          f"{s0 / s1:.2f}x; identical results in {same} of {len(keys)}")


if __name__ == "__main__":
    main()
