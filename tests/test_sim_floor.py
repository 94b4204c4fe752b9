"""The floor under every support: a dropped object lands on it and is reported as dropped."""

import mujoco
import numpy as np
import pytest

import cyjplan
from cyjplan.grasp.support import support_of
from cyjplan.objects import load
from cyjplan.sim import build_scene
from cyjplan.sim.report import failure_reason
from cyjplan.sim.scene import body_pose, release
from cyjplan.sim.support_geoms import FLOOR_DEPTH, on_floor
from cyjplan.taxonomy import posture


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def _far_away() -> np.ndarray:
    wrist = np.eye(4)
    wrist[:3, 3] = [-0.3, 0.0, 0.4]
    return wrist


@pytest.mark.parametrize(("name", "platform"), [("credit_card", False), ("small_box", True)])
def test_an_object_off_its_support_lands_on_the_floor(hand, name, platform):
    obj = load(name)
    support = support_of(obj, posture("cutkosky/15-hook-platform") if platform else None)
    scene = build_scene(hand, obj, support=support)
    floor = scene.model.geom("floor")
    assert floor.pos[2] == pytest.approx(support.top - FLOOR_DEPTH)
    data = scene.new_data(hand.neutral(), _far_away())
    if platform:
        release(scene, data)  # nothing under it
    else:
        data.qpos[scene.object_qpos] += 0.1  # beside the post, in the air
    mujoco.mj_forward(scene.model, data)
    assert not on_floor(scene.model, data, scene.object_body)
    mujoco.mj_step(scene.model, data, 1000)  # 3 s: it falls 0.3 m and comes to rest
    resting = body_pose(data, scene.object_body)[2, 3]
    lowest = float(np.asarray(obj.mesh.vertices)[:, 2].min())
    # it lies on the floor (on any face: its origin at most its half-diagonal above)
    assert floor.pos[2] < resting + lowest + 1e-3
    assert resting - floor.pos[2] < 0.5 * np.linalg.norm(obj.extents) + 1e-3
    dof = scene.model.jnt_dofadr[scene.model.joint("object_free").id]
    assert np.linalg.norm(data.qvel[dof: dof + 3]) < 0.05  # at rest
    assert on_floor(scene.model, data, scene.object_body)


def test_an_object_on_its_support_is_not_on_the_floor(hand):
    scene = build_scene(hand, load("small_box"))
    data = scene.new_data(hand.neutral(), _far_away())
    mujoco.mj_step(scene.model, data, 300)
    assert not on_floor(scene.model, data, scene.object_body)


def test_a_dropped_object_is_reported_as_dropped():
    lost = failure_reason(False, -0.3, 0.05, 0.08, "table", (), dropped=True)
    assert "dropped to the floor" in lost and "rose to 50 mm" in lost
    knocked = failure_reason(False, -0.3, 0.0, 0.08, "stand", (), dropped=True)
    assert "knocked off the stand" in knocked and "dropped" in knocked
    assert "dropped" not in failure_reason(False, 0.0, 0.0, 0.08, "table", ())
