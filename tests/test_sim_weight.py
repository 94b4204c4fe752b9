"""The compiler's executed path (friction and weight) against MuJoCo on one weak joint.

An SMA abduction pulls with :math:`F_{max}(1 - \\xi)`, a few newtons at a small contraction:
with the hand on its side the finger's weight decides whether it moves. The executed path
with ``friction=True, gravity=True`` must say what MuJoCo does, within :data:`BOUND`.
"""

import math

import numpy as np
import pytest
from test_schedule_gravity import ROT_X90, abduction_plan

from cyjplan.schedule import compile_schedule, reconstruct

BOUND = math.radians(1.5)
"""Largest difference between the executed path's and MuJoCo's final angle [rad]."""


def _mujoco_final(hand, schedule, wrist, joint):
    """Play ``schedule`` in a scene with the hand held still in the air; the joint's end [rad]."""
    from cyjplan.grasp.support import support_of
    from cyjplan.objects import load
    from cyjplan.sim.actuation import Player, schedule_events
    from cyjplan.sim.scene_cache import scene_for
    from cyjplan.sim.settings import SimSettings
    from cyjplan.sim.stepping import run_until

    obj = load("cylinder_medium")
    scene = scene_for(hand, obj, SimSettings(), 0, None, support_of(obj))
    player = Player(scene, schedule_events(hand, schedule))
    data = scene.new_data(schedule.plan.q[0], wrist, player.state.position)
    run_until(scene, data, player, None, 0.0, player.end + 1.0, None)
    return float(scene.joint_angles(data)[list(hand.joint_names).index(joint)])


@pytest.mark.parametrize("rotation, moves", [(np.eye(3), False), (ROT_X90, False),
                                             (ROT_X90.T, True)])
def test_an_index_abduction_ends_where_mujoco_puts_it(hand, rotation, moves):
    a = list(hand.q_names).index("index_mcp_abd")
    q0 = hand.neutral()
    # far above the object: nothing touches the hand
    plan = abduction_plan(hand, rotation, height=0.5)
    wrist = plan.wrist[0]
    schedule = compile_schedule(hand, plan)
    predicted = reconstruct(hand, schedule, collisions=False, friction=True,
                            gravity=True).final[a]
    simulated = _mujoco_final(hand, schedule, wrist, "index_mcp_abd")
    assert abs(predicted - simulated) < BOUND
    assert (simulated - q0[a] > math.radians(5.0)) == moves
