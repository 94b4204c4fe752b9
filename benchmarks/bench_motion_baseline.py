"""``plan_motion`` of this version against a git revision, on the same grasps, alternating.

The grasps are planned once by this version (``plan_grasp``, seed 0, the canonical object of
each posture, or the real set's pairs with ``--set real``) and saved as grasp files under
``--grasps``; one worker per version (``bench_grasp_baseline.baseline_python``'s virtualenv
for the revision) loads the hand once and plans each grasp's motion when sent its file; the
two get the same grasps in turn, alternating which goes first. Prints per version the median
and p95 of the wall time and of the CPU time, the ratios, the machine's load average, and
compares the plans: the same outcome (success, or the same failure message) and the largest
difference of ``q`` [rad] and of the wrist poses [m]. Run:
``python benchmarks/bench_motion_baseline.py --baseline 923a6a6 [--postures ID ...]
[--set real --objects OBJ ...] [--files GRASP.json ...]``.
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


def _worker() -> None:
    """Answer one JSON task (``{"file": ...}``) per stdin line with one JSON result line."""
    import warnings

    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.exceptions import CyjplanError
    from cyjplan.grasp.grasp import read_grasp
    from cyjplan.motion import plan_motion

    hand = cyjplan.load_hand()
    print(json.dumps({"ready": cyjplan.__file__}), flush=True)
    for line in sys.stdin:
        record = read_grasp(json.loads(line)["file"])
        obj = record.object.load()
        wall, cpu = time.perf_counter(), time.process_time()
        try:
            plan = plan_motion(hand, obj, record.grasp)
            out = {"q": plan.q.tolist(), "wrist": plan.wrist.tolist(), "failure": ""}
        except CyjplanError as error:
            out = {"failure": str(error)}
        print(json.dumps({"seconds": time.perf_counter() - wall,
                          "cpu": time.process_time() - cpu, **out}), flush=True)


def grasp_files(folder: Path, object_set: str, objects: list[str] | None,
                postures: list[str] | None) -> list[Path]:
    """Plan (once) and save the grasps of the tasks; returns their files."""
    import cyjplan
    from cyjplan.bench.stages import load_object
    from cyjplan.bench.suite import build_suite
    from cyjplan.exceptions import GraspNotFound
    from cyjplan.grasp import plan_grasp
    from cyjplan.taxonomy import posture as get_posture

    tasks = build_suite(kinds=["grasp"], object_set=object_set, objects=objects or None,
                        postures=postures or None, seeds=[0])
    hand, files = cyjplan.load_hand(), []
    for task in tasks:
        path = folder / (task.id.replace("/", "__") + ".json")
        if not path.exists():
            obj = load_object(task)
            try:
                grasp = plan_grasp(hand, obj, get_posture(task.name), seed=0)
            except GraspNotFound:
                print(f"no grasp: {task.id}", flush=True)
                continue
            grasp.save(path, hand, obj)
        files.append(path)
    return files


def _compare(a: dict, b: dict) -> tuple[bool, float, float]:
    """Same outcome, and the largest |dq| [rad] and |d wrist| [m] of two answers."""
    if a["failure"] or b["failure"]:
        return a["failure"] == b["failure"], 0.0, 0.0
    qa, qb = np.array(a["q"]), np.array(b["q"])
    wa, wb = np.array(a["wrist"]), np.array(b["wrist"])
    if qa.shape != qb.shape:
        return False, np.inf, np.inf
    return True, float(np.max(np.abs(qa - qb))), float(np.max(np.abs(wa - wb)))


def report(baseline: str, base: list[dict], this: list[dict], loads: list[float]) -> None:
    """Print the table, the ratios and the comparison of the plans."""
    print(f"load average (1 min): {loads[0]:.2f} at the start, {loads[1]:.2f} at the end")
    print(f"{'version':10s} {'median':>8s} {'p95':>8s} {'sum':>8s} {'cpu med':>8s} "
          f"{'cpu p95':>8s} {'cpu sum':>8s} {'ok':>6s}")
    stats = {}
    for name, results in ((baseline, base), ("this", this)):
        t = np.array([r["seconds"] for r in results])
        c = np.array([r["cpu"] for r in results])
        ok = sum(not r["failure"] for r in results)
        stats[name] = (np.median(t), np.percentile(t, 95), t.sum(), np.median(c),
                       np.percentile(c, 95), c.sum())
        print(f"{name:10s} " + " ".join(f"{v:8.2f}" for v in stats[name])
              + f" {ok:3d}/{len(results)}")
    ratio = np.array(stats[baseline]) / np.array(stats["this"])
    print(f"{'ratio':10s} " + " ".join(f"{v:7.2f}x" for v in ratio))
    same, worst_q, worst_w = 0, 0.0, 0.0
    for a, b in zip(base, this, strict=True):
        equal, dq, dw = _compare(a, b)
        same += equal
        worst_q, worst_w = max(worst_q, dq), max(worst_w, dw)
        name = Path(a["file"]).stem
        print(f"  {name:64s} {a['seconds']:7.2f} -> {b['seconds']:6.2f} s  "
              f"{'same' if equal else 'DIFFERENT'} |dq| {dq:.1e}"
              + (f"  ({a['failure'][:60]})" if a["failure"] else ""))
    print(f"same outcome in {same} of {len(base)}; largest |dq| {worst_q:.3g} rad, "
          f"|d wrist| {worst_w:.3g} m")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="923a6a6", help="git revision to compare with")
    parser.add_argument("--set", dest="object_set", default="canonical",
                        choices=("canonical", "real"), help="the grasps' object set")
    parser.add_argument("--objects", nargs="*", help="only these objects")
    parser.add_argument("--postures", nargs="*", help="only these postures")
    parser.add_argument("--grasps", type=Path, default=Path("/tmp/cyjplan-motion-grasps"),
                        help="where the grasps are saved (planned once)")
    parser.add_argument("--files", nargs="*", type=Path,
                        help="these grasp files instead (Grasp.save's), as they are")
    parser.add_argument("--json", type=Path, help="keep every answer in this file")
    version_arguments(parser, "one grasp (the tripod)")
    args = arguments_or_serve(parser, _worker, {"postures": ["cutkosky/14-tripod"]})
    if args is None:
        return
    args.grasps.mkdir(parents=True, exist_ok=True)
    files = args.files or grasp_files(args.grasps, args.object_set, args.objects,
                                      args.postures)
    base, this = start_workers(args.baseline, args.home, Path(__file__))
    loads = [os.getloadavg()[0]]
    alternate(base, this, [{"file": str(f)} for f in files])
    loads.append(os.getloadavg()[0])
    report(args.baseline, base.results, this.results, loads)
    if args.json:
        args.json.write_text(json.dumps({"base": base.results, "this": this.results}))


if __name__ == "__main__":
    main()
