import coal
import fcl
import numpy as np
import pinocchio as pin
import pytest
from ik_helpers import SOLVERS, TIGHT, finite_difference, random_q

from cyjplan import (
    CollisionLimit,
    Configuration,
    ConfigurationLimit,
    FrameTask,
    InvalidInput,
    NoSolutionFound,
    PostureTask,
    VelocityLimit,
    build_ik,
    solve_ik,
)
from cyjplan.ik.limits import as_coal_shape, as_placement

pytestmark = pytest.mark.filterwarnings("ignore::Warning")


def test_configuration_limit_closed_form(hand):
    q = hand.pose("point")
    bounds = ConfigurationLimit(hand, gain=0.25).compute_qp_bounds(Configuration(hand, q), 0.1)
    assert np.allclose(bounds.lower, 0.25 * (hand.lower - q))
    assert np.allclose(bounds.upper, 0.25 * (hand.upper - q))
    with pytest.raises(InvalidInput):
        ConfigurationLimit(hand, gain=0.0)


def test_velocity_limit_closed_form(hand):
    configuration = Configuration(hand, hand.neutral())
    limit = VelocityLimit(hand, velocity=1.5)
    for dt in (0.01, 0.02):
        bounds = limit.compute_qp_bounds(configuration, dt)
        assert np.allclose(bounds.upper, 1.5 * dt)
        assert np.allclose(bounds.lower, -1.5 * dt)
    assert np.allclose(VelocityLimit(hand).velocity, hand.model.velocityLimit)
    with pytest.raises(InvalidInput):
        VelocityLimit(hand, velocity=-1.0)


def _obstacle_limit(hand, **kwargs):
    limit = CollisionLimit(hand, **kwargs)
    limit.add_obstacle("box", coal.Box(0.03, 0.03, 0.03), [0.16, 0.03, -0.045])
    ball = fcl.Transform(np.eye(3), np.array([0.1, 0, -0.03]))
    limit.add_obstacle("ball", fcl.Sphere(0.01), ball)
    return limit


def _one_sided(model, function, q, sign, eps=1e-7):
    columns = []
    for i in range(model.nv):
        step = np.zeros(model.nv)
        step[i] = sign * eps
        columns.append(sign * (function(pin.integrate(model, q, step)) - function(q)) / eps)
    return np.array(columns).T


def test_distance_jacobian_matches_finite_differences(hand):
    """Rows of the collision limit are -d(distance)/dq, self pairs and obstacle pairs alike.

    Where a distance has a kink (a capsule parallel to a box face: the nearest point jumps
    from one end to the other), the two one-sided derivatives differ and the row is one of
    them; everywhere else it is the derivative.
    """
    rng = np.random.default_rng(7)
    limit = _obstacle_limit(hand, influence_distance=0.2)
    checked = 0
    for _ in range(3):
        q = random_q(hand, rng, 0.6)
        configuration = Configuration(hand, q)
        distances = np.array(list(limit.distances(configuration).values()))
        G, h = limit.compute_qp_inequalities(configuration, 0.01)
        active = np.flatnonzero(distances < 0.2)
        assert G.shape == (active.size, hand.nv)
        # coal's GJK stops at 1e-6 m: two evaluations of a box pair may differ that much
        assert np.allclose(h, limit.gain * (distances[active] - limit.safety_distance),
                           atol=1e-5)

        def function(x, rows=active):
            return np.array(list(limit.distances(Configuration(hand, x)).values()))[rows]

        numeric = finite_difference(hand.model, function, q)
        forward = _one_sided(hand.model, function, q, +1.0)
        backward = _one_sided(hand.model, function, q, -1.0)
        smooth = np.abs(forward - backward).max(axis=1) < 1e-4
        assert np.allclose(-G[smooth], numeric[smooth], atol=1e-6)
        for row in np.flatnonzero(~smooth):
            assert (np.allclose(-G[row], forward[row], atol=1e-4)
                    or np.allclose(-G[row], backward[row], atol=1e-4))
        checked += int(smooth.sum())
    assert checked > 200


def test_far_pairs_get_no_rows(hand):
    configuration = Configuration(hand, hand.neutral())
    nearest = min(CollisionLimit(hand).distances(configuration).values())
    limit = CollisionLimit(hand, safety_distance=0.0, influence_distance=0.9 * nearest)
    assert limit.compute_qp_inequalities(configuration, 0.01) is None
    assert CollisionLimit(hand, self_collision=False).compute_qp_inequalities(
        configuration, 0.01) is None


def _index_steps(hand, limits, steps=120):
    configuration = Configuration(hand, hand.neutral())
    task = FrameTask("index_tip", position_cost=1.0, orientation_cost=0.0)
    task.set_position_target([0.16, 0.03, -0.045])  # the centre of the box
    posture = PostureTask(cost=1e-3)
    posture.set_target(hand.neutral())
    history = []
    for _ in range(steps):
        velocity = solve_ik(configuration, [task, posture], 0.01, limits=limits)
        configuration.integrate_inplace(velocity, 0.01)
        history.append(configuration.q.copy())
    return history


def _box_distance(limit, hand, q):
    distances = limit.distances(Configuration(hand, q))
    return min(d for pair, d in distances.items() if "box" in pair)


def test_collision_limit_keeps_the_finger_out_of_a_box(hand):
    safety = 2e-3
    limit = _obstacle_limit(hand, safety_distance=safety, influence_distance=0.02)
    free = _index_steps(hand, [ConfigurationLimit(hand), VelocityLimit(hand)])
    assert _box_distance(limit, hand, free[-1]) < -5e-3, "the task must pull the finger in"
    guarded = _index_steps(hand, [ConfigurationLimit(hand), VelocityLimit(hand), limit])
    distances = [_box_distance(limit, hand, q) for q in guarded]
    assert min(distances) > safety - 2e-4
    assert distances[-1] < safety + 1e-3  # it got there and rests on the guard


@pytest.mark.parametrize("solver", SOLVERS)
def test_infeasible_limits_raise_with_the_problem(hand, solver):
    """A box through the index finger, a distance that must grow faster than joints can move."""
    limit = CollisionLimit(hand, safety_distance=0.02, influence_distance=0.03, gain=1.0)
    q = hand.neutral()
    tip = hand.frame_placement(q, "index_middle").translation
    limit.add_obstacle("wall", coal.Box(0.01, 0.01, 0.01), tip)
    limits = [VelocityLimit(hand, velocity=0.01), limit]
    configuration = Configuration(hand, q)
    task = PostureTask(cost=1.0)
    task.set_target(q)
    with pytest.raises(NoSolutionFound) as error:
        solve_ik(configuration, [task], 0.01, solver=solver, limits=limits, **TIGHT[solver])
    problem = error.value.problem
    assert problem.G is not None and problem.G.shape[1] == hand.nv
    assert error.value.result is None or not error.value.result.found


def test_obstacle_inputs(hand):
    assert isinstance(as_coal_shape(fcl.Box(0.1, 0.2, 0.3)), coal.Box)
    assert np.allclose(as_coal_shape(fcl.Box(0.1, 0.2, 0.3)).halfSide, [0.05, 0.1, 0.15])
    assert as_coal_shape(fcl.Capsule(0.01, 0.05)).halfLength == pytest.approx(0.025)
    assert isinstance(as_coal_shape(fcl.Cylinder(0.01, 0.05)), coal.Cylinder)
    with pytest.raises(InvalidInput):
        as_coal_shape("box")
    matrix = np.eye(4)
    matrix[:3, 3] = [1, 2, 3]
    assert np.allclose(as_placement(matrix).translation, [1, 2, 3])
    assert as_placement(None) == pin.SE3.Identity()
    with pytest.raises(InvalidInput):
        as_placement(np.ones((4, 4)))
    limit = CollisionLimit(hand)
    geometry = pin.GeometryObject("thing", 0, 0, pin.SE3(np.eye(3), np.ones(3)), coal.Sphere(0.01))
    limit.add_obstacle("thing", geometry)
    assert limit.obstacle_names == ("thing",)
    moving_links = sum(1 for o in hand.collision_model.geometryObjects if o.parentJoint != 0)
    assert sum("thing" in pair for pair in limit.pair_names) == moving_links
    with pytest.raises(InvalidInput):
        limit.add_obstacle("thing", coal.Sphere(0.01))
    with pytest.raises(InvalidInput):
        CollisionLimit(hand, safety_distance=0.02, influence_distance=0.01)


def test_build_ik_stacks_the_collision_rows(hand):
    configuration = Configuration(hand, hand.pose("fist"))
    task = PostureTask(cost=1.0)
    task.set_target(hand.neutral())
    limit = CollisionLimit(hand)
    problem = build_ik(configuration, [task], 0.01,
                       limits=[ConfigurationLimit(hand), VelocityLimit(hand), limit])
    rows = limit.compute_qp_inequalities(configuration, 0.01)
    assert np.allclose(problem.G, rows.G) and np.allclose(problem.h, rows.h)
    assert problem.lb.shape == problem.ub.shape == (hand.nv,)
