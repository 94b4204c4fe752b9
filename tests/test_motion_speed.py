"""The motion's fast checks give the answers of measuring everything, bit for bit.

``MotionChecker`` reads distances from the result arrays, measures only the (link, part) pairs
a lever-arm bound (:class:`~cyjplan.motion.sweep.Sweep`) cannot place above the floor, and
keeps one geometry data for the hand's own pairs. :class:`ReferenceChecker` is the checker as
it was before (every link measured with its witnesses at every step, a fresh geometry data per
self-distance query): ``plan_motion`` must give the same plans with both.
"""

import numpy as np
import pinocchio as pin
import pytest

import cyjplan.motion.grasp_motion as grasp_motion
from cyjplan.exceptions import CyjplanError, InvalidInput
from cyjplan.grasp.contact_geometry import HandObjectDistances, point_jacobian
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.motion import plan_motion
from cyjplan.motion.clearance import Bounds, Clearance
from cyjplan.motion.collision import CLEARANCE, CONTACT_OVERLAP, MotionChecker, opening_step
from cyjplan.motion.sweep import Sweep
from cyjplan.objects import load
from cyjplan.objects.real_set import load_real
from cyjplan.tendons.reach import reachable_bounds


def _fresh_self_distances(hand, q):
    data = hand.collision_model.createData()
    pin.computeDistances(hand.model, hand.data, hand.collision_model, data, q)
    return np.array([r.min_distance for r in data.distanceResults])


class ReferenceChecker(MotionChecker):
    """The checks as they were: every link's :meth:`HandObjectDistances.links` each time."""

    def opened(self, q, wrists, clearance=3e-3, fixed=None):
        hand = self.hand
        q = q.copy()
        lower, upper = reachable_bounds(hand)
        for _ in range(40):
            pin.computeJointJacobians(hand.model, hand.data, q)
            rows, gaps = [], []
            for wrist in wrists:
                below = self.support.links(q, wrist.inverse()) if self.support else []
                for link in [*self.distances.links(q, wrist.inverse()), *below]:
                    if link.distance < clearance:
                        rows.append(link.normal @ point_jacobian(hand, link.joint,
                                                                 link.point_hand))
                        gaps.append(clearance + 1e-3 - link.distance)
            moved = opening_step(self.distances, q, clearance, rows, gaps, fixed,
                                 (lower, upper))
            if moved is None:
                break
            q = moved
        return q

    def raised(self, wrist, q, clearance=3e-3):
        if self.support is None:
            return wrist
        low = min(p.distance for p in self.support.links(q, wrist.inverse()))
        if low >= clearance:
            return wrist
        return pin.SE3(wrist.rotation, wrist.translation + [0.0, 0.0, clearance - low])

    def margin(self, q, wrist, above=-np.inf):  # always exact
        pose = wrist.inverse()
        out = min(link.distance + (CONTACT_OVERLAP if link.name in self.touching else
                                   -CLEARANCE) for link in self.distances.links(q, pose))
        if self.support is not None:
            out = min(out, min(p.distance - CLEARANCE for p in self.support.links(q, pose)))
        return out

    def first_collision(self, samples):
        pairs = [(self.hand.collision_model.geometryObjects[p.first].name,
                  self.hand.collision_model.geometryObjects[p.second].name)
                 for p in self.hand.collision_model.collisionPairs]
        for q, wrist, phase, _ in samples:
            physical = self.grasp.q if phase.phase.value in ("squeeze", "lift") else q
            own = _fresh_self_distances(self.hand, self.hand.check_q(physical))
            if own.min() < -1e-4:
                a, b = (n.removesuffix("_collision") for n in pairs[int(np.argmin(own))])
                return f"self-collision {a}-{b} in phase {phase}"
            if self.support is not None:
                low = min(self.support.links(physical, wrist.inverse()), key=lambda p: p.distance)
                if low.distance < CLEARANCE - 1e-4:
                    return (f"{low.name} hits what the object rests on "
                            f"({low.distance * 1e3:.1f} mm) in phase {phase}")
            if phase.phase.value == "lift":
                continue
            for link in self.distances.links(physical, wrist.inverse()):
                floor = -CONTACT_OVERLAP if link.name in self.touching else CLEARANCE - 1e-4
                if link.distance < floor:
                    return (f"{link.name} hits the object ({link.distance * 1e3:.1f} mm) "
                            f"in phase {phase}")
        return None


def _plan(hand, obj, grasp, checker, monkeypatch):
    monkeypatch.setattr(grasp_motion, "MotionChecker", checker)
    try:
        return plan_motion(hand, obj, grasp)
    except CyjplanError as error:
        return str(error)


def _assert_same(reference, fast):
    if isinstance(reference, str) or isinstance(fast, str):
        assert reference == fast
        return
    assert reference.q.shape == fast.q.shape
    assert np.max(np.abs(reference.q - fast.q)) <= 1e-9
    assert np.max(np.abs(reference.wrist - fast.wrist)) <= 1e-9
    assert [str(p) for p in reference.phases] == [str(p) for p in fast.phases]
    assert np.array_equal(reference.times, fast.times)


@pytest.mark.parametrize("obj, posture", [("tennis_ball", "cutkosky/14-tripod"),
                                          ("mug", "schlesinger/hook")])
def test_plans_equal_the_reference_checks_on_canonical_grasps(hand, plans, obj, posture,
                                                              monkeypatch):
    """The tripod (straight approach, the opening and closing checks) and the hook (its way
    out by :meth:`MotionChecker.margin`, every sample checked at the end)."""
    grasp = plans.grasp(obj, posture)
    reference = _plan(hand, load(obj), grasp, ReferenceChecker, monkeypatch)
    fast = _plan(hand, load(obj), grasp, MotionChecker, monkeypatch)
    assert not isinstance(fast, str), fast
    _assert_same(reference, fast)


@pytest.mark.slow
def test_plans_equal_the_reference_checks_on_a_real_mesh_of_many_parts(hand, monkeypatch):
    """The can of the real set: 17 convex parts and a support, where pairs are selected."""
    import cyjplan

    can = load_real("can")
    grasp = cyjplan.plan_grasp(hand, can, "schlesinger/cylindrical", seed=0)
    reference = _plan(hand, can, grasp, ReferenceChecker, monkeypatch)
    fast = _plan(hand, can, grasp, MotionChecker, monkeypatch)
    assert not isinstance(fast, str), fast
    _assert_same(reference, fast)


def _random_states(hand, n, seed=0):
    rng = np.random.default_rng(seed)
    lower, upper = reachable_bounds(hand)
    return [lower + rng.uniform(0.0, 1.0, hand.nq) * (upper - lower) for _ in range(n)]


def test_self_distances_are_those_of_fresh_data_in_any_order(hand):
    states = _random_states(hand, 30)
    fresh = [_fresh_self_distances(hand, q) for q in states]
    for order in (range(30), reversed(range(30))):
        for i in order:
            kept = np.array(list(hand.self_distances(states[i]).values()))
            assert np.array_equal(kept, fresh[i])
            value, pair = hand.min_self_distance(states[i])
            assert value == fresh[i].min()
            assert pair == list(hand.self_distances(states[i]))[int(np.argmin(fresh[i]))]


def _object_states(hand, grasp, n):
    """A random walk of configurations and wrist poses from the grasp (0.03 rad, 1 mm a step)."""
    rng = np.random.default_rng(1)
    lower, upper = reachable_bounds(hand)
    q, wrist = np.array(grasp.q), pin.SE3(np.array(grasp.wrist))
    out = []
    for _ in range(n):
        q = np.clip(q + rng.normal(0.0, 0.03, hand.nq), lower, upper)
        wrist = pin.SE3(wrist.rotation, wrist.translation + rng.normal(0.0, 1e-3, 3))
        out.append((q, wrist))
    return out


def test_clearance_answers_equal_every_link_measured(hand):
    import cyjplan

    can = load_real("can")
    grasp = cyjplan.plan_grasp(hand, can, "schlesinger/cylindrical", seed=0)
    distances = HandObjectDistances(hand, convex_parts(can))
    clearance = Clearance(HandObjectDistances(hand, convex_parts(can)), Sweep(hand))
    bounds = Bounds(clearance)
    floors = np.full(len(clearance.names), 2e-3)
    skipped = 0
    for q, wrist in _object_states(hand, grasp, 60):
        pose = wrist.inverse()
        links = distances.links(q, pose)
        values = np.array([link.distance for link in links])
        assert np.array_equal(clearance.shape_distances(q, pose), values)
        assert clearance.nearest(q, pose) == (values.min(), links[int(np.argmin(values))].name)
        expected = [link for link in links if link.distance < 3e-3]
        bounds.move(q, wrist)
        unsure = bounds.unsure(3e-3)
        skipped += int(np.count_nonzero(~unsure))
        near = clearance.near_links(q, pose, 3e-3, unsure, bounds.values)
        assert [link.name for link in near] == [link.name for link in expected]
        for a, b in zip(near, expected, strict=True):
            assert a.distance == b.distance and a.joint == b.joint
            assert np.array_equal(a.point_hand, b.point_hand)
            assert np.array_equal(a.normal, b.normal)
        below = np.flatnonzero(values < floors)
        hit = clearance.first_below(q, pose, floors)
        assert hit == ((int(below[0]), values[below[0]]) if len(below) else None)
        assert np.all(bounds.values <= clearance.table(q, pose)[0] + 1e-9)
    assert skipped > 0  # the selection was exercised


def test_sweep_bounds_every_point_of_every_shape(hand):
    """The lever-arm bound holds for points all over each shape, joints and wrist moving."""
    sweep = Sweep(hand)
    rng = np.random.default_rng(2)
    geometry = hand.collision_model
    data = geometry.createData()
    local = []  # points on each shape, in its own frame
    for g in geometry.geometryObjects:
        shape = g.geometry
        if hasattr(shape, "halfLength"):
            z = rng.uniform(-shape.halfLength, shape.halfLength, 200)
            u = rng.normal(size=(200, 3))
            u /= np.linalg.norm(u, axis=1)[:, None]
            local.append(np.column_stack([np.zeros(200), np.zeros(200), z]) + shape.radius * u)
        else:
            local.append(rng.uniform(-1, 1, (200, 3)) * shape.halfSide)
    states = _random_states(hand, 40, seed=3)

    def points(q, wrist):
        pin.updateGeometryPlacements(hand.model, hand.data, geometry, data, q)
        return [np.array([(wrist * data.oMg[i]).act(p) for p in pts])
                for i, pts in enumerate(local)]

    for q0, q1 in zip(states[:-1], states[1:], strict=True):
        q1 = q0 + 0.1 * (q1 - q0)
        w0 = pin.SE3(pin.exp3(rng.normal(0, 0.1, 3)), rng.normal(0, 0.05, 3))
        w1 = w0 * pin.SE3(pin.exp3(rng.normal(0, 0.05, 3)), rng.normal(0, 0.01, 3))
        bound = sweep.relative(q1 - q0, w0, w1)
        moved = [np.max(np.linalg.norm(b - a, axis=1))
                 for a, b in zip(points(q0, w0), points(q1, w1), strict=True)]
        assert np.all(np.array(moved) <= bound + 1e-12)
        assert np.all(sweep.joints(q1 - q0) >= 0.0)


def test_clearance_refuses_pads(hand):
    distances = HandObjectDistances(hand, convex_parts(load("tennis_ball")),
                                    pads=("index_middle_pad",))
    with pytest.raises(InvalidInput, match="without pads"):
        Clearance(distances, Sweep(hand))


def test_margin_is_exact_unless_below_the_bound_asked(hand, plans):
    """``margin(q, wrist, above)``: the reference margin where that is at least ``above``,
    else some value below ``above``; on the mug (several parts, a support) about the hook."""
    grasp = plans.grasp("mug", "schlesinger/hook")
    reference = ReferenceChecker(hand, load("mug"), grasp)
    fast = MotionChecker(hand, load("mug"), grasp)
    below = 0
    for q, wrist in _object_states(hand, grasp, 40):
        exact = reference.margin(q, wrist)
        assert fast.margin(q, wrist) == exact
        for above in (exact - 1e-3, exact, exact + 1e-3, 0.0):
            value = fast.margin(q, wrist, above=above)
            if exact >= above:
                assert value == exact
            else:
                assert value < above
                below += 1
    assert below > 0
