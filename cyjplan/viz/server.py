"""Draw a :class:`~cyjplan.viz.scene.ViewScene` in the browser with viser (the ``viz`` extra).

:func:`serve` starts a viser server on localhost (a three.js page) and draws the hand's capsules,
the object, its support, the contacts with their normals and friction cones, a slider and a
play button over the hand's states (the motion's phases), and the holding tensions as a bar
chart. Units: [m], [N].
"""

from __future__ import annotations

import io
import threading
import time
from typing import Any

import numpy as np

from ..exceptions import MissingExtra
from .hand_meshes import link_meshes, link_poses, wxyz
from .scene import ViewScene

try:
    import viser
except ImportError as error:  # the optional extra
    raise MissingExtra("viz", "the browser viewer (cyjplan.viz)") from error

HAND_COLOR = (214, 150, 110)
FAILED_COLOR = (220, 70, 60)
OBJECT_COLOR = (70, 130, 200)
SUPPORT_COLOR = (150, 150, 145)
CONTACT_COLOR = (230, 30, 40)
CONE_COLOR = (250, 200, 40)
NORMAL_LENGTH = 0.02  # [m] drawn length of a contact normal
CONE_HEIGHT = 0.012  # [m] drawn height of a friction cone
CONE_SIDES = 16
PLAY_RATE = 20.0  # [states/s] of the play button
TENSIONS_HELD = "holding tensions"
TENSIONS_NOW = "tendon tensions in this state"


def cone_mesh(points: np.ndarray, normals: np.ndarray, friction: float
              ) -> tuple[np.ndarray, np.ndarray]:
    """Friction cones, apex at each contact, opening along its outward normal [m].

    Returns:
        Vertices (n * (sides + 1), 3) and triangles (n * sides, 3) of all cones together.
    """
    vertices, faces = [], []
    angles = np.linspace(0.0, 2 * np.pi, CONE_SIDES, endpoint=False)
    for k, (point, normal) in enumerate(zip(points, normals, strict=True)):
        normal = normal / np.linalg.norm(normal)
        side = np.cross(normal, [1.0, 0, 0] if abs(normal[0]) < 0.9 else [0, 1.0, 0])
        side /= np.linalg.norm(side)
        other = np.cross(normal, side)
        radius = friction * CONE_HEIGHT
        rim = (point + CONE_HEIGHT * normal + radius * (np.outer(np.cos(angles), side)
                                                        + np.outer(np.sin(angles), other)))
        base = k * (CONE_SIDES + 1)
        vertices += [point, *rim]
        faces += [(base, base + 1 + i, base + 1 + (i + 1) % CONE_SIDES)
                  for i in range(CONE_SIDES)]
    return np.reshape(vertices, (-1, 3)), np.reshape(faces, (-1, 3)).astype(np.uint32)


def tension_chart(names: list[str], tensions: np.ndarray, title: str = TENSIONS_HELD
                  ) -> np.ndarray:
    """A bar chart of the tensions [N] as an RGB image (matplotlib)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    figure = Figure(figsize=(4.2, 2.6), dpi=100)
    axes = figure.add_subplot()
    axes.bar(range(len(tensions)), tensions, color=["#c8643c" if "flex" in n else "#3c78c8"
                                                    for n in names])
    axes.set_xticks(range(len(names)), [n.replace("_", " ") for n in names], rotation=90,
                    fontsize=4)
    axes.set_ylabel("tension [N]", fontsize=7)
    axes.set_title(f"{title} (motor flexors orange, SMA blue)", fontsize=7)
    axes.tick_params(axis="y", labelsize=6)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="raw", dpi=100)
    width, height = (int(v) for v in figure.canvas.get_width_height())
    return np.frombuffer(buffer.getvalue(), np.uint8).reshape(height, width, 4)[:, :, :3].copy()


def _draw_static(server: viser.ViserServer, scene: ViewScene) -> None:
    """The support, and the object with its contacts (under ``/held``, which the hand moves)."""
    if scene.object_mesh is not None:
        mesh = scene.object_mesh
        server.scene.add_mesh_simple("/held/object", np.asarray(mesh.vertices, np.float32),
                                     np.asarray(mesh.faces, np.uint32), color=OBJECT_COLOR,
                                     opacity=0.85)
    for i, part in enumerate(scene.support):
        server.scene.add_mesh_simple(f"/support/{i}", np.asarray(part.vertices, np.float32),
                                     np.asarray(part.faces, np.uint32), color=SUPPORT_COLOR)
    points, normals = scene.contact_points, scene.contact_normals
    if len(points):
        server.scene.add_point_cloud("/held/contacts/points", points.astype(np.float32),
                                     colors=CONTACT_COLOR, point_size=0.004,
                                     point_shape="circle")
        segments = np.stack([points, points + NORMAL_LENGTH * normals], axis=1)
        server.scene.add_line_segments("/held/contacts/normals", segments.astype(np.float32),
                                       colors=CONTACT_COLOR, thickness=2.0,
                                       thickness_units="screen")
        vertices, faces = cone_mesh(points, normals, scene.friction)
        server.scene.add_mesh_simple("/held/contacts/cones", vertices.astype(np.float32), faces,
                                     color=CONE_COLOR, opacity=0.45, side="double")


def _look(server: viser.ViserServer, scene: ViewScene) -> None:
    """Point the first camera at the object from the side the palm faces and above."""
    last = scene.states[-1].wrist
    target = scene.states[-1].object_pose[:3, 3] if scene.object_mesh is not None else last[:3, 3]
    palm_normal = -last[:3, 2]  # the palm faces away from the dorsal z axis
    view = np.array([palm_normal[0], palm_normal[1], 0.0])
    view = -view / (np.linalg.norm(view) or 1.0)  # behind the hand looking at the object ...
    side = np.cross([0.0, 0.0, 1.0], view)
    direction = view + 0.9 * side + np.array([0.0, 0.0, 0.8])  # ... from its side and above
    server.initial_camera.look_at = tuple(target)
    server.initial_camera.position = tuple(target + 0.32 * direction / np.linalg.norm(direction))
    server.initial_camera.up = (0.0, 0.0, 1.0)


def _draw_hand(server: viser.ViserServer, scene: ViewScene):
    color = FAILED_COLOR if scene.failed else HAND_COLOR
    return [server.scene.add_mesh_simple(f"/hand/{link.name}", link.vertices, link.faces,
                                         color=color) for link in link_meshes(scene.hand)]


def _tension_panel(server: viser.ViserServer, scene: ViewScene) -> Any:
    """The bar chart: the grasp's holding tensions, or a function redrawing a state's."""
    names = [c.name for c in scene.hand.channels]
    if scene.tensions is not None:
        server.gui.add_image(tension_chart(names, scene.tensions), label="tensions [N]")
        return None
    if scene.states[-1].tensions is None:
        return None
    chart: Any = server.gui.add_image(
        tension_chart(names, scene.states[-1].tensions, TENSIONS_NOW), label="tensions [N]")

    def redraw(index: int) -> None:
        tensions = scene.states[index].tensions
        if tensions is not None:
            chart.image = tension_chart(names, tensions, TENSIONS_NOW)

    return redraw


def _controls(server: viser.ViserServer, scene: ViewScene, handles, held) -> None:
    """Title, phase, a slider and a play button over the states, the tension chart."""
    poses = [link_poses(scene.hand, s.q, s.wrist) for s in scene.states]
    server.gui.add_markdown(f"**{scene.title}**")
    # Any: viser's stubs call .value read-only, but setting it updates the page
    label: Any = server.gui.add_text("phase", initial_value=scene.states[-1].label, disabled=True)
    last = len(scene.states) - 1
    slider: Any = server.gui.add_slider("state", min=0, max=max(last, 1), step=1,
                                        initial_value=last, disabled=last == 0)
    play = server.gui.add_button("play", disabled=last == 0)
    redraw = _tension_panel(server, scene)

    def show(index: int) -> None:
        state = scene.states[index]
        for handle, pose in zip([*handles, held], [*poses[index], state.object_pose],
                                strict=True):
            handle.position = tuple(pose[:3, 3])
            handle.wxyz = tuple(wxyz(pose))
        label.value = state.label
        if redraw is not None:
            redraw(index)

    def run() -> None:
        for index in range(last + 1):
            slider.value = index
            time.sleep(1.0 / PLAY_RATE)

    slider.on_update(lambda _: show(min(int(slider.value), last)))
    play.on_click(lambda _: threading.Thread(target=run, daemon=True).start())
    show(last)


def serve(scene: ViewScene, host: str = "127.0.0.1", port: int = 8080) -> viser.ViserServer:
    """Start a viser server drawing ``scene``; returns it (``server.stop()`` ends it).

    Args:
        scene: What to draw.
        host: Interface to listen on (localhost by default).
        port: TCP port (viser takes the next free one if it is busy).
    """
    server = viser.ViserServer(host=host, port=port, verbose=False)
    server.scene.set_up_direction("+z")
    held = server.scene.add_frame("/held", show_axes=False)
    _draw_static(server, scene)
    handles = _draw_hand(server, scene)
    _controls(server, scene, handles, held)
    _look(server, scene)
    return server


def url(server: viser.ViserServer) -> str:
    """The page's address."""
    return f"http://{server.get_host()}:{server.get_port()}/"
