"""Rows built from Jacobians read once per iteration: the same numbers, and the right rates.

The synthesis reads every joint's Jacobian once per iteration (:func:`joint_jacobians`) and
hands it to :func:`rate_rows` and :func:`self_distance_arrays`; the support's query reads
witnesses only for the shapes within the influence distance
(:meth:`HandObjectDistances.within`). These tests hold each to the path it replaces, bit for
bit, and the rate rows to finite differences of coal's distances.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cyjplan.grasp.contact_geometry import (
    HandObjectDistances,
    joint_jacobians,
    rate_rows,
    self_distance_arrays,
    self_distance_rows,
)
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.grasp.support import support_of
from cyjplan.objects import load
from cyjplan.taxonomy import posture


def _random_q(hand, rng):
    return rng.uniform(hand.lower, hand.upper)


def test_rate_rows_from_shared_jacobians_are_identical(hand):
    distances = HandObjectDistances(hand, convex_parts(load("mug")))
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = _random_q(hand, rng)
        pose = pin.SE3(pin.exp3(rng.normal(size=3)), np.array([0.07, 0.0, -0.04]))
        pin.computeJointJacobians(hand.model, hand.data, q)
        links = distances.links(q, pose)
        shared = joint_jacobians(hand)
        assert shared.J.shape == (hand.model.njoints, 6, hand.nv)
        assert np.array_equal(rate_rows(hand, links, shared), rate_rows(hand, links))


def test_self_arrays_equal_the_rows(hand):
    distances = HandObjectDistances(hand, ())
    rng = np.random.default_rng(6)
    seen = 0
    for _ in range(20):
        q = _random_q(hand, rng)
        pin.computeJointJacobians(hand.model, hand.data, q)
        distances.reset()  # the same GJK guesses for both (Pinocchio keeps the last one)
        rows, values = self_distance_arrays(distances, q, 0.01, joint_jacobians(hand))
        distances.reset()
        expected = list(self_distance_rows(distances, q, 0.01))
        assert rows.shape == (len(expected), hand.nv) and values.shape == (len(expected),)
        for row, value, (row_e, value_e) in zip(rows, values, expected, strict=True):
            assert np.array_equal(row, row_e) and value == value_e
            seen += 1
    assert seen > 10


def test_within_equals_links(hand):
    """The support's query: same smallest distance, same shapes, same witnesses."""
    template = posture("cutkosky/1-large-diameter")
    support = support_of(load(template.object), template).parts()
    distances = HandObjectDistances(hand, support)
    assert len(distances.parts) == 1
    rng = np.random.default_rng(7)
    near_total = 0
    for _ in range(10):
        q = _random_q(hand, rng)
        pose = pin.SE3(pin.exp3(0.3 * rng.normal(size=3)), rng.normal(0.0, 0.03, size=3))
        links = distances.links(q, pose)
        lowest, near = distances.within(q, pose, 0.03)
        assert lowest == min(p.distance for p in links)
        wanted = [p for p in links if p.distance <= 0.03]
        assert [p.name for p in near] == [p.name for p in wanted]
        for a, b in zip(near, wanted, strict=True):
            assert a.distance == b.distance and a.joint == b.joint
            for u, v in ((a.point_hand, b.point_hand), (a.point_object, b.point_object),
                         (a.normal, b.normal)):
                assert np.array_equal(u, v)
        near_total += len(near)
    assert near_total > 0


def test_rate_rows_match_finite_differences(hand):
    """d(distance)/dt = r . (dq, xi): coal's distances after a small step agree to first order."""
    distances = HandObjectDistances(hand, convex_parts(load("mug")))
    rng = np.random.default_rng(8)
    checked = 0
    step = 1e-6
    for _ in range(15):
        q = _random_q(hand, rng)
        pose = pin.SE3(pin.exp3(rng.normal(size=3)), np.array([0.07, 0.0, -0.04]))
        pin.computeJointJacobians(hand.model, hand.data, q)
        links = distances.links(q, pose)
        rows = rate_rows(hand, links, joint_jacobians(hand))
        direction = rng.normal(size=hand.nv + 6)
        direction /= np.linalg.norm(direction)
        moved_q = q + step * direction[:hand.nv]
        moved_pose = pin.exp6(pin.Motion(step * direction[hand.nv:hand.nv + 3],
                                         step * direction[hand.nv + 3:])) * pose
        after = distances.links(moved_q, moved_pose)
        for link, moved, row in zip(links, after, rows, strict=True):
            if link.distance < 2e-3:  # overlaps and touches: EPA's normal may switch faces
                continue
            rate = (moved.distance - link.distance) / step
            assert abs(rate - row @ direction) < 2e-3 * max(1.0, abs(rate))
            checked += 1
    assert checked > 30
