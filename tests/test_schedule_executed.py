import numpy as np
import pytest

from cyjplan import InvalidInput, Schedule
from cyjplan.actuators.sma import SmaParams, simulate_sma
from cyjplan.schedule import Actuation, reconstruct, verify_executed
from cyjplan.schedule.commands import Commands, motor_positions, sma_states
from cyjplan.schedule.executed import Equilibrium
from cyjplan.schedule.format import FORMAT
from cyjplan.schedule.pins import channel_records


def schedule_of(events, duration=None, initial=None):
    meta = {"duration": duration if duration is not None else
            max([e["t"] for e in events] + [0.0]) + 0.5}
    if initial:
        meta["initial"] = {"motor_position": initial}
    return Schedule.from_dict({"format": FORMAT, "version": 1, "hand": "cyj_hand0",
                               "channels": channel_records(), "events": events, "meta": meta})


@pytest.fixture(scope="module")
def act(hand):
    return Actuation(hand)


def test_tendon_table_equals_the_hand(hand, act):
    rng = np.random.default_rng(1)
    theta_names = hand.joint_names
    for _ in range(20):
        q = rng.uniform(hand.lower, hand.upper)
        lengths, jacobian = act.table.lengths_and_jacobian(q)
        theta = hand.joint_angles(q)
        assert np.allclose(lengths[:32], hand.tendon_lengths(q), atol=1e-12)
        assert np.allclose(lengths[32:], hand.tendons.spring_lengths(theta), atol=1e-12)
        assert np.allclose(jacobian[:32], hand.moment_arms(q), atol=1e-12)
        assert np.allclose(jacobian[32:], hand.tendons.spring_jacobian(theta)
                           @ hand.coupling_matrix, atol=1e-12)
    assert len(theta_names) == 21


def test_zero_lengths_and_roles(hand, act):
    slack = act.slack(hand.neutral())
    for record in act.channels:
        if record.role == "flexor":  # taut, unstretched, at the open hand
            assert slack[record.index] == pytest.approx(0.0, abs=1e-12)
        elif record.role == "spring":  # pre-tensioned: the spring's pull at the open hand
            assert -slack[record.index] * act.tendon_stiffness == pytest.approx(
                2.0, abs=0.05) or record.name == "thumb_opp"
        else:  # slack everywhere in range
            assert record.zero_length == pytest.approx(
                max(record.min_length, record.zero_length))
        assert 0.0 < record.usable_stroke <= record.stroke
    roles = {r.name: r.role for r in act.channels}
    assert roles["thumb_abd"] == roles["thumb_add"] == "pair"
    assert roles["index_lat_radial"] == roles["thumb_opp"] == "spring"
    assert roles["index_ext_middle"] == "extensor"


def test_motor_positions_integrate_the_commands(hand, act):
    schedule = schedule_of([
        {"t": 0.5, "channel": "index_flex_proximal", "action": "fwd"},
        {"t": 2.5, "channel": "index_flex_proximal", "action": "rev"},
        {"t": 3.0, "channel": "index_flex_proximal", "action": "stop"},
    ], initial={"index_flex_proximal": 1e-3})
    commands = Commands.from_schedule(schedule, act.names)
    c = act.names.index("index_flex_proximal")
    v = act.motor.speed
    times = np.array([0.0, 0.5, 1.5, 2.5, 3.0, 4.0])
    x = motor_positions(commands, c, 1e-3, v, 0.02, times)
    expected = 1e-3 + v * np.array([0.0, 0.0, 1.0, 2.0, 1.5, 1.5])
    assert np.allclose(x, expected)
    clipped = motor_positions(commands, c, 0.0195, v, 0.02, times)
    assert clipped.max() == pytest.approx(0.02)


def test_sma_states_match_the_actuator_model(act):
    params: SmaParams = act.sma
    events = [{"t": 0.0, "channel": "thumb_abd", "action": "on", "duty": 1.0},
              {"t": 1.4, "channel": "thumb_abd", "action": "on", "duty": 0.2},
              {"t": 3.0, "channel": "thumb_abd", "action": "off"}]
    schedule = schedule_of(events, duration=5.0)
    commands = Commands.from_schedule(schedule, act.names)
    c = act.names.index("thumb_abd")
    dt = 0.01
    duty = np.concatenate([np.full(140, 1.0), np.full(160, 0.2), np.full(200, 0.0)])
    reference = simulate_sma(params, duty, dt)
    states = sma_states(commands, c, params, reference.time)
    assert np.allclose([s.temperature for s in states], reference.temperature, atol=1e-9)
    assert np.allclose([s.martensite_fraction for s in states],
                       reference.martensite_fraction, atol=1e-9)


def test_the_cold_hand_rests_open(hand, act):
    path = reconstruct(hand, schedule_of([], duration=1.0))
    assert np.allclose(path.final, hand.neutral(), atol=np.radians(0.05))
    assert path.min_distance > 0.0
    # the abduction springs hold each finger against its cold lateral module with 2 N
    for name in ("index_lat_radial", "ring_lat_ulnar"):
        assert path.tensions[-1, act.names.index(name)] == pytest.approx(2.0, abs=0.05)


def test_equilibrium_balances_the_springs(hand, act):
    """Nut positions from a pose plus the holding stretch give back the pose exactly."""
    q = hand.neutral()
    q[hand.joint_index("middle_mcp")] = np.radians(40.0)
    q[hand.joint_index("middle_pip")] = np.radians(50.0)
    taut = list(act.motor_index)
    tensions = act.holding_tensions(q, taut)
    x = (act.slack(q) + tensions / act.tendon_stiffness)[act.motor_index]
    solver = Equilibrium(act)
    found, t = solver.solve(hand.neutral(), hand.neutral(), x, np.zeros(17), np.zeros(17))
    middle = [hand.q_names.index(n) for n in ("middle_mcp", "middle_pip")]
    assert np.allclose(found[middle], q[middle], atol=np.radians(0.05))
    R = hand.moment_arms(found)
    from cyjplan.tendons import spring_torque

    residual = -R.T @ t + spring_torque(hand, found)
    assert np.abs(residual[middle]).max() < 1e-4


def test_hot_sma_pulls_its_joint(hand):
    events = [{"t": 0.0, "channel": "index_lat_radial", "action": "on", "duty": 1.0},
              {"t": 1.45, "channel": "index_lat_radial", "action": "on", "duty": 0.15}]
    path = reconstruct(hand, schedule_of(events, duration=3.0))
    j = hand.q_names.index("index_mcp_abd")
    assert path.q[0, j] == pytest.approx(0.0, abs=1e-3)
    assert np.degrees(path.final[j]) > 5.0
    assert path.sma_stroke[-1].max() > 0.0


def test_verify_needs_a_target(hand):
    schedule = schedule_of([], duration=1.0)
    with pytest.raises(InvalidInput):
        verify_executed(hand, schedule)
    report = verify_executed(hand, schedule, target=hand.neutral())
    assert report.passed and report.max_error < 1e-3
    assert "passed" in str(report)
    with pytest.raises(InvalidInput):
        reconstruct(hand, schedule, step=0.0)


def test_the_grasped_object_stops_the_squeeze(hand, act, plans):
    """A squeezed finger presses on the object; without it, it would close on into free space."""
    from cyjplan.motion import Phase, Trajectory, gesture_trajectory
    from cyjplan.motion.grasp_motion import grasp_digits
    from cyjplan.schedule import compile_schedule
    from cyjplan.schedule.executed import object_stops
    from cyjplan.schedule.verification import FINAL_TOLERANCE
    from cyjplan.taxonomy import posture

    grasp, motion = plans.grasp_motion("pen", "cutkosky/8-thumb-2-finger")
    schedule = compile_schedule(hand, Trajectory.from_samples(motion))
    stops = object_stops(hand, schedule)
    squeeze = schedule.timing.starts(Phase.SQUEEZE)
    assert stops is not None and stops.start == pytest.approx(squeeze[0])
    # the grasping digits close to the grasp; one that takes no part stays as the way in
    # left it (plan_motion), which is where the plan's closing ends
    grasping = grasp_digits(hand, posture(grasp.posture), grasp.contact_links)
    assert np.allclose(stops.grasp[grasping], np.array(grasp.q)[grasping], atol=1e-9)
    pressed = schedule.target > stops.grasp + 1e-9
    assert pressed.any() and np.allclose(stops.upper[pressed], stops.grasp[pressed])
    free = reconstruct(hand, schedule, collisions=False, with_object=False)
    held = reconstruct(hand, schedule, collisions=False)
    error = np.abs(hand.joint_angles(free.final) - hand.joint_angles(stops.grasp))
    assert error.max() > FINAL_TOLERANCE
    error = np.abs(hand.joint_angles(held.final) - hand.joint_angles(stops.grasp))
    assert error.max() <= FINAL_TOLERANCE
    flexors = [i for i, c in enumerate(act.channels)
               if c.kind == "motor" and c.digit in ("thumb", "index", "middle")]
    assert 5.0 < held.tensions[-1, flexors].max() < 60.17
    assert free.tensions[-1, flexors].max() < held.tensions[-1, flexors].max()
    # a gesture has no object
    gesture = compile_schedule(hand, gesture_trajectory(hand, "01100"))
    assert object_stops(hand, gesture) is None
