import numpy as np
import pytest
import qpsolvers
from ik_helpers import SOLVERS, TIGHT

from cyjplan import (
    Configuration,
    ConfigurationLimit,
    FrameTask,
    OutOfLimits,
    PostureTask,
    UnknownName,
    VelocityLimit,
    build_ik,
    solve_ik,
)
from cyjplan.ik import DEFAULT_SOLVER

pytestmark = pytest.mark.filterwarnings("ignore::Warning")


def _posture(hand, target, cost=2.0, gain=0.5):
    task = PostureTask(cost=cost, gain=gain)
    task.set_target(target)
    return task


def test_build_ik_returns_a_qpsolvers_problem(hand):
    configuration = Configuration(hand, hand.neutral())
    problem = build_ik(configuration, [_posture(hand, hand.pose("point"))], 0.01)
    assert isinstance(problem, qpsolvers.Problem)
    assert problem.P.shape == (hand.nv, hand.nv)
    assert np.allclose(problem.P, problem.P.T)
    assert problem.G is None and problem.A is None
    assert DEFAULT_SOLVER in qpsolvers.available_solvers


@pytest.mark.parametrize("solver", SOLVERS)
def test_posture_step_closed_form(hand, solver):
    """One posture task, no limits: dq = -gain (q - q*) exactly."""
    q = hand.pose("point")
    target = 0.5 * (hand.lower + hand.upper)
    velocity = solve_ik(Configuration(hand, q), [_posture(hand, target)], 0.1, solver=solver,
                        limits=[], **TIGHT[solver])
    assert np.allclose(velocity * 0.1, -0.5 * (q - target), atol=1e-7)


@pytest.mark.parametrize("solver", SOLVERS)
def test_bounds_clip_a_diagonal_problem(hand, solver):
    """Diagonal objective + box: the solution is the clipped unconstrained one."""
    q = hand.pose("point")
    target = hand.upper.copy()
    dt = 0.01
    limits = [ConfigurationLimit(hand, gain=0.5), VelocityLimit(hand, velocity=1.0)]
    velocity = solve_ik(Configuration(hand, q), [_posture(hand, target, gain=1.0)], dt,
                        solver=solver, limits=limits, **TIGHT[solver])
    expected = np.minimum(np.minimum(target - q, 0.5 * (hand.upper - q)), dt * 1.0)
    expected = np.maximum(expected, np.maximum(0.5 * (hand.lower - q), -dt))
    assert np.allclose(velocity * dt, expected, atol=1e-7)


@pytest.mark.parametrize("solver", SOLVERS)
def test_solvers_agree_on_the_full_hand_step(hand, solver):
    configuration = Configuration(hand, hand.neutral())
    goal = hand.pose("fist")
    tasks = []
    for tip in ("thumb_tip", "index_tip", "middle_tip", "ring_tip", "little_tip"):
        task = FrameTask(tip, position_cost=1.0, orientation_cost=0.0)
        task.set_position_target(hand.frame_placement(goal, tip).translation)
        tasks.append(task)
    tasks.append(_posture(hand, hand.neutral(), cost=1e-2))
    reference = solve_ik(configuration, tasks, 0.01, solver="daqp")
    velocity = solve_ik(configuration, tasks, 0.01, solver=solver, **TIGHT[solver])
    assert np.allclose(velocity, reference, atol=1e-5)


def test_uncoupled_model_keeps_the_coupling(uncoupled):
    hand = uncoupled
    configuration = Configuration(hand, hand.neutral())
    task = FrameTask("index_tip", position_cost=1.0, orientation_cost=0.0)
    task.set_position_target([0.14, 0.03, -0.05])
    damping = PostureTask(cost=1e-3)
    damping.set_target(hand.neutral())
    for _ in range(20):
        velocity = solve_ik(configuration, [task, damping], 0.02)
        configuration.integrate_inplace(velocity, 0.02)
    pip = configuration.q[hand.joint_index("index_pip")]
    dip = configuration.q[hand.joint_index("index_dip")]
    assert pip > 0.1
    assert dip == pytest.approx(hand.spec.coupling_k * pip, abs=1e-9)


def test_bad_calls_raise(hand):
    configuration = Configuration(hand, hand.neutral())
    with pytest.raises(UnknownName):
        solve_ik(configuration, [_posture(hand, hand.neutral())], 0.01, solver="nosuchsolver")
    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = -0.5
    with pytest.raises(OutOfLimits):
        solve_ik(Configuration(hand, q), [_posture(hand, hand.neutral())], 0.01)
    with pytest.raises(Exception, match="dt"):
        build_ik(configuration, [], 0.0)
