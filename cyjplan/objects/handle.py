"""A handle to hook: the bar of a loop (a mug's handle), given or found from the mesh.

:func:`find_handle` slices the object across each of its axes. In a slice through a mug's
handle, the handle's bar is a small island of material apart from the body's section; over
consecutive slices the islands line up along the bar. The longest such run that leaves a gap
a finger passes through, on a mesh with a through-hole (genus >= 1), is the bar: its centre,
its direction (the slicing axis) and the direction from it towards the body (where the fingers
go) make the :class:`Handle`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import shapely
import trimesh

from ..exceptions import InvalidInput

if TYPE_CHECKING:
    from .grasp_object import GraspObject

#: Clear gap [m] between bar and body that a finger passes through.
MIN_GAP = 0.010
#: Shortest bar [m] worth hooking (one finger's width and some).
MIN_BAR = 0.020
#: Thickest bar section [m] a hook closes around.
MAX_BAR = 0.040
#: An island is the bar if its area is under this fraction of the body's section.
ISLAND_FRACTION = 0.35
SLICES = 40


@dataclass(frozen=True)
class Handle:
    """A bar to hook, in the object frame.

    Attributes:
        center: The bar's centre [m].
        axis: The bar's direction (unit).
        opening: Unit vector from the bar towards the free space the fingers pass through.
    """

    center: tuple[float, float, float]
    axis: tuple[float, float, float]
    opening: tuple[float, float, float]


class _Island(NamedTuple):
    height: float  # [m] along the slicing axis
    center: np.ndarray  # (2,) [m] in the slice's two other axes
    towards_body: np.ndarray  # (2,) unit


def _material(obj: GraspObject, axis: int, height: float) -> list[shapely.Polygon]:
    """The slice's faces that are material, in the coordinates of the two other axes."""
    normal = np.eye(3)[axis]
    lines = trimesh.intersections.mesh_plane(obj.mesh, normal, normal * height)
    if len(lines) == 0:
        return []
    others = [k for k in range(3) if k != axis]
    segments = shapely.linestrings(np.round(lines[:, :, others], 8))  # shared ends must match
    faces = shapely.get_parts(shapely.polygonize(segments))
    kept = []
    for face in faces:
        if face.area <= 0.0:
            continue
        inside = np.zeros(3)
        inside[others] = np.asarray(face.representative_point().coords[0])
        inside[axis] = height
        if obj.signed_distance(inside[None, :])[0] < 0.0:
            kept.append(face)
    return kept


def _island(faces: list[shapely.Polygon], height: float) -> _Island | None:
    if len(faces) < 2:
        return None
    faces = sorted(faces, key=lambda f: f.area, reverse=True)
    body, rest = shapely.union_all(faces[:1]), faces[1:]
    bar = max(rest, key=lambda f: f.area)
    low_x, low_y, high_x, high_y = bar.bounds
    if (bar.area > ISLAND_FRACTION * body.area or min(high_x - low_x, high_y - low_y) > MAX_BAR
            or bar.distance(body) < MIN_GAP):
        return None
    center = np.asarray(bar.centroid.coords[0])
    nearest = np.asarray(shapely.shortest_line(bar.centroid, body).coords[1])
    towards = nearest - center
    return _Island(height, center, towards / np.linalg.norm(towards))


def _longest_run(islands: list[_Island], step: float) -> list[_Island]:
    runs: list[list[_Island]] = []
    for island in islands:
        last = runs[-1][-1] if runs else None
        if (last is not None and island.height - last.height < 1.5 * step
                and np.linalg.norm(island.center - last.center) < 0.5 * MIN_BAR):
            runs[-1].append(island)
        else:
            runs.append([island])
    return max(runs, key=len) if runs else []


def on_mesh(obj: GraspObject, handle: Handle | None) -> Handle | None:
    """``handle`` if its bar's centre lies in the object's material, else None.

    A handle known by an object's name (a catalogue mug's) fits only that mesh: another mesh
    of the same name (a user's mug, its handle elsewhere) gets :func:`find_handle`'s instead
    of a bar in the air, which no hook closes on.
    """
    if handle is None:
        return None
    inside = obj.signed_distance(np.array([handle.center], dtype=float))[0] < 0.0
    return handle if inside else None


def find_handle(obj: GraspObject) -> Handle:
    """The bar of the object's handle loop, found from its mesh.

    Args:
        obj: The object (its mesh in the object frame, [m]).

    Returns:
        The :class:`Handle`: the bar's centre [m], direction and opening.

    Raises:
        InvalidInput: The mesh has no through-hole, or no bar that leaves a finger's gap
            (:data:`MIN_GAP`) over :data:`MIN_BAR`; the message asks for ``handle=``.
    """
    ask = ("pass the bar yourself: handle=Handle(center=(x, y, z) [m], axis=(...), opening=(...))"
           " in the object frame (cyjplan.objects.Handle)")
    genus = 1 - obj.mesh.euler_number // 2
    if genus < 1:
        raise InvalidInput(f"{obj.name} has no handle to hook: its mesh has no through-hole"
                           f" (genus 0); {ask}")
    best: tuple[float, int, list[_Island]] | None = None
    for axis in range(3):
        low, high = obj.bounds[:, axis]
        heights = np.linspace(low, high, SLICES + 2)[1:-1]
        step = float(heights[1] - heights[0])
        islands = [i for h in heights if (i := _island(_material(obj, axis, float(h)), h))]
        run = _longest_run(islands, step)
        span = (run[-1].height - run[0].height + step) if run else 0.0
        if run and span >= MIN_BAR and (best is None or span > best[0]):
            best = (span, axis, run)
    if best is None:
        raise InvalidInput(f"{obj.name}: no handle bar found in its mesh (a bar at least"
                           f" {MIN_BAR * 1e3:.0f} mm long, at most {MAX_BAR * 1e3:.0f} mm thick,"
                           f" {MIN_GAP * 1e3:.0f} mm clear of the body); {ask}")
    _, axis, run = best
    middle = run[len(run) // 4: len(run) - len(run) // 4] or run
    others = [k for k in range(3) if k != axis]
    center, opening, direction = np.zeros(3), np.zeros(3), np.zeros(3)
    center[axis] = 0.5 * (run[0].height + run[-1].height)
    center[others] = np.mean([i.center for i in middle], axis=0)
    opening[others] = np.mean([i.towards_body for i in middle], axis=0)
    direction[axis] = 1.0
    opening /= np.linalg.norm(opening)
    return Handle(tuple(center.tolist()), tuple(direction.tolist()),  # type: ignore[arg-type]
                  tuple(opening.tolist()))  # type: ignore[arg-type]
