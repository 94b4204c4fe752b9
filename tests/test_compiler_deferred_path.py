"""The object check of a deferred pre-shape, closed form.

Two digits, one coordinate each, go from 0 to 1 over a 1 s window at a fixed wrist; the
stand-in object puts each digit's one link at a distance that is a function of its
coordinate. A link keeps 3 mm, or no less than where the pre-shape ends.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from cyjplan.schedule.deferred_path import (
    DEFER_CLEARANCE,
    OBJECT_STEP,
    Deferred,
    colliding_digits,
    link_distances,
)


class _Distances:
    def __init__(self, **shapes):
        self.shapes = shapes  # digit -> distance [m] as a function of its coordinate

    def links(self, q, pose):
        return [SimpleNamespace(name=f"{d}_link", distance=f(q[i]))
                for i, (d, f) in enumerate(self.shapes.items())]


def _plan():
    return SimpleNamespace(at=lambda t: np.array([t, t]), wrist_at=lambda t: np.eye(4))


def _near(done=None, support=None, **shapes):
    check = SimpleNamespace(distances=_Distances(**shapes), support=support)
    deferred = Deferred((0, 1000), done or {d: 1000 for d in shapes}, np.ones(2),
                        {d: [i] for i, d in enumerate(shapes)})
    return colliding_digits(check, _plan(), deferred)


def test_a_link_keeps_the_clearance():
    # b ends 4 mm away but passes 2 mm from the object half-way; a passes 3.5 mm
    b = lambda x: 4e-3 - 2e-3 * np.sin(np.pi * x)  # noqa: E731
    a = lambda x: 4e-3 - 0.5e-3 * np.sin(np.pi * x)  # noqa: E731
    assert _near(a=a, b=b) == {"b"}


def test_a_link_may_end_nearer_if_it_comes_no_nearer_than_its_end():
    # a curls straight to 1 mm (never nearer than its end); b dips to 1 mm and ends at 2 mm
    a = lambda x: 5e-3 - 4e-3 * x  # noqa: E731
    b = lambda x: 1e-3 + 4e-3 * (x - 0.5) ** 2  # noqa: E731
    assert _near(a=a, b=b) == {"b"}
    assert b(1.0) == pytest.approx(2e-3) and a(1.0) < DEFER_CLEARANCE


def test_a_digit_done_is_not_checked():
    # 10 mm but for a 1 mm dip at x = 0.5 (t = 0.5 s)
    dip = lambda x: 10e-3 - 9e-3 * np.exp(-(((x - 0.5) / 0.05) ** 2))  # noqa: E731
    assert _near(a=lambda x: 10e-3, b=dip, done={"a": 1000, "b": 300}) == set()
    assert _near(a=lambda x: 10e-3, b=dip, done={"a": 1000, "b": 500 + 1e3 * OBJECT_STEP}
                 ) == {"b"}


def test_the_support_counts_and_the_nearer_is_taken():
    far = _Distances(a=lambda x: 10e-3, b=lambda x: 10e-3)
    table = _Distances(a=lambda x: 10e-3, b=lambda x: 2e-3)
    check = SimpleNamespace(distances=far, support=table)
    assert link_distances(check, np.zeros(2), None) == {"a_link": 10e-3, "b_link": 2e-3}
    # b stays 2 mm from the table all the way, its end too: no nearer than its end
    assert _near(a=lambda x: 10e-3, b=lambda x: 10e-3, support=table) == set()
    table_dip = _Distances(a=lambda x: 10e-3, b=lambda x: 2e-3 * (1.0 - np.sin(np.pi * x) / 2))
    assert _near(a=lambda x: 10e-3, b=lambda x: 10e-3, support=table_dip) == {"b"}


class _Counted:
    """Every link of the real hand at ``10 mm - 8 mm x index_mcp`` [m] (a slope far below
    any link's lever arm about the MCP), counting the measurements."""

    def __init__(self, hand):
        self.names = [g.name.removesuffix("_collision")
                      for g in hand.collision_model.geometryObjects]
        self.mcp = hand.q_names.index("index_mcp")
        self.calls = 0

    def links(self, q, pose):
        self.calls += 1
        far = 10e-3 - 8e-3 * q[self.mcp]
        return [SimpleNamespace(name=n, distance=far if n.startswith("index") else 20e-3)
                for n in self.names]


@pytest.mark.parametrize("turn", [0.5, 1.2])  # index comes to 6 mm (clear), to 0.4 mm (near)
def test_the_lever_bound_skips_samples_but_finds_the_same_digits(turn):
    from cyjplan.hand import load_hand
    from cyjplan.schedule.deferred_path import PathCheck

    hand = load_hand()
    n = len(hand.q_names)
    mcp = np.eye(n)[hand.q_names.index("index_mcp")]
    plan = SimpleNamespace(at=lambda t: turn * t * mcp, wrist_at=lambda t: np.eye(4))
    columns = {d: [i for i, name in enumerate(hand.q_names) if name.startswith(d)]
               for d in ("index", "middle")}
    # the pre-shape ends at 0.6 rad, 5.2 mm away
    deferred = Deferred((0, 1000), {"index": 1000, "middle": 1000}, 0.6 * mcp, columns)
    plain, bounded = _Counted(hand), _Counted(hand)
    expected = colliding_digits(SimpleNamespace(distances=plain, support=None), plan, deferred)
    found = colliding_digits(PathCheck(SimpleNamespace(distances=bounded, support=None), hand),
                             plan, deferred)
    assert found == expected == ({"index"} if turn > 7 / 8 else set())
    assert bounded.calls < plain.calls, (bounded.calls, plain.calls)
