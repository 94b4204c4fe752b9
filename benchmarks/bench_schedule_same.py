"""Whether a change of the schedule compiler or of the MuJoCo validation changes its answers.

For every grasp task of a set (``--set canonical``: the 22 canonical postures on their
objects; ``--set real``: the real set's pairs; seed 0, as ``cyjplan bench`` plans them): the
grasp and the motion are planned once (kept in ``--plans FILE``, a pickle, so that two
versions compile the very same motions), then the schedule is compiled and checked as the
``schedule`` stage does (``compile_schedule`` with the motion checker, then
``check_schedule``: the executed-path validation and verification), and with ``--sim`` the
schedule saved by ``--save`` is validated in MuJoCo.

``--save F`` writes, per task, the schedule's JSON, the check's fields and verdict and the
MuJoCo report (without its wall-clock figures) to ``F`` (JSON); ``--compare F`` computes them
again (MuJoCo on the schedules saved in ``F``, so that a sim change is judged on the same
schedules) and prints which differ. The criterion: the same schedule (every event, bit for
bit), the same check verdict and fields, the same MuJoCo verdict, failure and report; a
number that differs is printed with its size. Prints the CPU time of each part [s].

Run: ``python benchmarks/bench_schedule_same.py --save before.json --plans plans.pkl [--sim]``
on one version, then ``... --compare before.json --plans plans.pkl [--sim]`` on the other.
``--quick``: one posture, compiled and simulated twice in one run and compared.
"""

from __future__ import annotations

import argparse
import copyreg
import json
import pickle
import tempfile
import time
import types
import warnings
from pathlib import Path
from typing import Any

import numpy as np


def _proxy(mapping: dict) -> types.MappingProxyType:
    return types.MappingProxyType(mapping)


copyreg.pickle(types.MappingProxyType, lambda m: (_proxy, (dict(m),)))


class _Run:
    """What ``check_schedule`` fills in (a bench run's fields)."""

    def __init__(self) -> None:
        self.fields: dict[str, Any] = {}


def _plain(value: Any) -> Any:
    """JSON's values (numpy scalars and arrays as numbers and lists)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    return value


def plans(hand: Any, object_set: str, postures: list[str] | None, path: Path | None) -> list:
    """Per task ``(id, object, posture, seed, grasp, trajectory)``, from ``path`` if there."""
    if path is not None and path.exists():
        return pickle.loads(path.read_bytes())
    from cyjplan.bench.stages import load_object
    from cyjplan.bench.suite import build_suite
    from cyjplan.exceptions import CyjplanError
    from cyjplan.grasp import plan_grasp
    from cyjplan.motion import Trajectory, plan_motion
    from cyjplan.taxonomy import posture as get_posture

    out = []
    for task in build_suite(kinds=["grasp"], seeds=[0], object_set=object_set,
                            postures=postures or None):
        obj = load_object(task)
        try:
            grasp = plan_grasp(hand, obj, get_posture(task.name), seed=task.seed)
            motion = plan_motion(hand, obj, grasp)
        except CyjplanError:
            continue  # no schedule to compile
        out.append((task.id, task, grasp, Trajectory.from_samples(motion)))
    if path is not None:
        path.write_bytes(pickle.dumps(out))
    return out


def answers(hand: Any, planned: list, sim: bool, saved: dict | None) -> tuple[dict, dict]:
    """Per task its schedule, check and (``sim``) MuJoCo report; the CPU seconds per part.

    With ``saved`` (a former run's answers), MuJoCo runs the schedules saved there.
    """
    from cyjplan.bench.stages import check_schedule, load_object
    from cyjplan.motion.collision import MotionChecker
    from cyjplan.schedule import Schedule, compile_schedule
    from cyjplan.sim import validate
    from cyjplan.taxonomy import posture as get_posture

    out: dict[str, Any] = {}
    cpu = {"schedule": 0.0, "sim": 0.0}
    for task_id, task, grasp, trajectory in planned:
        obj = load_object(task)
        started = time.process_time()
        schedule = compile_schedule(hand, trajectory, object_check=MotionChecker(hand, obj, grasp))
        run = _Run()
        checked = check_schedule(hand, schedule, run)
        cpu["schedule"] += time.process_time() - started
        entry = {"schedule": _plain(schedule.to_dict()), "failure": checked.failure,
                 "unsafe": checked.unsafe, "fields": _plain(run.fields)}
        if sim and not checked.unsafe:
            if saved is not None and task_id in saved:
                schedule = Schedule.from_dict(saved[task_id]["schedule"])
            started = time.process_time()
            report = validate(hand, obj, schedule, posture=get_posture(task.name), seed=task.seed)
            cpu["sim"] += time.process_time() - started
            record = _plain(report.as_dict())
            for key in ("wall_time", "real_time_factor"):
                record.pop(key, None)
            entry["sim"] = record
        out[task_id] = entry
    return out, cpu


def _leaves(value: Any, prefix: str = ""):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _leaves(v, f"{prefix}.{k}")
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, value


def differences(before: dict, now: dict) -> list[str]:
    """One line per task whose answers differ: the verdicts and the largest differences."""
    lines = []
    for task_id in sorted(set(before) | set(now)):
        a, b = before.get(task_id), now.get(task_id)
        if a == b:
            continue
        if a is None or b is None:
            lines.append(f"{task_id}: only in {'the new' if a is None else 'the saved'} run")
            continue
        verdicts = [(part, a.get(part, {}).get(key), b.get(part, {}).get(key))
                    for part, key in (("sim", "success"), ("sim", "failure"))]
        verdicts.append(("check", a["failure"], b["failure"]))
        changed = [f"{part} {x!r} -> {y!r}" for part, x, y in verdicts if x != y]
        la, lb = dict(_leaves(a)), dict(_leaves(b))
        sizes = []
        for key in sorted(set(la) | set(lb)):
            x, y = la.get(key), lb.get(key)
            if x != y:
                numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool)
                              for v in (x, y))
                sizes.append((abs(x - y) if numeric else float("inf"), key))
        sizes.sort(reverse=True)
        worst = ", ".join(f"{k} ({d:.3g})" for d, k in sizes[:3])
        lines.append(f"{task_id}: {len(sizes)} values differ"
                     f"{'; VERDICT ' + '; '.join(changed) if changed else ''}; largest: {worst}")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--save", type=Path, help="write the answers to this JSON file")
    action.add_argument("--compare", type=Path, help="compare with the answers in this file")
    parser.add_argument("--set", default="canonical", choices=["canonical", "real"])
    parser.add_argument("--postures", nargs="*", default=None)
    parser.add_argument("--plans", type=Path, default=None, help="pickle of the planned motions")
    parser.add_argument("--sim", action="store_true", help="also validate in MuJoCo")
    parser.add_argument("--quick", action="store_true",
                        help="one posture, compiled and simulated twice, compared")
    args = parser.parse_args()
    warnings.filterwarnings("ignore")
    import cyjplan

    hand = cyjplan.load_hand()
    if args.quick:
        with tempfile.TemporaryDirectory():
            planned = plans(hand, "canonical", ["schlesinger/three-finger-pinch"], None)
            first, cpu = answers(hand, planned, True, None)
            second, _ = answers(hand, planned, True, first)
        found = differences(first, second)
        print(f"{len(planned)} task(s), schedule {cpu['schedule']:.2f} s, sim {cpu['sim']:.2f} s"
              f" CPU; {len(found)} differ")
        for line in found:
            print(" ", line)
        raise SystemExit(1 if found else 0)
    planned = plans(hand, args.set, args.postures, args.plans)
    saved = json.loads(args.compare.read_text()) if args.compare else None
    now, cpu = answers(hand, planned, args.sim, saved)
    print(f"{len(now)} tasks; CPU schedule {cpu['schedule']:.2f} s, sim {cpu['sim']:.2f} s")
    if args.save:
        args.save.write_text(json.dumps(now))
    if saved is not None:
        found = differences(saved, now)
        print(f"{len(now) - len(found)} of {len(now)} identical")
        for line in found:
            print(" ", line)


if __name__ == "__main__":
    main()
