"""Tendon routing across one joint: Eq. (9)-(10), its derivative, and the paper's PIP facts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyjplan.exceptions import CyjplanError, InvalidInput
from cyjplan.tendons.channels import routing
from cyjplan.tendons.routing import JointRouting

MM = 1e-3
DEG = math.pi / 180.0
FLEXOR_MAIN = routing("flexor_main")  # actuation.toml [routing]

lengths = st.floats(1.0, 20.0)
offsets = st.floats(0.0, 8.0)
sides = st.sampled_from(["flexor", "extensor"])


def routings():
    return st.builds(
        lambda r1, d1, r2, d2, side: JointRouting.from_holes(
            r1 * MM, d1 * MM, r2 * MM, d2 * MM, side
        ),
        lengths,
        offsets,
        lengths,
        offsets,
        sides,
    )


def _valid_angles(routing: JointRouting, count: int = 25) -> np.ndarray:
    """Angles where 0.05 < alpha < pi - 0.05, so Eq. (9)-(10) are smooth."""
    # alpha = pi - offset - s theta  ->  theta = (pi - offset - alpha) / s
    alpha = np.linspace(0.05, math.pi - 0.05, count)
    return (math.pi - routing.offset_angle - alpha) / routing.sign


@settings(max_examples=60, deadline=None)
@given(routings())
def test_length_derivative_matches_finite_differences(routing):
    theta = _valid_angles(routing)
    step = 1e-6
    numeric = (routing.length(theta + step) - routing.length(theta - step)) / (2 * step)
    np.testing.assert_allclose(routing.length_derivative(theta), numeric, rtol=1e-6, atol=1e-10)


@settings(max_examples=60, deadline=None)
@given(routings())
def test_moment_arm_is_minus_signed_derivative(routing):
    theta = _valid_angles(routing)
    h = routing.moment_arm(theta)
    assert np.all(h > 0.0)
    np.testing.assert_allclose(routing.length_derivative(theta), -routing.sign * h, rtol=1e-12)


@settings(max_examples=60, deadline=None)
@given(routings(), st.floats(-1.0, 2.0))
def test_eq9_is_the_straight_segment_between_the_anchor_points(routing, theta):
    (x1, y1), (x2, y2) = routing.anchor_points()
    # The child frame turns by theta towards the flexor side; in (along, towards the
    # tendon's side) coordinates that is +theta for a flexor, -theta for an extensor.
    turn = routing.sign * theta
    cx = x2 * math.cos(turn) - y2 * math.sin(turn)
    cy = x2 * math.sin(turn) + y2 * math.cos(turn)
    distance = math.hypot(cx - x1, cy - y1)
    assert routing.length(theta) == pytest.approx(distance, rel=1e-9, abs=1e-12)
    # Eq. (10): h is the distance from the axis (origin) to the segment's line.
    line = abs(x1 * cy - y1 * cx) / distance
    if 0.0 < float(routing.interior_angle(theta)) < math.pi:
        assert float(routing.moment_arm(theta)) == pytest.approx(line, rel=1e-9, abs=1e-12)


def test_paper_pip_flexor_shortens_16_86_mm_over_0_to_110_deg():
    shortening = FLEXOR_MAIN.length(0.0) - FLEXOR_MAIN.length(110 * DEG)
    assert shortening == pytest.approx(16.86 * MM, abs=0.15 * MM)
    assert FLEXOR_MAIN.travel(0.0, 110 * DEG) == pytest.approx(shortening)


def test_paper_pip_flexor_moment_arm_increases_over_0_to_90_deg():
    theta = np.linspace(0.0, 90 * DEG, 2001)
    h = FLEXOR_MAIN.moment_arm(theta)
    assert np.all(np.diff(h) > 0.0)
    # and its derivative, by finite differences, stays positive to the end of the range
    step = 1e-6
    slope = (FLEXOR_MAIN.moment_arm(theta + step) - FLEXOR_MAIN.moment_arm(theta - step)) / (
        2 * step
    )
    assert np.all(slope > 0.0)


def test_paper_pip_flexor_length_is_nearly_linear():
    theta = np.linspace(0.0, 110 * DEG, 221)
    length = FLEXOR_MAIN.length(theta)
    fit = np.polyval(np.polyfit(theta, length, 1), theta)
    r_squared = 1.0 - np.sum((length - fit) ** 2) / np.sum((length - length.mean()) ** 2)
    assert r_squared > 0.99
    assert FLEXOR_MAIN.is_valid_over(0.0, 110 * DEG)


def test_vectorised_over_any_shape():
    theta = np.linspace(0.0, 1.0, 12).reshape(3, 4)
    assert FLEXOR_MAIN.length(theta).shape == (3, 4)
    assert FLEXOR_MAIN.moment_arm(theta).shape == (3, 4)
    assert FLEXOR_MAIN.length_derivative(theta).shape == (3, 4)
    assert float(FLEXOR_MAIN.length(theta)[1, 2]) == pytest.approx(
        float(FLEXOR_MAIN.length(theta[1, 2]))
    )


def test_scaled_routing_scales_lengths_and_keeps_angles():
    half = FLEXOR_MAIN.scaled(0.5)
    theta = np.linspace(0.0, 1.9, 7)
    np.testing.assert_allclose(half.length(theta), 0.5 * FLEXOR_MAIN.length(theta))
    np.testing.assert_allclose(half.moment_arm(theta), 0.5 * FLEXOR_MAIN.moment_arm(theta))
    assert half.offset_angle == pytest.approx(FLEXOR_MAIN.offset_angle)


def test_extensor_lengthens_as_the_joint_flexes():
    extensor = JointRouting.from_holes(3 * MM, 6.5 * MM, 3 * MM, 6.5 * MM, "extensor")
    assert extensor.length(1.0) > extensor.length(0.0)
    assert np.all(extensor.length_derivative(np.linspace(0, 1.9, 10)) > 0)


def test_travel_refuses_a_range_where_the_segment_crosses_the_axis():
    extensor = JointRouting.from_holes(10 * MM, 1 * MM, 10 * MM, 1 * MM, "extensor")
    assert not extensor.is_valid_over(0.0, 90 * DEG)
    with pytest.raises(InvalidInput):
        extensor.travel(0.0, 90 * DEG)
    with pytest.raises(InvalidInput):
        FLEXOR_MAIN.travel(1.0, 0.0)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(L1=-1e-3),
        dict(R2=0.0),
        dict(d1=-1e-3),
        dict(L2=math.nan),
        dict(R1=math.inf),
        dict(side="palmar"),
    ],
)
def test_bad_geometry_raises(kwargs):
    values = dict(L1=0.01, L2=0.01, R1=0.009, R2=0.009, d1=0.003, d2=0.003, side="flexor")
    values.update(kwargs)
    with pytest.raises(InvalidInput) as info:
        JointRouting(**values)
    assert isinstance(info.value, CyjplanError)


def test_routing_is_immutable():
    with pytest.raises(AttributeError):
        FLEXOR_MAIN.L1 = 1.0  # type: ignore[misc]
