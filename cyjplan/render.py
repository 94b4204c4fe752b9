"""Offscreen pictures of the hand alone or holding a planned grasp (``cyjplan render``).

The hand's MJCF with lights and a backdrop (:func:`scene_spec`, also the base of the
simulation's scene), drawn by MuJoCo's offscreen renderer (an optional backend: imported only
when rendering). Pictures of a *simulated* scene and its video are
:mod:`cyjplan.sim.camera`'s. On CPU-only machines MuJoCo renders through Mesa with
``MUJOCO_GL=egl`` (the default set here).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from .exceptions import RenderError
from .hand import Hand

os.environ.setdefault("MUJOCO_GL", "egl")

# Camera views of the palm frame: (azimuth, elevation) [deg], distance [m].
VIEWS = {
    "palmar": (180.0, 65.0, 0.34),
    "dorsal": (180.0, -60.0, 0.34),
    "side": (90.0, 5.0, 0.34),
    "thumb": (120.0, 35.0, 0.32),
}


def scene_spec(hand: Hand):
    """The hand's MJCF with lights and a backdrop added, as a ``mujoco.MjSpec``."""
    import mujoco

    spec = mujoco.MjSpec.from_file(str(hand.mjcf_path))
    world = spec.worldbody
    world.add_light(pos=[0.1, 0.0, 0.6], dir=[0, 0, -1], diffuse=[0.7, 0.7, 0.7])
    world.add_light(pos=[0.1, 0.4, -0.4], dir=[0, -0.7, 0.7], diffuse=[0.5, 0.5, 0.5])
    world.add_light(pos=[0.3, -0.3, 0.2], dir=[-0.6, 0.6, -0.3], diffuse=[0.3, 0.3, 0.3])
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]
    spec.add_texture(
        name="backdrop",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.98, 0.98, 0.98],
        rgb2=[0.72, 0.77, 0.83],
        width=256,
        height=256,
    )
    spec.visual.quality.offsamples = 8
    return spec


def offscreen_renderer(model, height: int, width: int):
    """A ``mujoco.Renderer`` of ``height`` x ``width`` pixels for ``model``.

    Raises:
        RenderError: The GL backend cannot render offscreen (the message says what to set).
    """
    import mujoco

    try:
        return mujoco.Renderer(model, height, width)
    except Exception as e:  # the GL backend raises several unrelated types
        raise RenderError(
            f"MuJoCo offscreen rendering failed ({e}); on a machine without a display set "
            "MUJOCO_GL=egl (Mesa) or MUJOCO_GL=osmesa"
        ) from e


def set_qpos(hand: Hand, model, data, q: np.ndarray) -> None:
    """Write the hand configuration ``q`` [rad] into a MuJoCo ``data.qpos`` by joint name."""
    for name, angle in hand.joint_values(q).items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle


def render_configurations(
    hand: Hand,
    configurations: Sequence[np.ndarray],
    labels: Sequence[str] | None = None,
    view: str = "palmar",
    size: tuple[int, int] = (480, 480),
) -> np.ndarray:
    """Render each configuration and tile them in a row; returns an RGB image (H, W, 3)."""
    import mujoco

    if view not in VIEWS:
        from .exceptions import UnknownName

        raise UnknownName("view", view, VIEWS)
    model = scene_spec(hand).compile()
    data = mujoco.MjData(model)
    height, width = size
    renderer = offscreen_renderer(model, height, width)
    camera = mujoco.MjvCamera()
    azimuth, elevation, distance = VIEWS[view]
    camera.lookat[:] = [0.085, 0.0, -0.01]
    camera.azimuth, camera.elevation, camera.distance = azimuth, elevation, distance
    tiles = []
    try:
        for q in configurations:
            set_qpos(hand, model, data, q)
            mujoco.mj_kinematics(model, data)
            renderer.update_scene(data, camera)
            tiles.append(renderer.render().copy())
    finally:
        renderer.close()
    image = np.concatenate(tiles, axis=1)
    if labels:
        image = label_tiles(image, labels, width)
    return image


def label_tiles(image: np.ndarray, labels: Sequence[str], width: int,
                warning: str = "") -> np.ndarray:
    """Write ``labels[i]`` at the top left of the i-th tile (``width`` pixels wide) of a row.

    A ``warning`` is written in red across the row, below the labels (wrapped to its width).
    """
    import textwrap

    from PIL import Image, ImageDraw

    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture)
    for i, text in enumerate(labels):
        draw.text((i * width + 10, 10), text, fill=(20, 20, 20))
    columns = max(20, image.shape[1] // 7)
    for k, line in enumerate(textwrap.wrap(warning, columns)[:6]):
        draw.text((10, 28 + 14 * k), line, fill=(200, 0, 0))
    return np.asarray(picture)


def save_png(image: np.ndarray, path: str | Path) -> Path:
    """Write an RGB array as a PNG, creating the folder; returns the path."""
    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(path)
    return path


def render_poses(
    hand: Hand, poses: Sequence[str], path: str | Path, views: Sequence[str] = ("palmar", "side")
) -> Path:
    """Render named poses (columns) from several views (rows) into one PNG."""
    rows = [
        render_configurations(hand, [hand.pose(p) for p in poses], list(poses), view)
        for view in views
    ]
    return save_png(np.concatenate(rows, axis=0), path)


def render_grasp(
    hand: Hand, obj, grasp, path: str | Path, views: Sequence[str] = ("palmar", "side", "thumb"),
    failure: str = "",
) -> Path:
    """Render a grasp (the hand and the object in its pose) from several views into a PNG.

    Args:
        hand: The hand.
        obj: The :class:`~cyjplan.objects.GraspObject` grasped.
        grasp: The :class:`~cyjplan.grasp.Grasp`.
        path: PNG file to write.
        views: Camera views, side by side.
        failure: Why the grasp fails, if it does: written on the picture as ``FAILED: ...``.
    """
    import mujoco

    spec = scene_spec(hand)
    mesh = obj.mesh
    spec.add_mesh(
        name="object", uservert=mesh.vertices.ravel().tolist(), userface=mesh.faces.ravel().tolist()
    )
    pose = grasp.object_pose
    quaternion = pin.Quaternion(pose.rotation)
    body = spec.worldbody.add_body(
        name="object", pos=pose.translation.tolist(),
        quat=[quaternion.w, quaternion.x, quaternion.y, quaternion.z],
    )
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_MESH, meshname="object", rgba=[0.25, 0.45, 0.85, 0.75],
        contype=0, conaffinity=0,
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    set_qpos(hand, model, data, grasp.q)
    mujoco.mj_kinematics(model, data)
    renderer = offscreen_renderer(model, 480, 480)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = pose.translation
    tiles = []
    try:
        for view in views:
            azimuth, elevation, distance = VIEWS[view]
            camera.azimuth, camera.elevation, camera.distance = azimuth, elevation, distance
            renderer.update_scene(data, camera)
            tiles.append(renderer.render().copy())
    finally:
        renderer.close()
    labels = [f"{grasp.posture} / {grasp.object}"] + [""] * (len(tiles) - 1)
    warning = f"FAILED: {failure}" if failure else ""
    return save_png(label_tiles(np.concatenate(tiles, axis=1), labels, 480, warning), path)
