"""Where SMA-only joints can be held: the side the wires pull, and far enough from rest."""

from dataclasses import replace

import numpy as np
import pytest

from cyjplan.actuators.sma import SmaParams, max_tension, stroke
from cyjplan.actuators.sma import initial_state as sma_initial
from cyjplan.tendons.channels import spring_torques
from cyjplan.tendons.reach import (
    ANGLE_STEP,
    SPRING_MARGIN,
    held_angles,
    sma_coordinates,
    sma_pair_coordinates,
)


def _wire_and_spring(hand, j, angle):
    """Torques [N m] of the wires pulling coordinate j to ``angle``, and of its spring."""
    params = SmaParams()
    zero = hand.actuation.zero_length
    q = hand.neutral()
    q[j] = angle
    lengths = hand.tendon_lengths(q)
    arms = hand.moment_arms(q)
    wire = 0.0
    for i, channel in enumerate(hand.channels):
        pulls_this_way = -arms[i, j] * np.sign(angle) > 1e-9
        if channel.kind != "sma" or not pulls_this_way:
            continue
        contraction = max(zero[i] - lengths[i], 0.0)
        pull = min(params.max_force * contraction / params.stroke, channel.max_tension)
        wire += pull * abs(arms[i, j])
    spring = abs((hand.coupling_matrix.T @ spring_torques(hand.joint_angles(q)))[j])
    return wire, spring


def test_held_angles_are_where_the_wires_first_hold_twice_the_spring(hand):
    held = held_angles(hand)
    pair = sma_pair_coordinates(hand)
    assert [n for n, m in zip(hand.q_names, pair, strict=True) if m] == ["thumb_cmc_abd"]
    for j in np.flatnonzero(sma_coordinates(hand)):
        if pair[j]:
            assert held[j] == 0.0  # no spring: both wires slack when cold
            continue
        assert abs(held[j]) >= np.radians(5.0)  # the old 6 deg constant was not enough
        wire, spring = _wire_and_spring(hand, j, held[j])
        assert wire >= SPRING_MARGIN * spring
        before = held[j] - np.sign(held[j]) * ANGLE_STEP
        wire, spring = _wire_and_spring(hand, j, before)
        assert wire < SPRING_MARGIN * spring
    assert np.all(held[~sma_coordinates(hand)] == 0.0)


def test_the_wire_force_model_is_linear_in_the_stroke():
    # held_angles uses F = F_max y / y_max: the thermal model's force and its stroke (less the
    # hot wire's sub-millimetre expansion) both go as 1 - xi
    params = SmaParams()
    cold = sma_initial(params)
    for xi in (1.0, 0.75, 0.5, 0.0):
        state = replace(cold, martensite_fraction=xi, temperature=params.ambient_temperature)
        assert max_tension(params, state) == params.max_force * (1.0 - xi)
        assert stroke(params, state) == pytest.approx(params.stroke * (1.0 - xi), abs=1e-12)


def test_grasp_and_motion_keep_sma_joints_at_rest_or_held(hand, plans):
    grasp, motion = plans.motion("tennis_ball", "cutkosky/14-tripod")
    held = np.abs(held_angles(hand))
    mask = sma_coordinates(hand) & ~sma_pair_coordinates(hand)
    # where the hand dwells: the grasp and the end of every phase (it moves through the rest)
    ends = [i for i in range(len(motion.phases) - 1) if motion.phases[i] != motion.phases[i + 1]]
    for q in [np.array(grasp.q), *motion.q[ends], motion.q[-1]]:
        values = np.abs(q[mask])
        assert np.all((values < 1e-9) | (values >= held[mask] - 1e-9))


def test_thumb_ab_ad_never_turns_back_in_a_wrap(hand, plans):
    grasp, motion = plans.motion("bottle_550ml", "schlesinger/cylindrical")
    j = hand.q_names.index("thumb_cmc_abd")
    steps = np.diff(motion.q[:, j])
    assert abs(grasp.q[j]) > np.radians(10.0)  # the wrap does adduct the thumb
    assert np.all(steps * np.sign(grasp.q[j]) >= -1e-9)
