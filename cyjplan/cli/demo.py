"""``cyjplan demo``: the main job, from the hand's tables to a validated, simulated schedule."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from ..exceptions import CyjplanError
from .common import console, load_hand
from .hand import channel_table, joint_table

if TYPE_CHECKING:
    from ..hand import Hand


def demo(
    out: Path = typer.Option(Path("demo"), "--out", help="Folder for the demo's files."),
) -> None:
    """Run the main job: a cylindrical grasp of the 550 ml bottle, planned to the hardware.

    Hand tables and pictures, then grasp -> motion -> actuator schedule (validated, saved as
    JSON with a Gantt chart) -> MuJoCo validation of the schedule; writes ``demo/``.
    """
    import time

    from ..motion import Trajectory, plan_grasp_motion
    from ..objects import load
    from ..render import render_grasp, render_poses
    from ..schedule import compile_schedule, validate_schedule
    from ..schedule.export import write_gantt

    started = time.perf_counter()
    hand = load_hand()
    console.print(joint_table(hand))
    console.print(channel_table(hand))
    poses = render_poses(hand, ["open", "fist", "point", "spread"], out / "hand.png")
    console.print(f"wrote {poses}")
    bottle = load("bottle_550ml")
    grasp, motion = plan_grasp_motion(hand, bottle, "schlesinger/cylindrical")
    console.print(
        f"grasp {grasp.posture} of {bottle.name} ({bottle.mass:.2f} kg): "
        f"{len(grasp.contacts)} contacts, force closure {grasp.force_closure}, "
        f"epsilon {grasp.quality.epsilon_l1:.3f}, penetration {grasp.penetration * 1e3:.2f} mm, "
        f"holds up to {grasp.max_object_mass:.2f} kg in all 6 gravity directions"
    )
    console.print(f"wrote {render_grasp(hand, bottle, grasp, out / 'grasp.png')}")
    phases = list(dict.fromkeys(p.phase.value for p in motion.phases))
    console.print(f"motion: {len(motion.times)} collision-checked samples, {' -> '.join(phases)}")
    try:
        schedule = compile_schedule(hand, Trajectory.from_samples(motion))
    except CyjplanError as failure:
        console.print(f"[yellow]schedule not compiled:[/yellow] {failure}")
    else:
        violations = validate_schedule(hand, schedule)
        console.print(
            f"schedule: {len(schedule.events)} events over {schedule.duration:.1f} s, "
            f"{len(violations)} violations; wrote {schedule.save(out / 'schedule.json')} and "
            f"{write_gantt(schedule, out / 'gantt.png', hand)}"
        )
        _demo_simulation(hand, bottle, schedule, grasp, out)
    console.print(f"demo done in {time.perf_counter() - started:.1f} s")


def _demo_simulation(hand: Hand, bottle, schedule, grasp, out: Path) -> None:
    from ..sim import validate

    try:
        report = validate(hand, bottle, schedule, posture=grasp.posture)
    except CyjplanError as failure:
        console.print(f"[yellow]simulation not run:[/yellow] {failure}")
        return
    console.print(f"MuJoCo: {report.summary()}")
