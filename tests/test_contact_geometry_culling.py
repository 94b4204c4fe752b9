"""Leaving far parts out of a nearest-part query changes no distance, witness or normal.

:mod:`cyjplan.grasp.part_culling` measures a hand shape's pair with its last nearest part first,
then only the parts whose bounding spheres could be nearer. These tests hold every query to
the answer of measuring every (shape, part) pair, bit for bit, and the sphere bounds to coal.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cyjplan.grasp import part_culling
from cyjplan.grasp.contact_geometry import HandObjectDistances
from cyjplan.grasp.object_parts import convex_parts
from cyjplan.objects import load


def _every_pair(self, distances, object_pose, rows):
    distances._activate_all()
    pin.computeDistances(distances.model, distances.geometry_data)
    return [list(range(len(self._radii))) for _ in rows]


def _starts(hand, obj, count, rng):
    """Configurations and object placements from far away to overlapping the hand."""
    centre = 0.5 * (obj.bounds[0] + obj.bounds[1])
    for k in range(count):
        q = rng.uniform(hand.lower, hand.upper) * rng.uniform(0.0, 1.0)
        offset = np.array([0.0, -0.03 - 0.1 * (k % 4) / 3, 0.06]) + 0.02 * rng.normal(size=3)
        rotation = pin.exp3(rng.normal(size=3))
        yield q, pin.SE3(rotation, offset - rotation @ centre)


@pytest.mark.parametrize("name", ["mug", "bottle_550ml", "key"])
def test_culled_queries_equal_every_pair(hand, name, monkeypatch):
    obj = load(name)
    parts = convex_parts(obj)
    assert len(parts) > 1
    culled = HandObjectDistances(hand, parts, ("index_distal_pad", "thumb_distal_pad"))
    full = HandObjectDistances(hand, parts, ("index_distal_pad", "thumb_distal_pad"))
    compared = skipped = 0
    for q, pose in _starts(hand, obj, 30, np.random.default_rng(3)):
        pin.computeJointJacobians(hand.model, hand.data, q)
        pin.updateFramePlacements(hand.model, hand.data)
        for within in (0.03, None):
            got = culled.query(q, pose, within=within)
            with monkeypatch.context() as patch:
                patch.setattr(part_culling.PartCulling, "measure", _every_pair)
                want = full.query(q, pose, within=within)
            for a, b in zip(got[0] + got[1], want[0] + want[1], strict=True):
                assert a.name == b.name and a.distance == b.distance
                assert np.array_equal(a.point_hand, b.point_hand)
                assert np.array_equal(a.point_object, b.point_object)
                assert np.array_equal(a.normal, b.normal)
                compared += 1
        # and the query left parts out (else the test would not test the culling)
        rows = list(range(len(culled.names)))
        skipped += sum(len(parts) - len(m) for m in
                       culled._culling.measure(culled, pose, rows))
    assert compared > 1000
    assert skipped > 0


def test_sphere_bounds_are_below_coal_distances(hand):
    """Each pair's sphere gap is at most its coal signed distance (overlaps included)."""
    obj = load("mug")
    distances = HandObjectDistances(hand, convex_parts(obj))
    culling = distances._culling
    count = len(distances.parts)
    checked = 0
    for q, pose in _starts(hand, obj, 20, np.random.default_rng(4)):
        results, _ = distances.pair_distances(q, pose)
        rows = list(range(len(distances.names)))
        lower = culling.bounds(distances.geometry_data, pose, rows)
        for row in rows:
            for part in range(count):
                assert lower[row, part] <= results[row * count + part].min_distance + 1e-12
                checked += 1
    assert checked > 10000
