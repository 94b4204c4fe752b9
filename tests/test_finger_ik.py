import numpy as np
import pytest

from cyjplan import Unreachable, finger_ik
from cyjplan.exceptions import InvalidInput, UnknownName
from cyjplan.ik import fingertip_position

FINGERS = ("index", "middle", "ring", "little")


def _finger_range(hand, digit):
    names = [f"{digit}_mcp_abd", f"{digit}_mcp", f"{digit}_pip"]
    index = [hand.joint_index(n) for n in names]
    return index, hand.lower[index], hand.upper[index]


@pytest.mark.parametrize("digit", FINGERS)
def test_paper_fk_is_the_model_fk(hand, digit):
    """Eq. 3-5 (+ Eq. 1) equals Pinocchio's FK of the tip site, over the joint ranges."""
    rng = np.random.default_rng(0)
    index, lower, upper = _finger_range(hand, digit)
    for _ in range(50):
        angles = rng.uniform(lower, upper)
        q = hand.neutral()
        q[index] = angles
        assert np.allclose(fingertip_position(hand, digit, angles),
                           hand.frame_placement(q, f"{digit}_tip").translation, atol=1e-12)


@pytest.mark.parametrize("digit", FINGERS)
def test_round_trip_on_1000_random_reachable_targets(hand, digit):
    rng = np.random.default_rng(hash(digit) % 2**32)
    index, lower, upper = _finger_range(hand, digit)
    worst = 0.0
    for _ in range(1000):
        q = hand.neutral()
        q[index] = rng.uniform(lower, upper)
        target = hand.frame_placement(q, f"{digit}_tip").translation
        solution = finger_ik(hand, digit, target)
        assert hand.within_limits(solution, tolerance=1e-6)
        worst = max(worst, np.linalg.norm(
            hand.frame_placement(solution, f"{digit}_tip").translation - target))
        others = np.setdiff1d(np.arange(hand.nq), index)
        assert np.all(solution[others] == 0.0)
    assert worst < 1e-5


def test_solution_is_the_sampled_angles(hand):
    """Inside the ranges the finger IK is unique: the angles come back."""
    index, _, _ = _finger_range(hand, "middle")
    angles = np.array([0.1, 0.7, 1.2])
    q = hand.neutral()
    q[index] = angles
    target = hand.frame_placement(q, "middle_tip").translation
    assert np.allclose(finger_ik(hand, "middle", target)[index], angles, atol=1e-10)


def test_other_coordinates_are_kept(hand):
    base = hand.pose("fist")
    q = hand.neutral()
    q[hand.joint_index("ring_mcp")] = 0.4
    target = hand.frame_placement(q, "ring_tip").translation
    solution = finger_ik(hand, "ring", target, q=base)
    index, _, _ = _finger_range(hand, "ring")
    others = np.setdiff1d(np.arange(hand.nq), index)
    assert np.allclose(solution[others], base[others])


def test_uncoupled_model_sets_the_dip(uncoupled):
    hand = uncoupled
    q = hand.neutral()
    q[hand.joint_index("index_mcp")] = 0.3
    q[hand.joint_index("index_pip")] = 0.9
    q[hand.joint_index("index_dip")] = 0.9 * hand.spec.coupling_k
    target = hand.frame_placement(q, "index_tip").translation
    solution = finger_ik(hand, "index", target)
    assert np.allclose(solution, q, atol=1e-10)


@pytest.mark.parametrize("digit", FINGERS)
def test_unreachable_says_how_far(hand, digit):
    straight = hand.frame_placement(hand.neutral(), f"{digit}_tip").translation
    base = hand.model.jointPlacements[hand.model.getJointId(f"{digit}_mcp_abd")].translation
    direction = (straight - base) / np.linalg.norm(straight - base)
    with pytest.raises(Unreachable) as error:
        finger_ik(hand, digit, straight + 0.01 * direction)
    assert error.value.distance == pytest.approx(0.01, abs=1e-6)
    assert "outside" in str(error.value)
    with pytest.raises(Unreachable) as error:  # behind the knuckle
        finger_ik(hand, digit, base - 0.03 * direction)
    assert error.value.distance > 0.0


def test_thumb_uses_the_qp_fallback(hand):
    q = hand.pose("point")
    target = hand.frame_placement(q, "thumb_tip").translation
    solution = finger_ik(hand, "thumb", target)
    assert np.linalg.norm(hand.frame_placement(solution, "thumb_tip").translation - target) < 1e-5
    assert hand.within_limits(solution, tolerance=1e-6)
    with pytest.raises(Unreachable) as error:
        finger_ik(hand, "thumb", target + [0.0, 0.2, 0.0])
    assert error.value.distance > 0.1


def test_bad_input(hand):
    with pytest.raises(UnknownName):
        finger_ik(hand, "pinky", [0.1, 0.0, 0.0])
    with pytest.raises(InvalidInput):
        finger_ik(hand, "index", [0.1, 0.0])
