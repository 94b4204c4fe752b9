"""The predicted closing contacts against MuJoCo's after the squeeze, and the LP over each.

For each (set, object, posture): plan the grasp, its motion and schedule as the bench does,
play the schedule in MuJoCo up to the lift's start (the squeeze done), and print
- the planned contacts (links within 1 mm) and the holding LP over them,
- the predicted contacts (:func:`cyjplan.grasp.closing_contacts.predict_closing`: with the
  squeeze's equilibrium, then the static closing alone) and the LP over each,
- MuJoCo's hand-object contacts there (link, normal force [N]) and the LP over them (at
  MuJoCo's joint angles and object pose),
then the MuJoCo verdict. Masses per direction +x +y +z -x -y -z [kg].

    python benchmarks/closing_contacts_check.py real:mug:schlesinger/cylindrical ...
    python benchmarks/closing_contacts_check.py --cache F PAIRS  # keeps the MuJoCo runs in F
    python benchmarks/closing_contacts_check.py --cache F        # the prediction again, on F's
"""

from __future__ import annotations

import argparse
import pickle
import time
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from cyjplan import load_hand
from cyjplan.grasp import plan_grasp
from cyjplan.grasp.closing_contacts import closing_masses, digit_of, predict_closing
from cyjplan.grasp.holding import ContactSet, Statics, holding_masses
from cyjplan.grasp.object_parts import collided_normal_error
from cyjplan.grasp.search import context
from cyjplan.motion import Trajectory, plan_motion
from cyjplan.motion.collision import MotionChecker
from cyjplan.objects import load
from cyjplan.objects.real_set import load_real
from cyjplan.schedule import compile_schedule
from cyjplan.sim import validate
from cyjplan.sim.scene import body_pose
from cyjplan.sim.settings import SimSettings
from cyjplan.sim.stepping import run_until
from cyjplan.sim.validation import _lift_start, prepared
from cyjplan.sim.wrist_path import WristPath
from cyjplan.taxonomy import posture as get_posture


def mujoco_contacts(hand, obj, posture, schedule, seed=0):
    """MuJoCo's hand-object contacts at the lift's start: q, object pose in palm, contacts."""
    settings = SimSettings()
    plan, _, scene, player, data = prepared(hand, obj, posture, schedule, None, settings, seed)
    model = scene.model
    model.opt.noslip_iterations = settings.noslip_iterations * settings.noslip_before_lift
    run_until(scene, data, None, None, -settings.settle_time, 0.0, None)
    path = WristPath(plan.times, plan.wrist)
    run_until(scene, data, player, path, 0.0, _lift_start(plan), None)
    palm = body_pose(data, scene.palm_body)
    obj_world = body_pose(data, scene.object_body)
    in_palm = pin.SE3(np.linalg.inv(palm) @ obj_world)
    angles = scene.joint_angles(data)
    q = np.array([angles[hand.joint_names.index(n)] for n in hand.q_names])
    hand_geoms, object_geoms = set(scene.hand_geoms.tolist()), set(scene.object_geoms.tolist())
    world_to_obj = np.linalg.inv(obj_world)
    rows = []
    force = np.zeros(6)
    for i in range(data.ncon):
        c = data.contact[i]
        g1, g2 = int(c.geom[0]), int(c.geom[1])
        if g1 in hand_geoms and g2 in object_geoms:
            hg, sign = g1, 1.0  # frame normal points geom1 -> geom2: hand -> object
        elif g2 in hand_geoms and g1 in object_geoms:
            hg, sign = g2, -1.0
        else:
            continue
        mujoco.mj_contactForce(model, data, i, force)
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, hg).removesuffix("_collision")
        normal_world = -sign * np.array(c.frame[:3])  # outward object normal
        p = world_to_obj[:3, :3] @ c.pos + world_to_obj[:3, 3]
        n = world_to_obj[:3, :3] @ normal_world
        rows.append((name, p, n, float(force[0]), float(c.dist)))
    return q, in_palm, rows, angles


def fmt(masses):
    return " ".join(f"{m:6.3f}" for m in masses)


def lp(hand, obj, q, pose, contacts):
    if not contacts.links:
        return [0.0] * 6
    s = Statics(hand, q, pose, contacts, obj.friction, obj.characteristic_length,
                collided_normal_error(obj))
    return holding_masses(hand, s, obj.mass)


def check(hand, spec: str, cached: dict) -> None:
    kind, name, posture_id = spec.split(":")
    obj = load_real(name) if kind == "real" else load(name)
    posture = get_posture(posture_id)
    t0 = time.perf_counter()
    if spec in cached:
        grasp = cached[spec]["grasp"]
    else:
        grasp = plan_grasp(hand, obj, posture, seed=0, raise_on_failure=False)
    pose = grasp.object_pose
    digits = set(posture.digits) | {digit_of(link) for link in grasp.contact_links
                                    if link != "palm"}
    ctx = context(hand, obj, posture, None, None)
    t1 = time.perf_counter()
    prediction = predict_closing(hand, obj, ctx.scene.distances, grasp.q, pose, digits)
    t_pred = time.perf_counter() - t1
    planned = ContactSet(np.array([c.position for c in grasp.contacts]).reshape(-1, 3),
                         np.array([c.normal for c in grasp.contacts]).reshape(-1, 3),
                         grasp.contact_links)
    print(f"== {spec}  mass {obj.mass:.3f} kg  mu {obj.friction}  (grasp {t1 - t0:.1f} s, "
          f"prediction {t_pred * 1e3:.0f} ms)")
    print(f"  planned   {len(planned.links):2d} {sorted(set(planned.links))}")
    print(f"            LP {fmt(lp(hand, obj, grasp.q, pose, planned))}")
    print(f"  predicted {len(prediction.contacts.links):2d} {sorted(prediction.links)}"
          f"  stopped {prediction.stopped_by}")
    print("            travel [deg] " + " ".join(
        f"{n}:{np.degrees(v):.1f}" for n, v in zip(hand.q_names, prediction.travel,
                                                     strict=True) if abs(v) > 1e-6))
    print(f"            LP {fmt(closing_masses(hand, obj, prediction))}")
    static = predict_closing(hand, obj, ctx.scene.distances, grasp.q, pose, digits,
                             equilibrium=False)
    print(f"  static    {len(static.contacts.links):2d} {sorted(static.links)}")
    print(f"            LP {fmt(closing_masses(hand, obj, static))}")
    if spec not in cached:
        motion = plan_motion(hand, obj, grasp)
        schedule = compile_schedule(hand, Trajectory.from_samples(motion),
                                    object_check=MotionChecker(hand, obj, grasp))
        q_mj, pose_mj, rows, _ = mujoco_contacts(hand, obj, posture, schedule)
        report = validate(hand, obj, schedule, posture=posture, seed=0)
        verdict = "HOLDS" if report.success else report.failure
        cached[spec] = {"grasp": grasp, "q": q_mj, "pose": pose_mj.homogeneous, "rows": rows,
                        "verdict": verdict}
    entry = cached[spec]
    q_mj, pose_mj, rows = entry["q"], pin.SE3(entry["pose"]), entry["rows"]
    links = sorted({r[0] for r in rows})
    print(f"  mujoco    {len(rows):2d} {links}")
    print("            " + " ".join(f"{r[0]}:{r[3]:.1f}N/{r[4] * 1e3:.2f}mm" for r in rows))
    dq = np.degrees(q_mj - prediction.q)
    print("            q_mj - q_pred [deg] " + " ".join(
        f"{n}:{v:.1f}" for n, v in zip(hand.q_names, dq, strict=True) if abs(v) > 1.0))
    shift = pose_mj.translation - pose.translation
    print(f"            object moved in palm {shift * 1e3} mm")
    mj = ContactSet(np.array([r[1] for r in rows]).reshape(-1, 3),
                    np.array([r[2] for r in rows]).reshape(-1, 3), tuple(r[0] for r in rows))
    print(f"            LP {fmt(lp(hand, obj, q_mj, pose_mj, mj))}")
    print(f"  verdict   {entry['verdict']}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("pairs", nargs="*", help="set:object:posture (none: the cache's)")
    parser.add_argument("--cache", type=Path, help="pickle of the MuJoCo runs (kept, reused)")
    args = parser.parse_args()
    hand = load_hand()
    cached = pickle.loads(args.cache.read_bytes()) if args.cache and args.cache.exists() else {}
    for spec in args.pairs or list(cached):
        try:
            check(hand, spec, cached)
        except Exception as error:  # a pair that fails to plan: say so, go on
            print(f"== {spec}: {type(error).__name__}: {error}")
        if args.cache:
            args.cache.write_bytes(pickle.dumps(cached))


if __name__ == "__main__":
    main()
