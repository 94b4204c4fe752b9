"""Time the tendon-force allocation QP on the hand's real-size problem, per installed solver.

The problem: R = M E (32 channels x 17 coupled coordinates) from the channel map at
random in-range postures, tau = R^T f for random in-bound tensions f (so every problem
is feasible), motor channels capped at the overload tension, SMA channels at their
full-austenite force. Each call of ``solve_allocation`` is timed end to end (input
checks, problem build, solve, feasibility check, result); the raw solver call on a
prebuilt problem is timed too. Prints median and p95 per call, the ratio of each
median to the fastest one measured in this run, and how many problems each solver solved
(a solver that raises ``NoSolutionFound`` on a feasible problem, as proxqp does on some of
them, is counted as failing it, and its failed calls are timed like the others).

Run: ``python benchmarks/bench_allocation.py [--problems 40] [--repeats 25] [--quick]``
"""

from __future__ import annotations

import argparse
import time
from functools import partial

import numpy as np
import qpsolvers

from cyjplan.exceptions import NoSolutionFound
from cyjplan.tendons.allocation import (
    _check,
    _relaxed_problem,
    _run,
    available_solvers,
    build_allocation_problem,
    solve_allocation,
)
from cyjplan.tendons.channels import JOINT_NAMES, channels, moment_arms_full

K = 0.6667


def coupling() -> np.ndarray:
    q_names = [name for name in JOINT_NAMES if not name.endswith("_dip")]
    E = np.zeros((len(JOINT_NAMES), len(q_names)))
    for row, name in enumerate(JOINT_NAMES):
        E[row, q_names.index(name.replace("_dip", "_pip"))] = K if name.endswith("_dip") else 1.0
    return E


def problems(count: int, seed: int = 0):
    E = coupling()
    f_max = np.array([c.max_tension for c in channels()])
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q = rng.uniform(0.05, 1.0, E.shape[1])
        R = moment_arms_full(E @ q) @ E
        f = rng.uniform(0.0, f_max)
        out.append((R, R.T @ f, f_max))
    return out


def attempt(R, tau, f_max, solver: str) -> bool:
    """One ``solve_allocation`` call: whether it found a feasible allocation."""
    try:
        return solve_allocation(R, tau, 0.0, f_max, solver=solver).feasible
    except NoSolutionFound:
        return False


def timed(function, repeats: int) -> list[float]:
    function()  # warm up (imports, caches)
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problems", type=int, default=40)
    parser.add_argument("--repeats", type=int, default=25)
    parser.add_argument("--quick", action="store_true",
                        help="3 problems x 3 calls (a few seconds): does it still run?")
    args = parser.parse_args()
    if args.quick:
        args.problems, args.repeats = 3, 3
    cases = problems(args.problems)
    print(
        f"allocation QP: 32 tensions, 17 equalities, 32 bounds; {args.problems} problems x "
        f"{args.repeats} calls; qpsolvers {qpsolvers.__version__}"
    )
    rows = []
    for solver in available_solvers():
        end_to_end: list[float] = []
        raw: list[float] = []
        feasible = 0
        for R, tau, f_max in cases:
            end_to_end += timed(partial(attempt, R, tau, f_max, solver), args.repeats)
            problem = build_allocation_problem(R, tau, 0.0, f_max)
            raw += timed(partial(_run, problem, solver, {}), args.repeats)
            feasible += attempt(R, tau, f_max, solver)
        rows.append((solver, np.array(end_to_end) * 1e6, np.array(raw) * 1e6, feasible))
    # the relaxed (diagnosis) problem, for the record
    R, tau, f_max = cases[0]
    relaxed = _relaxed_problem(_check(R, 10 * tau, 0.0, f_max, None, None), 1e-6)
    best = min(np.median(end) for _, end, _, _ in rows)
    print(
        f"{'solver':8s} {'median [us]':>12s} {'p95 [us]':>10s} {'x best':>7s}   "
        f"{'raw median':>10s} {'raw p95':>8s}   feasible   relaxed median [us]"
    )
    for solver, end, raw_times, feasible in sorted(rows, key=lambda r: np.median(r[1])):
        relaxed_times = np.array(timed(partial(_run, relaxed, solver, {}),
                                       20 if args.quick else 200)) * 1e6
        print(
            f"{solver:8s} {np.median(end):12.1f} {np.percentile(end, 95):10.1f} "
            f"{np.median(end) / best:7.2f}   {np.median(raw_times):10.1f} "
            f"{np.percentile(raw_times, 95):8.1f}   {feasible:3d}/{len(cases):<3d}    "
            f"{np.median(relaxed_times):10.1f}"
        )
    print("median / p95: one solve_allocation call, end to end; raw: the solver call only; "
          "feasible: problems solved (all are feasible by construction)")


if __name__ == "__main__":
    main()
