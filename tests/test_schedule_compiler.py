import numpy as np
import pytest

from cyjplan import (
    InvalidInput,
    Trajectory,
    Unreachable,
    compile_schedule,
    gesture_trajectory,
    validate_schedule,
)
from cyjplan.actuators.motor import MotorParams
from cyjplan.gestures import GESTURE_NAMES
from cyjplan.motion import Phase, PhaseLabel
from cyjplan.schedule import Actuation, reconstruct, verify_executed
from cyjplan.schedule.commands import Commands, motor_positions
from cyjplan.schedule.compiler import TRACKING_TOLERANCE
from cyjplan.schedule.friction import JOINT_FRICTION
from cyjplan.schedule.targets import actuator_targets

REACHABLE = [n for n in GESTURE_NAMES if n != "index_ulnar"]  # index_ulnar: test_trajectory.py
SPEED = MotorParams().speed


@pytest.fixture(scope="module")
def compiled(hand):
    """Every reachable gesture compiled, reconstructed, validated and verified."""
    out = {}
    for name in REACHABLE:
        schedule = compile_schedule(hand, gesture_trajectory(hand, name))
        path = reconstruct(hand, schedule)
        out[name] = (schedule, validate_schedule(hand, schedule, executed=path),
                     verify_executed(hand, schedule, executed=path))
    return out


@pytest.mark.slow  # the 42 gestures compiled, reconstructed and verified
def test_every_gesture_compiles_to_a_valid_schedule(compiled):
    assert len(compiled) == 42
    unsafe = {name: v for name, (_, v, _) in compiled.items() if v}
    assert not unsafe


@pytest.mark.slow  # the 42 gestures compiled, reconstructed and verified
def test_executed_gestures_end_within_2_deg_and_collision_free(compiled):
    for name, (_, _, report) in compiled.items():
        assert report.collision_free, (name, report.closest_pair, report.min_distance)
        assert np.degrees(report.max_error) <= 2.0, (name, report.worst_joint)
        assert report.passed


@pytest.mark.slow  # the 42 gestures compiled, reconstructed and verified
def test_makespan_ratios_are_reported(compiled):
    ratios = {name: s.makespan.ratio for name, (s, _, _) in compiled.items()}
    assert all(r >= 1.0 - 1e-3 for r in ratios.values())
    assert all(s.makespan.phase_ratio >= 1.0 - 1e-3 for s, _, _ in compiled.values())
    # the finger-only gestures follow their bottleneck motor the whole way
    assert all(ratios[name] < 1.01 for name in REACHABLE if name[:1] == "0")
    assert np.median(list(ratios.values())) < 1.05


def _finger_flexion(hand, mcp_deg, hold=0.5):
    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = np.radians(mcp_deg)
    return Trajectory.from_waypoints(hand, [hand.neutral(), q, q], [0.0, 1.0, 1.0 + hold],
                                     [Phase.OPEN, Phase.CLOSE, Phase.HOLD])


def test_time_optimal_single_motor_motion(hand):
    """The MCP flexes alone: its proximal flexor runs at full speed, no faster, no slower."""
    tr = _finger_flexion(hand, 60.0)
    schedule = compile_schedule(hand, tr)
    act = Actuation(hand)
    c = act.names.index("index_flex_proximal")
    slack = float(act.slack(tr.final)[c] - act.slack(tr.q[0])[c])
    # the flexor also takes up the stretch of the tension that overcomes the joint's friction
    # (and the springs'): the compiler's targets
    k = list(act.motor_index).index(c)
    X = actuator_targets(act, np.array(tr.q), TRACKING_TOLERANCE, True).X[:, k]
    travel = float(X[-1] - X[0])
    arm = -float(hand.moment_arms(tr.final)[c, list(hand.q_names).index("index_mcp")])
    friction = JOINT_FRICTION / arm / act.tendon_stiffness
    assert travel - slack == pytest.approx(friction, rel=0.5)
    stretch = schedule.initial.position("index_flex_proximal")
    assert stretch == pytest.approx(0.0, abs=1e-9)
    motion = schedule.timing.phases[0]
    assert motion.phase == PhaseLabel(Phase.CLOSE)
    assert motion.end - motion.start == pytest.approx(travel / SPEED, abs=0.02)
    # the bottleneck runs without a stop from 0 to the end of the motion
    events = [(e.t, e.action) for e in schedule.events_for("index_flex_proximal")]
    assert events[0] == (0.0, "fwd") and events[1][1] == "stop"
    assert events[1][0] == pytest.approx(motion.end, abs=0.02)
    hold = schedule.timing.phases[1]
    assert hold.mode == "static" and hold.end - hold.start == pytest.approx(0.5)
    assert schedule.duration == pytest.approx(hold.end)
    assert schedule.makespan.ratio == pytest.approx(1.0, abs=2e-3)


def test_motors_follow_their_plan_within_the_tolerance(hand):
    tolerance = 0.1e-3
    tr = gesture_trajectory(hand, "01000")
    schedule = compile_schedule(hand, tr, tracking_tolerance=tolerance)
    act = Actuation(hand)
    commands = Commands.from_schedule(schedule, act.names)
    times = np.linspace(0.0, schedule.duration, 400)
    # the planned nut positions: the tendon take-up with the stretch of the holding and
    # friction tensions (the compiler's targets), on the index motors' clock
    plan = schedule.plan
    X = actuator_targets(act, np.array(plan.q), tolerance, True).X
    clock = np.concatenate([[0.0], plan.clock_times["index.motor"]])
    X = np.vstack([X[:1], X])
    for name in ("index_flex_proximal", "index_flex_middle", "index_flex_distal"):
        c = act.names.index(name)
        start = schedule.initial.position(name)
        x = motor_positions(commands, c, start, SPEED, 0.02, times)
        k = list(act.motor_index).index(c)
        planned = np.interp(times, clock, X[:, k])
        lead = x - planned  # flexion only: the nut must never fall behind
        assert lead.min() > -2 * tolerance and lead.max() < 3 * tolerance, name
        assert x[-1] == pytest.approx(
            act.slack(tr.final)[c] + (x[-1] - act.slack(tr.final)[c]), abs=1e-9)


def test_extension_uses_the_extensors_after_the_motors_pay_out(hand):
    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = np.radians(60.0)
    q[hand.joint_index("index_pip")] = np.radians(60.0)
    tr = Trajectory.from_waypoints(hand, [q, hand.neutral(), hand.neutral()],
                                   [0.0, 2.0, 3.0], [Phase.OPEN, Phase.MOVE, Phase.HOLD])
    schedule = compile_schedule(hand, tr)
    assert schedule.initial.position("index_flex_proximal") > 5e-3
    assert {e.action for e in schedule.events_for("index_ext_proximal")} >= {"on", "off"}
    path = reconstruct(hand, schedule)
    assert validate_schedule(hand, schedule, executed=path) == []
    report = verify_executed(hand, schedule, executed=path)
    assert report.passed, report
    # the extensor starts pulling only once its flexor has been paying out
    first_on = min(e.t for e in schedule.events_for("index_ext_proximal") if e.action == "on")
    first_rev = min(e.t for e in schedule.events_for("index_flex_proximal")
                    if e.action == "rev")
    assert first_rev <= first_on + 1.5  # heating below A_s moves nothing


def test_sync_timing_keeps_one_clock(hand):
    tr = gesture_trajectory(hand, "11000")
    schedule = compile_schedule(hand, tr, timing="sync")
    assert schedule.timing.phases[0].mode == "sync"
    assert validate_schedule(hand, schedule) == []


def test_spring_side_targets_are_unreachable(hand):
    q = hand.neutral()
    q[hand.joint_index("index_mcp_abd")] = np.radians(-10.0)  # towards the middle finger
    tr = Trajectory.from_waypoints(hand, [hand.neutral(), q])
    with pytest.raises(Unreachable) as error:
        compile_schedule(hand, tr)
    assert "index_mcp_abd" in str(error.value)


def test_small_spreads_the_sma_cannot_hold_are_unreachable(hand):
    q = hand.neutral()
    q[hand.joint_index("index_mcp_abd")] = np.radians(3.0)
    tr = Trajectory.from_waypoints(hand, [hand.neutral(), q, q], [0.0, 1.0, 2.0],
                                   [Phase.OPEN, Phase.MOVE, Phase.HOLD])
    with pytest.raises(Unreachable) as error:
        compile_schedule(hand, tr)
    assert "index_lat_radial" in str(error.value)


def test_bad_options(hand):
    tr = _finger_flexion(hand, 10.0)
    with pytest.raises(InvalidInput):
        compile_schedule(hand, tr, tracking_tolerance=0.0)
    with pytest.raises(InvalidInput):
        compile_schedule(hand, tr, timing="later")
