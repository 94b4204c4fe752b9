"""The hook's pre-shape turns the knuckles first (the PIPs part of the way), where that is clear."""

import numpy as np
import pinocchio as pin

from cyjplan.motion.hook_entry import KNUCKLE_PIPS, knuckles_first


class _Clear:
    """A checker under which a sample collides when its ``column`` is over ``limit`` [rad]
    while its other coordinates are below ``q_to``'s; it records every sample it checks."""

    def __init__(self, column=None, limit=np.inf, q_to=None):
        self.column, self.limit, self.q_to = column, limit, q_to
        self.seen = []

    def first_collision(self, samples):
        self.seen += [q for q, *_ in samples]
        for q, *_ in samples:
            if self.column is not None and q[self.column] > self.limit + 1e-12:
                others = np.delete(q, self.column) < np.delete(self.q_to, self.column) - 1e-12
                if others.any():
                    return "hits"
        return ""


def _segment(a, b, count=10):
    return [(a + s * (b - a), pin.SE3.Identity(), "preshape", 0.1)
            for s in np.linspace(0, 1, count + 1)[1:]]


def test_the_knuckles_turn_first_and_the_pips_follow(hand):
    names = hand.q_names
    q_from = hand.neutral()
    q_to = q_from.copy()
    for d in ("ring", "little"):
        q_to[names.index(f"{d}_mcp")] = np.radians(80.0)
        q_to[names.index(f"{d}_pip")] = np.radians(95.0)
    samples = knuckles_first(_Clear(), names, q_from, q_to, _segment)
    path = np.array([q for q, *_ in samples])
    mcp, pip = names.index("little_mcp"), names.index("little_pip")
    way = int(np.argmax(path[:, mcp] >= q_to[mcp] - 1e-12))  # the knuckle has arrived
    assert np.isclose(path[way, pip], KNUCKLE_PIPS[0] * q_to[pip])
    assert np.allclose(path[way:, mcp], q_to[mcp])  # it stays while the PIP curls on
    assert np.all(np.diff(path[:, pip]) >= -1e-12) and np.allclose(path[-1], q_to)


def test_a_way_point_that_collides_gives_way_to_a_straighter_pip_then_to_a_straight_line(hand):
    names = hand.q_names
    q_from = hand.neutral()
    q_to = q_from.copy()
    mcp, pip = names.index("ring_mcp"), names.index("ring_pip")
    q_to[mcp], q_to[pip] = np.radians(80.0), np.radians(95.0)
    # a PIP over 30 % of its way before the knuckle arrives collides: 25 % is taken
    checker = _Clear(pip, 0.3 * q_to[pip], q_to)
    samples = knuckles_first(checker, names, q_from, q_to, _segment)
    path = np.array([q for q, *_ in samples])
    way = int(np.argmax(path[:, mcp] >= q_to[mcp] - 1e-12))
    assert np.isclose(path[way, pip], 0.25 * q_to[pip])
    # nothing clears: the straight line, every coordinate in proportion
    checker = _Clear(pip, -1.0, q_to)
    samples = knuckles_first(checker, names, q_from, q_to, _segment)
    path = np.array([q for q, *_ in samples])
    assert np.allclose(path[:, pip] / q_to[pip], path[:, mcp] / q_to[mcp])
