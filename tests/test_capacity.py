"""Fingertip load capacity: the paper's calibration posture, a closed form, the whole hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cyjplan import Infeasible, InvalidInput, UnknownName, fingertip_capacity, hand_capacity
from cyjplan.actuators.motor import (
    FINGERTIP_HELD_FORCE,
    FINGERTIP_OVERLOAD_FORCE,
    OVERLOAD_CALIBRATION_POSTURE,
)
from cyjplan.actuators.sma import SmaParams, initial_state
from cyjplan.tendons.capacity import POWER_GRASP, distal_normal
from cyjplan.tendons.channels import channel, routing, springs

FINGERS = ("index", "middle", "ring", "little")


def calibration_q(hand, finger):
    posture = OVERLOAD_CALIBRATION_POSTURE
    return hand.q_from_joints({f"{finger}_mcp": posture["mcp"], f"{finger}_pip": posture["pip"]})


@pytest.mark.parametrize("finger", FINGERS)
def test_universal_finger_capacity_in_the_paper_posture(hand, finger):
    q = calibration_q(hand, finger)
    capacity = fingertip_capacity(hand, q, finger, distal_normal(hand, q, finger))
    assert FINGERTIP_HELD_FORCE <= capacity <= 20.0
    # the overload tension was calibrated to make this exactly 1.5 kgf
    assert capacity == pytest.approx(FINGERTIP_OVERLOAD_FORCE, rel=1e-3)


def test_the_coupling_carries_torque(hand, uncoupled):
    """Uncoupled, the DIP needs its own flexor: the same finger holds less."""
    q = calibration_q(hand, "index")
    full = uncoupled.q_from_joints(hand.joint_values(q))
    coupled = fingertip_capacity(hand, q, "index", distal_normal(hand, q, "index"))
    free = fingertip_capacity(uncoupled, full, "index", distal_normal(uncoupled, full, "index"))
    assert free < coupled


@pytest.mark.parametrize("model_name", ["hand", "uncoupled"])
def test_single_joint_closed_form(request, model_name):
    """A straight index pushed sideways loads only its MCP ab/ad joint.

    Pressing radially with s at the tip, 99.5 mm from the ab/ad axis, the lateral SMA at its
    maximum F and the adduction spring at its preload t0 (both moment arm h at 0 deg) balance
    when s = h (F - t0) / 99.5 mm.
    """
    hand = request.getfixturevalue(model_name)
    q = hand.neutral()
    radial = hand.frame_placement(q, "index_knuckle").rotation[:, 1]
    capacity = fingertip_capacity(hand, q, "index", radial)
    h = float(routing("lateral_positive").moment_arm(0.0))
    preload = {s.name: s.preload for s in springs()}["index_abd_spring"]
    force = channel("index_lat_radial").max_tension
    expected = h * (force - preload) / (0.047 + 0.029 + 0.0235)
    assert capacity == pytest.approx(expected, rel=1e-6)
    # without springs the SMA holds the whole load
    no_springs = fingertip_capacity(hand, q, "index", radial, include_springs=False)
    assert no_springs == pytest.approx(h * force / 0.0995, rel=1e-6)


def test_a_load_the_structure_takes_is_unbounded(hand):
    q = hand.neutral()
    along = hand.frame_placement(q, "middle_distal").rotation[:, 0]
    assert fingertip_capacity(hand, q, "middle", along) == math.inf


def test_whole_hand_near_8_kgf(hand):
    result = hand_capacity(hand)
    assert result.digits == ("thumb", *FINGERS)
    assert result.total == pytest.approx(sum(result.capacities))
    assert abs(result.total_kgf - 8.0) <= 1.0
    for finger, capacity in zip(result.digits[1:], result.capacities[1:], strict=True):
        assert capacity == pytest.approx(FINGERTIP_OVERLOAD_FORCE, rel=1e-3), finger
    assert hand.within_limits(result.q)
    assert hand.min_self_distance(result.q)[0] > 0.0
    assert set(POWER_GRASP) <= set(hand.q_names)


def test_cold_smas_cannot_hold_the_ab_ad_springs(hand):
    q = calibration_q(hand, "index")
    with pytest.raises(Infeasible) as info:
        fingertip_capacity(hand, q, "index", distal_normal(hand, q, "index"),
                           sma_states=initial_state(SmaParams()))
    assert "index_mcp_abd" in info.value.rows


@pytest.mark.parametrize("direction", [np.zeros(3), np.array([np.nan, 0, 1]), np.ones(2)])
def test_bad_direction_raises(hand, direction):
    with pytest.raises(InvalidInput):
        fingertip_capacity(hand, hand.neutral(), "index", direction)


def test_unknown_digit_lists_the_digits(hand):
    with pytest.raises(UnknownName, match="thumb"):
        fingertip_capacity(hand, hand.neutral(), "pinky", [0, 0, -1])
    with pytest.raises(InvalidInput):
        fingertip_capacity(hand, np.zeros(3), "index", [0, 0, -1])
