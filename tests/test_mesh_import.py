"""User meshes as they come: several shells, holes, hull sets, unit slips, an up axis, a handle."""

import warnings

import numpy as np
import pytest
import trimesh

from cyjplan import objects
from cyjplan.exceptions import InvalidInput, MeshError, MeshWarning, MissingExtra
from cyjplan.grasp import object_parts
from cyjplan.objects import decomposition, shapes
from cyjplan.objects.mesh_checks import suggest_scale
from cyjplan.objects.mesh_repair import close_mesh


def _write(tmp_path, meshes, name="user.obj"):
    """One file holding every mesh of ``meshes`` as its own shell (an OBJ group each)."""
    path = tmp_path / name
    lines, base = [], 0
    for index, mesh in enumerate(meshes):
        lines.append(f"o shell{index}")
        lines += [f"v {x:.9f} {y:.9f} {z:.9f}" for x, y, z in mesh.vertices]
        lines += [f"f {a + base + 1} {b + base + 1} {c + base + 1}" for a, b, c in mesh.faces]
        base += len(mesh.vertices)
    path.write_text("\n".join(lines) + "\n")
    return path


def _load(path, mass, **options):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        obj = objects.from_mesh(path, mass=mass, **options)
    return obj, [str(w.message) for w in caught if issubclass(w.category, MeshWarning)]


def _box(size, center=(0.0, 0.0, 0.0)):
    box = trimesh.creation.box(extents=size)
    box.apply_translation(center)
    return box


# --- several shells: one solid, the union's volume -----------------------------------------------


def test_two_overlapping_spheres_have_the_volume_of_their_union(tmp_path):
    r, d = 0.02, 0.02  # [m] radius and centre distance: the lens is 5 pi r^3 / 12
    spheres = [trimesh.creation.icosphere(subdivisions=5, radius=r) for _ in range(2)]
    spheres[1].apply_translation([d, 0.0, 0.0])
    obj, said = _load(_write(tmp_path, spheres), mass=0.05)
    lens = np.pi * (4 * r + d) * (2 * r - d) ** 2 / 12
    union = 2 * 4 / 3 * np.pi * r**3 - lens
    assert obj.volume == pytest.approx(union, rel=2e-3)  # the icospheres' facets: -0.1 %
    assert obj.volume < 0.9 * sum(s.volume for s in spheres)  # not the summed volume
    assert obj.mesh.is_watertight and obj.repairs and "union" in said[0]
    assert np.allclose(obj.frame_offset, [-d / 2, 0.0, 0.0], atol=1e-6)  # symmetric: the middle
    assert obj.signed_distance(np.zeros(3)) == pytest.approx(-np.sqrt(r**2 - (d / 2) ** 2),
                                                             abs=2e-4)  # the waist, not a seam


def test_a_hollow_ball_keeps_its_cavity():
    outer = trimesh.creation.icosphere(subdivisions=4, radius=0.03)
    inner = trimesh.creation.icosphere(subdivisions=4, radius=0.02)
    inner.invert()  # a cavity: its triangles face inwards
    closed = close_mesh(trimesh.util.concatenate([outer, inner]), "hollow")
    assert closed.mesh.volume == pytest.approx(outer.volume + inner.volume, rel=1e-6)


def test_a_hull_set_is_one_object_whose_parts_are_the_hulls(tmp_path):
    boxes = [_box((0.06, 0.02, 0.02)), _box((0.02, 0.06, 0.02), (0.02, 0.0, 0.0)),
             _box((0.02, 0.02, 0.04), (0.02, 0.0, 0.01))]
    obj, said = _load(_write(tmp_path, boxes, "hulls_vhacd.obj"), mass=0.02)
    # Inclusion-exclusion over the three axis-aligned boxes [m^3]:
    a, b, c = 24e-6, 24e-6, 16e-6
    ab, ac, bc, abc = 8e-6, 8e-6, 8e-6, 8e-6
    assert obj.volume == pytest.approx(a + b + c - ab - ac - bc + abc, rel=1e-9)
    engine = trimesh.boolean.union(boxes, engine="manifold")
    assert obj.volume == pytest.approx(engine.volume, rel=1e-6)  # trimesh: float32 vertices
    assert len(obj.hulls) == 3 and "3 convex hulls" in said[0]
    parts = object_parts.part_points(obj)
    assert len(parts) == 3 and len(object_parts.convex_parts(obj)) == 3
    corners = {tuple(np.round(np.sort(p, axis=0), 9).ravel()) for p in parts}
    for box in boxes:  # the hulls are the boxes, moved to the object frame
        moved = np.sort(np.asarray(box.vertices) + obj.frame_offset, axis=0)
        assert tuple(np.round(moved, 9).ravel()) in corners


# --- open meshes: holes filled, or a watertight rebuild ------------------------------------------


def test_a_missing_triangle_is_filled_exactly(tmp_path):
    box = _box((0.03, 0.02, 0.01))
    box.update_faces(np.arange(len(box.faces)) != 0)
    obj, said = _load(_write(tmp_path, [box]), mass=0.006)
    assert obj.volume == pytest.approx(6e-6, rel=1e-9)
    assert said and "closed 1 hole" in said[0] and obj.repairs == tuple(
        s.removeprefix(f"mesh {tmp_path / 'user.obj'}: ") for s in said)


def test_a_mesh_no_fan_closes_is_rebuilt_watertight(tmp_path):
    box = _box((0.03, 0.02, 0.01))
    faces = np.asarray(box.faces)
    corner = faces[0, 0]
    # two holes that meet at one corner: a fan over their joint boundary pinches that corner
    others = [i for i in range(1, len(faces)) if corner in faces[i]
              and not set(faces[i]) & (set(faces[0]) - {corner})]
    box.update_faces(~np.isin(np.arange(len(faces)), [0, others[0]]))
    obj, said = _load(_write(tmp_path, [box]), mass=0.006)
    assert obj.mesh.is_watertight and "rebuilt" in said[0]
    assert obj.volume == pytest.approx(6e-6, rel=0.03)  # its edges rounded by about a cell
    face_centres = np.array([[0.015, 0, 0], [0, 0.01, 0], [0, 0, 0.005], [0, 0, -0.005]])
    distance = obj.signed_distance(face_centres + obj.frame_offset)
    assert np.abs(distance).max() < 1e-4  # flat faces land where they were, within 0.1 mm


def test_a_flat_sheet_is_refused(tmp_path):
    sheet = trimesh.Trimesh([[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0], [0.05, 0.05, 0]],
                            [[0, 1, 2], [1, 3, 2]])
    with pytest.raises(MeshError, match="no volume"):
        objects.from_mesh(_write(tmp_path, [sheet]), mass=0.01)


# --- units and density ---------------------------------------------------------------------------


def test_a_stone_in_decimetres_is_refused_with_the_scale_that_fixes_it(tmp_path):
    stone = _box((4.96, 4.96, 1.73))  # a 49.6 mm stone written in cm, read as m: 4.96 m
    path = _write(tmp_path, [stone])
    with pytest.raises(MeshError, match=r"larger than.*in cm.*scale=0\.01\b"):
        objects.from_mesh(path, mass=0.1)
    stone.apply_scale(0.1)  # written in dm: 496 mm at 0.1 kg, 2.4 kg/m^3, the stone
    path = _write(tmp_path, [stone])
    with pytest.raises(InvalidInput, match=r"lighter than any solid.*dm.*scale=0\.1\b"):
        objects.from_mesh(path, mass=0.1)
    obj, said = _load(path, mass=0.1, scale=0.1)
    assert obj.density == pytest.approx(0.1 / (0.0496**2 * 0.0173)) and not said


def test_an_unusual_density_warns_and_an_impossible_one_is_refused(tmp_path):
    path = _write(tmp_path, [_box((0.1, 0.1, 0.1))])  # 1 litre
    _, said = _load(path, mass=0.02)  # 20 kg/m^3: a foam, possible
    assert len(said) == 1 and "lighter than ordinary objects" in said[0]
    _, said = _load(path, mass=0.5)
    assert not said
    with pytest.raises(InvalidInput, match="grams instead of kg"):
        objects.from_mesh(path, mass=30.0)  # 30 000 kg/m^3


def test_the_suggested_scale_explains_size_and_density():
    assert suggest_scale(0.496, 0.0284, 0.057) == ("in dm", 0.1)  # the stone: 2 kg/m^3
    assert suggest_scale(8.0, 26.3, 0.1) == ("in cm", 0.01)
    explanation, factor = suggest_scale(80.0, 0.2, None)
    assert explanation == "in mm" and factor == 0.001
    assert suggest_scale(0.1, 1e-3, 0.5) is None  # a plausible 1 litre at 500 kg/m^3


# --- the up axis ---------------------------------------------------------------------------------


@pytest.mark.parametrize("up", ["+z", "-z", "+y", "-y", "+x", "-x"])
def test_up_rotation_turns_the_axis_to_plus_z(up):
    R = objects.up_rotation(up)
    axis = {"x": 0, "y": 1, "z": 2}[up[1]]
    given = np.eye(3)[axis] * (1.0 if up[0] == "+" else -1.0)
    assert np.allclose(R @ given, [0, 0, 1]) and np.allclose(R.T @ R, np.eye(3))
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_a_y_up_mesh_stands_on_z(tmp_path):
    # an L: a 10 x 40 x 20 mm bar with a 10 mm block at its +y end on +x
    shape = [_box((0.01, 0.04, 0.02)), _box((0.01, 0.01, 0.02), (0.01, 0.015, 0.0))]
    path = _write(tmp_path, shape)
    plain, _ = _load(path, mass=0.01)
    turned, _ = _load(path, mass=0.01, up="+y")
    assert np.allclose(turned.extents, plain.extents[[0, 2, 1]])
    R = objects.up_rotation("+y")
    assert np.allclose(turned.mesh.bounds.mean(axis=0), R @ plain.mesh.bounds.mean(axis=0))
    assert turned.mesh.bounds.mean(axis=0)[2] < 0  # the block (the mass) went up to +z
    with pytest.raises(InvalidInput, match=r"up must be one of"):
        objects.from_mesh(path, mass=0.01, up="y")


# --- a handle found from the mesh ----------------------------------------------------------------


def _mug(gap=0.025, bend=0.015):
    """A mug unlike the catalog's: 80 x 95 mm, its handle's bar 11 mm thick, 25 mm clear."""
    return shapes.mug(outer_diameter=0.080, height=0.095, wall=0.005, base=0.007,
                      handle_width=0.015, handle_thickness=0.011, handle_gap=gap,
                      handle_z=(0.018, 0.083), handle_bend_radius=bend, sections=64)


@pytest.mark.parametrize("turn", [0.0, 90.0])
def test_a_mug_handle_is_found_where_it_is(tmp_path, turn):
    mesh = _mug()
    R = trimesh.transformations.rotation_matrix(np.radians(turn), [0, 0, 1])
    mesh.apply_transform(R)
    obj, _ = _load(_write(tmp_path, [mesh], "cup.obj"), mass=0.3)
    handle = objects.find_handle(obj)
    grip = R[:3, :3] @ [0.040 + 0.025 + 0.0055, 0.0, 0.5 * (0.018 + 0.083)]  # centre line
    assert np.linalg.norm(np.array(handle.center) - (grip + obj.frame_offset)) < 0.0015
    assert np.allclose(np.abs(handle.axis), [0, 0, 1])
    towards_cup = -R[:3, :3] @ [1.0, 0.0, 0.0]
    assert np.dot(handle.opening, towards_cup) > 0.99


def test_the_catalog_mug_handle_is_found_at_its_catalog_place():
    from cyjplan.grasp import HANDLES

    found, known = objects.find_handle(objects.load("mug")), HANDLES["mug"]
    assert np.linalg.norm(np.subtract(found.center, known.center)) < 0.002
    assert np.allclose(found.axis, known.axis) and np.dot(found.opening, known.opening) > 0.99


@pytest.mark.parametrize("name, match", [("sphere_40mm", "no through-hole"),
                                         ("cd_disk", "no handle bar")])
def test_no_handle_asks_for_one(name, match):
    with pytest.raises(InvalidInput, match=f"{match}.*handle=Handle"):
        objects.find_handle(objects.load(name))


def test_a_handle_too_close_to_the_body_is_refused(tmp_path):
    obj, _ = _load(_write(tmp_path, [_mug(gap=0.008, bend=0.012)]), mass=0.3)  # no finger fits
    with pytest.raises(InvalidInput, match="no handle bar"):
        objects.find_handle(obj)


# --- convex decomposition of a concave mesh ------------------------------------------------------


def _l_shape():
    return trimesh.boolean.union([_box((0.06, 0.02, 0.02)), _box((0.02, 0.06, 0.02),
                                                                 (0.02, 0.02, 0.0))],
                                 engine="manifold")


def test_coacd_without_the_extra_says_how_to_install_it(monkeypatch, tmp_path):
    import builtins

    monkeypatch.setenv("CYJPLAN_CACHE", str(tmp_path))
    real_import = builtins.__import__

    def no_coacd(name, *args, **kwargs):
        if name == "coacd":
            raise ImportError("No module named 'coacd'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_coacd)
    with pytest.raises(MissingExtra, match=r"cyjplan\[coacd\]"):
        decomposition.coacd_hulls(_l_shape())


def test_coacd_parts_cover_a_concave_mesh_and_are_cached(monkeypatch, tmp_path):
    coacd = pytest.importorskip("coacd")
    monkeypatch.setenv("CYJPLAN_CACHE", str(tmp_path))
    mesh = _l_shape()
    hulls = decomposition.coacd_hulls(mesh)
    assert len(hulls) >= 2
    assert sum(trimesh.convex.convex_hull(h).volume for h in hulls) < 1.1 * mesh.convex_hull.volume
    assert sum(trimesh.convex.convex_hull(h).volume for h in hulls) == pytest.approx(
        mesh.volume, rel=0.1)  # two boxes' worth, not their hull's
    stored = list((tmp_path / "coacd").glob("*.npz"))
    assert len(stored) == 1 and decomposition.mesh_key(mesh, 0.05) in stored[0].name

    def fail(*args, **kwargs):
        raise AssertionError("the cache was not used")

    monkeypatch.setattr(coacd, "run_coacd", fail)
    again = decomposition.coacd_hulls(mesh)
    assert all(np.array_equal(a, b) for a, b in zip(hulls, again, strict=True))


def test_a_decomposition_asked_for_at_import_gives_the_parts(monkeypatch, tmp_path):
    pytest.importorskip("coacd")
    monkeypatch.setenv("CYJPLAN_CACHE", str(tmp_path))
    path = _write(tmp_path, [_l_shape()], "l_shape.obj")
    obj, _ = _load(path, mass=0.02, decomposition="coacd")
    parts = object_parts.part_points(obj)
    assert len(obj.hulls) >= 2 and all(a is b for a, b in zip(parts, obj.hulls, strict=True))
    volume = sum(trimesh.convex.convex_hull(h).volume for h in obj.hulls)
    assert volume == pytest.approx(obj.volume, rel=0.1)  # the L, not its hull (1.5 times)
    plain, _ = _load(path, mass=0.02)
    assert plain.hulls == ()
    with pytest.raises(InvalidInput, match="decomposition must be"):
        objects.from_mesh(path, mass=0.02, decomposition="vhacd")


def test_an_unknown_decomposition_method_is_refused():
    with pytest.raises(InvalidInput, match="valid: auto, slabs, coacd"):
        object_parts.part_points(objects.load("mug"), method="vhacd")


def test_a_user_mug_is_hooked_by_the_handle_found_in_its_mesh(tmp_path):
    from cyjplan.grasp import plan_grasp, problems
    from cyjplan.hand import load_hand
    from cyjplan.taxonomy import posture

    mesh = _mug()
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 0, 1]))
    obj, _ = _load(_write(tmp_path, [mesh], "user_mug.obj"), mass=0.3)
    grasp = plan_grasp(load_hand(), obj, "schlesinger/hook", seeds=4, raise_on_failure=False)
    assert problems(grasp, posture("schlesinger/hook")) == [] and grasp.resists_load
