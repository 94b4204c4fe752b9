"""The holding programs count on friction inside cones narrowed by the normal's error."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp.holding import (
    NORMAL_ERROR,
    ContactSet,
    Statics,
    direction_masses,
    holding_friction,
)
from cyjplan.hand import load_hand


@pytest.fixture(scope="module")
def hand():
    return load_hand()


def test_narrowed_cone_is_the_full_cone_less_the_error():
    for mu in (0.3, 0.5, 0.6, 0.8, 1.2):
        assert math.atan(holding_friction(mu)) == pytest.approx(math.atan(mu) - NORMAL_ERROR)
    assert holding_friction(0.6, normal_error=0.0) == pytest.approx(0.6)
    assert holding_friction(0.1, normal_error=math.radians(10.0)) == 0.0


def test_a_force_in_the_narrowed_cone_stays_in_every_nearby_full_cone():
    mu = 0.6
    rng = np.random.default_rng(3)
    normal = np.array([0.0, 0.0, 1.0])
    half = math.atan(holding_friction(mu))
    for _ in range(200):
        # a force on the narrowed cone's rim, any azimuth
        a = rng.uniform(0.0, 2 * math.pi)
        force = np.array([math.sin(half) * math.cos(a), math.sin(half) * math.sin(a),
                          math.cos(half)])
        # a normal turned by up to the error, any way
        b, tilt = rng.uniform(0.0, 2 * math.pi), rng.uniform(0.0, NORMAL_ERROR)
        other = np.array([math.sin(tilt) * math.cos(b), math.sin(tilt) * math.sin(b),
                          math.cos(tilt)])
        angle = math.acos(np.clip(force @ other, -1.0, 1.0))
        assert angle <= math.atan(mu) + 1e-9
    assert force @ normal == pytest.approx(math.cos(half))


def _wedge(tilt: float) -> ContactSet:
    """Two palm contacts on the upper half of an object, normals tilted up by ``tilt``.

    The palm because its force loads no tendon; the points off the palm box's surface, where
    the holding LP keeps the object's normals (on its face, it takes the face's normal).
    """
    c, s = math.cos(tilt), math.sin(tilt)
    positions = np.array([[0.03, 0.0, 0.05], [-0.03, 0.0, 0.05]])
    normals = np.array([[c, 0.0, s], [-c, 0.0, s]])
    return ContactSet(positions, normals, ("palm", "palm"))


def test_weight_on_the_rim_of_the_full_cone_is_not_counted(hand):
    # squeezed between two faces whose normals point 25 deg above horizontal, the object
    # is held by friction only if the cone's half-angle exceeds 25 deg: mu = 0.6 (31 deg)
    # does, the cone narrowed by 10 deg (21 deg) does not, and a normal 10 deg off the
    # plan (35 deg) would squeeze the object out downwards
    q, pose, mu, scale = hand.neutral(), pin.SE3.Identity(), 0.6, 0.05
    down = [(0.0, 0.0, -1.0)]
    on_rim = direction_masses(hand, q, pose, _wedge(math.radians(25.0)), mu, scale, down)
    assert on_rim[0] == pytest.approx(0.0, abs=1e-9)
    # the same wedge with a surface whose narrowed cone is 31 deg holds
    rougher = math.tan(math.atan(mu) + NORMAL_ERROR)
    held = direction_masses(hand, q, pose, _wedge(math.radians(25.0)), rougher, scale, down)
    assert held[0] == pytest.approx(50.0)
    inside = direction_masses(hand, q, pose, _wedge(math.radians(15.0)), mu, scale, down)
    assert inside[0] == pytest.approx(50.0)  # the LP's bound: friction holds any weight
    statics = Statics(hand, q, pose, _wedge(math.radians(15.0)), mu, scale)
    assert statics.mu == pytest.approx(holding_friction(mu))


def test_the_collided_normal_error_is_zero_on_a_convex_mesh_and_bounded_on_a_concave_one():
    import math

    from cyjplan.grasp.object_parts import collided_normal_error
    from cyjplan.objects import load

    box = load("small_box")  # convex: its own part
    assert collided_normal_error(box) == 0.0
    mug = load("mug")  # slab hulls bridge the handle's loop and the inside
    error = collided_normal_error(mug)
    assert 0.0 < error <= math.radians(10.0)
    assert collided_normal_error(mug, cap=math.radians(1.0)) == math.radians(1.0)
    assert collided_normal_error(mug, cap=math.pi) >= error  # the uncapped angle, kept
