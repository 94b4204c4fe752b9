"""Stepping a validation scene: actuator controls, the mount on its path, physics, records.

Units: [s], [m].
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import SimulationError
from .actuation import Player
from .recorder import Recorder
from .scene import Scene
from .wrist_path import WristPath

if TYPE_CHECKING:  # the camera imports the renderer: only when a video is made
    from .camera import VideoFrames


def run_until(scene: Scene, data: Any, player: Player | None, wrist: WristPath | None,
              start: float, end: float, recorder: Recorder | None,
              frames: VideoFrames | None = None,
              watch: Callable[[float], bool] | None = None) -> float:
    """Step from ``start`` to ``end`` [s] (schedule clock); returns the time reached [s].

    Every control period the player sets the actuators (none: they hold), the mount follows
    ``wrist`` (none: it stays), then the recorder and the video take the tick; ``watch(t)``
    returning True stops early.

    Raises:
        SimulationError: The state is no longer finite (the simulation diverged).
    """
    import mujoco

    model = scene.model
    settings = scene.settings
    steps = settings.steps_per_control
    period = steps * settings.timestep
    t = start
    while t < end - 1e-9:
        if player is not None:
            player.control(data)
        if wrist is not None and wrist.moving(t, t + period):
            positions, quaternions = wrist.at_many(t + settings.timestep * np.arange(1, steps + 1))
            for k in range(steps):
                _put_mount(scene, data, positions[k], quaternions[k])
                mujoco.mj_step(model, data)
        elif wrist is not None:
            _put_mount(scene, data, *wrist.at(t + period))
            mujoco.mj_step(model, data, steps)
        else:
            mujoco.mj_step(model, data, steps)
        t += period
        if player is not None:
            player.check_overload(data)
        if not np.all(np.isfinite(data.qpos)):
            raise SimulationError(
                f"the simulation diverged at t = {t:.3f} s: try a smaller SimSettings.timestep",
                t)
        if recorder is not None:
            recorder.record(data, t, period)
        if frames is not None:
            frames.capture(data, t)
        if watch is not None and watch(t):
            break
    return t


def _put_mount(scene: Scene, data: Any, position: np.ndarray, quaternion: np.ndarray) -> None:
    data.mocap_pos[scene.palm_mocap] = position
    data.mocap_quat[scene.palm_mocap] = quaternion
