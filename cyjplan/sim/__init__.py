"""MuJoCo validation: play an actuator schedule on the simulated hand and test the grasp.

The only package of cyjplan that imports MuJoCo (and only when its functions run). The scene
(:mod:`~cyjplan.sim.scene`), the actuators as the hardware drives them
(:mod:`~cyjplan.sim.actuation`), the run and DexGraspNet's six-direction test
(:mod:`~cyjplan.sim.validation`), pictures (:mod:`~cyjplan.sim.render`).
"""

from ..exceptions import SimulationError
from .actuation import Event, Player, schedule_events
from .scene import Scene, SimSettings, build_scene
from .validation import DIRECTIONS, DirectionResult, SimReport, validate

__all__ = [
    "DIRECTIONS",
    "DirectionResult",
    "Event",
    "Player",
    "Scene",
    "SimReport",
    "SimSettings",
    "SimulationError",
    "build_scene",
    "schedule_events",
    "validate",
]
