"""Whether an imported object stands on the table, and ``from_mesh(up="auto")``."""

import numpy as np
import pytest
import trimesh
from test_mesh_import import _load  # from_mesh and the MeshWarning messages it gave

from cyjplan import objects
from cyjplan.exceptions import InvalidInput
from cyjplan.objects.stability import resting_pose, standing_margin


def _turned(mesh, degrees, axis=(1.0, 0.0, 0.0)):
    mesh = mesh.copy()
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.radians(degrees), axis))
    return mesh


def test_a_box_on_its_long_face_stands_with_its_centre_half_its_width_inside():
    box = trimesh.creation.box([0.2, 0.1, 0.04])
    # the support is the 0.2 x 0.1 face; the centre projects onto its middle: 0.05 m from
    # the nearest (long) edge
    assert standing_margin(box) == pytest.approx(0.05, abs=1e-9)


def test_a_box_turned_45_degrees_rests_on_an_edge_and_falls():
    box = _turned(trimesh.creation.box([0.2, 0.1, 0.04]), 45.0)
    # the lowest edge is the corner (y, z) = (-0.05, -0.02) of the 0.1 x 0.04 section turned
    # 45 deg about x: at y = (-0.05 + 0.02) cos 45 = -0.0212 m from the centre of mass
    assert standing_margin(box) == pytest.approx(-0.03 / np.sqrt(2.0), abs=1e-9)
    cube = _turned(trimesh.creation.box([0.06, 0.06, 0.06]), 45.0)
    assert standing_margin(cube) == pytest.approx(0.0, abs=1e-9)  # balanced: not standing


def test_up_auto_puts_a_box_on_its_largest_face_by_the_smallest_turn(tmp_path):
    path = tmp_path / "box.stl"
    _turned(trimesh.creation.box([0.2, 0.1, 0.04]), 45.0).export(path)
    obj, warned = _load(path, 0.6, up="auto")  # STL: float32 coordinates, 1e-8 m
    assert obj.extents == pytest.approx([0.2, 0.1, 0.04], abs=1e-7)  # lying on 0.2 x 0.1
    assert standing_margin(obj.mesh) == pytest.approx(0.05, abs=1e-7)
    assert obj.up == "auto"
    assert any("rotated 45.0 deg about (-1.00, 0.00, 0.00)" in r for r in obj.repairs)
    assert any("stable resting pose" in w for w in warned)
    assert not any("would not stand on the table (" in w for w in warned)
    pose = resting_pose(_turned(trimesh.creation.box([0.2, 0.1, 0.04]), 45.0))
    assert pose.angle == pytest.approx(np.pi / 4.0)
    assert pose.rotation @ pose.rotation.T == pytest.approx(np.eye(3), abs=1e-12)


def test_a_bottle_turned_30_degrees_warns_and_auto_stands_it_up(tmp_path):
    path = tmp_path / "bottle.stl"
    bottle = trimesh.creation.cylinder(radius=0.035, height=0.2, sections=64)
    _turned(bottle, 30.0).export(path)
    obj, warned = _load(path, 0.5)
    # tipping angle atan(0.035 / 0.1) = 19.3 deg < 30: the centre of mass is outside the rim
    # point it rests on, by 0.1 sin 30 - 0.035 cos 30 = 19.7 mm
    assert standing_margin(obj.mesh) == pytest.approx(
        -(0.1 * np.sin(np.radians(30.0)) - 0.035 * np.cos(np.radians(30.0))), abs=2e-4)
    message = next(w for w in warned if "would not stand on the table" in w)
    assert "up='auto'" in message and "19.7 mm" in message
    upright, warned = _load(path, 0.5, up="auto")
    assert upright.extents[2] == pytest.approx(0.2, abs=1e-6)  # on its base: a cap is down
    assert standing_margin(upright.mesh) == pytest.approx(0.035 * np.cos(np.pi / 64), abs=1e-6)
    assert any("rotated 30.0 deg" in r for r in upright.repairs)


def test_a_standing_object_gives_no_warning_and_plus_z_stays_the_default(tmp_path):
    path = tmp_path / "standing.stl"
    trimesh.creation.cylinder(radius=0.035, height=0.2, sections=32).export(path)
    obj, warned = _load(path, 0.5)
    assert obj.up == "+z" and not warned
    assert obj.extents[2] == pytest.approx(0.2, abs=1e-7)


def test_a_y_up_mesh_read_as_z_up_is_flagged_and_stands_with_up_y_or_auto(tmp_path):
    """A cone exported y up (as pybullet's duck is): read z up it lies on its slant."""
    cone = _turned(trimesh.creation.cone(radius=0.03, height=0.08, sections=32), -90.0)
    path = tmp_path / "cone_y_up.stl"
    cone.export(path)
    _, warned = _load(path, 0.1)
    assert any("would not stand on the table" in w for w in warned)
    for up in ("+y", "auto"):
        turned, warned = _load(path, 0.1, up=up)
        assert standing_margin(turned.mesh) > 0.0
        assert not any("would not stand on the table (" in w for w in warned)


def test_a_bad_up_names_the_choices_auto_included(tmp_path):
    path = tmp_path / "box.stl"
    trimesh.creation.box([0.05, 0.05, 0.05]).export(path)
    with pytest.raises(InvalidInput, match="auto"):
        objects.from_mesh(path, mass=0.1, up="sideways")


def test_a_ball_balanced_on_a_vertex_is_not_warned_about_it_rolls(tmp_path):
    ball = trimesh.creation.icosphere(subdivisions=3, radius=0.02)
    assert standing_margin(ball) == pytest.approx(0.0, abs=1e-12)  # on its pole vertex
    path = tmp_path / "ball.stl"
    ball.export(path)
    _, warned = _load(path, 0.03)
    assert not any("would not stand" in w for w in warned)
    box = tmp_path / "box.stl"
    _turned(trimesh.creation.box([0.04, 0.04, 0.04]), 45.0).export(box)  # a cube on an edge
    _, warned = _load(box, 0.06)
    assert any("would not stand on the table (it balances on an edge or a point)" in w
               for w in warned)
