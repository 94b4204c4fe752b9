import numpy as np
import pytest

from cyjplan import UnknownName
from cyjplan import gestures as G


@pytest.fixture(scope="module")
def library(hand):
    return G.gestures(hand)


def test_names():
    assert len(G.COMBINATIONS) == 32 and len(set(G.COMBINATIONS)) == 32
    assert all(len(n) == 5 and set(n) <= {"0", "1"} for n in G.COMBINATIONS)
    assert len(G.INDEX_GESTURES) == 11
    assert G.describe("01000") == "index flexed"
    assert G.describe("00000").startswith("all extended")
    with pytest.raises(UnknownName):
        G.nominal_angles("0100")


def test_every_gesture_is_within_limits_and_collision_free(hand, library):
    assert set(library) == set(G.GESTURE_NAMES)
    for name, gesture in library.items():
        assert hand.within_limits(gesture.q, tolerance=1e-6), name
        distance, _ = hand.min_self_distance(gesture.q)
        assert distance > 0.0, (name, gesture.closest_pair)
        assert distance == pytest.approx(gesture.min_distance)
        assert len(gesture.as_dict()["joint_values_rad"]) == 21


def test_bits_mean_flexed_digits(hand, library):
    for name in G.COMBINATIONS:
        values = library[name].joint_values
        for digit, bit in zip(("index", "middle", "ring", "little"), name[1:], strict=True):
            flexion = values[f"{digit}_mcp"] + values[f"{digit}_pip"]
            assert (flexion > np.radians(120)) == (bit == "1"), (name, digit)
        thumb = values["thumb_cmc_flex"] + values["thumb_mcp"] + values["thumb_ip"]
        assert (thumb > np.radians(60)) == (name[0] == "1"), name


def test_unblocked_gestures_reach_their_nominal_pose(library):
    assert np.allclose(library["01111"].q, library["01111"].nominal, atol=1e-3)
    assert np.allclose(library["00000"].q, 0.0)


def test_contact_sheet(hand, library, tmp_path):
    path = G.contact_sheet(hand, tmp_path / "sheet.png", library, ("00000", "11111"),
                           columns=2, tile=64)
    from PIL import Image

    assert Image.open(path).size == (128, 64)


def test_cli_writes_json(tmp_path):
    import json

    from typer.testing import CliRunner

    from cyjplan.cli import app

    out = tmp_path / "gestures.json"
    result = CliRunner().invoke(app, ["gestures", "--json", str(out)])
    assert result.exit_code == 0, result.output
    records = json.loads(out.read_text())
    assert len(records) == 43
    assert records["01000"]["min_self_distance_m"] > 0.0
    assert "43/43" in result.output
