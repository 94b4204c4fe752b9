"""What objects rest on: the planner, the motion and the MuJoCo scene share one support."""

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import cyjplan
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.support import STAND_RADIUS, STUD_RADIUS, TABLE_CLEARANCE, support_of
from cyjplan.objects import load
from cyjplan.objects.real_set import load_real
from cyjplan.sim import build_scene
from cyjplan.sim.gravity_test import pose_change
from cyjplan.sim.scene import body_pose, release
from cyjplan.sim.settings import SimSettings
from cyjplan.sim.support_geoms import stud_geometry
from cyjplan.taxonomy import posture


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


def test_tall_objects_stand_on_a_table_at_their_lowest_point():
    bottle = load("bottle_550ml")
    support = support_of(bottle)
    assert support.kind == "table"
    assert support.top == pytest.approx(np.asarray(bottle.mesh.vertices)[:, 2].min())


def test_thin_objects_stand_on_a_post_narrower_than_themselves():
    card = support_of(load("credit_card"))
    assert card.kind == "stand" and not card.studs
    assert card.radius == STAND_RADIUS[1]  # a quarter of 54 mm, capped
    marble = load("marble_15mm")
    ball = support_of(marble)
    assert ball.kind == "stand" and ball.studs
    assert ball.radius == pytest.approx(0.25 * 0.015)
    assert support_of(load("tennis_ball")).studs  # every ball: it would roll off a table
    # the ball sits between the studs: their tops are below its centre, above its bottom
    assert -0.0075 < ball.top < 0.0


def test_narrow_footed_objects_stand_in_a_holder(hand):
    pen = load("pen")  # on its conical tip: it cannot stand by itself
    holder = support_of(pen)
    assert holder.kind == "holder"
    foot = np.asarray(pen.mesh.vertices)
    inside = foot[foot[:, 2] < holder.top + holder.height]
    assert holder.radius > np.linalg.norm(inside[:, :2], axis=1).max()
    assert support_of(load("cylinder_medium")).kind == "table"  # stands by itself
    scene = build_scene(hand, pen)
    data = scene.new_data(hand.neutral(), _far_away())
    mujoco.mj_step(scene.model, data, 1000)  # a couple of seconds: it leans, it stays
    R = body_pose(data, scene.object_body)[:3, :3]
    assert np.degrees(np.arccos(np.clip(R[2, 2], -1, 1))) < 5.0


def test_a_platform_object_is_put_on_the_hand():
    assert support_of(load("small_box"), posture("cutkosky/15-hook-platform")).kind == "hand"
    assert support_of(load("small_box")).kind == "stand"


@pytest.mark.parametrize("name, posture_id, kind", [
    ("tennis_ball", "schlesinger/spherical", "stand"),
    ("cylinder_medium", "cutkosky/3-medium-wrap", "table"),
])
def test_a_grasp_keeps_the_hand_off_the_support(hand, name, posture_id, kind, plans):
    obj = load(name)
    grasp = plans.grasp(name, posture_id)
    assert grasp.support == kind
    # measured again here, independently of the planner's own figure
    parts = support_of(obj).parts()
    below = HandObjectDistances(hand, parts).links(grasp.q, pin.SE3(grasp.wrist).inverse())
    clearance = min(p.distance for p in below)
    assert clearance == pytest.approx(grasp.support_clearance)
    assert clearance >= TABLE_CLEARANCE - 2e-4


def test_scene_builds_the_planners_support(hand):
    card = load("credit_card")
    scene = build_scene(hand, card)
    post = scene.model.geom("table")
    assert post.type[0] == mujoco.mjtGeom.mjGEOM_CYLINDER
    assert post.size[0] == pytest.approx(support_of(card).radius)
    data = scene.new_data(hand.neutral(), np.eye(4) @ _far_away())
    z0 = body_pose(data, scene.object_body)[2, 3]
    mujoco.mj_step(scene.model, data, 500)  # 1 s or so: it rests on the post
    assert abs(body_pose(data, scene.object_body)[2, 3] - z0) < 1e-3
    marble = build_scene(hand, load("marble_15mm"))
    assert all(marble.model.geom(f"table_stud_{k}").type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE
               for k in range(3))


@pytest.mark.parametrize("obj", [load("tennis_ball"), load("marble_15mm"),
                                 load_real("toy_ball")], ids=lambda o: o.name)
def test_a_ball_rests_on_the_three_stud_tips_alone(hand, obj):
    support = support_of(obj)
    tip, top = stud_geometry(support)
    R = float(np.linalg.norm(np.asarray(obj.mesh.vertices), axis=1).max())
    # each tip's centre is a ball radius plus a stud radius from the ball's centre
    assert np.hypot(support.radius, tip) == pytest.approx(math.hypot(support.top,
                                                                     support.radius)
                                                          + STUD_RADIUS)
    assert top < -R  # the post's top is below the ball's lowest point
    scene = build_scene(hand, obj, seed=0)
    data = scene.new_data(hand.neutral(), _far_away())
    start = body_pose(data, scene.object_body)
    mujoco.mj_step(scene.model, data, 200)  # 0.6 s: the nest centres it (placement noise)
    settled = body_pose(data, scene.object_body)
    shift, turn = pose_change(start, settled)
    assert shift < 1e-3 and turn < SimSettings().max_settle_shift[1]
    mujoco.mj_step(scene.model, data, 200)  # then it stays
    shift, turn = pose_change(settled, body_pose(data, scene.object_body))
    assert shift < 1e-5 and turn < math.radians(0.01)
    touching = {scene.model.geom(int(g)).name for c in data.contact[:data.ncon]
                for g in c.geom if int(g) not in scene.object_geoms}
    assert touching == {f"table_stud_{k}" for k in range(3)}


def test_an_object_put_on_the_hand_is_held_until_released(hand):
    box = load("small_box")
    scene = build_scene(hand, box, support=support_of(box, posture("cutkosky/15-hook-platform")))
    assert scene.table_geom == -1
    data = scene.new_data(hand.neutral(), _far_away())
    z0 = body_pose(data, scene.object_body)[2, 3]
    mujoco.mj_step(scene.model, data, 200)
    assert abs(body_pose(data, scene.object_body)[2, 3] - z0) < 1e-3
    release(scene, data)
    mujoco.mj_step(scene.model, data, 200)
    assert body_pose(data, scene.object_body)[2, 3] < z0 - 0.01  # nothing under it: it falls


def _far_away() -> np.ndarray:
    wrist = np.eye(4)
    wrist[:3, 3] = [0.0, 0.0, 0.5]
    return wrist
