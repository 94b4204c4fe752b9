import numpy as np
import pytest

from cyjplan import InvalidInput, OutOfLimits, Trajectory, UnknownName, Unreachable
from cyjplan.motion import Phase, PhaseLabel, Plan, gesture_trajectory, interpolate
from cyjplan.tendons.reach import reachable_bounds, sma_coordinates


def _simple(hand, n=3):
    qs = [hand.neutral() + s * 0.5 * (hand.upper - hand.lower) * 0.5 for s in np.linspace(0, 1, n)]
    qs = [np.clip(q, hand.lower, hand.upper) for q in qs]
    return Trajectory.from_waypoints(hand, qs, phases=[Phase.OPEN] + [Phase.CLOSE] * (n - 1))


def test_from_waypoints_default_times_follow_the_nominal_speed(hand):
    tr = _simple(hand)
    steps = np.abs(np.diff(tr.q, axis=0)).max(axis=1)
    assert tr.times[0] == 0.0
    assert np.allclose(np.diff(tr.times), steps / np.radians(30.0))
    assert tr.q_names == hand.q_names and tr.nq == hand.nq and len(tr) == 3


def test_interpolation_is_linear_and_held_outside(hand):
    tr = _simple(hand)
    t = 0.25 * tr.times[1] + 0.75 * tr.times[2]
    assert np.allclose(tr.at(t), 0.25 * tr.q[1] + 0.75 * tr.q[2])
    assert np.allclose(tr.at(-1.0), tr.q[0]) and np.allclose(tr.at(1e3), tr.q[-1])
    assert tr.phase_at(0.0) == PhaseLabel(Phase.OPEN)
    assert tr.phase_at(t).phase is Phase.CLOSE


def test_arrays_are_read_only_copies(hand):
    q = np.zeros((2, hand.nq))
    tr = Trajectory(np.array([0.0, 1.0]), q, ("open", "hold"))
    q[0, 0] = 1.0
    assert tr.q[0, 0] == 0.0
    with pytest.raises(ValueError):
        tr.q[0, 0] = 1.0


def test_phase_spans_and_retiming(hand):
    qs = [hand.neutral()] * 5
    tr = Trajectory.from_waypoints(hand, qs, np.arange(5.0), ["open", "close:index",
                                                               "close:index", "close:middle",
                                                               "close:middle"])
    spans = tr.phase_spans()
    assert [(str(s.phase), s.first, s.last) for s in spans] == [
        ("open", 0, 0), ("close:index", 1, 2), ("close:middle", 3, 4)]
    assert spans[1].phase == PhaseLabel(Phase.CLOSE, ("index",))
    assert spans[1].start_sample == 0
    assert tr.retimed(2 * tr.times).duration == pytest.approx(8.0)


def test_wrist_interpolation_is_a_geodesic(hand):
    import pinocchio as pin

    a = pin.SE3.Identity()
    b = pin.SE3(pin.exp3(np.array([0.0, 0.0, np.pi / 2])), np.array([0.1, 0.0, 0.0]))
    tr = Trajectory(np.array([0.0, 2.0]), np.zeros((2, hand.nq)), ("open", "lift"),
                    np.array([a.homogeneous, b.homogeneous]))
    mid = tr.wrist_at(1.0)
    assert np.allclose(mid[:3, 3], [0.05, 0.0, 0.0])
    assert np.allclose(pin.log3(mid[:3, :3]), [0.0, 0.0, np.pi / 4])


@pytest.mark.parametrize("bad", [
    dict(times=[1.0, 0.0]),
    dict(times=[0.0, np.nan]),
    dict(q=np.zeros((3, 17))),
    dict(phases=("open",)),
    dict(phases=("open", "")),
    dict(phases=("open", "a")),
    dict(phases=("open", "hold:index")),
    dict(wrist=np.zeros((2, 4, 4))),
])
def test_bad_input_raises(hand, bad):
    args = dict(times=[0.0, 1.0], q=np.zeros((2, hand.nq)), phases=("open", "hold"))
    args.update(bad)
    with pytest.raises(InvalidInput):
        Trajectory(**args)


def test_check_against_the_hand(hand):
    q = hand.neutral()
    q[hand.joint_index("index_pip")] = 3.0
    with pytest.raises(OutOfLimits):
        Trajectory.from_waypoints(hand, [hand.neutral(), q])
    with pytest.raises(InvalidInput):
        Trajectory(np.zeros(1), np.zeros((1, 5)), ("open",)).check(hand)


def test_from_samples_converts_anything_with_samples(hand):
    from types import SimpleNamespace

    from cyjplan.motion import MotionSamples

    assert MotionSamples is Plan and Trajectory is Plan
    samples = SimpleNamespace(times=np.array([0.0, 1.0]), q=np.zeros((2, hand.nq)),
                              wrist=np.tile(np.eye(4), (2, 1, 1)), phases=("open", "lift"))
    tr = Trajectory.from_samples(samples)
    assert tr.wrist is not None
    assert tr.phases == (PhaseLabel(Phase.OPEN), PhaseLabel(Phase.LIFT))
    assert Trajectory.from_samples(tr) is tr
    with pytest.raises(InvalidInput):
        Trajectory.from_samples(object())


def test_phase_labels_parse_and_print():
    label = PhaseLabel.parse("close:thumb+index")
    assert label.phase is Phase.CLOSE and label.digits == ("thumb", "index") and label.together
    assert str(label) == "close:thumb+index" and PhaseLabel.parse(label) is label
    assert PhaseLabel.parse(Phase.HOLD) == PhaseLabel(Phase.HOLD) and Phase.HOLD.value == "hold"
    with pytest.raises(InvalidInput, match="squeeze"):
        PhaseLabel.parse("grab")
    with pytest.raises(InvalidInput):
        PhaseLabel(Phase.LIFT, ("index",))


def test_interpolate_is_piecewise_linear_and_right_continuous():
    times = np.array([0.0, 1.0, 1.0, 3.0])
    values = np.array([[0.0], [2.0], [4.0], [8.0]])
    assert interpolate(times, values, 0.5)[0] == pytest.approx(1.0)
    assert interpolate(times, values, 1.0)[0] == 4.0  # of knots at one time, the last
    assert interpolate(times, values, 2.0)[0] == pytest.approx(6.0)
    assert interpolate(times, values, -1.0)[0] == 0.0 and interpolate(times, values, 9.0)[0] == 8.0
    assert interpolate([5.0], values[:1], 0.0)[0] == 0.0
    with pytest.raises(InvalidInput):
        interpolate(times, values, float("nan"))


def test_clocks_follow_their_own_times(hand):
    names = hand.q_names
    q = np.zeros((2, hand.nq))
    q[1] = 0.1
    index = tuple(n for n in names if n.startswith("index_"))
    plan = Plan(np.array([0.0, 2.0]), q, ("open", "move"), q_names=names,
                clocks={"index.motor": index}, clock_times={"index.motor": np.array([0.0, 1.0])})
    at = plan.at(0.5)
    columns = [names.index(n) for n in index]
    assert np.allclose(at[columns], 0.05)
    others = [j for j in range(hand.nq) if j not in columns]
    assert np.allclose(at[others], 0.1)  # coordinates on no clock: at the end
    with pytest.raises(InvalidInput):
        Plan(np.array([0.0, 2.0]), q, ("open", "move"), q_names=names,
             clocks={"index.motor": index}, clock_times={})
    with pytest.raises(InvalidInput):
        Plan(np.array([0.0, 2.0]), q, ("open", "move"), q_names=names,
             clocks={"x": ("nope",)}, clock_times={"x": np.array([0.0, 1.0])})


def test_gesture_trajectory_shape(hand):
    tr = gesture_trajectory(hand, "01100", hold=2.0)
    assert tr.phases[0].phase is Phase.OPEN and tr.phases[-1].phase is Phase.HOLD
    assert set(tr.phases[1:-1]) == {PhaseLabel(Phase.GESTURE)}
    assert np.allclose(tr.q[0], hand.neutral())
    assert tr.times[-1] - tr.times[-2] == pytest.approx(2.0)
    assert np.array_equal(tr.q[-1], tr.q[-2])
    assert hand.min_self_distance(tr.final)[0] > 0.0
    for q in tr.q:
        assert hand.within_limits(q, tolerance=1e-6)


def test_gesture_sma_coordinates_stay_on_their_sma_side_and_monotone(hand):
    lower, upper = reachable_bounds(hand)
    mask = sma_coordinates(hand)
    names = [n for n, m in zip(hand.q_names, mask, strict=True) if m]
    assert set(names) == {"thumb_cmc_abd", "thumb_cmc_rot", "index_mcp_abd", "middle_mcp_abd",
                          "ring_mcp_abd", "little_mcp_abd"}
    assert lower[hand.q_names.index("index_mcp_abd")] == 0.0  # one abduction SMA, radial
    assert upper[hand.q_names.index("ring_mcp_abd")] == 0.0  # ring's pulls ulnar
    tr = gesture_trajectory(hand, "11000")
    assert np.all(tr.q >= lower - 1e-9) and np.all(tr.q <= upper + 1e-9)
    steps = np.diff(tr.q[:, mask], axis=0)
    assert np.all(steps >= -1e-9) or np.all(steps <= 1e-9)


def test_gestures_on_the_spring_side_are_unreachable(hand):
    with pytest.raises(Unreachable) as error:
        gesture_trajectory(hand, "index_ulnar")
    assert "index_mcp_abd" in str(error.value) and error.value.distance > 0.0


def test_unknown_gesture_and_bad_hold(hand):
    with pytest.raises(UnknownName):
        gesture_trajectory(hand, "0110")
    with pytest.raises(InvalidInput):
        gesture_trajectory(hand, "01100", hold=0.0)
