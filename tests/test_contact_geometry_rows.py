"""The stacked Jacobian rows of contact_geometry: the per-point arithmetic, bit for bit.

The synthesis builds its rows for all proximities at once (:func:`rate_rows`,
:func:`self_distance_rows`); these tests hold them to the one-point formulas
(:func:`point_jacobian`, :func:`object_point_jacobian`), exactly, so that the stacking
changes no grasp.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from cyjplan.grasp.contact_geometry import (
    HandObjectDistances,
    object_point_jacobian,
    point_jacobian,
    rate_rows,
    self_distance_rows,
    skews,
)
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.objects import load


def test_skews_are_pinocchio_skews():
    vectors = np.random.default_rng(1).normal(size=(50, 3))
    other = np.array([0.3, -1.2, 0.7])
    for vector, matrix in zip(vectors, skews(vectors), strict=True):
        assert np.array_equal(matrix, pin.skew(vector))
        assert np.allclose(matrix @ other, np.cross(vector, other), rtol=0, atol=1e-14)


def test_rate_rows_are_the_per_point_formula(hand):
    """Every link of a hand closed round a mug (many parts): rows equal the one-point rows."""
    distances = HandObjectDistances(hand, convex_parts(load("mug")))
    rng = np.random.default_rng(2)
    compared = 0
    for _ in range(5):
        q = rng.uniform(hand.lower, hand.upper)
        pose = pin.SE3(pin.exp3(rng.normal(size=3)), np.array([0.07, 0.0, -0.04]))
        pin.computeJointJacobians(hand.model, hand.data, q)
        links = distances.links(q, pose)
        rows = rate_rows(hand, links)
        assert rows.shape == (len(links), hand.nv + 6)
        for link, row in zip(links, rows, strict=True):
            hand_part = link.normal @ point_jacobian(hand, link.joint, link.point_hand)
            object_part = -(link.normal @ object_point_jacobian(link.point_object))
            assert np.array_equal(row, np.concatenate([hand_part, object_part]))
            compared += 1
    assert compared >= 5 * len(distances.names)
    assert rate_rows(hand, []).shape == (0, hand.nv + 6)


def test_self_rows_are_the_per_pair_formula(hand):
    """Each close pair's row is ``u . (J_a - J_b)`` of its witness points, exactly."""
    distances = HandObjectDistances(hand, ())
    geometry = hand.collision_model
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(30):
        q = rng.uniform(hand.lower, hand.upper)
        pin.computeJointJacobians(hand.model, hand.data, q)
        rows = list(self_distance_rows(distances, q, 0.01))
        results = distances.self_data.distanceResults
        close = [k for k, r in enumerate(results) if r.min_distance <= 0.01]
        assert len(rows) == len(close)
        for (row, distance), k in zip(rows, close, strict=True):
            pair, result = geometry.collisionPairs[k], results[k]
            first = geometry.geometryObjects[pair.first].parentJoint
            second = geometry.geometryObjects[pair.second].parentJoint
            expected = -np.array(result.normal) @ (
                point_jacobian(hand, first, np.array(result.getNearestPoint1()))
                - point_jacobian(hand, second, np.array(result.getNearestPoint2())))
            assert distance == result.min_distance
            assert np.array_equal(row, expected)
            compared += 1
    assert compared > 20
