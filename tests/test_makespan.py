"""Makespan: a pinch that squeezes arrives together (each digit on its own time); no extensor
assist in a closing; the global lower bound's maths."""

import numpy as np
import pytest

from cyjplan.actuators.sma import heating_time, initial_state
from cyjplan.motion import Plan
from cyjplan.motion.phase import Phase
from cyjplan.schedule import compile_schedule, reconstruct, validate_schedule, verify_executed
from cyjplan.schedule.blocks import holding_digits
from cyjplan.schedule.sma_control import heating_threshold


def _q(hand, **degrees):
    names = list(hand.q_names)
    q = hand.neutral()
    for name, value in degrees.items():
        q[names.index(name)] += np.radians(value)
    return q


def _pinch(hand, squeeze=True):
    """A lockstep closing of the index and the little finger; the index alone squeezes.

    The little finger is done halfway (it only curls out of the way), the index straight on:
    in lockstep the little finger's part holds the index up.
    """
    q0 = hand.neutral()
    q1 = _q(hand, index_mcp=60, index_pip=60, little_mcp=50, little_pip=50)
    q_half = 0.5 * (q0 + q1)
    names = list(hand.q_names)
    for name in ("little_mcp", "little_pip"):
        q_half[names.index(name)] = q1[names.index(name)]
    qs = [q0, q_half, q1]
    phases = ["open", "close:index+little", "close:index+little"]
    if squeeze:
        qs.append(_q(hand, index_mcp=63, index_pip=63, little_mcp=50, little_pip=50))
        phases.append("squeeze")
    return Plan.from_waypoints(hand, qs, times=np.arange(len(qs), dtype=float), phases=phases)


def _close(schedule):
    (window,) = [w for w in schedule.timing.phases if w.phase.phase is Phase.CLOSE]
    return window


def test_the_holding_digits_are_those_that_squeeze(hand):
    assert holding_digits(_pinch(hand), hand.q_names) == {"index"}
    assert holding_digits(_pinch(hand, squeeze=False), hand.q_names) == set()


def test_a_pinch_that_squeezes_arrives_together(hand):
    split = compile_schedule(hand, _pinch(hand))
    whole = compile_schedule(hand, _pinch(hand, squeeze=False))  # where contact starts: unknown
    s, w = _close(split), _close(whole)
    # it ends with a motor stopping at the end: one final stop, not two at one time
    assert not validate_schedule(hand, whole)
    assert w.mode == "sync"
    assert s.mode == "async"
    assert ("index.motor",) in s.clocks and ("little.motor",) in s.clocks
    # the index no longer waits for the little finger's first half: the closing lasts the
    # slower digit's own travel, shorter than in lockstep
    assert s.end - s.start < w.end - w.start - 0.05
    plan = split.plan
    closing = [i for i, label in enumerate(plan.phases) if label.phase is Phase.CLOSE]
    index, little = (plan.clock_times[c][closing] for c in ("index.motor", "little.motor"))
    # both meet the object at the phase's end
    assert index[-1] == pytest.approx(s.end, abs=2e-3)
    assert little[-1] == pytest.approx(s.end, abs=2e-3)
    # the index gets halfway on its own time, without waiting for the little finger's half
    names = list(hand.q_names)
    done = np.flatnonzero(np.isclose(plan.q[closing, names.index("little_mcp")],
                                     plan.q[closing[-1], names.index("little_mcp")]))[0]
    assert index[done] < little[done] - 0.05
    path = reconstruct(hand, split)
    assert not validate_schedule(hand, split, executed=path)
    assert verify_executed(hand, split, executed=path).passed


def _extending(hand, label):
    """The index flexes; its PIP extends by 40 deg while its MCP flexes on, then flexes again."""
    qs = [hand.neutral(), _q(hand, index_mcp=20, index_pip=70),
          _q(hand, index_mcp=60, index_pip=30), _q(hand, index_mcp=60, index_pip=70)]
    return Plan.from_waypoints(hand, qs, times=[0.0, 1.0, 2.0, 3.0],
                               phases=["open", "move", label, label])


def _extensor_on(schedule, window):
    return [e for e in schedule.events if e.channel.startswith("index_ext") and e.action == "on"
            and window.start <= e.t < window.end]


def test_no_extensor_assists_an_extension_in_a_closing(hand):
    moving = compile_schedule(hand, _extending(hand, "move"))
    closing = compile_schedule(hand, _extending(hand, "close:index"))
    (move,) = [w for w in moving.timing.phases if str(w.phase) == "move"][-1:]
    assert _extensor_on(moving, move)  # outside a closing the extensor assists
    assert not _extensor_on(closing, _close(closing))
    # and then must cool before its flexor may pull again
    assert closing.duration < moving.duration - 0.5
    path = reconstruct(hand, closing)
    assert not validate_schedule(hand, closing, executed=path)
    assert verify_executed(hand, closing, executed=path).passed


def test_the_global_bound_is_the_slowest_channel_or_the_heating(hand):
    act = hand.actuation
    schedule = compile_schedule(hand, _pinch(hand))
    from cyjplan.schedule.friction import feed_forward_weights
    from cyjplan.schedule.path import path_points
    from cyjplan.schedule.targets import actuator_targets

    plan = _pinch(hand)
    path = path_points(plan)
    labels = path.labels(plan)
    weights = feed_forward_weights((labels[0], *labels))
    X = actuator_targets(act, path.q, 0.05e-3, True, weights).X
    travel = np.abs(np.diff(X, axis=0)).sum(axis=0).max() / act.motor.speed
    heat = heating_time(act.sma, heating_threshold(act.sma, initial_state(act.sma)), 1.0)
    bound = schedule.makespan.lower_bound
    assert bound >= travel - 1e-9 and bound == pytest.approx(max(travel, heat), rel=0.02)
    assert schedule.duration >= bound - 1e-3  # knots on the 1 ms grid
