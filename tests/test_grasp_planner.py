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
    heavy = GraspObject("lead_bar", load("cylinder_medium").mesh.copy(), mass=2.0)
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
