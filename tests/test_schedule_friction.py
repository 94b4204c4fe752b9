"""The joints' dry friction in the compiler: feed-forward tensions and the stick-slip pose."""

import numpy as np
import pytest

from cyjplan.motion import Plan
from cyjplan.schedule import compile_schedule, reconstruct
from cyjplan.schedule.friction import (
    JOINT_FRICTION,
    LATERAL_FRICTION,
    coordinate_friction,
    directions,
    friction_tensions,
)


def test_coordinate_friction_sums_the_coupled_joints(hand):
    friction = coordinate_friction(hand)
    names = list(hand.q_names)
    E = np.asarray(hand.coupling_matrix)
    pip = names.index("index_pip")
    # the PIP coordinate drives the PIP and the DIP (DIP = k PIP)
    assert friction[pip] == pytest.approx(JOINT_FRICTION * np.abs(E[:, pip]).sum())
    assert friction[pip] > JOINT_FRICTION
    assert friction[names.index("index_mcp")] == pytest.approx(JOINT_FRICTION)
    assert friction[names.index("index_mcp_abd")] == pytest.approx(LATERAL_FRICTION)
    assert friction[names.index("thumb_cmc_rot")] == pytest.approx(LATERAL_FRICTION)
    assert friction[names.index("thumb_cmc_abd")] == pytest.approx(JOINT_FRICTION)


def test_directions_keep_the_last_motion_at_rest():
    q = np.array([[0.0], [0.1], [0.1], [0.05], [0.05]])
    assert directions(q)[:, 0].tolist() == [0.0, 1.0, 1.0, -1.0, -1.0]


def test_friction_tensions_balance_the_friction_of_flexing_joints(hand):
    act = hand.actuation
    names = list(hand.q_names)
    mcp = names.index("index_mcp")
    q0 = hand.neutral()
    q1 = q0.copy()
    q1[mcp] += np.radians(20.0)
    f = friction_tensions(act, np.array([q0, q1]))
    assert np.all(f[0] == 0.0)  # nothing moves into the first point
    assert np.all(f >= 0.0)
    index = [int(c) for c in act.motor_index if act.channels[int(c)].digit == "index"]
    others = [c for c in range(len(act.names)) if c not in index]
    assert np.all(f[1, others] == 0.0)
    torque = -np.asarray(hand.moment_arms(q1)).T @ f[1]
    assert torque[mcp] == pytest.approx(coordinate_friction(hand)[mcp], rel=1e-6)


@pytest.fixture(scope="module")
def flexion(hand):
    """The index flexing at its MCP and PIP, then holding."""
    names = list(hand.q_names)
    q0 = hand.neutral()
    q1 = q0.copy()
    q1[names.index("index_mcp")] += np.radians(40.0)
    q1[names.index("index_pip")] += np.radians(40.0)
    return Plan.from_waypoints(hand, [q0, q1, q1], times=[0.0, 1.0, 2.0])


def _final_error(hand, schedule, friction):
    path = reconstruct(hand, schedule, collisions=False, friction=friction)
    return np.degrees(np.abs(path.final - schedule.plan.q[-1])).max()


def test_friction_stops_a_joint_short_and_the_feed_forward_makes_up_for_it(hand, flexion,
                                                                          monkeypatch):
    import cyjplan.schedule.compiler as compiler

    # the take-up's maths, on the compiler's first pass (compile_schedule returns it only
    # when the gate accepts it)
    compensated, took_up, _ = compiler._compile(hand, flexion.check(hand), hand.actuation,
                                             compiler.TRACKING_TOLERANCE, True, True, "async", None)
    assert took_up
    plain_targets = compiler.actuator_targets
    monkeypatch.setattr(compiler, "actuator_targets",
                        lambda act, q, tolerance, assist, *_: plain_targets(
                            act, q, tolerance, assist, friction=False))
    plain = compile_schedule(hand, flexion)
    # without friction in the model the plain schedule reaches the plan; with it, short
    assert _final_error(hand, plain, friction=False) < 0.2
    short = _final_error(hand, plain, friction=True)
    assert short > 0.3
    # the feed-forward takes up the friction's stretch: the frictional pose is on the plan
    assert _final_error(hand, compensated, friction=True) < 0.5 * short
    # the frictionless pose of the compensated schedule flexes a little past the plan
    mcp = list(hand.q_names).index("index_mcp")
    free = reconstruct(hand, compensated, collisions=False).final
    beyond = np.degrees(free[mcp] - compensated.plan.q[-1][mcp])
    assert 0.0 < beyond < 3.0


def test_feed_forward_fades_over_the_squeeze_and_a_pinch_has_none():
    from cyjplan.motion.phase import PhaseLabel
    from cyjplan.schedule.friction import feed_forward_weights

    wrap = [PhaseLabel.parse(s) for s in
            ["open", "close:index,thumb", "close:index,thumb", "squeeze", "squeeze", "squeeze",
             "lift"]]
    assert feed_forward_weights(wrap) == pytest.approx([1.0, 1.0, 1.0, 2 / 3, 1 / 3, 0.0, 0.0])
    gesture = [PhaseLabel.parse(s) for s in ["open", "gesture", "hold"]]
    assert feed_forward_weights(gesture).tolist() == [1.0, 1.0, 1.0]
    pinch = [PhaseLabel.parse(s) for s in ["open", "close:thumb+index", "squeeze", "lift"]]
    assert not np.any(feed_forward_weights(pinch))
