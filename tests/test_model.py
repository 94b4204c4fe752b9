"""The generated hand description: one source, Table I/II ranges, mass, coupling."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from cyjplan.generated import stale
from cyjplan.model.spec import load_spec
from cyjplan.tendons.generate import generated_files

TABLE_DEG = {
    "mcp_abd": (-15, 15),
    "mcp": (0, 90),
    "pip": (0, 110),
    "dip": (0, 90),
}


def test_regenerating_changes_nothing():
    assert stale(generated_files()) == []


def test_generation_is_deterministic():
    first = generated_files()
    second = generated_files()
    assert first == second


def test_twenty_one_named_revolute_joints():
    spec = load_spec()
    names = spec.joint_names
    assert len(names) == 21
    for finger in ("index", "middle", "ring", "little"):
        for joint in ("mcp_abd", "mcp", "pip", "dip"):
            assert f"{finger}_{joint}" in names
    assert sum(n.startswith("thumb_") for n in names) == 5


@pytest.mark.parametrize("finger", ["index", "middle", "ring", "little"])
def test_finger_ranges_match_tables(finger):
    spec = load_spec()
    joints = {j.name: j for j in spec.joints}
    for joint, (lo, hi) in TABLE_DEG.items():
        j = joints[f"{finger}_{joint}"]
        assert abs(np.degrees(j.lower) - lo) <= 0.5
        assert abs(np.degrees(j.upper) - hi) <= 0.5


def test_thumb_ranges_match_table_one():
    joints = {j.name: j for j in load_spec().joints}
    for name, span in (("thumb_cmc_abd", 53.0), ("thumb_cmc_flex", 107.0)):
        assert np.degrees(joints[name].lower) == pytest.approx(0.0, abs=0.5)
        assert np.degrees(joints[name].upper) == pytest.approx(span, abs=0.5)


def test_total_mass_is_380_grams():
    spec = load_spec()
    assert abs(sum(link.mass for link in spec.links) - 0.380) <= 0.005


def test_urdf_mimic_and_mjcf_equality(hand):
    urdf = ET.parse(hand.urdf_path).getroot()
    mimics = {
        j.get("name"): j.find("mimic") for j in urdf.iter("joint") if j.find("mimic") is not None
    }
    assert set(mimics) == {f"{f}_dip" for f in ("index", "middle", "ring", "little")}
    for name, mimic in mimics.items():
        assert mimic.get("joint") == name.replace("dip", "pip")
        assert float(mimic.get("multiplier")) == pytest.approx(0.6667)
    mjcf = ET.parse(hand.mjcf_path).getroot()
    equalities = list(mjcf.find("equality"))
    assert len(equalities) == 4
    for eq in equalities:
        assert eq.get("joint2") == eq.get("joint1").replace("dip", "pip")
        assert [float(c) for c in eq.get("polycoef").split()] == pytest.approx([0, 0.6667, 0, 0, 0])


def test_mujoco_mass_and_joints_match(hand):
    import mujoco

    model = mujoco.MjModel.from_xml_path(str(hand.mjcf_path))
    assert model.njnt == 21
    assert model.body_mass.sum() == pytest.approx(0.380, abs=1e-9)
    for joint in hand.spec.joints:
        j = model.joint(joint.name)
        assert j.range == pytest.approx([joint.lower, joint.upper])
