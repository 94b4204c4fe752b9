"""The gravity test's six directions on several threads, with the serial run's numbers.

MuJoCo steps without Python's lock, so directions that start from one held state can run
side by side, each on a *lane*: its own copy of the model (a direction changes gravity, and
the player the SMA modules' force ranges) and its own ``MjData``, set to the held state as
the serial test sets it. What makes the result the serial one, bit for bit:

- the open-loop actuator rows the test reads (:class:`~cyjplan.sim.open_loop.OpenLoop`) are
  made before the threads start, by the same calls the first direction makes, so the threads
  only look them up (every direction replays the same ticks);
- each direction's ticks are kept (:meth:`~cyjplan.sim.recorder.Recorder.tick`) and folded
  into the recorder afterwards in the directions' order, as the serial test records them;
- the player and ``data`` are left as the last direction leaves them.

Units: [s].
"""

from __future__ import annotations

import copy
import dataclasses
import os
import queue
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from .actuation import Player
from .recorder import Recorder, Tick
from .report import DirectionResult
from .scene import Scene
from .stepping import tick_times

MAX_THREADS = 6
"""At most one thread per direction."""


def test_threads() -> int:
    """Threads for the gravity test: the cores this process may run on, at most six."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover (not Linux)
        cores = os.cpu_count() or 1
    return max(1, min(cores, MAX_THREADS))


class _Log:
    """A direction's ticks, kept to be folded into the recorder later."""

    def __init__(self, recorder: Recorder):
        self.recorder = recorder
        self.ticks: list[tuple[Tick, float]] = []

    def record(self, data: Any, t: float, period: float) -> None:
        self.ticks.append((self.recorder.tick(data), period))


def _prepare_rows(player: Player, start: float, end: float) -> None:
    """Make the open-loop rows of the ticks from ``start`` to ``end`` [s] (from the held state).

    The calls are :meth:`Player.control`'s, tick by tick, on a copy of the player's state.
    """
    probe = player.snapshot()
    for _ in range(len(tick_times(start, end, player.period)) - 1):
        probe.row = probe.loop.advance(probe.row, probe.time + player.period, player.period)
        probe.time = probe.loop.times[probe.row]


def run_directions(scene: Scene, data: Any, player: Player, recorder: Recorder, start: float,
                   reference: np.ndarray, directions: Sequence[tuple[tuple[float, float, float],
                                                                      bool]],
                   threads: int, one_direction: Callable[..., DirectionResult]
                   ) -> list[DirectionResult]:
    """The gravity test's directions from the held state in ``data`` (module docstring).

    Args:
        scene: The scene.
        data: The held state (``mujoco.MjData``); left at the end of the last direction.
        player: The actuators at the held state; left at the end of the last direction.
        recorder: Gets every direction's ticks, in the directions' order.
        start: The schedule-clock time of the held state [s].
        reference: The object's pose in the palm at the held state (4x4).
        directions: Per direction, gravity's direction and whether success needs it.
        threads: How many directions run at once.
        one_direction: Runs one direction: :func:`cyjplan.sim.gravity_test.one_direction`'s
            arguments and result.
    """
    import mujoco

    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.zeros(mujoco.mj_stateSize(scene.model, kind))
    mujoco.mj_getState(scene.model, data, saved, kind)
    held = player.snapshot()
    _prepare_rows(player, start, start + scene.settings.test_time)
    lanes: queue.Queue[tuple[Scene, Any]] = queue.Queue()
    for _ in range(min(threads, len(directions))):
        model = copy.copy(scene.model)
        lanes.put((dataclasses.replace(scene, model=model), mujoco.MjData(model)))

    def run(direction: tuple[float, float, float], needed: bool, last: bool
            ) -> tuple[DirectionResult, _Log, Player, Any]:
        lane, lane_data = lanes.get()
        try:
            mujoco.mj_setState(lane.model, lane_data, saved, kind)
            mujoco.mj_forward(lane.model, lane_data)
            own = copy.copy(player)
            own.scene, own.state = lane, held.copy()
            log = _Log(recorder)
            result = one_direction(lane, lane_data, own, log, None, start, reference,
                                   direction, needed)
            return result, log, own, copy.copy(lane_data) if last else None
        finally:
            lanes.put((lane, lane_data))

    with ThreadPoolExecutor(max_workers=min(threads, len(directions))) as pool:
        futures = [pool.submit(run, d, n, k == len(directions) - 1)
                   for k, (d, n) in enumerate(directions)]
        done = [f.result() for f in futures]
    for _, log, _, _ in done:
        for tick, period in log.ticks:
            recorder.fold(tick, period)
    _, _, last_player, last_data = done[-1]
    player.state = last_player.state
    mujoco.mj_copyData(data, scene.model, last_data)
    return [result for result, _, _, _ in done]
