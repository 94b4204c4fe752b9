"""Time grasp synthesis on the 22 postures (canonical objects), and verified grasps per second.

Each (object, posture) is planned with ``--seeds`` different seeds; a grasp counts as verified
when it passes every check of :func:`cyjplan.grasp.planner.problems` (penetration, contacts,
closure or load resistance, tendon feasibility). Prints per posture the median and p95 planning
time and the verified fraction, then the throughput of a process pool with ``--jobs`` workers.

``--quick``: one seed of the three-finger pinch of the 40 mm sphere, in one process.
``--batch N``: each task is ``plan_grasps(..., n=N)`` and counts its distinct verified grasps.
Against an older revision in one run: ``benchmarks/bench_grasp_baseline.py``.

Run: ``python benchmarks/bench_grasp.py [--seeds 3] [--jobs 2] [--quick] [--batch N]``
"""

from __future__ import annotations

import argparse
import os
import time
import warnings
from concurrent.futures import ProcessPoolExecutor

import numpy as np

_HAND = None


def _task(args: tuple[str, int, int]) -> tuple[str, int, float, int]:
    global _HAND
    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.grasp.planner import plan_grasp, plan_grasps, problems
    from cyjplan.taxonomy import posture

    if _HAND is None:
        _HAND = cyjplan.load_hand()
    posture_id, seed, batch = args
    template = posture(posture_id)
    started = time.perf_counter()
    if batch:
        try:
            found = len(plan_grasps(_HAND, template.object, template, n=batch, seed=seed))
        except cyjplan.GraspNotFound:
            found = 0
    else:
        grasp = plan_grasp(_HAND, template.object, template, seed=seed, raise_on_failure=False)
        found = int(not problems(grasp, template))
    return posture_id, seed, time.perf_counter() - started, found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--quick", action="store_true",
                        help="One seed of one posture (a few seconds).")
    parser.add_argument("--batch", type=int, default=0,
                        help="Each task is plan_grasps(n=BATCH) (its verified grasps count).")
    args = parser.parse_args()
    from cyjplan.taxonomy import posture, postures

    chosen = [posture("schlesinger/three-finger-pinch")] if args.quick else list(postures())
    if args.quick:
        args.seeds, args.jobs = 1, 1
    tasks = [(p.id, seed, args.batch) for p in chosen for seed in range(args.seeds)]
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(_task, tasks))
    wall = time.perf_counter() - started
    print(f"{'posture':34s} {'median [s]':>10s} {'p95 [s]':>8s} {'verified':>9s}")
    times: list[float] = []
    for p in chosen:
        rows = [r for r in results if r[0] == p.id]
        t = np.array([r[2] for r in rows])
        times.extend(t)
        ok = sum(r[3] for r in rows)
        print(f"{p.id:34s} {np.median(t):10.3f} {np.percentile(t, 95):8.3f} {ok:>5d}/"
              f"{len(rows) * max(args.batch, 1)}")
    verified = sum(r[3] for r in results)
    print(
        f"\nall: median {np.median(times):.3f} s, p95 {np.percentile(times, 95):.3f} s per grasp; "
        f"{len(results)} grasps in {wall:.1f} s on {args.jobs} workers = "
        f"{len(results) / wall:.2f} grasps/s, {verified / wall:.2f} verified grasps/s "
        f"({verified}/{len(results) * max(args.batch, 1)} verified)"
    )


if __name__ == "__main__":
    main()
