"""Kinematics of the hand model against the paper (Eq. 3-5), MuJoCo and finite differences."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import cyjplan
from cyjplan import InvalidInput, UnknownName

RNG_SEED = 7
N_RANDOM = 1000


def paper_tip(theta, a2=47.0, a3=29.0, a4=23.5):
    """Eq. (3)-(5): fingertip in the finger's MCP frame [mm]."""
    t1, t2, t3, t4 = theta.T
    r = a4 * np.cos(t2 + t3 + t4) + a3 * np.cos(t2 + t3) + a2 * np.cos(t2)
    z = -(a4 * np.sin(t2 + t3 + t4) + a3 * np.sin(t2 + t3) + a2 * np.sin(t2))
    return np.column_stack([r * np.cos(t1), r * np.sin(t1), z])


def random_q(hand, n, seed=RNG_SEED):
    rng = np.random.default_rng(seed)
    return rng.uniform(hand.lower, hand.upper, size=(n, hand.nq))


def test_load_hand_dimensions(hand, uncoupled):
    assert hand.nq == hand.nv == 17
    assert uncoupled.nq == 21
    assert hand.collision_model.ngeoms == 16  # palm + 3 thumb + 4 x 3 phalanges
    assert isinstance(hand.model, pin.Model)
    assert hand.urdf_path.exists() and hand.mjcf_path.exists()


@pytest.mark.parametrize(
    ("finger", "a2"), [("index", 47.0), ("middle", 47.0), ("ring", 47.0), ("little", 38.0)]
)
def test_fk_matches_paper_equations(uncoupled, finger, a2):
    hand = uncoupled
    qs = random_q(hand, N_RANDOM)
    joints = [f"{finger}_{j}" for j in ("mcp_abd", "mcp", "pip", "dip")]
    idx = [hand.joint_index(j) for j in joints]
    # The D-H base frame: the joint frame of {finger}_mcp_abd before its own rotation.
    jid = hand.model.getJointId(f"{finger}_mcp_abd")
    assert hand.model.parents[jid] == 0
    base = hand.model.jointPlacements[jid]
    tip = hand.frame_id(f"{finger}_tip")
    ours = []
    for q in qs:
        pin.framesForwardKinematics(hand.model, hand.data, q)
        ours.append(base.actInv(hand.data.oMf[tip].translation))
    expected = paper_tip(qs[:, idx], a2=a2) * 1e-3
    assert np.max(np.abs(np.array(ours) - expected)) < 1e-6


def _mujoco(hand):
    model = mujoco.MjModel.from_xml_path(str(hand.mjcf_path))
    return model, mujoco.MjData(model)


def _tips(hand):
    return [f"{d}_tip" for d in hand.digits]


def test_pinocchio_and_mujoco_agree_uncoupled(uncoupled):
    model, data = _mujoco(uncoupled)
    sites = [s for s in uncoupled.spec.site_names]
    worst = 0.0
    for q in random_q(uncoupled, N_RANDOM):
        for name, angle in uncoupled.joint_values(q).items():
            data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
        mujoco.mj_kinematics(model, data)
        fk = uncoupled.fk(q)
        for site in sites:
            worst = max(worst, np.max(np.abs(fk[site].translation - data.site(site).xpos)))
    assert worst < 1e-6


def test_coupled_model_agrees_with_mujoco_equality(hand):
    """MuJoCo starts with every DIP at 0; its equality constraint pulls DIP to k PIP."""
    model, data = _mujoco(hand)
    model.opt.gravity[:] = 0
    model.tendon_stiffness[:] = 0  # the return springs would load the soft equality too
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT  # random poses may overlap
    for q in random_q(hand, 20):
        mujoco.mj_resetData(model, data)
        values = hand.joint_values(q)
        for name, angle in values.items():
            if not name.endswith("_dip"):
                data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle
        for _ in range(1500):
            mujoco.mj_step(model, data)
        settled = {n: data.qpos[model.jnt_qposadr[model.joint(n).id]] for n in hand.q_names}
        q_settled = hand.q_from_joints(settled)
        fk = hand.fk(q_settled)
        for finger in ("index", "middle", "ring", "little"):
            pip = data.qpos[model.jnt_qposadr[model.joint(f"{finger}_pip").id]]
            dip = data.qpos[model.jnt_qposadr[model.joint(f"{finger}_dip").id]]
            assert dip == pytest.approx(0.6667 * pip, abs=2e-5)
        for site in _tips(hand):
            assert np.max(np.abs(fk[site].translation - data.site(site).xpos)) < 1e-6


def test_coupled_and_uncoupled_models_agree(hand, uncoupled):
    for q in random_q(hand, 200):
        full = uncoupled.q_from_joints(hand.joint_values(q))
        a, b = hand.fk(q), uncoupled.fk(full)
        for site in _tips(hand):
            assert np.allclose(a[site].translation, b[site].translation, atol=1e-12)


@pytest.mark.parametrize("frame", ["index_tip", "little_distal_pad", "thumb_tip", "ring_middle"])
def test_coupled_frame_jacobian_matches_finite_differences(hand, frame):
    eps = 1e-7
    for q in random_q(hand, 10):
        J = hand.frame_jacobian(q, frame, "local_world_aligned")
        base = hand.frame_placement(q, frame)
        numeric = np.zeros_like(J)
        for i in range(hand.nv):
            dq = np.zeros(hand.nv)
            dq[i] = eps
            moved = hand.frame_placement(q + dq, frame)
            numeric[:3, i] = (moved.translation - base.translation) / eps
            numeric[3:, i] = pin.log3(moved.rotation @ base.rotation.T) / eps
        assert np.max(np.abs(J - numeric)) < 1e-5


def test_mimic_chain_rule_in_the_jacobian(hand, uncoupled):
    """J_coupled = J_uncoupled @ E (the DIP column folded into the PIP with k)."""
    E = hand.coupling_matrix
    order = [uncoupled.joint_index(n) for n in hand.joint_names]
    for q in random_q(hand, 5):
        full = uncoupled.q_from_joints(hand.joint_values(q))
        Ju = uncoupled.frame_jacobian(full, "middle_tip")[:, order]
        assert np.allclose(hand.frame_jacobian(q, "middle_tip"), Ju @ E, atol=1e-12)


def test_open_hand_has_no_self_collision(hand):
    distance, pair = hand.min_self_distance(hand.neutral())
    assert distance > 0.0, pair


def test_self_distance_sees_a_collision(hand):
    """Full adduction of index and middle towards each other must bring them into contact."""
    q = hand.q_from_joints({"index_mcp_abd": -np.radians(15), "middle_mcp_abd": np.radians(15)})
    distances = hand.self_distances(q)
    assert distances[("index_proximal", "middle_proximal")] < 0.0


def test_unknown_names_list_the_valid_ones(hand):
    with pytest.raises(UnknownName, match="index_tip"):
        hand.frame_placement(hand.neutral(), "index_tipp")
    with pytest.raises(UnknownName, match="index_pip"):
        hand.joint_index("index_pipp")
    with pytest.raises(UnknownName, match="open"):
        hand.pose("nope")
    with pytest.raises(cyjplan.CyjplanError):
        hand.q_from_joints({"thumb_cmc": 0.1})


def test_coupled_dip_is_not_a_coordinate(hand):
    with pytest.raises(UnknownName):
        hand.joint_index("index_dip")
    with pytest.raises(InvalidInput, match="coupling"):
        hand.q_from_joints({"index_pip": 0.6, "index_dip": 0.1})
    q = hand.q_from_joints({"index_pip": 0.6, "index_dip": 0.6 * 0.6667})
    assert hand.joint_values(q)["index_dip"] == pytest.approx(0.6 * 0.6667)


def test_bad_configurations_raise(hand):
    with pytest.raises(InvalidInput):
        hand.fk(np.zeros(21))
    with pytest.raises(InvalidInput):
        hand.fk(np.full(17, np.nan))


def test_q_names_name_the_coordinates(hand, uncoupled):
    for model in (hand, uncoupled):
        for i, name in enumerate(model.q_names):
            assert model.joint_index(name) == i
            q = model.neutral()
            q[i] = 0.1
            assert model.joint_values(q)[name] == pytest.approx(0.1)


def test_named_poses_are_within_limits_and_free_of_self_collision(hand):
    for name in hand.pose_names:
        q = hand.pose(name)
        assert hand.within_limits(q), name
        distance, pair = hand.min_self_distance(q)
        assert distance > 0.0, (name, pair, distance)
