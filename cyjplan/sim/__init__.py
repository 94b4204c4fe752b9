"""MuJoCo validation: play an actuator schedule on the simulated hand and test the grasp.

The only package of cyjplan that imports MuJoCo (and only when its functions run). The scene
(:mod:`~cyjplan.sim.scene`), the actuators as the hardware drives them
(:mod:`~cyjplan.sim.actuation`), the run and DexGraspNet's six-direction test
(:mod:`~cyjplan.sim.validation`; its steps: :mod:`~cyjplan.sim.stepping`,
:mod:`~cyjplan.sim.lift`, :mod:`~cyjplan.sim.gravity_test`, :mod:`~cyjplan.sim.report`),
pictures and video (:mod:`~cyjplan.sim.camera`).
"""

from ..exceptions import SimulationError
from .actuation import Event, Player, schedule_events
from .gravity_test import DIRECTIONS
from .report import DirectionResult, SimReport
from .scene import Scene, build_scene
from .settings import SimSettings
from .validation import validate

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
