"""Whether the SMA wires bring a grasp's SMA-driven coordinates to their angles (grasp layer)."""

import math

import numpy as np
import pytest

from cyjplan.exceptions import InvalidInput
from cyjplan.grasp.sma_reach import (
    SmaShortfall,
    sma_reachable,
    sma_shortfalls,
    wire_pulls,
)
from cyjplan.tendons.held import JOINT_FRICTION, LATERAL_FRICTION
from cyjplan.tendons.reach import reachable_bounds, sma_coordinates
from cyjplan.tendons.weight import gravity_torques


def _latched(params, contraction: float) -> float:
    """The latched wire's force [N], written out (module docstring of actuators.sma_hold)."""
    rise = params.martensite_start + 5.0 - params.ambient_temperature
    denominator = params.recoverable_strain - (
        params.expansion_austenite - params.expansion_martensite) * rise
    austenite = (params.expansion_martensite * rise
                 + contraction / (params.amplification * params.wire_length)) / denominator
    return params.max_force * min(max(austenite, 0.0), 1.0)


def _start_balance(hand, q, coordinate: str, wrist=None):
    """(wire + spring torque towards q, weight against it) at the open hand [N m]."""
    c = hand.q_names.index(coordinate)
    side = math.copysign(1.0, q[c])
    zero = hand.neutral()
    take_up = hand.actuation.slack(q)
    arms = np.asarray(hand.moment_arms(zero))[:, c]
    wire = sum(_latched(hand.actuation.sma, float(take_up[j])) * max(-side * arms[j], 0.0)
               for j in hand.actuation.sma_index if take_up[j] > 1e-6)
    spring = (hand.coupling_matrix.T @ hand.tendons.spring_torques(hand.joint_angles(zero)))[c]
    return wire + side * spring, side * gravity_torques(hand, zero, wrist)[c]


@pytest.mark.parametrize("coordinate", ["index_mcp_abd", "little_mcp_abd", "thumb_cmc_rot",
                                        "thumb_cmc_abd"])
@pytest.mark.parametrize("degrees", [4.0, 8.0, 12.0, 25.0])
def test_a_single_abduction_moves_iff_the_wire_beats_spring_friction_and_weight(
        hand, coordinate, degrees):
    c = hand.q_names.index(coordinate)
    lower, upper = reachable_bounds(hand)
    q = hand.neutral()
    q[c] = math.radians(degrees) * (1.0 if upper[c] > 1e-9 else -1.0)
    torque, weight = _start_balance(hand, q, coordinate)
    friction = JOINT_FRICTION if coordinate == "thumb_cmc_abd" else LATERAL_FRICTION
    found = sma_shortfalls(hand, q)
    at_start = torque < friction + weight
    if at_start:  # the first posture on the path is the open hand
        (short,) = found
        assert short.coordinate == coordinate and short.at == 0.0 and not short.holding
        assert short.torque == pytest.approx(torque, abs=1e-9)
        assert short.weight == pytest.approx(weight, abs=1e-12)
        assert short.friction == pytest.approx(friction)
        assert short.planned == q[c]
    else:
        assert all(s.at != 0.0 for s in found)


def test_small_finger_abductions_stall_and_large_ones_reach(hand):
    c = hand.q_names.index("index_mcp_abd")
    q = hand.neutral()
    q[c] = math.radians(4.0)
    (short,) = sma_shortfalls(hand, q)
    assert "index_lat_radial" in str(short) and "planned 4.0 deg" in str(short)
    q[c] = math.radians(25.0)
    assert sma_shortfalls(hand, q) == ()


def test_the_weight_decides_a_marginal_abduction(hand):
    """Gravity reversed (wrist turned 180 deg) flips the weight's torque; friction does not."""
    c = hand.q_names.index("thumb_cmc_abd")
    q = hand.neutral()
    q[c] = math.radians(6.0)
    flip = np.diag([1.0, -1.0, -1.0])
    torque, weight = _start_balance(hand, q, "thumb_cmc_abd")
    _, flipped = _start_balance(hand, q, "thumb_cmc_abd", flip)
    assert flipped == pytest.approx(-weight, abs=1e-12)
    helped, hindered = sorted([(weight, None), (flipped, flip)], key=lambda pair: pair[0])
    assert torque >= JOINT_FRICTION + helped[0]  # the case is marginal: weight decides
    assert torque < JOINT_FRICTION + hindered[0]
    assert sma_shortfalls(hand, q, helped[1]) == ()
    (short,) = sma_shortfalls(hand, q, hindered[1])
    assert short.at == 0.0 and short.weight == pytest.approx(hindered[0])


#: The canonical cylinder_medium cutkosky/4-adducted-thumb grasp (seed 0, main fa725d1), whose
#: thumb CMC ab/ad never leaves 0 deg in MuJoCo: its posture [rad] and wrist (object frame).
ADDUCTED_THUMB = {"index_mcp": 0.546358, "index_pip": 1.032833, "little_mcp": 0.15029,
                  "little_pip": 1.17355, "middle_mcp": 0.65639, "middle_pip": 1.138171,
                  "ring_mcp": 0.506447, "ring_pip": 1.235755, "thumb_cmc_abd": 0.348044,
                  "thumb_ip": 0.700244}
ADDUCTED_WRIST = [[0.987337, -0.098244, 0.124551, -0.090733],
                  [0.113284, -0.11296, -0.98712, -0.05022],
                  [0.111048, 0.988731, -0.1004, -0.016215], [0.0, 0.0, 0.0, 1.0]]


def test_the_adducted_thumb_on_the_medium_cylinder_stalls(hand):
    """The measured case: 7.04 N on the thumb's abductor, 35.2 mN m against 30 + 12.4 mN m."""
    q = hand.neutral()
    for name, value in ADDUCTED_THUMB.items():
        q[hand.q_names.index(name)] = value
    wrist = np.array(ADDUCTED_WRIST)
    (short,) = sma_shortfalls(hand, q, wrist)
    assert short.coordinate == "thumb_cmc_abd" and short.at == 0.0
    assert math.degrees(short.planned) == pytest.approx(19.9, abs=0.05)
    assert dict(short.pulls) == {"thumb_abd": pytest.approx(7.04, abs=0.005)}
    assert short.torque == pytest.approx(0.0352, abs=1e-4)
    assert short.friction == JOINT_FRICTION
    assert short.weight == pytest.approx(0.0124, abs=1e-4)
    torque, weight = _start_balance(hand, q, "thumb_cmc_abd", wrist[:3, :3])
    assert (short.torque, short.weight) == (pytest.approx(torque), pytest.approx(weight))


def test_the_planner_picks_an_adducted_thumb_the_wires_reach(hand):
    from cyjplan.grasp import plan_grasp

    grasp = plan_grasp(hand, "cylinder_medium", "cutkosky/4-adducted-thumb", seed=0,
                       raise_on_failure=False)
    assert sma_reachable(hand, grasp), sma_shortfalls(hand, np.asarray(grasp.q),
                                                      np.asarray(grasp.wrist))


def test_the_open_hand_and_motor_only_postures_have_no_shortfall(hand):
    assert sma_shortfalls(hand, hand.neutral()) == ()
    q = hand.neutral()
    flexions = ~sma_coordinates(hand)
    q[flexions] = 0.5 * hand.upper[flexions]
    assert sma_shortfalls(hand, q) == ()


def test_wire_pulls_are_the_latched_force_of_the_take_up(hand):
    q = hand.neutral()
    c = hand.q_names.index("index_mcp_abd")
    q[c] = math.radians(10.0)
    pulls = wire_pulls(hand, q)
    take_up = hand.actuation.slack(q)
    roles = [c.role for c in hand.actuation.channels]
    for j, channel in enumerate(hand.channels):
        if channel.kind != "sma" or take_up[j] <= 1e-6 or roles[j] == "extensor":
            assert pulls[j] == 0.0
        else:
            expected = min(_latched(hand.actuation.sma, float(take_up[j])), channel.max_tension)
            assert pulls[j] == pytest.approx(expected, rel=1e-9)
    assert pulls[[ch.name for ch in hand.channels].index("index_lat_radial")] > 0.0
    # the open hand takes up only the thumb's adductor, which holds its CMC ab/ad at 0
    opened = wire_pulls(hand, hand.neutral())
    assert [hand.channels[j].name for j in np.flatnonzero(opened)] == ["thumb_add"]


def test_a_shortfall_reads_its_numbers():
    short = SmaShortfall("thumb_cmc_abd", math.radians(19.9), 0.0, 0.0352, 0.03, 0.0124,
                         (("thumb_abd", 7.04),))
    assert str(short) == ("thumb_cmc_abd planned 19.9 deg stalls at 0.0 deg: thumb_abd 7.04 N "
                          "give 35.2 mN m, it needs 42.4 (friction 30.0, weight +12.4)")
    held = SmaShortfall("ring_mcp_abd", -0.2, -0.2, 0.001, 0.005, 0.01, ())
    assert held.holding and "cannot hold it" in str(held) and "no SMA" in str(held)


def test_bad_input_is_refused(hand):
    with pytest.raises(InvalidInput, match="finite angles"):
        sma_shortfalls(hand, np.zeros(3))
    with pytest.raises(InvalidInput, match="finite angles"):
        sma_shortfalls(hand, np.full(hand.nq, np.nan))
    with pytest.raises(InvalidInput, match="tolerance"):
        sma_shortfalls(hand, hand.neutral(), tolerance=0.0)
    with pytest.raises(InvalidInput, match="rotation"):
        sma_shortfalls(hand, np.full(hand.nq, 0.3), np.eye(2))


def _candidate(hand, stalls: bool):
    """A stand-in grasp: the adducted thumb's posture (stalls) or the open hand (reaches)."""
    from types import SimpleNamespace

    q = hand.neutral()
    if stalls:
        for name, value in ADDUCTED_THUMB.items():
            q[hand.q_names.index(name)] = value
    return SimpleNamespace(q=q, wrist=np.array(ADDUCTED_WRIST))


def test_a_choice_prefers_a_reached_grasp_as_good_but_in_epsilon(hand):
    from cyjplan.grasp.sma_reach import ReachChoice

    stalled, reached = _candidate(hand, True), _candidate(hand, False)
    assert not sma_reachable(hand, stalled) and sma_reachable(hand, reached)
    choice = ReachChoice(hand, 2.0)
    choice.offer(stalled, (0, True, 2.0, 0.3))
    choice.offer(reached, (0, True, 2.0, 0.1))  # worse only in epsilon
    assert choice.choice(stalled, (0, True, 2.0, 0.3)) is reached
    for worse in [(0, False, 2.0, 0.3), (0, True, 1.06, 0.3)]:  # not opposed; holds less
        weaker = ReachChoice(hand, 2.0)
        weaker.offer(stalled, (0, True, 2.0, 0.3))
        weaker.offer(reached, worse)
        assert weaker.choice(stalled, (0, True, 2.0, 0.3)) is stalled
    fewer = ReachChoice(hand, 2.0)  # the reached one has a problem more: the best stands
    fewer.offer(stalled, (0, True, 2.0, 0.3))
    fewer.offer(reached, (-1, True, 2.0, 0.3))
    assert fewer.choice(stalled, (0, True, 2.0, 0.3)) is stalled


def test_a_choice_keeps_the_search_s_stop_when_every_grasp_stalls(hand):
    from cyjplan.grasp.sma_reach import ReachChoice

    first, later = _candidate(hand, True), _candidate(hand, True)
    choice = ReachChoice(hand, 2.0)
    choice.offer(first, (0, True, 2.0, 0.3))
    assert not choice.settled(first)  # good enough, but the wires do not reach it: go on
    choice.offer(later, (0, True, 2.0, 0.5))
    assert not choice.settled(later)
    assert choice.choice(later, (0, True, 2.0, 0.5)) is first  # where the search stopped
    reached = _candidate(hand, False)
    choice.offer(reached, (0, True, 1.5, 0.1))
    assert not choice.settled(later)  # reached, but short of the hold margin
    choice.offer(reached, (0, True, 2.0, 0.1))
    assert choice.settled(later) and choice.choice(later, (0, True, 2.0, 0.5)) is reached
