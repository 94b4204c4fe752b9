r"""DexGraspNet's test of a held grasp: gravity turned to each of six directions in turn.

From the held state, gravity is turned to each of the six directions :math:`\pm x, \pm y,
\pm z` of the world (the object's initial frame) for :attr:`SimSettings.test_time`, the hand
still; each direction starts from the same held state. A direction passes when the object's
pose relative to the palm moved less than :attr:`SimSettings.max_displacement` (2 cm, its
centre of mass) and rotated less than :attr:`SimSettings.max_rotation` (15 deg) at the end of
the test. A test whose object has already moved :data:`EARLY_STOP` times the allowed
displacement is stopped early (it cannot pass). A prehensile posture needs all six; a
non-prehensile one (hook, platform) only world :math:`-z` (:func:`required_directions`).

Units: [m], [rad], [s], [m/s^2].
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .actuation import Player
from .lanes import run_directions, test_threads
from .recorder import Recorder
from .report import DirectionResult
from .scene import Scene
from .settings import STANDARD_GRAVITY
from .stepping import Records, run_until

if TYPE_CHECKING:  # the camera imports the renderer: only when a video is made
    from .camera import VideoFrames

DIRECTIONS: tuple[tuple[float, float, float], ...] = (
    (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0),
    (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0),
)
"""The test's gravity directions (world frame): +x, +y, +z, -x, -y, -z."""
EARLY_STOP = 3.0
"""A test stops once the displacement exceeds this many times the allowed one."""


def required_directions(posture: Any) -> tuple[bool, ...]:
    """Per direction of :data:`DIRECTIONS`, whether success needs it for ``posture``.

    All six for a prehensile posture (or None); world -z alone for a non-prehensile one.
    """
    if posture is None or getattr(posture, "prehensile", True):
        return (True,) * len(DIRECTIONS)
    return tuple(d == (0.0, 0.0, -1.0) for d in DIRECTIONS)


def rotation_angle(R: np.ndarray) -> float:
    """The angle [rad] of a rotation matrix, in [0, pi]."""
    return float(math.acos(min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))))


def pose_change(before: np.ndarray, after: np.ndarray) -> tuple[float, float]:
    """Translation [m] and rotation angle [rad] from pose ``before`` to ``after`` (4x4)."""
    return (float(np.linalg.norm(after[:3, 3] - before[:3, 3])),
            rotation_angle(before[:3, :3].T @ after[:3, :3]))


def gravity_test(scene: Scene, data: Any, player: Player, recorder: Recorder,
                 frames: VideoFrames | None, start: float,
                 required: tuple[bool, ...]) -> tuple[DirectionResult, ...]:
    """Run the six directions from the held state in ``data`` at ``start`` [s].

    Each direction starts from that state (physics and actuators); gravity is put back
    down at the end, ``data`` and the player left at the end of the last direction. Without
    a video the directions run on :func:`test_threads` threads (:mod:`cyjplan.sim.lanes`:
    each on its own copy of the model, the records folded in the directions' order): the
    same numbers as one after the other.

    Args:
        scene: The scene.
        data: The held state (``mujoco.MjData``).
        player: The actuators (they keep playing the schedule's end: holding).
        recorder: Records the tests too (tensions, penetrations).
        frames: Video frames, or None.
        start: The schedule-clock time of the held state [s].
        required: Per direction, whether success needs it (:func:`required_directions`).
    """
    import mujoco

    state = mujoco.mjtState.mjSTATE_INTEGRATION
    saved = np.zeros(mujoco.mj_stateSize(scene.model, state))
    mujoco.mj_getState(scene.model, data, saved, state)
    saved_player = player.snapshot()
    reference = scene.object_in_palm(data)
    threads = test_threads()
    if frames is None and threads > 1 and recorder.quiet_after(start):
        results = run_directions(scene, data, player, recorder, start, reference,
                                 tuple(zip(DIRECTIONS, required, strict=True)), threads,
                                 one_direction)
    else:
        results = []
        for direction, needed in zip(DIRECTIONS, required, strict=True):
            mujoco.mj_setState(scene.model, data, saved, state)
            mujoco.mj_forward(scene.model, data)
            player.restore(saved_player)
            results.append(one_direction(scene, data, player, recorder, frames, start,
                                         reference, direction, needed))
    scene.model.opt.gravity[:] = [0.0, 0.0, -STANDARD_GRAVITY]
    return tuple(results)


def one_direction(scene: Scene, data: Any, player: Player, recorder: Records,
                  frames: VideoFrames | None, start: float, reference: np.ndarray,
                  direction: tuple[float, float, float], needed: bool) -> DirectionResult:
    """Gravity along ``direction`` for the test time; the object's move against the palm."""
    settings = scene.settings
    scene.model.opt.gravity[:] = STANDARD_GRAVITY * np.asarray(direction)
    peak = [0.0]

    def watch(_t: float) -> bool:
        moved = scene.object_in_palm(data)
        shift = float(np.linalg.norm(moved[:3, 3] - reference[:3, 3]))
        peak[0] = max(peak[0], shift)
        return shift > EARLY_STOP * settings.max_displacement

    reached = run_until(scene, data, player, None, start, start + settings.test_time, recorder,
                        frames, watch)
    displacement, rotation = pose_change(reference, scene.object_in_palm(data))
    passed = displacement < settings.max_displacement and rotation < settings.max_rotation
    return DirectionResult(direction, displacement, rotation, peak[0], reached - start, passed,
                           needed)
