"""The 32-channel map: names, strokes, tendon lengths and moment arms against finite differences."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import cyjplan.tendons.channels as cm
from cyjplan.exceptions import InvalidInput, UnknownName
from cyjplan.tendons.channels import (
    JOINT_NAMES,
    JOINT_RANGES,
    channel,
    channel_names,
    channels,
    moment_arms_full,
    spring_lengths,
    spring_moment_arms,
    spring_tensions,
    spring_torques,
    springs,
    tendon_lengths,
)

MM = 1e-3
DEG = math.pi / 180.0
K = 0.6667
LOWER = np.array([JOINT_RANGES[name][0] for name in JOINT_NAMES])
UPPER = np.array([JOINT_RANGES[name][1] for name in JOINT_NAMES])


def random_angles(count: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(LOWER, UPPER, size=(count, len(JOINT_NAMES)))


def coupling_matrix() -> tuple[np.ndarray, list[str]]:
    """E (21 x 17): all joint angles = E q, DIP = k PIP (built here, independent of Hand)."""
    q_names = [name for name in JOINT_NAMES if not name.endswith("_dip")]
    E = np.zeros((len(JOINT_NAMES), len(q_names)))
    for row, name in enumerate(JOINT_NAMES):
        if name.endswith("_dip"):
            E[row, q_names.index(name.replace("_dip", "_pip"))] = K
        else:
            E[row, q_names.index(name)] = 1.0
    return E, q_names


def test_32_channels_15_motor_first_then_17_sma():
    records = channels()
    assert len(records) == 32
    assert [c.kind for c in records] == ["motor"] * 15 + ["sma"] * 17
    names = channel_names()
    assert len(set(names)) == 32
    digits = ("thumb", "index", "middle", "ring", "little")
    for digit in digits:
        for part in ("proximal", "middle", "distal"):
            assert channel(f"{digit}_flex_{part}").kind == "motor"
        for part in ("proximal", "middle"):
            assert channel(f"{digit}_ext_{part}").kind == "sma"
    lateral = [c.name for c in records[25:]]
    assert len(lateral) == 7
    assert all(re.match(r"(thumb|index|middle|ring|little)_", name) for name in lateral)


def test_unknown_channel_lists_the_valid_names():
    with pytest.raises(UnknownName) as info:
        channel("index_flex_tip")
    assert "index_flex_middle" in str(info.value)
    assert info.value.valid == channel_names()


def test_joint_names_and_ranges_match_the_hand_model():
    from cyjplan.model.spec import load_spec

    spec = load_spec()
    assert spec.joint_names == JOINT_NAMES
    for joint in spec.joints:
        lower, upper = JOINT_RANGES[joint.name]
        assert joint.lower == pytest.approx(lower, abs=1e-6), joint.name
        assert joint.upper == pytest.approx(upper, abs=1e-6), joint.name


def test_every_crossing_obeys_eq9_over_its_joint_range():
    for record in (*channels(), *springs()):
        for joint, routing in record.crossings:
            assert routing.is_valid_over(*JOINT_RANGES[joint]), (record.name, joint)


def test_strokes_fit_motor_20_mm_sma_18_mm():
    for record in channels():
        assert record.stroke == pytest.approx(20 * MM if record.kind == "motor" else 18 * MM)
        assert record.travel() <= record.stroke, (record.name, record.travel())


def test_strokes_fit_empirically_over_random_configurations():
    lengths = tendon_lengths(random_angles(4000, seed=1))
    corners = tendon_lengths(np.stack([LOWER, UPPER]))
    spread = np.ptp(np.vstack([lengths, corners]), axis=0)
    strokes = np.array([c.stroke for c in channels()])
    travel = np.array([c.travel() for c in channels()])
    assert np.all(spread <= travel + 1e-12)
    assert np.all(spread <= strokes)
    # all 4000 samples and the corners span almost the whole designed travel
    assert np.all(spread > 0.8 * travel)


def test_pip_flexor_of_the_universal_finger_shortens_16_86_mm():
    for finger in ("index", "middle", "ring", "little"):
        row = channel_names().index(f"{finger}_flex_middle")
        column = JOINT_NAMES.index(f"{finger}_pip")
        theta = np.zeros((2, 21))
        theta[1, column] = 110 * DEG
        lengths = tendon_lengths(theta)[:, row]
        assert lengths[0] - lengths[1] == pytest.approx(16.86 * MM, abs=0.15 * MM)
        sweep = np.zeros((91, 21))
        sweep[:, column] = np.linspace(0, 90 * DEG, 91)
        arm = -moment_arms_full(sweep)[:, row, column]
        assert np.all(np.diff(arm) > 0.0)


def test_moment_arms_match_finite_differences():
    step = 1e-6
    for theta in random_angles(8, seed=2):
        M = moment_arms_full(theta)
        numeric = np.empty_like(M)
        for j in range(len(JOINT_NAMES)):
            plus, minus = theta.copy(), theta.copy()
            plus[j] += step
            minus[j] -= step
            numeric[:, j] = (tendon_lengths(plus) - tendon_lengths(minus)) / (2 * step)
        np.testing.assert_allclose(M, numeric, atol=1e-9)


def test_spring_moment_arms_and_torques():
    step = 1e-6
    theta = random_angles(1, seed=3)[0]
    Ms = spring_moment_arms(theta)
    numeric = np.empty_like(Ms)
    for j in range(len(JOINT_NAMES)):
        plus, minus = theta.copy(), theta.copy()
        plus[j] += step
        minus[j] -= step
        numeric[:, j] = (spring_lengths(plus) - spring_lengths(minus)) / (2 * step)
    np.testing.assert_allclose(Ms, numeric, atol=1e-9)
    np.testing.assert_allclose(spring_torques(theta), -Ms.T @ spring_tensions(theta))
    # the torque is minus the gradient of the spring energy while all springs are taut
    records = springs()
    rest = spring_lengths(np.zeros(21))
    k = np.array([s.stiffness for s in records])
    t0 = np.array([s.preload for s in records])

    def energy(angles):
        stretch = spring_lengths(angles) - rest
        return float(np.sum(t0 * stretch + 0.5 * k * stretch**2))

    gradient = np.array(
        [
            (energy(theta + step * e) - energy(theta - step * e)) / (2 * step)
            for e in np.eye(len(JOINT_NAMES))
        ]
    )
    np.testing.assert_allclose(spring_torques(theta), -gradient, atol=1e-8)


def test_coupled_moment_arms_are_M_times_E():
    E, q_names = coupling_matrix()
    step = 1e-6
    q = np.random.default_rng(4).uniform(0.0, 1.2, len(q_names))
    R = moment_arms_full(E @ q) @ E
    numeric = np.empty_like(R)
    for i in range(len(q_names)):
        plus, minus = q.copy(), q.copy()
        plus[i] += step
        minus[i] -= step
        numeric[:, i] = (tendon_lengths(E @ plus) - tendon_lengths(E @ minus)) / (2 * step)
    np.testing.assert_allclose(R, numeric, atol=1e-9)


def test_springs_stay_taut_and_return_the_joints():
    for theta in np.vstack([random_angles(500, seed=5), LOWER, UPPER]):
        assert np.all(spring_tensions(theta) > 0.0)
    # at the open hand the dorsal and distal springs extend, the ab/ad springs adduct
    torque = dict(zip(JOINT_NAMES, spring_torques(np.zeros(21)), strict=True))
    for finger in ("index", "middle", "ring", "little"):
        for joint in ("mcp", "pip", "dip"):
            assert torque[f"{finger}_{joint}"] < 0.0
    assert torque["index_mcp_abd"] < 0.0 and torque["middle_mcp_abd"] < 0.0
    assert torque["ring_mcp_abd"] > 0.0 and torque["little_mcp_abd"] > 0.0
    assert torque["thumb_cmc_rot"] < 0.0


def test_tendon_roles_have_the_designed_signs():
    M = moment_arms_full(np.full(21, 0.3) * (UPPER > 0))
    names = channel_names()
    for row, record in enumerate(channels()):
        for joint, routing in record.crossings:
            value = M[row, JOINT_NAMES.index(joint)]
            assert np.sign(value) == -routing.sign, (record.name, joint)
        if "_flex_" in record.name:
            assert all(M[row, JOINT_NAMES.index(j)] < 0 for j in record.joints)
        if "_ext_" in record.name:
            assert all(M[row, JOINT_NAMES.index(j)] > 0 for j in record.joints)
    # lateral SMAs pull each finger away from the middle finger (middle: radially)
    col = {name: JOINT_NAMES.index(f"{name.split('_')[0]}_mcp_abd") for name in names[25:29]}
    assert M[names.index("index_lat_radial"), col["index_lat_radial"]] < 0
    assert M[names.index("ring_lat_ulnar"), col["ring_lat_ulnar"]] > 0


def test_mapping_and_array_inputs_agree_and_batch():
    theta = random_angles(3, seed=6)
    mapping = dict(zip(JOINT_NAMES, theta[0], strict=True))
    np.testing.assert_allclose(tendon_lengths(mapping), tendon_lengths(theta[0]))
    np.testing.assert_allclose(tendon_lengths(theta)[2], tendon_lengths(theta[2]))
    assert moment_arms_full(theta).shape == (3, 32, 21)
    partial = tendon_lengths({"index_pip": 1.0})
    full = np.zeros(21)
    full[JOINT_NAMES.index("index_pip")] = 1.0
    np.testing.assert_allclose(partial, tendon_lengths(full))


@pytest.mark.parametrize(
    "bad, error",
    [
        (np.zeros(20), InvalidInput),
        (np.zeros((2, 17)), InvalidInput),
        (0.0, InvalidInput),
        (np.full(21, np.nan), InvalidInput),
        ({"index_knuckle": 0.1}, UnknownName),
        ({"index_pip": math.inf}, InvalidInput),
    ],
)
def test_bad_joint_angles_raise(bad, error):
    with pytest.raises(error):
        tendon_lengths(bad)
    with pytest.raises(error):
        moment_arms_full(bad)


def test_channel_validation():
    routing = cm.routing("flexor_main")
    with pytest.raises(InvalidInput):
        cm.Channel("x", "pneumatic", (("index_pip", routing),), 0.02, 10.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidInput):
        cm.Channel("x", "motor", (), 0.02, 10.0)
    with pytest.raises(UnknownName):
        cm.Channel("x", "motor", (("index_pipp", routing),), 0.02, 10.0)
    with pytest.raises(InvalidInput):
        cm.Channel("x", "motor", (("index_pip", routing),), 0.02, 10.0, min_tension=11.0)
    with pytest.raises(InvalidInput):
        cm.Channel("x", "motor", (("index_pip", routing), ("index_pip", routing)), 0.02, 10.0)
