"""Validation scenes compiled once and reused, per (hand, object, settings, seed, mass, support).

Compiling the scene (the hand's MJCF, the object's convex parts as meshes, the tendons) costs
a few tenths of a second, as much as several seconds of simulation; a caller that validates
several grasps of one object (candidates in turn, a benchmark's repeats) compiles it once.
A run changes a few fields of the model (gravity in the test, the SMA force ranges, the
noslip iterations): :func:`scene_for` puts them back to the compiled values before handing a
cached scene out, so a run on a reused scene is the run on a fresh one.

Units: [m], [kg].
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..grasp.support import Support
from ..hand import Hand
from ..objects import GraspObject
from .scene import Scene, build_scene
from .settings import STANDARD_GRAVITY, SimSettings

CACHE_SIZE = 24
"""Scenes kept (least recently used dropped first): 1-3 MB of model each, so a worker that runs
a suite keeps the scene of every grasp of the canonical set (22; 16 objects)."""


@dataclass(frozen=True, eq=False)
class _Entry:
    hand: Hand  # kept alive: the key holds their ids
    obj: GraspObject
    scene: Scene
    forcerange: np.ndarray  # the compiled actuator force ranges [N]


_CACHE: OrderedDict[tuple, _Entry] = OrderedDict()


def scene_for(hand: Hand, obj: GraspObject, settings: SimSettings, seed: int,
              object_mass: float | None, support: Support) -> Scene:
    """:func:`cyjplan.sim.scene.build_scene`'s scene, compiled once and reset for each run."""
    key = (id(hand), id(obj), settings, seed, object_mass, support)
    entry = _CACHE.get(key)
    if entry is None or entry.hand is not hand or entry.obj is not obj:
        scene = build_scene(hand, obj, settings, seed=seed, object_mass=object_mass,
                            support=support)
        entry = _Entry(hand, obj, scene, np.array(scene.model.actuator_forcerange))
        _CACHE[key] = entry
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(key)
    reset(entry.scene, entry.forcerange)
    return entry.scene


def reset(scene: Scene, forcerange: np.ndarray) -> None:
    """The model fields a run changes, back to their compiled values."""
    model: Any = scene.model
    model.opt.gravity[:] = [0.0, 0.0, -STANDARD_GRAVITY]
    model.opt.noslip_iterations = scene.settings.noslip_iterations
    model.actuator_forcerange[:] = forcerange


def clear() -> None:
    """Forget every cached scene."""
    _CACHE.clear()
