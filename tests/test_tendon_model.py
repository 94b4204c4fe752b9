"""Tendons in the hand model: sites from the spec, lengths and moment arms against MuJoCo and
finite differences, in both the coupled and the uncoupled model."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from cyjplan import InvalidInput, UnknownName
from cyjplan.model.mjcf import write_mjcf
from cyjplan.model.spec import Capsule, load_spec
from cyjplan.tendons.channels import channel_names, channels, springs
from cyjplan.tendons.model import TendonModel, crossing_plane, rpy_matrix

N_RANDOM = 250
FINGERS = ("index", "middle", "ring", "little")


def random_q(hand, count, seed=3):
    rng = np.random.default_rng(seed)
    return rng.uniform(hand.lower, hand.upper, size=(count, hand.nq))


def corners(hand):
    return np.stack([np.asarray(hand.lower), np.asarray(hand.upper)])


@pytest.fixture(scope="module")
def mj(uncoupled):
    model = mujoco.MjModel.from_xml_path(str(uncoupled.mjcf_path))
    return model, mujoco.MjData(model)


def set_angles(model, data, names, theta):
    for name, angle in zip(names, theta, strict=True):
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = angle


def mujoco_tendons(model, data, joint_names, theta, tendons):
    """MuJoCo ten_length and dense ten_J (columns in joint_names order) for named tendons."""
    set_angles(model, data, joint_names, theta)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)  # the Jacobians need the motion axes (cdof)
    mujoco.mj_tendon(model, data)
    J = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(J, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr,
                            model.ten_J_colind)
    rows = [model.tendon(name).id for name in tendons]
    columns = [model.jnt_dofadr[model.joint(name).id] for name in joint_names]
    return data.ten_length[rows].copy(), J[np.ix_(rows, columns)]


def test_hand_channels_are_the_channel_map(hand):
    assert hand.channels == channels()
    assert tuple(c.name for c in hand.channels) == channel_names()
    assert hand.channel("index_flex_middle").kind == "motor"
    with pytest.raises(UnknownName) as info:
        hand.channel("index_flex_tip")
    assert "index_flex_middle" in str(info.value) and len(info.value.valid) == 32


@pytest.mark.parametrize("model_name", ["hand", "uncoupled"])
def test_moment_arms_match_finite_differences(request, model_name):
    hand = request.getfixturevalue(model_name)
    step = 1e-6
    for q in random_q(hand, 6):
        lengths = hand.tendon_lengths(q)
        assert lengths.shape == (32,)
        R = hand.moment_arms(q)
        assert R.shape == (32, hand.nv)
        numeric = np.empty_like(R)
        for i in range(hand.nv):
            dq = np.zeros(hand.nq)
            dq[i] = step
            numeric[:, i] = (hand.tendon_lengths(q + dq) - hand.tendon_lengths(q - dq)) / (2 * step)
        assert np.max(np.abs(R - numeric)) < 1e-9


def test_coupled_moment_arms_are_the_chain_rule(hand, uncoupled):
    """R = M E: the coupled DIP's moment arm folds into the PIP column with k."""
    order = [uncoupled.joint_index(name) for name in hand.joint_names]
    for q in random_q(hand, 5):
        full = uncoupled.q_from_joints(hand.joint_values(q))
        M = uncoupled.moment_arms(full)[:, order]
        assert np.allclose(hand.moment_arms(q), M @ hand.coupling_matrix, atol=1e-15)
        assert np.allclose(hand.tendon_lengths(q), uncoupled.tendon_lengths(full), atol=1e-15)


def test_mujoco_tendon_lengths_and_jacobians_equal_the_hand(uncoupled, mj):
    model, data = mj
    names = uncoupled.joint_names
    worst_length = worst_arm = 0.0
    qs = np.vstack([random_q(uncoupled, N_RANDOM), corners(uncoupled)])
    for q in qs:
        theta = uncoupled.joint_angles(q)
        lengths, J = mujoco_tendons(model, data, names, theta, channel_names())
        order = [uncoupled.joint_index(name) for name in names]
        worst_length = max(worst_length, np.max(np.abs(lengths - uncoupled.tendon_lengths(q))))
        worst_arm = max(worst_arm, np.max(np.abs(J - uncoupled.moment_arms(q)[:, order])))
    assert len(qs) >= 200
    assert worst_length < 1e-6
    assert worst_arm < 1e-6


def test_mujoco_springs_equal_the_spring_law(uncoupled, mj):
    model, data = mj
    tendons = uncoupled.tendons
    names = uncoupled.joint_names
    assert {model.tendon(i).name for i in range(model.ntendon)} == set(channel_names()) | {
        s.name for s in springs()
    }
    for q in random_q(uncoupled, 30):
        theta = uncoupled.joint_angles(q)
        lengths, _ = mujoco_tendons(model, data, names, theta, tendons.spring_names)
        assert np.allclose(lengths, tendons.spring_lengths(theta), atol=1e-9)
        mujoco.mj_passive(model, data)
        columns = [model.jnt_dofadr[model.joint(name).id] for name in names]
        assert np.allclose(data.qfrc_spring[columns], tendons.spring_torques(theta), atol=1e-9)
    for spring in springs():
        tendon = model.tendon(spring.name).id
        assert model.tendon_stiffness[tendon] == pytest.approx(spring.stiffness)


def test_flexors_and_extensors_do_not_see_ab_ad_or_the_thumb_roll(uncoupled, mj):
    """Tendons that do not list a joint keep their MuJoCo length whatever that joint does."""
    model, data = mj
    names = list(uncoupled.joint_names)
    rng = np.random.default_rng(5)
    checks = {f"{f}_mcp_abd": [c.name for c in channels() if c.name.startswith(f"{f}_")
                               and "lat" not in c.name] for f in FINGERS}
    checks["thumb_cmc_rot"] = [c.name for c in channels()
                               if c.name.startswith("thumb_") and c.name != "thumb_opp"]
    checks["thumb_cmc_abd"] = [c.name for c in channels() if c.name.startswith("thumb_")
                               and c.name not in ("thumb_abd", "thumb_add")]
    spec = {j.name: j for j in uncoupled.spec.joints}
    for joint, tendons in checks.items():
        theta = rng.uniform([j.lower for j in uncoupled.spec.joints],
                            [j.upper for j in uncoupled.spec.joints])
        seen = []
        for angle in np.linspace(spec[joint].lower, spec[joint].upper, 7):
            theta[names.index(joint)] = angle
            seen.append(mujoco_tendons(model, data, names, theta, tendons)[0])
        assert np.ptp(np.array(seen), axis=0).max() < 1e-12, joint


def test_crossing_planes_follow_the_joint_axes():
    spec = load_spec()
    for joint in spec.joints:
        plane = crossing_plane(spec, joint.name)
        axis, along, side = (np.array(v) for v in (plane.axis, plane.along, plane.flexor_side))
        assert np.linalg.norm(along) == pytest.approx(1.0)
        assert along @ axis == pytest.approx(0.0, abs=1e-12)
        assert np.allclose(side, np.cross(axis, along))
        assert np.cross(np.array(plane.origin), axis) == pytest.approx(np.zeros(3), abs=1e-12)
    for finger in FINGERS:
        flexion = crossing_plane(spec, f"{finger}_mcp")
        assert flexion.along == pytest.approx((1, 0, 0)) and not flexion.roll
        assert flexion.flexor_side == pytest.approx((0, 0, -1))  # palmar
        assert crossing_plane(spec, f"{finger}_mcp_abd").flexor_side == pytest.approx((0, 1, 0))
    assert crossing_plane(spec, "thumb_cmc_rot").roll


def test_sites_sit_on_the_right_links_inside_their_shapes(hand):
    tendons = hand.tendons
    for name, path in tendons.paths.items():
        for site, (joint_name, role) in zip(path.sites, path.roles, strict=True):
            joint = next(j for j in hand.spec.joints if j.name == joint_name)
            expected = joint.parent if role == "parent" else joint.child
            assert site.body == expected, (name, site.name)
    finger_flexors = [c for c in channels() if c.name.split("_")[0] in FINGERS
                      and "lat" not in c.name]
    for record in finger_flexors:
        assert tendons.path(record.name).sites[0].body.endswith("_knuckle")
    outside = {}
    for site in tendons.sites():
        depth = tendons.site_depth(site)
        if depth is not None and depth < -1e-9:
            outside[site.name] = depth
    # documented in robots/cyj_hand0/README.md: the palm anchors of the ab/ad crossings (finger
    # MCP ab/ad and thumb CMC ab/ad) lie in the metacarpal heads / thenar eminence, which the
    # palm box does not cover, within 5 mm of it
    assert all(name.endswith(("_mcp_abd.parent", "thumb_cmc_abd.parent")) for name in outside)
    assert all(depth > -5e-3 for depth in outside.values()), outside


def test_strokes_fit_and_eq9_holds_over_the_spec_ranges(hand):
    tendons = hand.tendons
    joints = {j.name: j for j in hand.spec.joints}
    for record in (*tendons.channels, *tendons.springs):
        for joint, routing in record.crossings:
            assert routing.is_valid_over(joints[joint].lower, joints[joint].upper), record.name
    for record in tendons.channels:
        assert tendons.travel(record.name) <= record.stroke, record.name


def test_sites_are_derived_from_whatever_the_thumb_spec_says():
    """Another thumb (axes, base, ranges): the generated MJCF still equals the model."""
    spec = load_spec()
    rng = np.random.default_rng(11)
    joints = []
    for joint in spec.joints:
        if joint.name.startswith("thumb_") and joint.name != "thumb_cmc_rot":
            axis = np.array(joint.axis) + 0.3 * rng.normal(size=3)
            joint = dataclasses.replace(
                joint, axis=tuple((axis / np.linalg.norm(axis)).tolist()),
                rpy=tuple((np.array(joint.rpy) + 0.2 * rng.normal(size=3)).tolist()),
            )
        joints.append(joint)
    changed = dataclasses.replace(spec, joints=tuple(joints))
    tendons = TendonModel(changed)
    model = mujoco.MjModel.from_xml_string(write_mjcf(changed, tendons.mjcf_tendons()))
    data = mujoco.MjData(model)
    lower = np.array([j.lower for j in joints])
    upper = np.array([j.upper for j in joints])
    for theta in rng.uniform(lower, upper, size=(40, 21)):
        lengths, J = mujoco_tendons(model, data, changed.joint_names, theta, tendons.channel_names)
        assert np.max(np.abs(lengths - tendons.lengths(theta))) < 1e-6
        assert np.max(np.abs(J - tendons.jacobian(theta))) < 1e-6


def test_anchor_frames_compose_like_pinocchio(uncoupled):
    """The zero-configuration placements the constants use are the model's own."""
    fk = uncoupled.fk(uncoupled.neutral())
    tendons = uncoupled.tendons
    for link in uncoupled.spec.links:
        if link.name not in fk or link.shape is None or not isinstance(link.shape, Capsule):
            continue
        R, p = tendons._placements[link.name]
        assert np.allclose(R, fk[link.name].rotation, atol=1e-12)
        assert np.allclose(p, fk[link.name].translation, atol=1e-12)
    assert np.allclose(rpy_matrix((0.1, -0.2, 0.3)) @ rpy_matrix((0.1, -0.2, 0.3)).T, np.eye(3))


def test_bad_joint_angles_raise(hand):
    with pytest.raises(InvalidInput, match="21"):
        hand.tendons.lengths(np.zeros(17))
    with pytest.raises(InvalidInput):
        hand.tendon_lengths(np.full(17, np.nan))
    with pytest.raises(UnknownName):
        hand.tendons.path("nope")
