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


def test_unknown_position(hand):
    with pytest.raises(UnknownName):
        K.solve_position(hand, 11)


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
