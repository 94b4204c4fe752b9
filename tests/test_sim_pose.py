"""The MuJoCo object is the planner's object, wherever a mesh file puts its origin and axes.

Issue 17's "likely bug": a user mesh (robosuite's milk carton, pybullet's duck) tracked the
plan's joints yet was not lifted. ``benchmarks/pose_check.py`` found the object where the
plan put it (within 1 mm and 2 deg at the end of the closing) and these tests pin that down:
the simulated geometry coincides with the planner's for meshes whose file origin is not the
centre of mass or whose axes are turned, and the hand-object distances agree. What it did
find is a mesh whose pose in its file is not a stable one: it topples while it settles, and
the report now says so first (``SimReport.settle_shift``).
"""

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest
import trimesh
from scipy.spatial import ConvexHull

import cyjplan
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.objects import from_mesh, load
from cyjplan.sim import SimSettings, build_scene, validate
from cyjplan.sim.gravity_test import pose_change
from cyjplan.sim.scene import body_pose
from cyjplan.sim.stepping import run_until

EXACT = SimSettings(placement_noise=(0.0, 0.0))


@pytest.fixture(scope="module")
def hand():
    return cyjplan.load_hand()


@pytest.fixture(scope="module")
def objects(tmp_path_factory):
    """The catalogue bottle, and copies of its mesh turned (30 deg about x, 40 about z) and
    moved (origin 50 mm off the centroid), read back from OBJ files."""
    folder = tmp_path_factory.mktemp("meshes")
    bottle = load("bottle_550ml")
    turned = bottle.mesh.copy()
    turned.apply_transform(trimesh.transformations.euler_matrix(
        math.radians(30), 0.0, math.radians(40), "sxyz"))
    moved = bottle.mesh.copy()
    moved.apply_translation([0.05, -0.02, 0.03])
    turned.export(folder / "turned.obj")
    moved.export(folder / "moved.obj")
    return {"bottle": bottle,
            "turned": from_mesh(folder / "turned.obj", bottle.mass, bottle.friction),
            "moved": from_mesh(folder / "moved.obj", bottle.mass, bottle.friction)}


def _mujoco_hulls(scene, data) -> list[np.ndarray]:
    """World vertices [m] of the object's MuJoCo mesh geoms."""
    model = scene.model
    hulls = []
    for geom in scene.object_geoms:
        assert model.geom_type[geom] == mujoco.mjtGeom.mjGEOM_MESH
        mesh = model.geom_dataid[geom]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        vertices = model.mesh_vert[start:start + count]
        hulls.append(vertices @ data.geom_xmat[geom].reshape(3, 3).T + data.geom_xpos[geom])
    return hulls


@pytest.mark.parametrize("name", ["bottle", "turned", "moved"])
def test_the_simulated_object_is_the_planned_one(hand, objects, name):
    obj = objects[name]
    pose = np.eye(4)
    pose[:3, :3] = trimesh.transformations.euler_matrix(0.1, -0.2, 0.7)[:3, :3]
    pose[:3, 3] = [0.03, -0.02, 0.01]  # any pose: the geoms follow the body
    scene = build_scene(hand, obj, EXACT)
    data = scene.new_data(hand.neutral(), np.eye(4))
    data.qpos[scene.object_qpos:scene.object_qpos + 3] = pose[:3, 3]
    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, pose[:3, :3].ravel())
    data.qpos[scene.object_qpos + 3:scene.object_qpos + 7] = quaternion
    mujoco.mj_forward(scene.model, data)
    assert np.allclose(body_pose(data, scene.object_body), pose, atol=1e-9)
    hulls = _mujoco_hulls(scene, data)
    # every MuJoCo vertex lies on the planner's surface (object frame) ...
    inverse = np.linalg.inv(pose)
    local = np.vstack(hulls) @ inverse[:3, :3].T + inverse[:3, 3]
    assert np.abs(obj.signed_distance(local)).max() < 1e-5
    # ... and the hulls fill the planner's volume: points 2 mm under its surface are inside
    samples, faces = trimesh.sample.sample_surface(obj.mesh, 2000, seed=1)
    inside = samples - 0.002 * obj.mesh.face_normals[faces]
    world = inside @ pose[:3, :3].T + pose[:3, 3]
    covered = np.zeros(len(world), dtype=bool)
    for vertices in hulls:
        equations = ConvexHull(vertices).equations
        covered |= np.all(world @ equations[:, :3].T + equations[:, 3] < 1e-9, axis=1)
    assert covered.mean() > 0.99
    # the centre of mass is the object frame's origin, in the planner's and in MuJoCo
    assert np.allclose(obj.mesh.center_mass, 0.0, atol=1e-9)
    assert np.allclose(data.xipos[scene.object_body], pose[:3, 3], atol=1e-9)


@pytest.mark.parametrize("name", ["turned", "moved"])
def test_hand_object_distances_agree(hand, objects, name):
    """MuJoCo's link-object distances are the planner's (coal, convex parts), hand near it."""
    obj = objects[name]
    scene = build_scene(hand, obj, EXACT)
    planner = HandObjectDistances(hand, convex_parts(obj))
    model = scene.model
    rng = np.random.default_rng(0)
    fromto = np.zeros(6)
    compared = 0
    q = hand.neutral()
    palm = hand.frame_placement(q, "palm_center").homogeneous
    for _ in range(12):
        wrist = np.eye(4)  # a random turn, the palm centre 50-70 mm from the centre of mass
        wrist[:3, :3] = trimesh.transformations.random_rotation_matrix(rng.random(3))[:3, :3]
        direction = rng.normal(size=3)
        centre = rng.uniform(0.05, 0.07) * direction / np.linalg.norm(direction)
        wrist[:3, 3] = centre - wrist[:3, :3] @ palm[:3, 3]
        data = scene.new_data(q, wrist)
        expected: dict[str, float] = {}
        for proximity in planner.links(q, pin.SE3(np.linalg.inv(wrist))):
            expected[proximity.name] = min(expected.get(proximity.name, math.inf),
                                           proximity.distance)
        for link, distance in expected.items():
            if distance > 0.045 or mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, link) < 0:
                continue
            body = model.body(link).id
            geoms = [int(g) for g in scene.hand_geoms if model.geom_bodyid[g] == body]
            simulated = min(mujoco.mj_geomDistance(model, data, g, int(o), 0.05, fromto)
                            for g in geoms for o in scene.object_geoms)
            assert simulated == pytest.approx(distance, abs=2e-4), link
            compared += 1
    assert compared >= 10


def test_a_mesh_that_does_not_rest_where_planned_is_reported(hand, objects):
    """The turned bottle stands on an edge: it topples in the settle, and the failure says so
    first; the upright one rests where it was put."""
    away = np.eye(4)
    away[:3, 3] = [-0.3, 0.0, 0.3]
    trajectory = _Still(np.array([0.0, 0.5]), np.array([hand.neutral()] * 2),
                        np.array([away, away]), ("open", "open"))
    schedule = {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
                "channels": [{"name": c.name, "kind": c.kind, "pins": {}}
                             for c in hand.channels], "events": [], "meta": {}}
    settings = SimSettings(hold_time=0.1, placement_noise=(0.0, 0.0))
    upright = validate(hand, objects["moved"], schedule, trajectory, settings=settings)
    assert upright.settle_shift[0] < 1e-3 and upright.settle_shift[1] < math.radians(0.5)
    assert upright.failure.startswith("not lifted")
    turned = validate(hand, objects["turned"], schedule, trajectory, settings=settings)
    assert turned.settle_shift[0] > settings.max_settle_shift[0]
    assert turned.failure.startswith("not at rest where planned"), turned.failure
    scene = build_scene(hand, objects["turned"], settings)
    data = scene.new_data(hand.neutral(), away)
    # as validate settles (noslip runs then unless noslip_before_lift is False)
    scene.model.opt.noslip_iterations = settings.noslip_iterations * \
        settings.noslip_before_lift
    run_until(scene, data, None, None, -settings.settle_time, 0.0, None)  # the settle again
    moved = pose_change(scene.object_pose, body_pose(data, scene.object_body))
    assert moved == pytest.approx(turned.settle_shift)


class _Still:
    """A trajectory with the hand far away (times [s], q [rad], wrist 4x4 [m], phases)."""

    def __init__(self, times, q, wrist, phases):
        self.times, self.q, self.wrist, self.phases = times, q, wrist, phases
