"""The mesh penetration check against a brute-force measurement of every link surface point."""

import fcl
import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp import verify
from cyjplan.grasp.verify import penetrations
from cyjplan.objects import load


def _brute_force(hand, q, obj, pose):
    """Each link's depth from all its surface points and all mesh vertices (python-fcl
    deciding which links collide, as the check does)."""
    target = fcl.CollisionObject(obj.fcl_geometry(),
                                 fcl.Transform(pose.rotation, pose.translation))
    fk = hand.fk(q)
    vertices = np.asarray(obj.mesh.vertices) @ pose.rotation.T + pose.translation
    out = {}
    for name, link in verify.hand_fcl_objects(hand, q, fk).items():
        request = fcl.CollisionRequest(num_max_contacts=1, enable_contact=False)
        if not fcl.collide(link, target, request, fcl.CollisionResult()):
            out[name] = 0.0
            continue
        shape = hand.spec.link(name).shape
        surface = verify._to_local(pose, verify._surface_points(shape, fk[name]))
        inside = -np.min(obj.signed_distance(surface))
        local = verify._to_local(fk[name], vertices)
        out[name] = float(max(inside, verify._depth_in_shape(shape, local), 0.0))
    return out


@pytest.mark.parametrize("name", ["sphere_40mm", "mug", "bottle_550ml", "cylinder_thick"])
def test_penetration_depths_equal_the_brute_force_ones(hand, name):
    obj = load(name)
    rng = np.random.default_rng(7)
    deep = 0
    for _ in range(12):
        q = hand.neutral() + rng.uniform(0.0, 0.6, size=hand.model.nq) * (hand.upper - hand.lower)
        q = np.clip(q, hand.lower, hand.upper)
        link = str(rng.choice(["index_proximal", "middle_middle", "thumb_distal", "palm"]))
        centre = hand.fk(q)[link].translation + rng.normal(scale=0.01, size=3)
        pose = pin.SE3(pin.exp3(rng.normal(size=3)), centre)
        found = penetrations(hand, q, obj, pose)
        reference = _brute_force(hand, q, obj, pose)
        assert found == reference  # bit for bit: the slabs only drop points outside the mesh
        deep += sum(d > 1e-3 for d in found.values())
    assert deep >= 5  # the poses do push links deep into the object


@pytest.mark.parametrize("name", ["sphere_40mm", "mug", "cylinder_medium"])
def test_points_beyond_a_slab_are_outside_the_mesh(name):
    obj = load(name)
    directions, support = verify._slabs(obj)
    assert np.allclose(np.linalg.norm(directions, axis=1), 1.0)
    vertices = np.asarray(obj.mesh.vertices)
    assert np.all(vertices @ directions.T <= support)
    low, high = obj.bounds
    points = np.random.default_rng(3).uniform(low - 0.01, high + 0.01, size=(4000, 3))
    beyond = np.any(points @ directions.T > support, axis=1)
    assert beyond.sum() > 1000
    assert np.all(obj.signed_distance(points[beyond]) > 0.0)


@pytest.mark.parametrize("name", ["cylinder_medium", "mug", "key"])
def test_points_beyond_a_hull_plane_are_outside_the_mesh_and_the_planes_are_tight(name):
    obj = load(name)
    normals, reach = verify._facets(obj)
    vertices = np.asarray(obj.mesh.vertices)
    assert np.all(vertices @ normals.T <= reach)
    low, high = obj.bounds
    points = np.random.default_rng(4).uniform(low - 0.005, high + 0.005, size=(4000, 3))
    beyond = np.any(points @ normals.T > reach, axis=1)
    assert np.all(obj.signed_distance(points[beyond]) > 0.0)
    # the hull's planes drop every point outside the hull, which the slabs leave in
    directions, support = verify._slabs(obj)
    between = ~np.any(points @ directions.T > support, axis=1) & beyond
    assert between.any()
    if name == "cylinder_medium":  # a convex mesh: behind every plane is inside the mesh
        assert between.sum() > 50
        assert np.all(obj.signed_distance(points[~beyond]) <= 1e-9)
