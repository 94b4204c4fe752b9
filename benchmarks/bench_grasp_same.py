"""Whether a change of the grasp engine changes its answers: save the arrays, compare them.

For every canonical posture (its catalog object): ``plan_grasp(seed=0)``'s ``q`` and wrist,
and ``plan_grasps(n=N, seed=1)``'s ``q`` and wrists. ``--save F`` writes them to ``F``
(.npz); ``--compare F`` computes them again and reports which differ (bit for bit) and the
set sizes. A speed change must leave all of them equal. Prints the time taken [s].

Run: ``python benchmarks/bench_grasp_same.py --save before.npz`` on one version, then
``python benchmarks/bench_grasp_same.py --compare before.npz`` on the other
(``--postures ID ...`` for a subset, ``--batch N``, default 8). ``--quick``: one posture,
``n=2``, computed twice in one run and compared (the engine is deterministic).
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

import numpy as np


def answers(postures: list[str] | None, batch: int) -> dict[str, np.ndarray]:
    """The engine's arrays per posture: ``<id>|one|q``, ``|one|wrist``, ``|set|q``, ..."""
    import cyjplan
    from cyjplan.grasp import planner
    from cyjplan.taxonomy import postures as canonical

    hand = cyjplan.load_hand()
    out: dict[str, np.ndarray] = {}
    for template in canonical():
        if postures and template.id not in postures:
            continue
        grasp = planner.plan_grasp(hand, template.object, template, seed=0,
                                   raise_on_failure=False)
        out[f"{template.id}|one|q"] = np.asarray(grasp.q)
        out[f"{template.id}|one|wrist"] = np.asarray(grasp.wrist)
        try:
            found = planner.plan_grasps(hand, template.object, template, n=batch, seed=1)
            out[f"{template.id}|set|q"] = np.asarray(found.q)
            out[f"{template.id}|set|wrist"] = np.asarray(found.wrist)
        except cyjplan.GraspNotFound:
            out[f"{template.id}|set|q"] = np.zeros((0, hand.nq))
    return out


def differences(before: dict[str, np.ndarray], now: dict[str, np.ndarray]) -> list[str]:
    """The keys whose arrays are not equal bit for bit (or present in one only)."""
    keys = sorted(set(before) | set(now))
    return [k for k in keys if k not in before or k not in now
            or before[k].shape != now[k].shape or not np.array_equal(before[k], now[k])]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--save", type=Path, help="write the arrays to this .npz")
    action.add_argument("--compare", type=Path, help="compare with the arrays of this .npz")
    parser.add_argument("--postures", nargs="*", default=None)
    parser.add_argument("--batch", type=int, default=8)
    parser.add_argument("--quick", action="store_true",
                        help="one posture, n=2, computed twice and compared")
    args = parser.parse_args()
    if not (args.save or args.compare or args.quick):
        parser.error("one of --save, --compare or --quick is required")
    warnings.filterwarnings("ignore")
    started = time.perf_counter()
    if args.quick:
        postures = args.postures or ["cutkosky/14-tripod"]
        first, again = answers(postures, 2), answers(postures, 2)
        differ = differences(first, again)
        print(f"{len(first)} arrays computed twice, {len(differ)} differ")
        print(f"time {time.perf_counter() - started:.1f} s")
        raise SystemExit(1 if differ else 0)
    now = answers(args.postures, args.batch)
    sizes = sum(len(v) for k, v in now.items() if k.endswith("|set|q"))
    if args.save:
        np.savez(args.save, **now)
        print(f"saved {len(now)} arrays ({sizes} set grasps) to {args.save}")
    else:
        with np.load(args.compare) as stored:
            before = {k: stored[k] for k in stored.files}
            if args.postures:
                before = {k: v for k, v in before.items() if k.split("|")[0] in args.postures}
        differ = differences(before, now)
        was = sum(len(v) for k, v in before.items() if k.endswith("|set|q"))
        print(f"{len(now)} arrays, {len(differ)} differ; set grasps {was} -> {sizes}")
        for key in differ:
            print("  differs:", key)
    print(f"time {time.perf_counter() - started:.1f} s")


if __name__ == "__main__":
    main()
