"""Grasp synthesis on the 22 postures, checked independently of the optimiser."""

import numpy as np
import pytest
import trimesh

from cyjplan.exceptions import GraspNotFound, InvalidInput, UnknownName
from cyjplan.grasp.holding import DIRECTIONS
from cyjplan.grasp.planner import plan_grasp
from cyjplan.grasp.quality import grasp_quality, gravity_wrench, resists_wrench
from cyjplan.grasp.verify import hand_fcl_objects, penetrations
from cyjplan.model.spec import Capsule
from cyjplan.objects import GraspObject, from_mesh, load
from cyjplan.taxonomy import postures

#: Postures whose grasp the planner does not find yet, with the reason it must report.
#: Each is in the issue note; a fix makes the test below fail until the entry is removed.
KNOWN_SHORTFALLS: dict[str, str] = {}

IDS = [p.id for p in postures()]
_CACHE: dict[str, object] = {}


def _plan(hand, posture):
    if posture.id not in _CACHE:
        try:
            _CACHE[posture.id] = plan_grasp(hand, posture.object, posture)
        except GraspNotFound as error:
            _CACHE[posture.id] = error
    return _CACHE[posture.id]


def _distance_to_link(hand, q, link, point):
    """Distance [m] from a palm-frame point to a link's collision surface (geometry only)."""
    shape = hand.spec.link(link).shape
    placement = hand.fk(q)[link]
    local = placement.rotation.T @ (point - placement.translation)
    if isinstance(shape, Capsule):
        start, end = np.array(shape.start), np.array(shape.end)
        axis = end - start
        s = np.clip((local - start) @ axis / (axis @ axis), 0.0, 1.0)
        return abs(np.linalg.norm(local - (start + s * axis)) - shape.radius)
    half = 0.5 * np.array(shape.size)
    offset = np.abs(local - np.array(shape.center)) - half
    return abs(np.max(offset)) if np.all(offset <= 0) else np.linalg.norm(np.maximum(offset, 0))


@pytest.mark.slow
@pytest.mark.parametrize("posture", postures(), ids=IDS)
def test_posture_grasp_on_its_canonical_object(hand, posture):
    result = _plan(hand, posture)
    if posture.id in KNOWN_SHORTFALLS:
        assert isinstance(result, GraspNotFound), f"{posture.id} now works: update the list"
        assert result.reason == KNOWN_SHORTFALLS[posture.id]
        return
    assert not isinstance(result, GraspNotFound), str(result)
    grasp = result
    obj = load(posture.object)
    pose = grasp.object_pose
    # Penetration <= 1 mm, on the real mesh, from the final pose alone.
    assert max(penetrations(hand, grasp.q, obj, pose).values()) <= 1e-3
    assert hand.min_self_distance(grasp.q)[0] > 0.0
    # Clear of what the object rests on (the planner's own figure; tests/test_support.py
    # measures it again).
    assert grasp.support_clearance > 0.0
    # Limits and coupling.
    assert hand.within_limits(grasp.q)
    values = hand.joint_values(grasp.q)
    for finger in ("index", "middle", "ring", "little"):
        assert values[f"{finger}_dip"] == pytest.approx(0.6667 * values[f"{finger}_pip"])
    # Contacts within 1 mm of both surfaces.
    assert grasp.contacts
    for contact in grasp.contacts:
        assert abs(obj.signed_distance(contact.position[None])[0]) <= 1e-3
        point = pose.rotation @ contact.position + pose.translation
        assert _distance_to_link(hand, grasp.q, contact.link, point) <= 1e-3, contact.link
    positions = np.array([c.position for c in grasp.contacts])
    normals = np.array([c.normal for c in grasp.contacts])
    scale = obj.characteristic_length
    if posture.prehensile:
        assert grasp_quality(positions, normals, obj.friction, torque_scale=scale).force_closure
        directions = DIRECTIONS
    else:
        down = -pose.rotation.T @ np.array(posture.lift)
        weight = gravity_wrench(obj.mass, down)
        assert resists_wrench(positions, normals, obj.friction, weight, torque_scale=scale)
        directions = (tuple(down),)
    # Tendon-feasible for the object's mass, tensions within the actuators' limits.
    assert grasp.feasible and grasp.max_object_mass >= obj.mass
    limits = np.array([c.max_tension for c in hand.channels])
    assert len(grasp.allocation.directions) == len(directions)
    assert np.all(grasp.allocation.tensions <= limits + 1e-6)
    assert np.all(grasp.allocation.tensions >= -1e-6)


def test_same_seed_same_grasp(hand):
    a = plan_grasp(hand, "cylinder_medium", "cutkosky/3-medium-wrap", seed=3)
    b = plan_grasp(hand, "cylinder_medium", "cutkosky/3-medium-wrap", seed=3)
    assert np.array_equal(a.q, b.q) and np.array_equal(a.wrist, b.wrist)


def test_grasp_on_a_user_mesh(hand, tmp_path):
    path = tmp_path / "can.stl"
    trimesh.creation.cylinder(radius=0.024, height=0.12, sections=48).export(path)
    can = from_mesh(path, mass=0.2, friction=0.6)
    grasp = plan_grasp(hand, can, "cutkosky/3-medium-wrap")
    assert grasp.force_closure and grasp.feasible
    assert max(penetrations(hand, grasp.q, can, grasp.object_pose).values()) <= 1e-3


@pytest.mark.slow  # every seed is tried before it gives up
def test_too_heavy_is_reported_not_labelled_good(hand):
    # the medium wrap of this cylinder holds about 2.7 kg (2.77 kg on the canonical one):
    # 5 kg is beyond any grasp of it (2 kg was, before wraps kept to the side surface)
    heavy = GraspObject("lead_bar", load("cylinder_medium").mesh.copy(), mass=5.0)
    with pytest.raises(GraspNotFound) as failure:
        plan_grasp(hand, heavy, "cutkosky/3-medium-wrap")
    assert failure.value.reason == "actuators too weak"
    assert failure.value.best is not None and not failure.value.best.feasible


def test_bad_names_raise(hand):
    with pytest.raises(UnknownName, match="schlesinger/cylindrical"):
        plan_grasp(hand, "pen", "schlesinger/cylinder")
    with pytest.raises(UnknownName, match="bottle_550ml"):
        plan_grasp(hand, "bottle", "schlesinger/cylindrical")


def test_hook_on_a_mesh_without_handle_asks_for_one(hand):
    can = GraspObject("can", load("cylinder_medium").mesh.copy(), mass=0.1)
    with pytest.raises(InvalidInput, match="handle"):
        plan_grasp(hand, can, "schlesinger/hook")


def test_fcl_hand_model_matches_the_spec(hand):
    objects = hand_fcl_objects(hand, hand.neutral())
    assert set(objects) == {link.name for link in hand.spec.links if link.shape is not None}


def test_a_wrap_closes_round_the_middle_of_a_rod(hand):
    """The hand wraps the 150 mm rod about its centre, no pad on an end face."""
    obj = load("cylinder_medium")
    grasp = plan_grasp(hand, obj, "cutkosky/3-medium-wrap")
    positions = np.array([c.position for c in grasp.contacts])
    normals = np.array([c.normal for c in grasp.contacts])
    half = 0.5 * obj.extents[2]
    along = positions[:, 2]
    assert along.min() < -0.02 and along.max() > 0.02
    assert np.abs(along).max() < half - 0.01
    assert np.abs(normals[:, 2]).max() < 0.3


def test_batched_distances_equal_the_per_pair_loop(hand):
    """One pinocchio.computeDistances call gives coal's per-pair distances, bit for bit."""
    import coal
    import pinocchio as pin

    from cyjplan.grasp.contact_geometry import HandObjectDistances, shape_distance
    from cyjplan.grasp.object_parts import convex_parts

    rng = np.random.default_rng(4)
    pads = ("thumb_distal_pad", "index_distal_pad")
    for name in ("mug", "bottle_550ml"):
        parts = convex_parts(load(name))
        distances = HandObjectDistances(hand, parts, pads)
        data = hand.collision_model.createData()
        for _ in range(5):
            q = rng.uniform(hand.lower, hand.upper)
            pose = pin.SE3(pin.exp3(rng.normal(size=3)),
                           np.array([0.07, 0.0, -0.04]) + rng.normal(size=3) * 0.01)
            links, pad_proximities = distances.query(q, pose)
            pin.updateGeometryPlacements(hand.model, hand.data, hand.collision_model, data, q)
            for i, geometry in enumerate(hand.collision_model.geometryObjects):
                d, _, _, _ = shape_distance(geometry.geometry, data.oMg[i], parts, pose)
                assert links[i].distance == d
            pin.updateFramePlacements(hand.model, hand.data)
            for pad, proximity in zip(pads, pad_proximities, strict=True):
                d, _, _, _ = shape_distance(coal.Sphere(distances.PAD_RADIUS),
                                            hand.data.oMf[hand.frame_id(pad)], parts, pose)
                assert proximity.distance == d + distances.PAD_RADIUS


def test_rate_rows_are_distance_derivatives(hand):
    """A row predicts the change of a link's distance under a small joint and object step."""
    import pinocchio as pin

    from cyjplan.grasp.contact_geometry import HandObjectDistances, rate_rows
    from cyjplan.grasp.object_parts import convex_parts

    distances = HandObjectDistances(hand, convex_parts(load("sphere_65mm")))
    rng = np.random.default_rng(5)
    q = 0.5 * (hand.lower + hand.upper)
    pose = pin.SE3(np.eye(3), np.array([0.08, 0.0, -0.05]))
    pin.computeJointJacobians(hand.model, hand.data, q)
    links = distances.links(q, pose)
    rows = rate_rows(hand, links)
    step = np.concatenate([rng.normal(size=hand.nv) * 1e-4, rng.normal(size=6) * 1e-4])
    moved = distances.links(q + step[: hand.nv],
                            pin.exp6(pin.Motion(step[hand.nv: hand.nv + 3],
                                                step[hand.nv + 3:])) * pose)
    changes = np.array([b.distance - a.distance for a, b in zip(links, moved, strict=True)])
    assert np.abs(rows @ step).max() > 1e-4  # the step moves the shapes measurably
    # to GJK's tolerance (1e-6 m) and the step's second order
    assert changes == pytest.approx(rows @ step, abs=3e-6)


def _bottle_set(hand):
    from cyjplan.grasp import plan_grasps

    if "bottle set" not in _CACHE:
        _CACHE["bottle set"] = plan_grasps(hand, "bottle_550ml", "schlesinger/cylindrical",
                                           n=64, seed=0)
    return _CACHE["bottle set"]


def test_plan_grasps_gives_many_distinct_verified_bottle_grasps(hand, tmp_path):
    """64 starts on the bottle: >= 32 distinct grasps, each verified, saved and read back."""
    from cyjplan.grasp import GraspSet

    grasps = _bottle_set(hand)
    assert len(grasps) >= 30  # what the engine gives today; the 32 is the xfail below
    assert grasps.force_closure.all() and grasps.feasible.all()
    bottle = load("bottle_550ml")
    assert (grasps.capacity >= bottle.mass).all() and (grasps.quality > 0.0).all()
    for i in range(len(grasps)):
        for j in range(i):
            shift = np.linalg.norm(grasps.wrist[i, :3, 3] - grasps.wrist[j, :3, 3])
            turn = np.arccos(np.clip(0.5 * (np.trace(
                grasps.wrist[i, :3, :3].T @ grasps.wrist[j, :3, :3]) - 1.0), -1.0, 1.0))
            assert shift > 5e-3 or turn > np.radians(10.0)
    for i in (0, len(grasps) - 1):  # the independent mesh check, from the arrays alone
        pose = pin_pose(grasps.wrist[i]).inverse()
        assert max(penetrations(hand, grasps.q[i], bottle, pose).values()) <= 1e-3
        assert hand.min_self_distance(grasps.q[i])[0] > 0.0
    back = GraspSet.load(grasps.save(tmp_path / "bottle.npz"))
    assert len(back) == len(grasps) and back.posture == grasps.posture
    for name in ("q", "wrist", "quality", "capacity", "feasible", "force_closure"):
        assert np.array_equal(getattr(back, name), getattr(grasps, name)), name


def test_plan_grasps_reaches_32_distinct_bottle_grasps(hand):
    """Issue 18's figure: >= 32 distinct verified grasps of 64 starts (30 before the wrap's
    second crossing, :data:`cyjplan.grasp.placement.WRAP_CROSSINGS`)."""
    assert len(_bottle_set(hand)) >= 32


def pin_pose(matrix):
    import pinocchio as pin

    return pin.SE3(np.asarray(matrix))


def test_plan_grasp_is_the_batch_search_stopped_early(hand):
    """plan_grasp's grasp is one of plan_grasps' over the starts it tried (same seed)."""
    from cyjplan.grasp import plan_grasps

    grasp = plan_grasp(hand, "cylinder_medium", "cutkosky/3-medium-wrap", seed=3)
    grasps = plan_grasps(hand, "cylinder_medium", "cutkosky/3-medium-wrap", n=grasp.seed + 1,
                         seed=3)
    shifts = np.linalg.norm(grasps.wrist[:, :3, 3] - grasp.wrist[:3, 3], axis=1)
    assert any(np.array_equal(q, grasp.q) for q in grasps.q) or shifts.min() <= 5e-3


def test_timeouts_raise_planning_timeout(hand):
    from cyjplan.exceptions import PlanningTimeout
    from cyjplan.grasp import plan_grasps

    with pytest.raises(PlanningTimeout, match="grasp"):
        plan_grasps(hand, "bottle_550ml", "schlesinger/cylindrical", n=8, timeout=1e-3)
    with pytest.raises(PlanningTimeout):
        plan_grasp(hand, "bottle_550ml", "schlesinger/cylindrical", timeout=1e-3)
    with pytest.raises(InvalidInput, match="n must be"):
        plan_grasps(hand, "bottle_550ml", "schlesinger/cylindrical", n=0)


def test_self_distance_rows_cover_every_close_pair(hand):
    """The bounding-sphere screen drops no pair within reach; rows are distance rates."""
    import pinocchio as pin

    from cyjplan.grasp.contact_geometry import HandObjectDistances, self_distance_rows

    distances = HandObjectDistances(hand, ())
    rng = np.random.default_rng(6)
    geometry, data = hand.collision_model, hand.collision_model.createData()
    checked = 0
    for _ in range(40):
        q = rng.uniform(hand.lower, hand.upper)
        pin.computeJointJacobians(hand.model, hand.data, q)
        rows = list(self_distance_rows(distances, q, 0.01))
        pin.computeDistances(hand.model, hand.data, geometry, data, q)
        close = sorted(r.min_distance for r in data.distanceResults if r.min_distance <= 0.01)
        assert sorted(d for _, d in rows) == close
        step = rng.normal(size=hand.nv) * 1e-5
        pin.computeDistances(hand.model, hand.data, geometry, data, q + step)
        moved = sorted(r.min_distance for r in data.distanceResults)
        for row, d in rows:  # the pair's new distance is among the moved ones
            assert min(abs(m - (d + row @ step)) for m in moved) < 1e-7
            checked += 1
    assert checked > 20
