"""The object catalog and user meshes: real sizes, masses, closed meshes, exact surface queries."""

import dataclasses

import numpy as np
import pytest
import trimesh

from cyjplan import objects
from cyjplan.exceptions import CyjplanError, InvalidInput, MeshError, UnknownName
from cyjplan.generated import stale
from cyjplan.objects.build import generated_files

# The numbers (mm, g), independent of objects/catalog.toml.
DOCUMENTED = {
    "bottle_550ml": ((65.0, 65.0, 215.0), 570.0),
    "tennis_ball": ((67.0, 67.0, 67.0), 58.0),
    "sphere_65mm": ((65.0, 65.0, 65.0), None),
    "sphere_40mm": ((40.0, 40.0, 40.0), None),
    "marble_15mm": ((15.0, 15.0, 15.0), None),
    "credit_card": ((85.6, 54.0, 0.76), None),
    "cd_disk": ((120.0, 120.0, 1.2), None),
    "cylinder_thin": ((22.0, 22.0, None), None),
    "cylinder_medium": ((42.0, 42.0, None), None),
    "cylinder_thick": ((75.0, 75.0, None), None),
}
# Every object a posture template names (cyjplan.taxonomy), and the list.
REQUIRED = {
    "bottle_550ml", "pen", "tennis_ball", "sphere_65mm", "sphere_40mm", "mug", "credit_card",
    "key", "cd_disk", "jar_lid", "small_box", "tool_handle", "cylinder_thin", "cylinder_medium",
    "cylinder_thick", "marble_15mm",
}
NAMES = objects.catalog()


def test_catalog_has_every_required_object():
    assert REQUIRED <= set(NAMES)


def test_taxonomy_objects_are_in_the_catalog():
    taxonomy = pytest.importorskip("cyjplan.taxonomy")
    assert {p.object for p in taxonomy.postures()} <= set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_object_matches_its_catalog_record(name):
    obj = objects.load(name)
    entry = objects.catalog_entry(name)
    assert obj.name == name
    assert np.abs(obj.extents - np.array(entry.size)).max() <= 1e-3  # within 1 mm
    assert obj.mass == entry.mass
    assert obj.friction == entry.friction
    mesh = obj.mesh
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert np.abs(mesh.center_mass).max() < 1e-7  # origin at the centre of mass (0.1 um)
    # Inertia about the COM: symmetric, positive definite, triangle inequality.
    eigen = np.linalg.eigvalsh(obj.inertia)
    assert np.allclose(obj.inertia, obj.inertia.T)
    assert eigen.min() > 0 and eigen.max() <= eigen.sum() - eigen.max() + 1e-15
    radius = np.linalg.norm(mesh.vertices, axis=1).max()
    assert obj.characteristic_length == pytest.approx(radius)
    assert obj.characteristic_length >= 0.5 * obj.extents.max() - 1e-9
    assert 50.0 < obj.density < 5000.0  # [kg/m^3] a household object


@pytest.mark.parametrize("name", sorted(DOCUMENTED))
def test_documented_sizes_and_masses(name):
    size_mm, mass_g = DOCUMENTED[name]
    obj = objects.load(name)
    for measured, documented in zip(obj.extents * 1e3, size_mm, strict=True):
        if documented is not None:
            assert measured == pytest.approx(documented, abs=1.0)
    if mass_g is not None:
        assert obj.mass == pytest.approx(mass_g / 1000.0)


def test_cd_has_its_15mm_hole_and_the_mug_a_loop_handle():
    cd = objects.load("cd_disk")
    # The centre is outside the disk, 7.5 mm from the hole's rim.
    assert cd.signed_distance(np.zeros(3)) == pytest.approx(0.0075, abs=1e-4)
    assert cd.mesh.euler_number == 0  # a ring: genus 1

    mug = objects.load("mug")
    assert mug.mesh.euler_number == 0  # one handle: genus 1
    # Cup axis and base in the object frame (the cup is 82 mm wide, the handle on +x).
    x_axis = mug.bounds[0][0] + 0.041
    z_base = mug.bounds[0][2]
    centre = np.array([x_axis + 0.041 + 0.013, 0.0, z_base + 0.052])  # middle of the opening
    # A 16 mm finger along y through the opening touches nothing...
    finger = centre + np.outer(np.linspace(-0.06, 0.06, 121), [0.0, 1.0, 0.0])
    assert mug.signed_distance(finger).min() > 0.008
    # ...and the mug surrounds it in the xz-plane: cup wall, grip, upper and lower roots.
    for direction in ([1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, 0, -1]):
        ray = centre + np.outer(np.linspace(0.0, 0.05, 501), direction)
        assert mug.contains(ray).any(), direction


def test_regenerating_the_meshes_changes_nothing():
    assert stale(generated_files()) == []


def test_generation_is_deterministic():
    assert generated_files() == generated_files()


def test_load_is_cached_and_the_object_immutable():
    bottle = objects.load("bottle_550ml")
    assert objects.load("bottle_550ml") is bottle
    with pytest.raises(dataclasses.FrozenInstanceError):
        bottle.mass = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        bottle.inertia[0, 0] = 1.0


def test_unknown_name_lists_the_valid_ones():
    with pytest.raises(UnknownName) as error:
        objects.load("bottle_1l")
    assert "bottle_550ml" in str(error.value) and "mug" in error.value.valid


# --- closest points: closed-form cases -----------------------------------------------------


def _directions(n, seed=0):
    u = np.random.default_rng(seed).normal(size=(n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


@pytest.mark.parametrize("radius", [0.01, 0.0325, 0.045, 0.08])
def test_closest_points_on_a_sphere(radius):
    sphere = objects.load("sphere_65mm")
    r = 0.0325
    u = _directions(300)
    points, distances, normals = sphere.closest_points(radius * u)
    chord = 5e-5  # [m] the icosphere lies within 0.04 mm inside the true sphere
    assert np.abs(distances - (radius - r)).max() < chord
    assert np.abs(np.linalg.norm(points, axis=1) - r).max() < chord
    assert np.degrees(np.arccos(np.clip(np.sum(normals * u, axis=1), -1, 1))).max() < 3.0
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    assert (distances < 0).all() == (radius < r)


def test_closest_points_on_a_box_are_exact():
    box = objects.load("small_box")
    half = np.array([0.045, 0.0325, 0.010])
    rng = np.random.default_rng(1)
    p = rng.uniform(-2 * half, 2 * half, size=(2000, 3))
    outside = np.linalg.norm(np.maximum(np.abs(p) - half, 0.0), axis=1)
    inside = (half - np.abs(p)).min(axis=1)
    expected = np.where(outside > 0, outside, -inside)
    points, distances, normals = box.closest_points(p)
    assert np.allclose(distances, expected, atol=1e-12)
    # Outside: the normal points from the closest point to the query point.
    out = outside > 1e-6
    direction = (p[out] - points[out]) / outside[out, None]
    assert np.allclose(normals[out], direction, atol=1e-9)
    # Just outside the middle of the top face: the normal is +z.
    _, d, n = box.closest_points(np.array([0.0, 0.0, 0.011]))
    assert d == pytest.approx(0.001) and np.allclose(n, [0, 0, 1])
    # On a face: distance 0 and the face normal.
    _, d, n = box.closest_points(np.array([[0.045, 0.01, 0.0]]))
    assert abs(d[0]) < 1e-15 and np.allclose(n[0], [1, 0, 0])


def test_inside_test_agrees_with_the_volume():
    bottle = objects.load("bottle_550ml")
    rng = np.random.default_rng(2)
    lo, hi = bottle.bounds
    p = rng.uniform(lo, hi, size=(20000, 3))
    fraction = bottle.contains(p).mean()
    assert fraction * np.prod(hi - lo) == pytest.approx(bottle.volume, rel=0.03)


def test_fcl_and_coal_see_the_same_mesh():
    import coal
    import fcl

    box = objects.load("small_box")
    probe = 0.005
    centre = np.array([0.0, 0.0, 0.030])  # 20 mm above the top face (z = 10 mm)
    request = fcl.DistanceRequest()
    result = fcl.DistanceResult()
    d_fcl = fcl.distance(
        box.fcl_object(), fcl.CollisionObject(fcl.Sphere(probe), fcl.Transform(centre)),
        request, result,
    )
    d_coal = coal.distance(
        box.coal_geometry(), coal.Transform3s(), coal.Sphere(probe),
        coal.Transform3s(np.eye(3), centre), coal.DistanceRequest(), coal.DistanceResult(),
    )
    assert d_fcl == pytest.approx(0.015, abs=1e-9)
    assert d_coal == pytest.approx(0.015, abs=1e-9)
    assert box.fcl_geometry() is box.fcl_geometry()  # built once
    pose = np.eye(4)
    pose[:3, 3] = [0.0, 0.0, 0.005]  # lift the box 5 mm: 10 mm left
    moved = fcl.distance(
        box.fcl_object(pose), fcl.CollisionObject(fcl.Sphere(probe), fcl.Transform(centre)),
        request, fcl.DistanceResult(),
    )
    assert moved == pytest.approx(0.010, abs=1e-9)


# --- from_mesh: a user's file ------------------------------------------------------------------


def _box_file(tmp_path, suffix, size_mm=(30.0, 20.0, 10.0), offset_mm=(5.0, -3.0, 40.0)):
    mesh = trimesh.creation.box(extents=size_mm)
    mesh.apply_translation(offset_mm)
    path = tmp_path / f"user_box{suffix}"
    mesh.export(path)
    return path


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply"])
def test_from_mesh_reads_a_user_file_in_mm(tmp_path, suffix):
    path = _box_file(tmp_path, suffix)
    obj = objects.from_mesh(path, mass=0.05, friction=0.7, scale=0.001)
    assert obj.name == "user_box" and obj.friction == 0.7 and obj.source == str(path)
    assert np.allclose(obj.extents, [0.030, 0.020, 0.010])
    assert np.allclose(obj.frame_offset, [-0.005, 0.003, -0.040])
    assert np.allclose(obj.bounds, [[-0.015, -0.010, -0.005], [0.015, 0.010, 0.005]])
    a, b, c = 0.030, 0.020, 0.010
    m = 0.05
    assert np.allclose(
        obj.inertia, np.diag([m * (b**2 + c**2), m * (a**2 + c**2), m * (a**2 + b**2)]) / 12
    )
    assert obj.characteristic_length == pytest.approx(0.5 * np.sqrt(a**2 + b**2 + c**2))
    assert obj.signed_distance(np.array([0.0, 0.0, 0.0])) == pytest.approx(-0.005)


def test_from_mesh_fixes_an_inverted_mesh(tmp_path):
    mesh = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    mesh.invert()
    path = tmp_path / "inside_out.stl"
    mesh.export(path)
    obj = objects.from_mesh(path, mass=0.01)
    assert obj.volume == pytest.approx(6e-6)
    assert obj.signed_distance(np.zeros(3)) < 0


# --- bad meshes and bad numbers raise, with a fix in the message --------------------------------


def test_missing_file(tmp_path):
    with pytest.raises(MeshError, match="not found"):
        objects.from_mesh(tmp_path / "nothing.stl", mass=0.1)


def test_unreadable_file(tmp_path):
    path = tmp_path / "garbage.stl"
    path.write_bytes(b"\x00\x01 not a mesh at all")
    with pytest.raises(MeshError):
        objects.from_mesh(path, mass=0.1)


def test_empty_mesh(tmp_path):
    path = tmp_path / "empty.obj"
    path.write_text("# nothing here\n")
    with pytest.raises(MeshError, match="no triangles"):
        objects.from_mesh(path, mass=0.1)


def test_unsupported_format(tmp_path):
    path = tmp_path / "box.xyz"
    path.write_text("1 2 3\n")
    with pytest.raises(MeshError, match="format"):
        objects.from_mesh(path, mass=0.1)


def test_open_mesh_is_refused_by_the_object_but_repaired_by_from_mesh():
    mesh = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)  # drop one triangle
    with pytest.raises(MeshError, match="not watertight.*from_mesh"):
        objects.GraspObject("open", mesh, mass=0.01)


def test_millimetres_without_scale_are_refused(tmp_path):
    path = _box_file(tmp_path, ".stl")  # 30 mm box written in mm
    with pytest.raises(MeshError, match=r"looks in mm: pass scale=0\.001"):
        objects.from_mesh(path, mass=0.05)


def test_scaling_twice_is_refused(tmp_path):
    path = _box_file(tmp_path, ".stl", size_mm=(0.03, 0.02, 0.01), offset_mm=(0, 0, 0))
    with pytest.raises(MeshError, match="smaller than 2 mm"):
        objects.from_mesh(path, mass=0.05, scale=0.001)


def test_nan_vertices_are_refused():
    mesh = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    vertices = np.array(mesh.vertices)
    vertices[0, 0] = np.nan
    bad = trimesh.Trimesh(vertices=vertices, faces=mesh.faces, process=False)
    with pytest.raises(MeshError, match="NaN"):
        objects.GraspObject("nan_box", bad, mass=0.1)


@pytest.mark.parametrize("mass", [0.0, -1.0, float("nan"), float("inf"), "heavy"])
def test_bad_mass_is_refused(mass):
    box = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    with pytest.raises(InvalidInput, match="mass"):
        objects.GraspObject("box", box, mass=mass)


def test_grams_for_kilograms_are_refused():
    box = trimesh.creation.box(extents=(0.03, 0.02, 0.01))  # 6 cm^3
    with pytest.raises(InvalidInput, match="grams instead of kg"):
        objects.GraspObject("box", box, mass=50.0)


@pytest.mark.parametrize("friction", [-0.1, float("nan")])
def test_bad_friction_is_refused(friction):
    box = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    with pytest.raises(InvalidInput, match="friction"):
        objects.GraspObject("box", box, mass=0.01, friction=friction)


@pytest.mark.parametrize("scale", [0.0, -1.0, float("nan")])
def test_bad_scale_is_refused(tmp_path, scale):
    path = _box_file(tmp_path, ".stl")
    with pytest.raises(InvalidInput, match="scale"):
        objects.from_mesh(path, mass=0.05, scale=scale)


def test_every_error_is_a_cyjplan_error():
    assert issubclass(MeshError, CyjplanError) and issubclass(MeshError, ValueError)


def test_bad_query_points():
    sphere = objects.load("sphere_40mm")
    with pytest.raises(InvalidInput):
        sphere.closest_points(np.zeros((4, 2)))
    with pytest.raises(InvalidInput):
        sphere.closest_points(np.array([np.nan, 0.0, 0.0]))


def test_a_triangle_soup_is_welded():
    box = trimesh.creation.box(extents=(0.03, 0.02, 0.01))
    soup = trimesh.Trimesh(
        vertices=box.vertices[box.faces].reshape(-1, 3),
        faces=np.arange(3 * len(box.faces)).reshape(-1, 3),
        process=False,
    )
    assert not soup.is_watertight
    obj = objects.GraspObject("soup", soup, mass=0.01)
    assert obj.mesh.is_watertight and obj.volume == pytest.approx(6e-6)


def test_a_handle_known_by_name_is_kept_only_on_its_own_mesh():
    """The catalogue mug's bar lies in its mesh; the real set's mug (same name, its handle
    on +y, not +x) gets None from on_mesh and its own bar from find_handle."""
    from cyjplan.grasp import HANDLES
    from cyjplan.objects.real_set import load_real

    known = HANDLES["mug"]
    assert objects.on_mesh(objects.load("mug"), known) is known
    real = load_real("mug")
    assert real.name == "mug" and objects.on_mesh(real, known) is None
    found = objects.find_handle(real)
    assert objects.on_mesh(real, found) is found
    assert found.center[1] > 0.06 and np.dot(found.opening, [0.0, -1.0, 0.0]) > 0.99
    assert objects.on_mesh(real, None) is None
