import numpy as np
import pytest
from ik_helpers import finite_difference, random_q

from cyjplan import Configuration, UnknownName
from cyjplan import kapandji as K


@pytest.fixture(scope="module")
def results(hand):
    return {r.position: r for r in K.kapandji(hand)}


def test_targets_are_model_frames(hand):
    assert set(K.TARGETS) == set(range(1, 11))
    for target in K.TARGETS.values():
        assert target.frame == f"kapandji_{target.position}"
        assert target.frame in hand.frame_names
        relative = [
            hand.frame_placement(q, target.link).actInv(hand.frame_placement(q, target.frame))
            for q in (hand.neutral(), hand.pose("fist"))
        ]
        assert relative[0].isApprox(relative[1]), target  # the site is fixed on its link


def test_relative_contact_jacobian_matches_finite_differences(hand):
    rng = np.random.default_rng(11)
    task = K.RelativeContactTask(K.PAD, "kapandji_6", (0.0, 0.0, -1.0))
    task.standoff = 0.01
    for _ in range(2):
        q = random_q(hand, rng)
        analytic = task.compute_jacobian(Configuration(hand, q))
        numeric = finite_difference(
            hand.model, lambda x: task.compute_error(Configuration(hand, x)), q
        )
        assert np.allclose(analytic, numeric, atol=1e-7)


def test_results_meet_their_own_criteria(hand, results):
    for position, result in results.items():
        again = K.evaluate(hand, position, result.q)
        assert again.pad_distance == pytest.approx(result.pad_distance)
        expected = (result.pad_distance <= K.PAD_TOLERANCE
                    and result.min_distance > -K.MAX_PENETRATION and result.within_limits)
        assert result.passed == expected
        assert hand.within_limits(result.q, tolerance=1e-6)
        record = result.as_dict()
        assert record["target"] == f"kapandji_{position}"
        assert len(record["joint_values_rad"]) == 21


def test_only_the_thumb_and_the_target_finger_move(hand, results):
    for position, result in results.items():
        moving = {name for name in hand.q_names
                  if abs(result.q[hand.joint_index(name)]) > 1e-12}
        digit = K.TARGETS[position].digit
        allowed = {n for n in hand.digit_joints("thumb")}
        if digit is not None:
            allowed |= set(hand.digit_joints(digit))
        assert moving <= allowed, (position, moving - allowed)


def test_score(results):
    """The documented design reaches these positions (see robots/cyj_hand0/README.md)."""
    passed = {p for p, r in results.items() if r.passed}
    assert passed >= set(K.EXPECTED_PASSING), sorted(set(K.EXPECTED_PASSING) - passed)


def test_the_pad_faces_each_target(hand, results):
    """Not a pass criterion, but the pad must touch with its face: within 45 deg."""
    for position, result in results.items():
        fk = hand.fk(result.q)
        target = K.TARGETS[position]
        normal = fk[K.PAD].rotation @ np.array([0.0, 0.0, -1.0])
        outward = fk[target.frame].rotation @ np.array(target.normal)
        assert result.normal_angle == pytest.approx(np.arccos(np.clip(-normal @ outward, -1, 1)))
        if result.passed:
            assert result.normal_angle < np.radians(45), (position, np.degrees(result.normal_angle))


def test_sampled_starts_are_deterministic_collision_free_and_move_only_free_joints(hand):
    for position in (5, 10):
        starts = K.sampled_starts(hand, position, count=3, samples=300)
        again = K.sampled_starts(hand, position, count=3, samples=300)
        assert len(starts) == 3
        digit = K.TARGETS[position].digit
        allowed = set(hand.digit_joints("thumb"))
        if digit is not None:
            allowed |= set(hand.digit_joints(digit))
        for q, q_again in zip(starts, again, strict=True):
            assert np.array_equal(q, q_again)
            assert hand.within_limits(q)
            assert hand.min_self_distance(q)[0] > 0.0
            moving = {n for n in hand.q_names if abs(q[hand.joint_index(n)]) > 0.0}
            assert moving <= allowed
    with pytest.raises(UnknownName):
        K.sampled_starts(hand, 0)


def test_unknown_position(hand):
    with pytest.raises(UnknownName):
        K.solve_position(hand, 11)


@pytest.mark.slow  # the CLI solves the ten positions again
def test_cli_writes_json_per_position(tmp_path):
    import json

    from typer.testing import CliRunner

    from cyjplan.cli import app

    out = tmp_path / "kapandji.json"
    result = CliRunner().invoke(app, ["kapandji", "--json", str(out)])
    assert result.exit_code == 0, result.output
    records = json.loads(out.read_text())
    assert [r["position"] for r in records] == list(range(1, 11))
    assert all(r["target"] == f"kapandji_{r['position']}" for r in records)
    assert "thumb_cmc_abd" in records[0]["joint_values_rad"]
    assert "/10 positions" in result.output
