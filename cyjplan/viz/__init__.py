"""A 3D viewer in the browser (viser, the ``viz`` extra): grasps, motions and schedules.

>>> import cyjplan, cyjplan.viz
>>> hand = cyjplan.load_hand()
>>> grasp = cyjplan.plan_grasp(hand, "bottle_550ml", "schlesinger/cylindrical")
>>> server = cyjplan.viz.show(hand, grasp, "bottle_550ml")   # open the printed address
>>> cyjplan.viz.save_screenshot(server, "grasp.png")          # headless Chromium
>>> server.stop()

The scene (:mod:`~cyjplan.viz.scene`) needs only the core dependencies; drawing it
(:mod:`~cyjplan.viz.server`) needs viser, and :class:`~cyjplan.exceptions.MissingExtra` says
how to install it when it is missing. ``import cyjplan`` never imports this package.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from ..exceptions import InvalidInput
from ..grasp import Grasp, read_grasp
from ..hand import Hand
from ..objects import GraspObject, load
from ..schedule import Schedule
from .scene import (
    HandState,
    ViewScene,
    grasp_scene,
    motion_states,
    planned_scene,
    record_scene,
    schedule_scene,
)
from .screenshot import screenshot

__all__ = [
    "HandState",
    "ViewScene",
    "file_scene",
    "grasp_scene",
    "motion_states",
    "planned_scene",
    "record_scene",
    "save_screenshot",
    "schedule_scene",
    "screenshot",
    "serve",
    "show",
]


def serve(scene: ViewScene, host: str = "127.0.0.1", port: int = 8080) -> Any:
    """Start the viewer on ``scene``; returns the ``viser.ViserServer`` (:mod:`.server`).

    Raises:
        MissingExtra: viser is not installed (``pip install "cyjplan[viz]"``).
    """
    from .server import serve as start

    return start(scene, host, port)


def show(hand: Hand, grasp: Grasp | None = None, obj: GraspObject | str | None = None,
         motion: Any = None, schedule: Schedule | None = None, port: int = 8080) -> Any:
    """Show a grasp (with its motion) or a schedule in the browser; returns the server.

    Args:
        hand: The hand.
        grasp: A grasp (:func:`cyjplan.plan_grasp`).
        obj: The object (a catalogue name or the object); the grasp's catalogue object if
            None.
        motion: The grasp's motion (:func:`cyjplan.plan_motion`): a slider over its phases.
        schedule: A schedule instead of a grasp: its planned path.
        port: TCP port of the page.
    """
    if isinstance(obj, str):
        obj = load(obj)
    if grasp is not None:
        if obj is None:
            obj = load(grasp.object)
        states = motion_states(motion) if motion is not None else ()
        return serve(grasp_scene(hand, grasp, obj, states), port=port)
    if schedule is not None:
        return serve(schedule_scene(hand, schedule, obj), port=port)
    raise InvalidInput("show() needs a grasp or a schedule")


def file_scene(hand: Hand, path: str | Path, obj: GraspObject | None = None,
               posture: str | None = None) -> ViewScene:
    """The scene of a grasp file (``cyjplan.grasp``) or a schedule file (``cyjplan.schedule``).

    Args:
        hand: The hand.
        path: The JSON file.
        obj: For a schedule: the object it grasps (none drawn if None).
        posture: For a schedule: the posture (for the object's support).

    Raises:
        InvalidInput: The file is neither (its own format error when it says it is one).
    """
    try:
        kind = json.loads(Path(path).read_bytes()).get("format")
    except (OSError, ValueError, AttributeError) as e:
        raise InvalidInput(f"cannot read {path} as a grasp or schedule JSON file: {e}") from e
    if kind == "cyjplan.grasp":
        return record_scene(hand, read_grasp(path))
    if kind == "cyjplan.schedule":
        return schedule_scene(hand, Schedule.load(path), obj, posture)
    raise InvalidInput(f"{path}: format {kind!r} is neither 'cyjplan.grasp' nor "
                       "'cyjplan.schedule'")


def save_screenshot(server: Any, path: str | Path, size: tuple[int, int] = (1280, 800)
                    ) -> Path:
    """Picture of a running viewer from headless Chromium (:func:`.screenshot.screenshot`)."""
    from .server import url

    return screenshot(url(server), path, size)
