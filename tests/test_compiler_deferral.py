"""The compiler defers a pre-shape past the approach only where the object leaves room for it.

A grasp on the real hand: the ring and little fingers curl out of the way (the long part of
the pre-shape), the wrist approaches, the index closes, the wrist lifts. The object check is
a stand-in that puts every link at one distance from the object, some digits' nearer (while
they are on their way to the pre-shape, or all the time); the real motion checker is used on
a planned hook below.
"""

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest
from test_makespan import _q  # a configuration from joint offsets [deg]

from cyjplan.motion import Plan
from cyjplan.motion.collision import MotionChecker
from cyjplan.motion.phase import Phase
from cyjplan.objects import load
from cyjplan.schedule import compile_schedule, reconstruct, validate_schedule, verify_executed
from cyjplan.schedule.deferred_path import DEFER_CLEARANCE


def _wrist(z):
    pose = np.eye(4)
    pose[2, 3] = z
    return pose


def _grasp(hand):
    curled = dict(ring_mcp=70, ring_pip=80, little_mcp=70, little_pip=80)
    pre = _q(hand, index_mcp=10, **curled)
    closed = _q(hand, index_mcp=60, index_pip=50, **curled)
    qs = [hand.neutral(), pre, pre, closed, closed]
    wrist = [_wrist(0.10), _wrist(0.10), _wrist(0.02), _wrist(0.02), _wrist(0.10)]
    return Plan.from_waypoints(hand, qs, times=np.arange(5.0) * 2.0, wrist=np.array(wrist),
                               phases=["open", "preshape", "approach", "close:index", "lift"])


class _Distances:
    """Every link at ``distance`` [m] from the object, or ``near`` [m] for ``digits``'.

    With ``at``, a configuration, a digit of ``digits`` is ``near`` only while its
    coordinates are not where they are in ``at`` (on its way there).
    """

    def __init__(self, hand, distance, digits=(), near=0.0, at=None):
        self.names = [g.name.removesuffix("_collision")
                      for g in hand.collision_model.geometryObjects]
        self.distance, self.digits, self.near, self.at = distance, set(digits), near, at
        self.columns = {d: [j for j, n in enumerate(hand.q_names) if n.startswith(f"{d}_")]
                        for d in self.digits}

    def _near(self, digit, q):
        if digit not in self.digits:
            return False
        return self.at is None or not np.allclose(q[self.columns[digit]],
                                                  self.at[self.columns[digit]], atol=1e-6)

    def links(self, q, pose):
        return [SimpleNamespace(name=n, distance=self.near if self._near(n.split("_")[0], q)
                                else self.distance) for n in self.names]


def _check(hand, **kwargs):
    return SimpleNamespace(distances=_Distances(hand, **kwargs), support=None)


def _window(schedule, phase):
    (window,) = [w for w in schedule.timing.phases if w.phase.phase is phase]
    return window


def _motor_commands(schedule, hand, t):
    """Each motor's command at ``t`` [s]."""
    state = {c.name: "stop" for c in schedule.channels if c.kind == "motor"}
    for event in schedule.events:
        if event.t > t:
            break
        if event.channel in state:
            state[event.channel] = event.action
    return state


def test_a_deferred_pre_shape_goes_on_through_the_approach(hand):
    """The ring and little fingers curl on while the wrist approaches (only they move), and
    then while the index closes: the approach's 2 s no longer add to the schedule, which so
    ends below the global bound (it counts the approach whole)."""
    plan = _grasp(hand)
    sequential = compile_schedule(hand, plan)
    deferred = compile_schedule(hand, plan, object_check=_check(hand, distance=0.05))
    assert deferred.makespan.lower_bound == pytest.approx(sequential.makespan.lower_bound)
    curl = _window(sequential, Phase.PRESHAPE)  # the ring's and little's curl, the longest
    lift = _window(deferred, Phase.LIFT)
    assert lift.start == pytest.approx(curl.end - curl.start, abs=0.01)  # the curl, no wait
    assert deferred.makespan.duration < sequential.makespan.duration - 2.0
    assert deferred.makespan.ratio < 1.0
    approach = _window(deferred, Phase.APPROACH)
    for t in np.linspace(approach.start + 1e-3, approach.end - 1e-3, 9):
        moving = {c for c, command in _motor_commands(deferred, hand, t).items()
                  if command != "stop"}
        assert moving and {c.split("_")[0] for c in moving} <= {"ring", "little"}
    assert not validate_schedule(hand, deferred)
    report = verify_executed(hand, deferred, target=plan.q[-1])
    assert report.passed, report


def test_the_object_forbids_a_deferral_near_it(hand):
    plan = _grasp(hand)
    sequential = compile_schedule(hand, plan)
    near = _check(hand, distance=0.05, digits=("ring", "little"), near=0.5 * DEFER_CLEARANCE,
                  at=plan.q[1])
    blocked = compile_schedule(hand, plan, object_check=near)
    assert blocked.makespan.duration == sequential.makespan.duration
    assert blocked.events == sequential.events
    # held as near at the pre-shape's end, they come no nearer on the way: deferred
    held = _check(hand, distance=0.05, digits=("ring", "little"), near=0.5 * DEFER_CLEARANCE)
    assert (compile_schedule(hand, plan, object_check=held).makespan.duration
            < sequential.makespan.duration - 1.0)
    # digits that do not pre-shape may touch it: only the deferred digits are kept clear
    still_near = _check(hand, distance=0.05, digits=("thumb", "middle"), near=0.0)
    assert (compile_schedule(hand, plan, object_check=still_near).makespan.duration
            < sequential.makespan.duration - 1.0)


def test_sync_timing_defers_nothing(hand):
    plan = _grasp(hand)
    far = _check(hand, distance=0.05)
    assert (compile_schedule(hand, plan, timing="sync", object_check=far).events
            == compile_schedule(hand, plan, timing="sync").events)


def test_a_hook_curls_its_fingers_on_while_the_wrist_comes_in_clear_of_the_table(hand, plans):
    """The mug's hook curls the ring and little fingers for 13.5 s. Curled whole at once, a
    finger finishing that beside the handle dips its proximal phalanx into the table the mug
    stands on (MuJoCo, deferred without the check: the mug pushed 49 mm, not lifted); its
    knuckles turned first, it curls on through the approach and the closing, its PIP last with
    that phalanx where it ends (1.8 mm above the table), each link clear (measured: 23.48 ->
    19.62 s, ratio 1.275 -> 1.065, held in MuJoCo)."""
    grasp, motion = plans.motion("mug", "schlesinger/hook")
    checker = MotionChecker(hand, load("mug"), grasp)
    checked = compile_schedule(hand, motion, object_check=checker)
    sequential = compile_schedule(hand, motion)
    assert checked.makespan.duration < sequential.makespan.duration - 2.0
    assert checked.makespan.ratio <= 1.15 < sequential.makespan.ratio
    plan = checked.plan
    approach = _window(checked, Phase.APPROACH)
    assert checker.support is not None  # the mug stands on a table
    names = hand.q_names
    done = plan.at(approach.end + 8.0)  # every pre-shape done: the closing's end
    curled = [names.index(f"{d}_{j}") for d in ("ring", "little") for j in ("mcp", "pip")]
    still = np.abs(plan.at(approach.end)[curled] - done[curled]) > np.radians(1.0)
    assert still[1::2].all()  # the PIPs curl on after the approach
    for t in np.linspace(approach.start, approach.end + 5.0, 60):
        q, pose = plan.at(float(t)), pin.SE3(np.asarray(plan.wrist_at(float(t)))).inverse()
        finished = q.copy()
        finished[curled] = done[curled]
        for distances in (checker.distances, checker.support):
            end = {link.name: link.distance for link in distances.links(finished, pose)}
            for link in distances.links(q, pose):
                if link.name.split("_")[0] in ("ring", "little"):
                    assert link.distance >= min(DEFER_CLEARANCE, end[link.name]) - 1e-7
    assert not validate_schedule(hand, checked)


def test_a_digit_that_would_come_near_keeps_its_pre_shape_and_the_other_is_deferred(hand):
    """The ring curls further than the little finger; the little would pass near the object
    on its way: it pre-shapes whole before the approach, the ring finishes during and after
    it."""
    curled = dict(ring_mcp=70, ring_pip=80, little_mcp=50, little_pip=60)
    pre = _q(hand, index_mcp=10, **curled)
    closed = _q(hand, index_mcp=60, index_pip=50, **curled)
    wrist = [_wrist(0.10), _wrist(0.10), _wrist(0.02), _wrist(0.02), _wrist(0.10)]
    plan = Plan.from_waypoints(hand, [hand.neutral(), pre, pre, closed, closed],
                               times=np.arange(5.0) * 2.0, wrist=np.array(wrist),
                               phases=["open", "preshape", "approach", "close:index", "lift"])
    sequential = compile_schedule(hand, plan).makespan.duration
    every = compile_schedule(hand, plan, object_check=_check(hand, distance=0.05))
    near = _check(hand, distance=0.05, digits=("little",), near=0.5 * DEFER_CLEARANCE, at=pre)
    kept = compile_schedule(hand, plan, object_check=near)
    assert every.makespan.duration < kept.makespan.duration - 1.0
    assert kept.makespan.duration < sequential - 1.0
    approach = _window(kept, Phase.APPROACH)
    path = reconstruct(hand, kept)
    inside = (path.times > approach.start) & (path.times < approach.end)
    little = [hand.q_names.index(j) for j in ("little_mcp", "little_pip")]
    assert np.abs(np.diff(path.q[inside][:, little], axis=0)).max() < np.radians(0.1)
    at_start = path.q[int(np.searchsorted(path.times, approach.start))]
    names = hand.q_names
    for joint in ("little_mcp", "little_pip"):  # the little's pre-shape done
        assert abs(at_start[names.index(joint)] - pre[names.index(joint)]) < np.radians(2.0)
    for joint in ("ring_mcp", "ring_pip"):  # the ring's deferred
        assert at_start[names.index(joint)] < pre[names.index(joint)] - np.radians(10.0)
    assert not validate_schedule(hand, kept)
    report = verify_executed(hand, kept, target=plan.q[-1])
    assert report.passed, report


def test_the_light_tools_little_finger_curls_on_through_the_approach(hand, plans):
    """The light tool's little finger pre-shapes for 8 s, 2.4 s longer than any other digit:
    it finishes while the wrist approaches, clear of the handle and the table, and the
    schedule comes within 1.15 of its global bound (1.22 one phase after another)."""
    grasp, motion = plans.motion("tool_handle", "cutkosky/5-light-tool")
    checker = MotionChecker(hand, load("tool_handle"), grasp)
    sequential = compile_schedule(hand, motion)
    checked = compile_schedule(hand, motion, object_check=checker)
    assert sequential.makespan.ratio > 1.2
    assert checked.makespan.ratio <= 1.15
    approach = _window(checked, Phase.APPROACH)
    middle = approach.start + 0.5 * (approach.end - approach.start)
    moving = {c for c, command in _motor_commands(checked, hand, middle).items()
              if command != "stop"}
    assert moving and {c.split("_")[0] for c in moving} == {"little"}
    plan = checked.plan
    nearest = min(link.distance for t in np.linspace(approach.start, approach.end, 41)
                  for distances in (checker.distances, checker.support)
                  for link in distances.links(
                      plan.at(float(t)), pin.SE3(np.asarray(plan.wrist_at(float(t)))).inverse())
                  if link.name.startswith("little_"))
    assert nearest >= DEFER_CLEARANCE
    assert not validate_schedule(hand, checked)


def test_a_deferral_whose_executed_path_self_collides_is_compiled_safe(hand, plans):
    """Deferring the medium wrap's pre-shape keeps its planned path clear, but on the
    executed path, with the flexors' friction take-up, the index then touches the thumb: it
    is compiled again without the take-up, keeping the deferral (safe, and 2 s shorter)."""
    grasp, motion = plans.motion("cylinder_medium", "cutkosky/3-medium-wrap")
    checker = MotionChecker(hand, load("cylinder_medium"), grasp)
    checked = compile_schedule(hand, motion, object_check=checker)
    assert not validate_schedule(hand, checked)
    sequential = compile_schedule(hand, motion)
    assert checked.makespan.duration < sequential.makespan.duration - 1.5


def test_an_sma_driven_pre_shape_is_done_before_the_approach(hand, plans):
    """The bottle's thumb CMC (SMAs only) pre-shapes in 1.5 s, heating included: it is not
    deferred (on the executed path the thumb's tip comes within 3 mm of the bottle while its
    CMC still swings: :mod:`cyjplan.schedule.sma_deferral`), while the ring and little
    fingers' motors pre-shape on into the approach."""
    grasp, motion = plans.motion("bottle_550ml", "schlesinger/cylindrical")
    checker = MotionChecker(hand, load("bottle_550ml"), grasp)
    checked = compile_schedule(hand, motion, object_check=checker)
    approach = _window(checked, Phase.APPROACH)
    plan, names = checked.plan, hand.q_names
    start, end = (np.asarray(plan.at(t)) for t in (approach.start, approach.end))
    cmc = [names.index(j) for j in ("thumb_cmc_abd", "thumb_cmc_rot")]
    assert np.allclose(start[cmc], end[cmc], atol=1e-9)
    assert np.abs(start - end).max() > np.radians(1.0)  # a motor clock pre-shapes on
    assert approach.start >= 1.4  # the thumb's 1.47 s of heating and contraction first
    assert checked.makespan.duration < compile_schedule(hand, motion).makespan.duration
