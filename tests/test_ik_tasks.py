import numpy as np
import pinocchio as pin
import pytest
from ik_helpers import SOLVERS, TIGHT, finite_difference, random_q

from cyjplan import (
    Configuration,
    ContactTask,
    DampingTask,
    FrameTask,
    InvalidInput,
    PostureTask,
    solve_ik,
)


def _frame_task(hand, rng):
    task = FrameTask("index_tip", position_cost=[1.0, 2.0, 0.5], orientation_cost=[0.1, 0.2, 0.3])
    target = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3) * 0.05)
    task.set_target(target)
    return task


def _contact_task(hand, rng):
    task = ContactTask("thumb_distal_pad", position_cost=1.0, normal_cost=0.1)
    task.set_target(rng.normal(size=3) * 0.05, rng.normal(size=3))
    return task


def _posture_task(hand, rng):
    task = PostureTask(cost=np.linspace(0.1, 1.0, hand.nv))
    task.set_target(random_q(hand, rng))
    return task


@pytest.mark.parametrize("make", [_frame_task, _contact_task, _posture_task])
def test_task_jacobian_matches_finite_differences(hand, make):
    rng = np.random.default_rng(3)
    task = make(hand, rng)
    for _ in range(3):
        q = random_q(hand, rng)
        analytic = task.compute_jacobian(Configuration(hand, q))
        numeric = finite_difference(
            hand.model, lambda x: task.compute_error(Configuration(hand, x)), q
        )
        assert np.allclose(analytic, numeric, atol=1e-7), np.abs(analytic - numeric).max()


def test_position_only_frame_task_is_the_position_rows(hand):
    rng = np.random.default_rng(4)
    q = random_q(hand, rng)
    configuration = Configuration(hand, q)
    task = FrameTask("middle_tip", position_cost=[3.0, 1.0, 2.0], orientation_cost=0.0, gain=0.5)
    task.set_position_target([0.15, 0.0, -0.03])
    A, b, mu = task.compute_residual(configuration)
    w = np.array([3.0, 1.0, 2.0])
    assert np.allclose(A, w[:, None] * task.compute_jacobian(configuration)[:3])
    assert np.allclose(b, -0.5 * w * task.compute_error(configuration)[:3])
    assert mu == 0.0


def test_qp_objective_closed_form(hand):
    rng = np.random.default_rng(5)
    configuration = Configuration(hand, random_q(hand, rng))
    task = _frame_task(hand, rng)
    task.gain, task.lm_damping = 0.7, 0.2
    H, c = task.compute_qp_objective(configuration)
    J, e = task.compute_jacobian(configuration), task.compute_error(configuration)
    W = np.diag(task.weights())
    mu = 0.2 * np.sum((0.7 * W @ e) ** 2)
    assert np.allclose(H, J.T @ W @ W @ J + mu * np.eye(hand.nv))
    assert np.allclose(c, 0.7 * J.T @ W @ W @ e)


def test_damping_task_is_tikhonov(hand):
    configuration = Configuration(hand, hand.neutral())
    task = DampingTask(cost=0.3)
    H, c = task.compute_qp_objective(configuration)
    assert np.allclose(H, 0.09 * np.eye(hand.nv))
    assert np.allclose(c, 0.0)
    assert np.allclose(task.compute_error(configuration), 0.0)


@pytest.mark.parametrize("solver", SOLVERS)
def test_satisfied_tasks_give_zero_velocity(hand, solver):
    configuration = Configuration(hand, hand.pose("point"))
    tasks = []
    for frame in ("thumb_tip", "index_tip", "ring_tip"):
        task = FrameTask(frame, position_cost=1.0, orientation_cost=0.1)
        task.set_target_from_configuration(configuration)
        tasks.append(task)
    posture = PostureTask(cost=1e-2)
    posture.set_target_from_configuration(configuration)
    contact = ContactTask("little_tip_pad", position_cost=1.0, normal_cost=0.1)
    contact.set_target(configuration.frame_position("little_tip_pad"),
                       -configuration.frame_rotation("little_tip_pad") @ [0, 0, -1.0])
    velocity = solve_ik(configuration, [*tasks, posture, contact], 0.01, solver=solver,
                        **TIGHT[solver])
    assert np.abs(velocity).max() < 1e-6


@pytest.mark.parametrize("solver", SOLVERS)
def test_frame_task_error_strictly_decreases(hand, solver):
    configuration = Configuration(hand, hand.neutral())
    goal = hand.q_from_joints({"index_mcp": 0.7, "index_pip": 0.7, "index_mcp_abd": 0.1})
    task = FrameTask("index_tip", position_cost=1.0, orientation_cost=0.05, gain=0.5)
    task.set_target(hand.frame_placement(goal, "index_tip"))
    posture = PostureTask(cost=1e-3)
    posture.set_target(hand.neutral())
    errors = [np.linalg.norm(task.compute_error(configuration))]
    for _ in range(40):
        velocity = solve_ik(configuration, [task, posture], 0.01, solver=solver,
                            **TIGHT[solver])
        configuration.integrate_inplace(velocity, 0.01)
        errors.append(np.linalg.norm(task.compute_error(configuration)))
    assert all(later < earlier for earlier, later in zip(errors, errors[1:], strict=False))
    assert errors[-1] < 0.5 * errors[0]


@pytest.mark.parametrize("solver", SOLVERS)
def test_contact_task_error_strictly_decreases(hand, solver):
    q = hand.pose("point")
    configuration = Configuration(hand, hand.neutral())
    task = ContactTask("thumb_distal_pad", position_cost=1.0, normal_cost=0.01, gain=0.3)
    goal = Configuration(hand, q)
    task.set_target(goal.frame_position("thumb_distal_pad"),
                    -goal.frame_rotation("thumb_distal_pad") @ [0, 0, -1.0])
    errors = [np.linalg.norm(task.compute_error(configuration) * task.weights())]
    for _ in range(30):
        velocity = solve_ik(configuration, [task, DampingTask(1e-3)], 0.01, solver=solver,
                            **TIGHT[solver])
        configuration.integrate_inplace(velocity, 0.01)
        errors.append(np.linalg.norm(task.compute_error(configuration) * task.weights()))
    assert all(later < earlier for earlier, later in zip(errors, errors[1:], strict=False))


def test_bad_task_input_raises(hand):
    with pytest.raises(InvalidInput):
        FrameTask("index_tip", position_cost=-1.0, orientation_cost=0.0)
    with pytest.raises(InvalidInput):
        FrameTask("index_tip", position_cost=1.0, orientation_cost=0.0, gain=1.5)
    with pytest.raises(InvalidInput):
        PostureTask(cost=[1.0, np.nan])
    with pytest.raises(InvalidInput):
        ContactTask("index_tip_pad", 1.0, 1.0, local_normal=(0, 0, 0))
    configuration = Configuration(hand, hand.neutral())
    with pytest.raises(InvalidInput, match="no target"):
        FrameTask("index_tip", 1.0, 0.0).compute_error(configuration)
    with pytest.raises(InvalidInput, match="no target"):
        PostureTask(1.0).compute_error(configuration)
    posture = PostureTask(1.0)
    posture.set_target(np.zeros(3))
    with pytest.raises(InvalidInput):
        posture.compute_error(configuration)
