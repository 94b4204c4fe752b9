import numpy as np
import pinocchio as pin
import pytest
from ik_helpers import finite_difference, random_q

from cyjplan import Configuration, InvalidInput, OutOfLimits, UnknownName


def test_q_is_a_read_only_copy(hand):
    q = hand.pose("point")
    configuration = Configuration(hand, q)
    q[0] = 1.0
    assert configuration.q[0] != 1.0
    with pytest.raises(ValueError):
        configuration.q[0] = 0.5


def test_frame_quantities_match_the_hand(hand):
    q = hand.pose("point")
    configuration = Configuration(hand, q)
    for frame in ("index_tip", "thumb_distal_pad", "kapandji_10"):
        assert np.allclose(configuration.frame_position(frame),
                           hand.frame_placement(q, frame).translation)
        for reference in ("local", "world", "local_world_aligned"):
            assert np.allclose(configuration.frame_jacobian(frame, reference),
                               hand.frame_jacobian(q, frame, reference))


def test_frame_jacobian_is_the_derivative_of_the_position(hand):
    rng = np.random.default_rng(0)
    q = random_q(hand, rng)
    configuration = Configuration(hand, q)
    for frame in ("index_tip", "little_tip", "thumb_tip"):
        numeric = finite_difference(
            hand.model, lambda x, f=frame: hand.frame_placement(x, f).translation, q
        )
        assert np.allclose(configuration.frame_jacobian(frame)[:3], numeric, atol=1e-8)


def test_mimic_dip_is_in_the_jacobian(hand):
    """The coupled model moves the DIP with the PIP (Eq. 1): d tip / d pip includes it."""
    q = hand.neutral()
    configuration = Configuration(hand, q)
    column = configuration.frame_jacobian("index_tip")[:3, hand.joint_index("index_pip")]
    # Straight finger, axes along y: tip speed = (a3 + a4) + k a4 per rad at the PIP.
    a3, a4, k = 0.029, 0.0235, hand.spec.coupling_k
    assert np.linalg.norm(column) == pytest.approx(a3 + a4 + k * a4, rel=1e-9)


def test_joint_jacobians_give_point_velocities(hand):
    rng = np.random.default_rng(1)
    q = random_q(hand, rng)
    configuration = Configuration(hand, q)
    J = configuration.joint_jacobians()
    joint = hand.model.getJointId("middle_dip")  # a mimic joint
    point_local = np.array([0.01, 0.002, -0.003])

    def point(x):
        data = hand.model.createData()
        pin.forwardKinematics(hand.model, data, x)
        return data.oMi[joint].act(point_local)

    p = point(q)
    analytic = J[joint, :3] - pin.skew(p) @ J[joint, 3:]
    assert np.allclose(analytic, finite_difference(hand.model, point, q), atol=1e-8)


def test_integrate(hand):
    configuration = Configuration(hand, hand.neutral())
    v = np.linspace(0.0, 1.0, hand.nv)
    assert np.allclose(configuration.integrate(v, 0.1), 0.1 * v)
    configuration.integrate_inplace(v, 0.1)
    assert np.allclose(configuration.q, 0.1 * v)
    with pytest.raises(InvalidInput):
        configuration.integrate(np.ones(3), 0.1)


def test_bad_input(hand):
    with pytest.raises(InvalidInput):
        Configuration(hand, np.zeros(3))
    with pytest.raises(InvalidInput):
        Configuration(hand, np.full(hand.nq, np.nan))
    configuration = Configuration(hand, hand.neutral())
    with pytest.raises(UnknownName):
        configuration.frame_jacobian("index_tpi")
    with pytest.raises(UnknownName):
        configuration.frame_jacobian("index_tip", "body")


def test_check_limits_names_the_joint(hand):
    q = hand.neutral()
    q[hand.joint_index("ring_pip")] = 2.5
    with pytest.raises(OutOfLimits) as error:
        Configuration(hand, q).check_limits()
    assert error.value.joint == "ring_pip"
    assert error.value.value == 2.5
    Configuration(hand, hand.pose("point")).check_limits()
