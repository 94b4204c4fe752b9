"""Where the object is against the palm at the end of the closing: the plan vs MuJoCo.

For a catalogue object and for user meshes whose file origin is not their centre of mass or
whose axes are not the catalogue's (robosuite's milk carton, a rotated and an offset copy of
the bottle mesh, written to temporary OBJ files), plans a grasp and its motion
(:func:`cyjplan.plan_grasp`, :func:`cyjplan.plan_motion`), compiles the schedule
(:func:`cyjplan.compile_schedule`), plays it in the MuJoCo scene of
:func:`cyjplan.sim.validate` up to the end of the closing phase, and prints:

- the object's pose relative to the palm at that time in the plan (the object at its
  frame = the world's origin, the palm at the plan's wrist) and in MuJoCo, and the
  difference (position [mm], angle [deg]);
- where the object starts in the scene (after the settle) against where the plan assumed it
  (the world origin, its frame);
- the largest joint error at the end of the closing and the full validation's verdict.

Run: ``nice python benchmarks/pose_check.py [--posture ID] [--only NAME ...]``
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np


def _angle(R: np.ndarray) -> float:
    return math.degrees(math.acos(min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))))


def objects(folder: Path, only: list[str] | None) -> dict:
    """The objects checked: the catalogue bottle, the milk, a rotated and an offset bottle."""
    import trimesh

    from cyjplan.objects import from_mesh, load
    from cyjplan.objects.real_set import real_object

    milk, duck = real_object("milk_carton"), real_object("rubber_duck")  # robosuite, pybullet

    bottle = load("bottle_550ml")
    rotated = bottle.mesh.copy()
    rotated.apply_transform(trimesh.transformations.euler_matrix(
        math.radians(30), 0.0, math.radians(40), "sxyz"))
    offset = bottle.mesh.copy()
    offset.apply_translation([0.05, 0.0, 0.0])  # the file's origin 50 mm off the centroid
    rotated.export(folder / "bottle_rotated.obj")
    offset.export(folder / "bottle_offset.obj")
    makers = {
        "bottle": lambda: bottle,
        "milk": lambda: from_mesh(milk.mesh_path, milk.mass, milk.friction, name="milk"),
        "duck": lambda: from_mesh(duck.mesh_path, duck.mass, duck.friction, name="duck"),
        "bottle_rotated": lambda: from_mesh(folder / "bottle_rotated.obj", bottle.mass,
                                            bottle.friction),
        "bottle_offset": lambda: from_mesh(folder / "bottle_offset.obj", bottle.mass,
                                           bottle.friction),
    }
    default = ("bottle", "milk", "bottle_rotated", "bottle_offset")
    return {name: make() for name, make in makers.items() if name in (only or default)}


def closing_poses(hand, obj, schedule, posture) -> dict:
    """Play the schedule in the validation scene to the end of the closing; the poses there."""
    from cyjplan.grasp.support import support_of
    from cyjplan.motion.phase import Phase
    from cyjplan.sim.actuation import Player, schedule_events
    from cyjplan.sim.scene import body_pose, build_scene
    from cyjplan.sim.stepping import run_until
    from cyjplan.sim.validation import _initial_positions, _plan
    from cyjplan.sim.wrist_path import WristPath

    settings = None
    plan = _plan(hand, schedule, None)
    scene = build_scene(hand, obj, settings, seed=0, support=support_of(obj, posture))
    player = Player(scene, schedule_events(hand, schedule),
                    initial=_initial_positions(hand, schedule))
    data = scene.new_data(plan.q[0], plan.wrist[0], player.state.position)
    scene.model.opt.noslip_iterations = 0  # as validate runs until the lift
    start = body_pose(data, scene.object_body)  # the plan's pose and the placement noise
    run_until(scene, data, None, None, -scene.settings.settle_time, 0.0, None)
    rest = np.linalg.inv(start) @ body_pose(data, scene.object_body)  # the settle's move
    closing = [i for i, p in enumerate(plan.phases) if p.phase is Phase.CLOSE]
    last = closing[-1]
    run_until(scene, data, player, WristPath(plan.times, plan.wrist), 0.0,
              float(plan.times[last]), None)
    planned = np.linalg.inv(plan.wrist[last])  # the object frame is the world's origin
    simulated = scene.object_in_palm(data)
    joints = scene.joint_angles(data) - hand.coupling_matrix @ plan.q[last]
    return {"planned": planned, "simulated": simulated, "start": start, "rest": rest,
            "joint_error": float(np.degrees(np.abs(joints).max()))}


def check(hand, name: str, obj, posture_id: str) -> dict:
    """Plan, compile, compare the closing poses, validate; one row."""
    from cyjplan import compile_schedule, plan_grasp, plan_motion
    from cyjplan.exceptions import CyjplanError
    from cyjplan.sim import validate
    from cyjplan.taxonomy import posture

    started = time.perf_counter()
    template = posture(posture_id)
    try:
        grasp = plan_grasp(hand, obj, template)
        motion = plan_motion(hand, obj, grasp)
        schedule = compile_schedule(hand, motion)
    except CyjplanError as e:
        return {"name": name, "error": f"{type(e).__name__}: {e}"[:140]}
    poses = closing_poses(hand, obj, schedule, template)
    report = validate(hand, obj, schedule, posture=template)
    p, s = poses["planned"], poses["simulated"]
    return {
        "name": name, "planned_mm": p[:3, 3] * 1e3, "sim_mm": s[:3, 3] * 1e3,
        "shift_mm": float(np.linalg.norm(s[:3, 3] - p[:3, 3]) * 1e3),
        "turn_deg": _angle(p[:3, :3].T @ s[:3, :3]),
        "start_mm": float(np.linalg.norm(poses["start"][:3, 3]) * 1e3),
        "rest_mm": float(np.linalg.norm(poses["rest"][:3, 3]) * 1e3),
        "rest_deg": _angle(poses["rest"][:3, :3]),
        "joint_error": poses["joint_error"], "success": report.success,
        "failure": report.failure, "seconds": time.perf_counter() - started,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--posture", default="schlesinger/cylindrical")
    parser.add_argument("--only", nargs="*", help="These objects (default: bottle, milk, "
                        "bottle_rotated, bottle_offset; also duck).")
    parser.add_argument("--posture-of", nargs="*", default=[], metavar="NAME=POSTURE",
                        help="Another posture for one object, e.g. duck=schlesinger/spherical.")
    args = parser.parse_args()
    postures = dict(item.split("=", 1) for item in args.posture_of)
    warnings.filterwarnings("ignore")
    import cyjplan

    hand = cyjplan.load_hand()
    print(f"posture {args.posture}; poses of the object in the palm frame at the end of the "
          "closing; start/rest: the object's origin from where the plan put it (after the "
          "settle)")
    print(f"{'object':15s} {'plan xyz [mm]':>22s} {'MuJoCo xyz [mm]':>22s} {'shift':>6s} "
          f"{'turn':>5s} {'start':>5s} {'rest':>5s} {'restdeg':>7s} {'jerr':>5s}  verdict")
    with tempfile.TemporaryDirectory(prefix="cyjplan-pose-check-") as folder:
        for name, obj in objects(Path(folder), args.only).items():
            row = check(hand, name, obj, postures.get(name, args.posture))
            if "error" in row:
                print(f"{name:15s} planning failed: {row['error']}")
                continue
            xyz = " ".join(f"{v:6.1f}" for v in row["planned_mm"])
            sim = " ".join(f"{v:6.1f}" for v in row["sim_mm"])
            print(f"{name:15s} {xyz:>22s} {sim:>22s} {row['shift_mm']:6.1f} "
                  f"{row['turn_deg']:5.1f} {row['start_mm']:5.1f} {row['rest_mm']:5.1f} "
                  f"{row['rest_deg']:7.1f} {row['joint_error']:5.1f}  "
                  f"{'ok' if row['success'] else 'FAIL'} {row['failure']} "
                  f"({row['seconds']:.0f} s)", flush=True)


if __name__ == "__main__":
    main()
