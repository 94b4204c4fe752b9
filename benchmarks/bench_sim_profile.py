"""Where :func:`cyjplan.sim.validate` spends its time, on canonical and real-set grasps.

Plans each grasp once (grasp, motion, schedule, as ``cyjplan bench`` does: seed 0) and saves
its schedule under ``--cache``; then runs ``validate`` under ``cProfile`` on each and prints,
per grasp, the simulated time, the wall time, the real-time factor, and the functions with the
most cumulative time, with ``mj_step``'s own share.

A grasp is ``SET:OBJECT:POSTURE`` (``SET`` is ``canonical`` or ``real``); the default five are
three canonical grasps (bottle, 40 mm sphere, tennis ball) and two of the real set (the
bottle's 16-part mesh, the bread roll's).

Run: ``nice python benchmarks/bench_sim_profile.py [--cache DIR] [--grasp SET:OBJ:POSTURE ...]
[--top N] [--quick]``; ``--quick`` profiles the 40 mm sphere's pinch alone, planned in a
temporary folder.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import tempfile
import time
import warnings
from pathlib import Path

DEFAULT = (
    "canonical:bottle_550ml:schlesinger/cylindrical",
    "canonical:sphere_40mm:schlesinger/three-finger-pinch",
    "canonical:tennis_ball:cutkosky/14-tripod",
    "real:bottle:cutkosky/1-large-diameter",
    "real:bread_roll:cutkosky/13-precision-sphere",
)


def load_object(object_set: str, name: str):
    """The grasp object ``name`` of ``object_set`` (``canonical`` or ``real``)."""
    if object_set == "real":
        from cyjplan.objects.real_set import load_real

        return load_real(name)
    from cyjplan.objects import load

    return load(name)


def schedule_path(cache: Path, grasp: str) -> Path:
    return cache / (grasp.replace("/", "__").replace(":", "--") + ".json")


def planned(hand, cache: Path, grasp: str):
    """(object, posture, schedule) of ``grasp``, planned once and cached as the schedule's JSON."""
    from cyjplan.grasp import plan_grasp
    from cyjplan.motion import Trajectory, plan_motion
    from cyjplan.schedule import Schedule, compile_schedule
    from cyjplan.taxonomy import posture as get_posture

    object_set, name, posture_id = grasp.split(":")
    obj = load_object(object_set, name)
    posture = get_posture(posture_id)
    path = schedule_path(cache, grasp)
    if not path.exists():
        chosen = plan_grasp(hand, obj, posture, seed=0)
        motion = plan_motion(hand, obj, chosen)
        compile_schedule(hand, Trajectory.from_samples(motion)).save(path)
    return obj, posture, Schedule.load(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cache", default="/tmp/cyjplan-sim-profile")
    parser.add_argument("--grasp", action="append", help="SET:OBJECT:POSTURE (repeatable).")
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--quick", action="store_true",
                        help="One grasp, planned in a temporary folder, top 10 functions.")
    args = parser.parse_args()
    if args.quick:
        with tempfile.TemporaryDirectory() as folder:
            profile_grasps(Path(folder), [DEFAULT[1]], 10)
        return
    profile_grasps(Path(args.cache), args.grasp or DEFAULT, args.top)


def profile_grasps(cache: Path, grasps, top: int) -> None:
    """Plan (or read from ``cache``) each grasp, profile its ``validate``, print the stats."""
    warnings.filterwarnings("ignore")
    import cyjplan
    from cyjplan.sim import validate

    cache.mkdir(parents=True, exist_ok=True)
    hand = cyjplan.load_hand()
    profile = cProfile.Profile()
    for grasp in grasps:
        obj, posture, schedule = planned(hand, cache, grasp)
        validate(hand, obj, schedule, posture=posture)  # the scene compiled, caches warm
        started = time.perf_counter()
        profile.enable()
        report = validate(hand, obj, schedule, posture=posture)
        profile.disable()
        wall = time.perf_counter() - started
        print(f"{grasp}: {'ok' if report.success else report.failure}; simulated "
              f"{report.simulated_time:.2f} s, wall {wall:.2f} s under cProfile, real-time "
              f"factor {report.real_time_factor:.1f}")
    stats = pstats.Stats(profile)
    stats.sort_stats("cumulative").print_stats(top)
    stats.sort_stats("tottime").print_stats(top)


if __name__ == "__main__":
    main()
