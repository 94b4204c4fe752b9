"""Stepping a validation scene: actuator controls, the mount on its path, physics, records.

Units: [s], [m].
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from ..exceptions import SimulationError
from .actuation import Player
from .scene import Scene
from .wrist_path import WristPath

if TYPE_CHECKING:  # the camera imports the renderer: only when a video is made
    from .camera import VideoFrames


class Records(Protocol):
    """What takes every tick (:class:`~cyjplan.sim.recorder.Recorder`)."""

    def record(self, data: Any, t: float, period: float) -> None:
        """Take the tick at ``t`` [s] from ``data``; ``period`` [s] since the last."""


def run_until(scene: Scene, data: Any, player: Player | None, wrist: WristPath | None,
              start: float, end: float, recorder: Records | None,
              frames: VideoFrames | None = None,
              watch: Callable[[float], bool] | None = None) -> float:
    """Step from ``start`` to ``end`` [s] (schedule clock); returns the time reached [s].

    Every control period the player sets the actuators (none: they hold), the mount follows
    ``wrist`` (none: it stays), then the recorder and the video take the tick; ``watch(t)``
    returning True stops early. The mount's poses of all ticks are computed before the first.

    Raises:
        SimulationError: The state is no longer finite (the simulation diverged).
    """
    import mujoco

    model = scene.model
    steps = scene.settings.steps_per_control
    period = steps * scene.settings.timestep
    ticks = tick_times(start, end, period)
    timestep = scene.settings.timestep
    mount = None if wrist is None else _Mount(wrist, ticks, period, timestep, steps)
    mocap_pos, mocap_quat = data.mocap_pos[scene.palm_mocap], data.mocap_quat[scene.palm_mocap]
    qpos = data.qpos
    t = start
    for k in range(len(ticks) - 1):
        if player is not None:
            player.control(data)
        if mount is None:
            mujoco.mj_step(model, data, steps)
        elif mount.moving[k]:
            positions, quaternions = mount.poses(k)
            for j in range(steps):
                mocap_pos[:] = positions[j]
                mocap_quat[:] = quaternions[j]
                mujoco.mj_step(model, data)
        else:
            mocap_pos[:], mocap_quat[:] = mount.held(k)
            mujoco.mj_step(model, data, steps)
        t = ticks[k + 1]
        if player is not None:
            player.check_overload(data)
        if not np.isfinite(qpos).all():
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


def tick_times(start: float, end: float, period: float) -> list[float]:
    """The tick times from ``start`` [s], ``period`` [s] apart, up to ``end`` (within 1 ns).

    Made by repeated additions, as the loop's clock always was.
    """
    ticks = [start]
    t = start
    while t < end - 1e-9:
        t += period
        ticks.append(t)
    return ticks


class _Mount:
    """The mount's poses on ``wrist`` for the control ticks that start at ``ticks[:-1]``.

    Each tick is ``period`` [s] long: ``steps`` physics steps of ``timestep`` [s].
    A tick during which the path moves sets the mount at every step (the poses of all such
    ticks from one :meth:`WristPath.at_many` call); any other, once, at the tick's end.
    """

    def __init__(self, wrist: WristPath, ticks: list[float], period: float, timestep: float,
                 steps: int):
        self.wrist, self.ticks, self.period = wrist, ticks, period
        starts = np.array(ticks[:-1])
        self.moving = _moving(wrist, starts, starts + period)
        self._row = np.cumsum(self.moving) - 1
        times = starts[self.moving][:, None] + timestep * np.arange(1, steps + 1)
        positions, quaternions = wrist.at_many(times.ravel()) if len(times) else (
            np.zeros((0, 3)), np.zeros((0, 4)))
        self._positions = positions.reshape(len(times), steps, 3)
        self._quaternions = quaternions.reshape(len(times), steps, 4)

    def poses(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Tick ``k``'s mount positions (steps, 3) [m] and quaternions (steps, 4)."""
        row = self._row[k]
        return self._positions[row], self._quaternions[row]

    def held(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Tick ``k``'s mount pose: position [m] and quaternion at its end."""
        return self.wrist.at(self.ticks[k] + self.period)


def _moving(wrist: WristPath, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """``wrist.moving(start, end)`` of every tick, asked once per span of samples.

    The answer depends only on the samples the tick spans.
    """
    last = len(wrist.times) - 1
    first = np.maximum(np.searchsorted(wrist.times, starts, side="right") - 1, 0)
    after = np.minimum(np.searchsorted(wrist.times, ends, side="left"), last)
    spans, tick, which = np.unique(np.stack([first, after], axis=1), axis=0,
                                   return_index=True, return_inverse=True)
    answers = np.array([wrist.moving(float(starts[k]), float(ends[k])) for k in tick], dtype=bool)
    return answers[which.ravel()] if len(spans) else np.zeros(0, dtype=bool)
