"""The grasp checks alone: every candidate a search checks, replayed and timed per check.

Runs ``plan_grasp(seed=0)`` and ``plan_grasps(n=N, seed=1)`` on canonical postures and real
objects and records every call of the checks the searches make (:func:`~cyjplan.grasp.
evaluation.evaluate`, :func:`~cyjplan.grasp.sma_reach.sma_reachable`, the closing-contact
ranking), then replays them ``--repeat`` times and prints the CPU time per check [ms] (the
process's: less sensitive to a loaded machine than the wall clock) and a digest of their
answers (every figure of every checked grasp, bit for bit): two versions' digests are equal
when their checks answer alike. ``--profile F`` writes a cProfile of the replays.

Run: ``python benchmarks/bench_checks.py [--repeat 3] [--batch 8] [--profile F]``
(``--quick``: one posture, a smoke run).
"""

from __future__ import annotations

import argparse
import cProfile
import hashlib
import time
import warnings
from collections import defaultdict

import numpy as np

CANONICAL = ("cutkosky/1-large-diameter", "cutkosky/12-precision-disk",
             "schlesinger/three-finger-pinch", "cutkosky/16-lateral-pinch", "schlesinger/hook")
REAL = (("mug", "schlesinger/cylindrical"), ("wood_cube", "cutkosky/6-thumb-4-finger"),
        ("lemon", "cutkosky/14-tripod"))


def _bytes(value) -> bytes:
    """A value's exact bytes (arrays, floats, tuples, dataclasses), for the digest."""
    if value is None or isinstance(value, (bool, int, str)):
        return repr(value).encode()
    if isinstance(value, float):
        return np.float64(value).tobytes()
    if isinstance(value, np.ndarray):
        return np.ascontiguousarray(value).tobytes() + repr(value.shape).encode()
    if isinstance(value, (tuple, list)):
        return b"(" + b",".join(_bytes(v) for v in value) + b")"
    if hasattr(value, "__dataclass_fields__"):
        return b"{" + b",".join(_bytes(getattr(value, f)) for f in value.__dataclass_fields__
                                if f != "solve_time") + b"}"
    if hasattr(value, "_fields"):
        return _bytes(tuple(value))
    return repr(value).encode()


def capture(batch: int, canonical=CANONICAL, real=REAL) -> list[tuple[str, tuple]]:
    """The checks' calls of the searches on ``canonical`` postures and ``real`` (object,
    posture) pairs, in order: ``(check, arguments)``."""
    import cyjplan
    from cyjplan.grasp import evaluation, planner, sma_reach
    from cyjplan.grasp import search as search_module
    from cyjplan.objects import load
    from cyjplan.objects.real_set import load_real
    from cyjplan.taxonomy import posture

    hand = cyjplan.load_hand()
    calls: list[tuple[str, tuple]] = []
    evaluate, reachable, ranked = (evaluation.evaluate, sma_reach.sma_reachable,
                                   search_module.closing_ranked)

    def evaluate_spy(sc, result, seed, started, bar=None):
        calls.append(("evaluate", (sc, result, seed, started, bar)))
        return evaluate(sc, result, seed, started, bar)

    def reachable_spy(h, grasp):
        calls.append(("sma_reach", (h, grasp)))
        return reachable(h, grasp)

    def ranked_spy(sc, grasp, score):
        calls.append(("closing", (sc, grasp, score)))
        return ranked(sc, grasp, score)

    evaluation.evaluate, sma_reach.sma_reachable = evaluate_spy, reachable_spy
    search_module.closing_ranked = ranked_spy
    try:
        tasks = [(load(posture(p).object), posture(p)) for p in canonical]
        tasks += [(load_real(o), posture(p)) for o, p in real]
        for obj, template in tasks:
            planner.plan_grasp(hand, obj, template, seed=0, raise_on_failure=False)
            try:
                planner.plan_grasps(hand, obj, template, n=batch, seed=1)
            except cyjplan.GraspNotFound:
                continue  # no verified grasp: its checks' calls are recorded all the same
    finally:
        evaluation.evaluate, sma_reach.sma_reachable = evaluate, reachable
        search_module.closing_ranked = ranked
    return calls


def replay(calls, profile: cProfile.Profile | None = None):
    """Run the calls once: CPU seconds per check and each answer's bytes."""
    from cyjplan.grasp import evaluation, sma_reach
    from cyjplan.grasp import search as search_module

    checks = {"evaluate": evaluation.evaluate, "sma_reach": sma_reach.sma_shortfalls,
              "closing": search_module.closing_ranked}
    seconds: dict[str, float] = defaultdict(float)
    answers = []
    for check, arguments in calls:
        if check == "sma_reach":
            hand, grasp = arguments
            arguments = (hand, np.asarray(grasp.q), np.asarray(grasp.wrist))
        for distances in {id(a.distances): a.distances for a in arguments if hasattr(
                a, "distances")}.values():
            distances.reset()  # the hand's own pairs start afresh, as in a search
        started = time.process_time()
        if profile is not None:
            profile.enable()
        answer = checks[check](*arguments)
        if profile is not None:
            profile.disable()
        seconds[check] += time.process_time() - started
        answers.append(_bytes(answer))
    return seconds, answers


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--batch", type=int, default=8)
    parser.add_argument("--profile", help="write a cProfile of the replays here")
    parser.add_argument("--quick", action="store_true",
                        help="one canonical posture, a batch of 2, two replays (a smoke run)")
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    import os

    if args.quick:
        args.batch, args.repeat = 2, 2
        calls = capture(args.batch, CANONICAL[2:3], ())
    else:
        calls = capture(args.batch)
    counts: dict[str, int] = defaultdict(int)
    for check, _ in calls:
        counts[check] += 1
    profile = cProfile.Profile() if args.profile else None
    best: dict[str, float] = {}
    digests = set()
    load = os.getloadavg()[0]
    for _ in range(args.repeat):
        seconds, answers = replay(calls, profile)
        for check, value in seconds.items():
            best[check] = min(best.get(check, np.inf), value)
        digests.add(hashlib.sha256(b"|".join(answers)).hexdigest()[:16])
    if profile is not None:
        profile.dump_stats(args.profile)
    print(f"load average {load:.2f} at the start, {os.getloadavg()[0]:.2f} at the end")
    for check in sorted(counts):
        print(f"{check:10s} {counts[check]:5d} calls  best of {args.repeat}: "
              f"{best[check]:7.3f} s  {best[check] / counts[check] * 1e3:7.2f} ms per call")
    print(f"total {sum(best.values()):.3f} s; answers digest {' '.join(sorted(digests))}")
    if len(digests) > 1:
        raise SystemExit("the replays answered differently: the checks are not deterministic")


if __name__ == "__main__":
    main()
