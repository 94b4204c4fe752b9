"""The real-object benchmark set: its catalogue, meshes, loader and README table."""

from __future__ import annotations

import math
import os
import re

import numpy as np
import pytest
import trimesh

from cyjplan.exceptions import ModelError, UnknownName
from cyjplan.objects import objects_dir
from cyjplan.objects.real_set import REPAIRS, load_real, real_dir, real_object, real_objects
from cyjplan.taxonomy import posture

OBJECTS = real_objects()
NAMES = [o.name for o in OBJECTS]
SOURCES = {"robosuite 1.5.2": ("MIT", "robosuite/"), "pybullet 3.2.7": ("Zlib", "pybullet_data/")}


def test_the_set_has_at_least_20_objects_with_2_or_3_postures_each():
    assert len(OBJECTS) >= 20 and len(set(NAMES)) == len(NAMES)
    assert all(2 <= len(o.postures) <= 3 for o in OBJECTS)
    assert sum(len(o.postures) for o in OBJECTS) >= 40


@pytest.mark.parametrize("name", NAMES)
def test_each_object_loads_through_from_mesh_closed_centred_at_its_real_size(name):
    entry = real_object(name)
    obj = load_real(name)
    assert obj.mesh.is_watertight and len(obj.mesh.split(only_watertight=False)) == 1
    assert obj.mass == entry.mass and obj.friction == entry.friction
    # The committed file is already in the object frame: centred on its centre of mass.
    raw = trimesh.load(entry.mesh_path, force="mesh")
    assert np.linalg.norm(raw.center_mass) < 1e-5
    np.testing.assert_allclose(raw.extents, entry.size, atol=5e-4)  # the file's frame
    if entry.up == "+z":
        np.testing.assert_allclose(obj.extents, entry.size, atol=5e-4)
    else:  # turned onto its resting pose: the same solid
        assert obj.volume == pytest.approx(raw.volume, rel=1e-6)
    # A hand this size grasps it: 40-120 mm across (its middle extent: the span a grasp
    # closes on), nothing longer than 250 mm, 10-600 g.
    across = sorted(entry.size)[1]
    assert 0.040 <= across <= 0.120 and max(entry.size) <= 0.250
    assert 0.010 <= entry.mass <= 0.600
    # Plausible density: from foam and bread (~0.1 g/cm3) to stone (~2.7 g/cm3).
    density = entry.mass / obj.volume
    assert 50.0 <= density <= 3000.0, f"{name}: {density:.0f} kg/m3"
    assert 0.2 <= entry.friction <= 1.2


@pytest.mark.parametrize("name", NAMES)
def test_each_object_rests_on_the_table_as_loaded(name):
    """No object topples before the hand comes (the simulator reports that as a failure)."""
    from cyjplan.objects import is_round, stands

    mesh = load_real(name).mesh
    assert stands(mesh) or is_round(mesh), f"{name} would topple; give it up = \"auto\""


@pytest.mark.parametrize("name", NAMES)
def test_each_object_states_its_source_licence_repair_and_postures(name):
    entry = real_object(name)
    licence, prefix = SOURCES[entry.package]
    assert entry.license == licence and entry.mesh.startswith(prefix)
    assert entry.repair in REPAIRS and entry.repair_reason
    for posture_id in entry.postures:
        assert posture(posture_id).id == posture_id  # in the taxonomy
    assert entry.mesh_path.stat().st_size < 300_000
    assert all(abs(r) <= math.pi for r in entry.rotation)


def test_the_readme_table_lists_every_object_with_its_numbers():
    text = (objects_dir() / "README.md").read_text()
    rows = {m.group(1): m.group(0) for m in re.finditer(r"^\| `([a-z_0-9]+)` \|.*$", text,
                                                        re.MULTILINE)}
    for entry in OBJECTS:
        row = rows.get(entry.name)
        assert row is not None, f"objects/README.md lacks a row for {entry.name}"
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert entry.package in cells[2] and entry.mesh in cells[2]
        assert cells[3] == entry.license
        assert cells[4] == " x ".join(f"{v * 1e3:g}" for v in entry.size)
        assert float(cells[5]) == pytest.approx(entry.mass * 1e3)
        assert float(cells[6]) == pytest.approx(entry.friction)
        assert all(p in cells[8] for p in entry.postures)
    assert (real_dir() / "LICENSE-robosuite.txt").read_text().startswith("MIT License")
    assert "zlib" in (real_dir() / "LICENSE-pybullet.txt").read_text()


def test_an_unknown_object_names_the_valid_ones():
    with pytest.raises(UnknownName, match="lemon"):
        real_object("lemmon")


def test_a_bad_catalogue_entry_is_refused(monkeypatch):
    from cyjplan.objects import real_set

    good = dict(description="x", package="p", license="MIT", mesh="m", rotate_deg=[0, 0, 0],
                size_mm=[50, 50, 50], mass_g=10, friction=0.5, repair="weld",
                repair_reason="r", postures=["schlesinger/spherical"])
    assert real_set._entry("x", good).size == (0.05, 0.05, 0.05)
    with pytest.raises(ModelError, match="lacks mass_g"):
        real_set._entry("x", {k: v for k, v in good.items() if k != "mass_g"})
    with pytest.raises(ModelError, match="repair 'glue' is not one of weld, union, hull"):
        real_set._entry("x", {**good, "repair": "glue"})
    with pytest.raises(ModelError, match="size_mm needs 3 numbers"):
        real_set._entry("x", {**good, "size_mm": [50, 50]})


SRC = os.environ.get("CYJPLAN_REAL_SRC")


@pytest.mark.skipif(not SRC, reason="set CYJPLAN_REAL_SRC to the unpacked robosuite and "
                                    "pybullet wheels' folder")
def test_the_build_script_regenerates_the_committed_meshes():
    from cyjplan.objects.real_build import main

    assert main([str(SRC), "--check"]) == 0
