"""Grasps: ``plan`` one, ``validate`` one in MuJoCo (plan -> motion -> schedule -> simulation)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..exceptions import GraspNotFound
from .common import UP, UpAxis, console, load_hand, target_object, titled_table, write_json

OBJECT = typer.Argument(..., metavar="OBJECT", help="Catalog name or a mesh file.")
POSTURE = typer.Argument(..., help="Posture id, e.g. schlesinger/cylindrical.")
MASS = typer.Option(0.2, help="Mass \\[kg] of a mesh file's object.")
SCALE = typer.Option(1.0, help="A mesh file's unit in \\[m] (0.001 for mm).")
"""The arguments and options ``plan`` and ``validate`` share."""


def plan(
    obj: str = OBJECT,
    posture: str = POSTURE,
    seed: int = typer.Option(0, help="Random seed of the starts."),
    mass: float = MASS,
    scale: float = SCALE,
    up: UpAxis = UP,
    render_to: Path | None = typer.Option(None, "--render", help="PNG of the grasp."),
    json_path: Path | None = typer.Option(None, "--json",
                                          help="Write the grasp as JSON (cyjplan view reads it)."),
) -> None:
    """Plan a grasp of OBJECT in POSTURE and print its contacts and quality."""
    from ..grasp.planner import plan_grasp

    hand = load_hand()
    target = target_object(obj, mass, scale, up)
    try:
        grasp = plan_grasp(hand, target, posture, seed=seed)
    except GraspNotFound as failure:
        if render_to is not None and failure.best is not None:
            from ..render import render_grasp

            path = render_grasp(hand, target, failure.best, render_to, failure=str(failure))
            console.print(f"wrote {path} (the best attempt, which fails)")
        if json_path is not None and failure.best is not None:
            path = failure.best.save(json_path, hand, target, scale=_file_scale(obj, scale))
            console.print(f"wrote {path} (the best attempt, which fails)")
        raise
    table = titled_table(f"{grasp.posture} on {grasp.object}: {len(grasp.contacts)} contacts",
                         ("link", "x [mm]", "y [mm]", "z [mm]", "distance [mm]"))
    for c in grasp.contacts:
        table.add_row(c.link, *(f"{v * 1e3:.1f}" for v in c.position), f"{c.distance * 1e3:.2f}")
    console.print(table)
    console.print(
        f"force closure {grasp.force_closure}, epsilon (L1) {grasp.quality.epsilon_l1:.4f}, "
        f"penetration {grasp.penetration * 1e3:.2f} mm, holds up to "
        f"{grasp.max_object_mass:.3f} kg ({'feasible' if grasp.feasible else 'NOT feasible'} "
        f"for {target.mass:.3f} kg), planned in {grasp.solve_time:.2f} s"
    )
    if render_to is not None:
        from ..render import render_grasp

        console.print(f"wrote {render_grasp(hand, target, grasp, render_to)}")
    if json_path is not None:
        _save_grasp(hand, target, grasp, json_path, _file_scale(obj, scale))


def _file_scale(obj: str, scale: float) -> float | None:
    """The scale to record for a mesh file (None for a catalogue object)."""
    return scale if Path(obj).suffix else None


def _save_grasp(hand, target, grasp, path: Path, scale: float | None) -> None:
    """Write the grasp file, with its motion's states when a motion is found."""
    from ..exceptions import NoSolutionFound
    from ..motion import plan_motion

    try:
        motion = plan_motion(hand, target, grasp)
    except NoSolutionFound as failure:
        console.print(f"no motion ({failure}): the file holds the grasp only", markup=False)
        motion = None
    console.print(f"wrote {grasp.save(path, hand, target, motion, scale=scale)}")


def validate_command(
    obj: str = OBJECT,
    posture: str = POSTURE,
    seed: int = typer.Option(0, help="Seed of the grasp's starts and the object's placement."),
    mass: float = MASS,
    scale: float = SCALE,
    up: UpAxis = UP,
    render_to: Path | None = typer.Option(None, "--render", help="PNG of the lifted grasp."),
    video: Path | None = typer.Option(None, "--video", help="MP4 of the run (needs imageio)."),
    json_path: Path | None = typer.Option(None, "--json", help="Write the report as JSON."),
) -> None:
    """Plan, compile and simulate a grasp in MuJoCo: lift, hold, six gravity directions."""
    from ..grasp.planner import plan_grasp
    from ..motion import plan_motion
    from ..schedule import compile_schedule
    from ..sim import validate

    hand = load_hand()
    target = target_object(obj, mass, scale, up)
    grasp = plan_grasp(hand, target, posture, seed=seed)
    schedule = compile_schedule(hand, plan_motion(hand, target, grasp))
    report = validate(hand, target, schedule, posture=posture, seed=seed, render=render_to,
                      video=video)
    console.print(report.summary(), markup=False, highlight=False)
    console.print(f"grasp: holds up to {grasp.max_object_mass:.3f} kg (object "
                  f"{target.mass:.3f} kg)")
    for path in (render_to, video):
        if path is not None:
            console.print(f"wrote {path}")
    if json_path is not None:
        write_json(json_path, report.as_dict())
    if not report.success:
        raise typer.Exit(1)
