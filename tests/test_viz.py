"""The browser viewer: its scene, the optional extra, and a real page in headless Chromium."""

import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

from cyjplan.viz import file_scene, grasp_scene, motion_states, schedule_scene
from cyjplan.viz.hand_meshes import link_meshes, link_poses
from cyjplan.viz.screenshot import browser

OBJECT, POSTURE = "bottle_550ml", "schlesinger/cylindrical"
HAND_COLOR = (214, 150, 110)


def needs(available: bool, what: str):
    """Skip without ``what`` unless CI is set, where it must be there (the test then fails)."""
    if not available and not os.environ.get("CI"):
        pytest.skip(f"{what} is not installed (CI installs it)")


@pytest.fixture(scope="module")
def planned(plans):
    from cyjplan.objects import load

    return (*plans.motion(OBJECT, POSTURE), load(OBJECT))


def test_import_cyjplan_does_not_import_viser():
    code = "import sys, cyjplan, cyjplan.viz; assert 'viser' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_viser_raises_missing_extra(hand, planned):
    code = ("import sys; sys.modules['viser'] = None; import cyjplan.viz as v, cyjplan as c\n"
            "try: v.serve(None)\nexcept c.MissingExtra as e: print(e)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    assert 'pip install "cyjplan[viz]"' in out


def test_hand_meshes_follow_the_kinematics(hand, planned):
    grasp = planned[0]
    meshes = link_meshes(hand)
    assert len(meshes) == len(hand.collision_model.geometryObjects) and meshes[0].name == "palm"
    poses = link_poses(hand, grasp.q, grasp.wrist)
    # every contact lies on its link's capsule, placed where link_poses says (within 1 mm)
    for contact in grasp.contacts:
        if contact.link == "palm":
            continue
        i = [m.name for m in meshes].index(contact.link)
        shape = hand.collision_model.geometryObjects[i].geometry
        local = np.linalg.inv(poses[i]) @ np.append(contact.position, 1.0)
        along = np.clip(local[2], -shape.halfLength, shape.halfLength)
        gap = np.linalg.norm(local[:3] - [0.0, 0.0, along]) - shape.radius
        assert abs(gap - contact.distance) < 1e-3
        extent = meshes[i].vertices.max(axis=0)
        np.testing.assert_allclose(extent, [shape.radius, shape.radius,
                                            shape.halfLength + shape.radius], rtol=0.02)


def test_scenes(hand, planned, tmp_path):
    grasp, motion, obj = planned
    scene = grasp_scene(hand, grasp, obj, motion_states(motion))
    assert not scene.failed and "FAILED" not in scene.title
    assert scene.states[-1].phase == "lift" and scene.support
    lifted = scene.states[-1].object_pose
    assert lifted[2, 3] > 0.01  # carried up with the hand
    np.testing.assert_array_equal(scene.states[0].object_pose, np.eye(4))
    assert scene.tensions is not None and scene.tensions.shape == (len(hand.channels),)
    record = file_scene(hand, grasp.save(tmp_path / "g.json", hand, motion=motion))
    assert [s.phase for s in record.states] == ["pregrasp", "grasp", "squeeze"]
    weak = grasp_scene(hand, grasp.__class__(**{**grasp.__dict__, "feasible": False}), obj)
    assert weak.failed and weak.title.startswith("FAILED")


def test_schedule_scene(hand, planned):
    from cyjplan.schedule import compile_schedule

    grasp, motion, obj = planned
    schedule = compile_schedule(hand, motion)
    planned = schedule_scene(hand, schedule, obj, POSTURE, executed=False)
    assert 2 < len(planned.states) <= 240
    np.testing.assert_array_equal(planned.states[-1].q, schedule.target)
    executed = schedule_scene(hand, schedule, obj, POSTURE)
    for scene in (planned, executed):
        assert {"approach", "squeeze", "lift"} <= {s.phase for s in scene.states}
        assert scene.states[-1].object_pose[2, 3] > 0.01
    times = [s.time for s in executed.states]
    assert times == sorted(times) and times[-1] == pytest.approx(schedule.duration, abs=0.06)
    tensions = executed.states[-1].tensions
    assert tensions is not None and tensions.shape == (32,) and tensions.max() > 5.0  # squeezing


def test_the_page_in_a_real_browser(hand, planned, tmp_path):
    needs(importlib.util.find_spec("viser") is not None, "viser (pip install -e '.[viz]')")
    needs(browser() is not None, "chromium (apt-get install -y chromium)")
    from PIL import Image

    import cyjplan.viz

    grasp, motion, obj = planned
    server = cyjplan.viz.show(hand, grasp, obj, motion, port=8099)
    try:
        path = cyjplan.viz.save_screenshot(server, tmp_path / "view.png")
    finally:
        server.stop()
    picture = np.asarray(Image.open(path).convert("RGB")).astype(int)
    assert picture.shape == (800, 1280, 3)
    colours = {tuple(c) for c in picture[::4, ::4].reshape(-1, 3) // 8}
    assert len(colours) > 200, "the page looks blank"
    skin = np.all(np.abs(picture - HAND_COLOR) < 60, axis=2) & (picture[..., 0] > picture[..., 2])
    blue = (picture[..., 2] > picture[..., 0] + 40)
    assert skin.mean() > 0.005, "no hand on the picture"
    assert blue.mean() > 0.005, "no object on the picture"


@pytest.mark.slow
def test_plan_json_then_view_screenshot_from_the_command_line(tmp_path):
    needs(importlib.util.find_spec("viser") is not None, "viser (pip install -e '.[viz]')")
    needs(browser() is not None, "chromium (apt-get install -y chromium)")
    from cyjplan.grasp import read_grasp

    def cli(*args):
        subprocess.run([sys.executable, "-m", "cyjplan.cli", *args], check=True,
                       capture_output=True, text=True, timeout=900)

    cli("plan", OBJECT, POSTURE, "--json", str(tmp_path / "g.json"))
    record = read_grasp(tmp_path / "g.json")
    assert record.grasp.posture == POSTURE and set(record.states) == {"pregrasp", "grasp",
                                                                       "squeeze"}
    cli("view", str(tmp_path / "g.json"), "--screenshot", str(tmp_path / "v.png"),
        "--port", "8098")
    assert (tmp_path / "v.png").stat().st_size > 20_000
