"""Compile time and makespan ratios of actuator schedules: gestures, and grasps if planned.

For every gesture (``cyjplan.gestures.GESTURE_NAMES``; ``index_ulnar`` is unreachable by this
hand's actuators and reported as such) and every posture's grasp motion on its canonical
object (:func:`cyjplan.motion.plan_grasp_motion`): the trajectory is compiled ``--repeat``
times (timed), then reconstructed once and validated. Prints per item the compile time (median,
p95), events, duration, the makespan ratio against the lower bound (``meta.makespan``: the
phases' fixed durations plus the largest motor travel over speed or SMA heating) and against
the phase-wise bound, the executed final error, the error at the end of the closing that the
executed path predicts with the joints' dry friction (``reconstruct(..., friction=True)``: median
and max over the coordinates, deg) and whether it validates; then the medians.

Usage: ``python benchmarks/bench_schedule.py [--repeat 3] [--no-grasps] [--only 01100 ...]``;
``--quick``: the gesture 01100 compiled once, no grasps.
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np

import cyjplan
from cyjplan.gestures import GESTURE_NAMES
from cyjplan.motion import gesture_trajectory
from cyjplan.motion.phase import Phase
from cyjplan.schedule import compile_schedule, reconstruct, validate_schedule, verify_executed


def stats(samples: list[float]) -> tuple[float, float]:
    """Median and 95th percentile of timings in [s], returned in [ms]."""
    array = np.array(samples) * 1e3
    return float(np.median(array)), float(np.percentile(array, 95))


def measure(hand, name: str, trajectory, repeat: int) -> dict:
    times, schedule = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        schedule = compile_schedule(hand, trajectory)
        times.append(time.perf_counter() - start)
    assert schedule is not None
    start = time.perf_counter()
    path = reconstruct(hand, schedule)
    violations = validate_schedule(hand, schedule, executed=path)
    report = verify_executed(hand, schedule, executed=path)
    check = time.perf_counter() - start
    closing = closing_error(hand, schedule)
    median, p95 = stats(times)
    return {
        "name": name, "median": median, "p95": p95, "check": check * 1e3,
        "events": len(schedule.events), "duration": schedule.duration,
        "ratio": schedule.makespan.ratio, "phase_ratio": schedule.makespan.phase_ratio,
        "error": float(np.degrees(report.max_error)), "valid": not violations,
        "passed": report.passed, "closing": closing,
        "rules": sorted({v.rule for v in violations}),
    }


def closing_error(hand, schedule) -> tuple[float, float]:
    """Median and max [deg] of |predicted - planned| over the coordinates where the closing
    ends (the end of the schedule for a motion without a squeeze), friction included."""
    squeeze = schedule.timing.starts(Phase.SQUEEZE) if schedule.timing else []
    end = min(squeeze) if squeeze else schedule.duration
    path = reconstruct(hand, schedule, collisions=False, friction=True)
    i = max(int(np.searchsorted(path.times, end - 1e-9)) - 1, 0) if squeeze else -1
    error = np.degrees(np.abs(path.q[i] - schedule.plan.at(float(path.times[i]))))
    return float(np.median(error)), float(error.max())


def grasp_trajectories(hand):
    """(posture id, trajectory or the reason it could not be planned) for every posture."""
    from cyjplan.motion import plan_grasp_motion

    out = []
    for posture in cyjplan.postures():
        try:
            _, motion = plan_grasp_motion(hand, posture.object, posture.id)
            out.append((posture.id, motion))
        except cyjplan.CyjplanError as e:
            out.append((posture.id, f"{type(e).__name__}: {str(e)[:90]}"))
    return out


def print_rows(title: str, rows: list[dict], failures: list[tuple[str, str]]) -> None:
    print(f"\n{title}")
    print(f"{'name':34s} {'compile ms':>10s} {'p95':>7s} {'check ms':>8s} {'events':>6s} "
          f"{'dur s':>6s} {'ratio':>6s} {'phase':>6s} {'err deg':>7s} {'fric med/max':>12s}  valid")
    for r in rows:
        flag = "yes" if r["valid"] and r["passed"] else f"NO {' '.join(r['rules'])}"
        print(f"{r['name']:34s} {r['median']:10.1f} {r['p95']:7.1f} {r['check']:8.0f} "
              f"{r['events']:6d} {r['duration']:6.2f} {r['ratio']:6.3f} {r['phase_ratio']:6.3f} "
              f"{r['error']:7.2f} {r['closing'][0]:5.2f}/{r['closing'][1]:6.2f}  {flag}")
    for name, reason in failures:
        print(f"{name:34s} not compiled: {reason}")
    if rows:
        ratios = np.array([r["ratio"] for r in rows])
        print(f"{len(rows)} compiled ({sum(r['valid'] and r['passed'] for r in rows)} valid and "
              f"verified), {len(failures)} not; compile median "
              f"{np.median([r['median'] for r in rows]):.1f} ms; makespan ratio median "
              f"{np.median(ratios):.3f}, max {ratios.max():.3f}, <= 1.05 for "
              f"{int(np.sum(ratios <= 1.05))}/{len(rows)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="compilations timed per item")
    parser.add_argument("--no-grasps", action="store_true", help="gestures only")
    parser.add_argument("--only", nargs="*", help="these gestures only")
    parser.add_argument("--quick", action="store_true", help="01100 once, no grasps")
    args = parser.parse_args()
    if args.quick:
        args.only, args.repeat = ["01100"], 1
    print(f"cyjplan {cyjplan.__version__}, Python {platform.python_version()}, "
          f"{platform.machine()}")
    hand = cyjplan.load_hand()
    rows, failures = [], []
    for name in args.only or GESTURE_NAMES:
        try:
            trajectory = gesture_trajectory(hand, name)
        except cyjplan.CyjplanError as e:
            failures.append((name, f"{type(e).__name__}: {str(e)[:90]}"))
            continue
        rows.append(measure(hand, name, trajectory, args.repeat))
    print_rows("gestures (open -> gesture -> hold 1 s)", rows, failures)
    if args.no_grasps or args.only:
        return
    rows, failures = [], []
    for name, item in grasp_trajectories(hand):
        if isinstance(item, str):
            failures.append((name, item))
            continue
        try:
            rows.append(measure(hand, name, item, args.repeat))
        except cyjplan.CyjplanError as e:
            failures.append((name, f"{type(e).__name__}: {str(e)[:90]}"))
    print_rows("grasps (plan_grasp_motion on the canonical objects)", rows, failures)


if __name__ == "__main__":
    main()
