"""``view``: a grasp file, a schedule file, or a grasp planned on the spot, in the browser."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from ..exceptions import InvalidInput
from ..hand import load_hand
from .common import UP, UpAxis, console, target_object


def view(
    target: str = typer.Argument(..., metavar="GRASP.json|SCHEDULE.json|OBJECT",
                                 help="A grasp file, a schedule file, or an object to plan."),
    posture: str | None = typer.Argument(None, help="With OBJECT: the posture id to plan."),
    screenshot: Path | None = typer.Option(None, "--screenshot",
                                           help="Write a PNG of the page and exit."),
    obj: str | None = typer.Option(None, "--object",
                                   help="With a schedule: the object it grasps."),
    mass: float = typer.Option(0.2, help="Mass \\[kg] of a mesh file's object."),
    scale: float = typer.Option(1.0, help="Mesh file units to metres (0.001 for mm)."),
    up: UpAxis = UP,
    seed: int = typer.Option(0, help="With OBJECT: random seed of the grasp's starts."),
    port: int = typer.Option(8080, help="TCP port of the page (localhost)."),
) -> None:
    """Show a grasp, its motion's phases and its tensions, or a schedule, in the browser."""
    from ..viz import file_scene, planned_scene, save_screenshot, serve

    hand = load_hand()
    if target.endswith(".json"):
        held = target_object(obj, mass, scale, up) if obj else None
        scene = file_scene(hand, target, held, posture)
    elif posture is None:
        raise InvalidInput("view OBJECT needs a POSTURE (or give a GRASP.json / SCHEDULE.json)")
    else:
        scene = planned_scene(hand, target_object(target, mass, scale, up), posture, seed)
    server = serve(scene, port=port)
    address = f"http://127.0.0.1:{server.get_port()}/"
    try:
        if screenshot is not None:
            console.print(f"wrote {save_screenshot(server, screenshot)}")
            return
        console.print(f"{scene.title}\nviewer at {address} (Ctrl-C ends it)", markup=False)
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
