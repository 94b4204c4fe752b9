"""Pictures of a simulated grasp: a camera on the scene, a PNG, and a video (imageio).

Offscreen through MuJoCo's renderer (``MUJOCO_GL=egl`` on machines without a display, the
default set by :mod:`cyjplan.render`, which draws the hand alone, outside a simulation). The
camera looks at the object from a few views fixed to the world; tendons are drawn (group 3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import RenderError
from ..render import label_tiles, offscreen_renderer, save_png
from .scene import Scene

# (azimuth, elevation) [deg] and distance [m] of the views, world frame
VIEWS = {
    "front": (90.0, -20.0, 0.42),
    "side": (0.0, -20.0, 0.42),
    "top": (135.0, -60.0, 0.42),
}


class SceneCamera:
    """An offscreen renderer looking at the scene's object.

    Args:
        scene: The scene.
        width: Image width in pixels.
        height: Image height in pixels.
        view: One of :data:`VIEWS`.
    """

    def __init__(self, scene: Scene, width: int = 480, height: int = 480, view: str = "front"):
        import mujoco

        self.scene = scene
        self.renderer = offscreen_renderer(scene.model, height, width)
        self.camera = mujoco.MjvCamera()
        self.option = mujoco.MjvOption()
        self.option.tendongroup[3] = 1
        self.set_view(view)

    def set_view(self, view: str) -> None:
        """Turn the camera to a named view."""
        if view not in VIEWS:
            from ..exceptions import UnknownName

            raise UnknownName("view", view, VIEWS)
        azimuth, elevation, distance = VIEWS[view]
        self.camera.azimuth, self.camera.elevation = azimuth, elevation
        self.camera.distance = distance

    def render(self, data: Any) -> np.ndarray:
        """An RGB image (H, W, 3) of ``data``, looking at the object."""
        self.camera.lookat[:] = data.xpos[self.scene.object_body]
        self.renderer.update_scene(data, self.camera, self.option)
        return self.renderer.render().copy()

    def close(self) -> None:
        """Free the renderer."""
        self.renderer.close()


def render_scene(
    scene: Scene,
    data: Any,
    path: str | Path,
    views: Sequence[str] = ("front", "side", "top"),
    title: str = "",
    size: int = 480,
) -> Path:
    """Render ``data`` from several views side by side into a PNG; returns the path."""
    camera = SceneCamera(scene, size, size)
    tiles = []
    try:
        for view in views:
            camera.set_view(view)
            tiles.append(camera.render(data))
    finally:
        camera.close()
    labels = [title] + [""] * (len(tiles) - 1)
    return save_png(label_tiles(np.concatenate(tiles, axis=1), labels, size), path)


def write_video(frames: Sequence[np.ndarray], path: str | Path, fps: int) -> Path:
    """Write frames as a video (MP4 through imageio's ffmpeg plugin, or a GIF).

    Raises:
        RenderError: imageio (or its ffmpeg plugin for MP4) is not installed.
    """
    try:
        import imageio.v2 as imageio
    except ImportError as e:
        raise RenderError(
            "writing a video needs imageio: pip install imageio imageio-ffmpeg"
        ) from e
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        if path.suffix.lower() == ".gif":
            imageio.mimsave(path, list(frames), duration=1.0 / fps)
        else:
            imageio.mimsave(path, list(frames), fps=fps, macro_block_size=1)
    except (ValueError, RuntimeError, OSError) as e:
        raise RenderError(f"cannot write the video {path}: {e} (MP4 needs imageio-ffmpeg)") from e
    return path


class VideoFrames:
    """Video frames, :attr:`FPS` per second of simulated time (written by :meth:`save`).

    CPU rendering (Mesa) costs tens of milliseconds a frame: a 40 s run at 20 frames per
    second, 480 x 360, adds about half a minute.

    Args:
        scene: The scene.
        path: MP4 (or GIF) file to write.
    """

    FPS = 20

    def __init__(self, scene: Scene, path: str | Path):
        self.path = Path(path)
        self.camera = SceneCamera(scene, width=480, height=360)
        self.frames: list[np.ndarray] = []
        self.next_time = -math.inf

    def capture(self, data: Any, t: float) -> None:
        """Take a frame of ``data`` if one is due at ``t`` [s]."""
        if t + 1e-9 < self.next_time:
            return
        self.frames.append(self.camera.render(data))
        self.next_time = t + 1.0 / self.FPS

    def save(self) -> None:
        """Free the camera and write the video."""
        self.camera.close()
        write_video(self.frames, self.path, self.FPS)
