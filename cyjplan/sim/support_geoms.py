"""What the object of a validation scene rests on, as world geoms named ``table*``.

The planner's support (:func:`cyjplan.grasp.support.support_of`): a table (a box whose top is
the object's lowest point), a post (with three round-tipped studs for a ball, which it
rests on alone: :func:`stud_geometry`), a pen cup (smooth walls,
friction :data:`HOLDER_FRICTION`, whatever the object's), or nothing for an object put on the
palm (:func:`cyjplan.sim.object_body.add_object_hold`). Under every one of them, and under
nothing, lies the **floor** (:func:`add_floor`, the world geom ``floor``,
:data:`FLOOR_DEPTH` below the support's top), so an object the hand drops or knocks off lands
somewhere and is reported as dropped (:func:`on_floor`) rather than falling for ever.

Units: [m].
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..grasp.support import HOLDER_WALL, ROUNDNESS, STAND_HEIGHT, STUD_RADIUS, Support

TABLE_SIZE = (0.6, 0.6, 0.02)
"""Table box size (x, y, thickness) in [m]."""
HOLDER_STAVES = 16  # boxes around a holder's tube
HOLDER_FRICTION = 0.3  # a smooth plastic pen cup: its walls' friction overrides the object's
COLOR = [0.55, 0.45, 0.35, 1.0]  # RGBA of the supports
FLOOR_DEPTH = STAND_HEIGHT
"""Depth [m] of the floor below the support's top (the object's lowest point): a post's
foot."""
FLOOR_COLOR = [0.35, 0.35, 0.38, 1.0]


def add_floor(spec: Any, support: Support, friction: list[float]) -> None:
    """The floor: a plane (world geom ``floor``) :data:`FLOOR_DEPTH` below ``support.top``.

    Args:
        spec: The ``mujoco.MjSpec`` of the scene.
        support: The object's support (any kind, ``"hand"`` too).
        friction: MuJoCo's friction triple (the object's).
    """
    import mujoco

    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2.0, 2.0, 0.05],
        pos=[0.0, 0.0, support.top - FLOOR_DEPTH], friction=friction, condim=3,
        rgba=FLOOR_COLOR)


def on_floor(model: Any, data: Any, body: int) -> bool:
    """Whether ``body`` (the object) touches the world geom ``floor``: it was dropped."""
    floor = model.geom("floor").id
    ncon = data.ncon
    if not ncon:
        return False
    geoms = np.asarray(data.contact.geom[:ncon])
    bodies = np.asarray(model.geom_bodyid)[geoms]
    touching = ((geoms[:, 0] == floor) & (bodies[:, 1] == body)) | \
        ((geoms[:, 1] == floor) & (bodies[:, 0] == body))
    return bool(np.any(touching))


def add_support(spec: Any, support: Support, friction: list[float]) -> None:
    """The table, the post (with studs for round objects) or the pen cup: world geoms table*.

    Args:
        spec: The ``mujoco.MjSpec`` of the scene.
        support: The support (not ``"hand"``).
        friction: MuJoCo's friction triple of a table or post (the object's).
    """
    import mujoco

    if support.kind == "table":
        size = np.array(TABLE_SIZE) / 2
        spec.worldbody.add_geom(
            name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=size.tolist(),
            pos=[0.0, 0.0, support.top - size[2]], friction=friction, condim=3, rgba=COLOR)
    elif support.kind == "holder":
        _add_holder(spec, support)
    else:
        _add_post(spec, support, friction)


def _add_holder(spec: Any, support: Support) -> None:
    """A pen cup: a bottom disc and :data:`HOLDER_STAVES` boxes around it, smooth."""
    import mujoco

    ring = support.radius + 0.5 * HOLDER_WALL
    half = 0.5 * support.height
    spec.worldbody.add_geom(
        name="table", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[support.radius + HOLDER_WALL, 0.005, 0], pos=[0.0, 0.0, support.top - 0.005],
        friction=[HOLDER_FRICTION, 0.0, 0.0], condim=3, rgba=COLOR, priority=2)
    for k in range(HOLDER_STAVES):
        angle = 2 * math.pi * k / HOLDER_STAVES
        spec.worldbody.add_geom(
            name=f"table_stave_{k}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * HOLDER_WALL, 1.1 * math.pi * ring / HOLDER_STAVES, half],
            pos=[ring * math.cos(angle), ring * math.sin(angle), support.top + half],
            quat=[math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)],
            friction=[HOLDER_FRICTION, 0.0, 0.0], condim=3, rgba=COLOR, priority=2)


def _add_post(spec: Any, support: Support, friction: list[float]) -> None:
    """A post :data:`~cyjplan.grasp.support.STAND_HEIGHT` high, with three studs for a ball."""
    import mujoco

    top = support.top
    if support.studs:
        top = _add_studs(spec, support, friction)
    half = 0.5 * STAND_HEIGHT
    spec.worldbody.add_geom(
        name="table", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[support.radius, half, 0],
        pos=[0.0, 0.0, top - half], friction=friction, condim=3, rgba=COLOR)


def stud_geometry(support: Support) -> tuple[float, float]:
    r"""Height of the studs' tip centres and of the post's top under them [m] (object frame).

    The ball (radius :math:`R = \sqrt{top^2 + r^2}`, ``support.top`` being the height at
    which it meets a circle of the post's radius :math:`r`) touches each stud's round tip
    (radius :math:`r_s`) where its centre is :math:`R + r_s` from the ball's:
    :math:`z_c = -\sqrt{(R + r_s)^2 - r^2}`. The post's top lies below the ball's lowest
    point, by the roundness a ball may lack (:data:`ROUNDNESS`) and a stud's radius, so the
    ball rests on the three tips only: a ball resting on the flat top besides the studs
    rolls on its facets (a faceted 70 mm ball rolled 4 mm off its post in 0.3 s).
    """
    r, rs = support.radius, STUD_RADIUS
    R = math.hypot(support.top, r)
    tip = -math.sqrt((R + rs) ** 2 - r * r)
    return tip, min(tip, -R * (1.0 + ROUNDNESS) - rs)


def _add_studs(spec: Any, support: Support, friction: list[float]) -> float:
    """Three pins with round tips on the post's rim (a ball's support); the post's top [m]."""
    import mujoco

    tip, top = stud_geometry(support)
    half = 0.5 * (tip - top)
    for k in range(3):
        angle = 2 * math.pi * k / 3
        spec.worldbody.add_geom(
            name=f"table_stud_{k}", type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            size=[STUD_RADIUS, max(half, 1e-6), 0], friction=friction, condim=3, rgba=COLOR,
            pos=[support.radius * math.cos(angle), support.radius * math.sin(angle),
                 top + half])
    return top
