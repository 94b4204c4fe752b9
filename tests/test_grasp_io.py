"""Grasps and grasp sets as data: exact round trips, named errors, the DexGraspNet/Bench layouts."""

import json
import subprocess
import sys
from dataclasses import fields, replace

import numpy as np
import pytest

from cyjplan.grasp import (
    Grasp,
    GraspFormatError,
    GraspSet,
    ObjectReference,
    read_grasp,
)

OBJECT, POSTURE = "bottle_550ml", "schlesinger/cylindrical"


@pytest.fixture(scope="module")
def planned(plans):
    return plans.motion(OBJECT, POSTURE)


def assert_same(a, b):
    """Every field equal, arrays exactly (NaN where NaN)."""
    for f in fields(type(a)):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and x.dtype == y.dtype, f.name
            assert np.array_equal(x, y, equal_nan=True), f.name
        elif isinstance(x, tuple) and x and hasattr(x[0], "__dataclass_fields__"):
            assert len(x) == len(y), f.name
            for u, v in zip(x, y, strict=True):
                assert_same(u, v)
        elif hasattr(x, "__dataclass_fields__"):
            assert_same(x, y)
        else:
            assert x == y, f.name
            assert type(x) is type(y) or isinstance(x, bool | np.bool_), f.name


def test_grasp_round_trip_is_exact(hand, planned, tmp_path):
    grasp, motion = planned
    path = grasp.save(tmp_path / "g.json", hand, motion=motion)
    assert_same(grasp, Grasp.load(path))
    record = read_grasp(path)
    assert record.q_names == hand.q_names
    assert record.channels == tuple(c.name for c in hand.channels)
    assert record.object == ObjectReference.of(OBJECT)
    assert record.object.catalog and record.object.load().name == OBJECT
    assert set(record.states) == {"pregrasp", "grasp", "squeeze"}
    q, wrist = record.states["grasp"]
    np.testing.assert_array_equal(q, grasp.q)
    np.testing.assert_allclose(wrist, grasp.wrist, atol=1e-12)  # the motion's interpolated pose
    # the pre-grasp is more open than the grasp, the squeeze more closed
    assert record.states["pregrasp"][0].sum() < grasp.q.sum() < record.states["squeeze"][0].sum()


def test_grasp_file_states_units_and_names(hand, planned, tmp_path):
    grasp, _ = planned
    document = json.loads(grasp.save(tmp_path / "g.json", hand).read_text())
    assert document["format"] == "cyjplan.grasp" and document["version"] == 1
    assert document["units"]["length"] == "m" and document["units"]["angle"] == "rad"
    assert list(document["q_by_name"]) == list(hand.q_names)
    assert document["q_by_name"]["index_mcp"] == grasp.q[hand.q_names.index("index_mcp")]
    np.testing.assert_array_equal(np.array(document["object"]["pose"]),
                                  grasp.object_pose.homogeneous)
    assert document["capacity"]["max_object_mass"] == grasp.max_object_mass
    assert document["states"] == {}
    assert len(document["contacts"]["links"]) == len(grasp.contacts)


@pytest.mark.parametrize(
    ("edit", "where"),
    [
        (lambda d: d.update(format="other"), "format"),
        (lambda d: d.update(version=2), "version"),
        (lambda d: d.pop("wrist"), "wrist"),
        (lambda d: d.update(q=d["q"][:-1]), "q"),
        (lambda d: d["contacts"]["points"].pop(), "contacts.points"),
        (lambda d: d["quality"].update(mu="high"), "quality.mu"),
        (lambda d: d["allocation"].update(tensions=[[0.0]]), "allocation.tensions"),
        (lambda d: d.update(force_closure="yes"), "force_closure"),
        (lambda d: d["object"].pop("mass"), "object.mass"),
    ],
)
def test_bad_grasp_files_name_the_field(hand, planned, tmp_path, edit, where):
    document = json.loads(planned[0].save(tmp_path / "g.json", hand).read_text())
    edit(document)
    (tmp_path / "bad.json").write_text(json.dumps(document))
    with pytest.raises(GraspFormatError) as error:
        Grasp.load(tmp_path / "bad.json")
    assert error.value.where == where


def test_unreadable_grasp_file(tmp_path):
    (tmp_path / "x.json").write_text("{not json")
    with pytest.raises(GraspFormatError, match="cannot read"):
        Grasp.load(tmp_path / "x.json")


@pytest.fixture(scope="module")
def grasp_set(hand, planned):
    grasp, motion = planned
    other = replace(grasp, q=grasp.q * 0.9, feasible=False)
    return GraspSet.from_grasps([other, grasp, grasp], hand.q_names, motions=[motion] * 3)


def test_grasp_set_arrays_and_best(hand, planned, grasp_set):
    grasp, _ = planned
    assert len(grasp_set) == 3
    assert grasp_set.q.shape == (3, hand.nq) and grasp_set.wrist.shape == (3, 4, 4)
    assert grasp_set.capacity[1] == grasp.max_object_mass
    assert grasp_set.best_index == 2  # feasible ones first; equal quality: the last
    np.testing.assert_array_equal(grasp_set.best().q, grasp.q)
    assert len(grasp_set[1:]) == 2 and grasp_set[0].feasible is False
    with pytest.raises(ValueError):
        grasp_set.q[0, 0] = 1.0


def test_grasp_set_round_trip_is_exact(grasp_set, tmp_path):
    loaded = GraspSet.load(grasp_set.save(tmp_path / "set.npz"))
    assert_same(grasp_set, loaded)
    np.load(tmp_path / "set.npz", allow_pickle=False)  # no pickles inside


def test_grasp_set_bad_file(grasp_set, tmp_path):
    path = grasp_set.save(tmp_path / "set.npz")
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files if k != "quality"}
    np.savez(tmp_path / "bad.npz", **arrays)
    with pytest.raises(GraspFormatError) as error:
        GraspSet.load(tmp_path / "bad.npz")
    assert error.value.where == "quality"


def test_dexgraspnet_layout_loads_with_numpy_alone(grasp_set, tmp_path):
    path = grasp_set.to_dexgraspnet(tmp_path)
    script = (
        "import sys, numpy as np\n"
        f"d = np.load({str(path)!r}, allow_pickle=True).item()\n"
        "assert d['trans'].shape == (3, 3) and d['rot'].shape == (3, 3, 3)\n"
        "assert d['joint_angles'].shape == (3, 17) and d['scale'] == 1.0\n"
        "assert not [m for m in sys.modules if m.split('.')[0] in ('cyjplan', 'pinocchio')]\n"
        "print(d['trans'][1].tolist())"
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True).stdout
    offset = np.array(grasp_set.object.frame_offset)
    assert json.loads(out) == (grasp_set.wrist[1, :3, 3] - offset).tolist()


def test_dexgraspbench_layout(grasp_set, tmp_path):
    paths = grasp_set.to_dexgraspbench(tmp_path)
    assert len(paths) == 3 and paths[0].parent.name == OBJECT
    data = np.load(paths[1], allow_pickle=True).item()
    assert set(data) == {"obj_path", "obj_scale", "obj_pose", "pregrasp_qpos", "grasp_qpos",
                         "squeeze_qpos"}
    np.testing.assert_array_equal(data["grasp_qpos"][7:], grasp_set.q[1])
    np.testing.assert_array_equal(data["squeeze_qpos"][7:], grasp_set.squeeze_q[1])
    w, x, y, z = data["grasp_qpos"][3:7]
    import pinocchio as pin

    rotation = pin.Quaternion(w, x, y, z).toRotationMatrix()
    np.testing.assert_allclose(rotation, grasp_set.wrist[1, :3, :3], atol=1e-12)
    no_states = replace(grasp_set, pregrasp_q=None, pregrasp_wrist=None, squeeze_q=None,
                        squeeze_wrist=None)
    with pytest.raises(ValueError, match="motions"):
        no_states.to_dexgraspbench(tmp_path)


def test_a_mesh_file_in_mm_is_referenced_with_its_scale(tmp_path):
    import trimesh

    from cyjplan.objects import from_mesh

    mesh = trimesh.creation.cylinder(radius=33.0, height=120.0, sections=48)
    mesh.apply_translation((5.0, -2.0, 60.0))  # off-centre: the object frame is shifted
    mesh.export(tmp_path / "can_mm.stl")
    obj = from_mesh(tmp_path / "can_mm.stl", 0.3, scale=0.001)
    reference = ObjectReference.of(obj)  # the scale found from the file
    assert not reference.catalog and reference.scale == 0.001
    again = ObjectReference.from_dict(json.loads(json.dumps(reference.to_dict())))
    assert again == reference
    reloaded = again.load()
    np.testing.assert_array_equal(reloaded.mesh.vertices, obj.mesh.vertices)
    np.testing.assert_allclose(reference.frame_offset, (-0.005, 0.002, -0.06), atol=1e-9)
    assert ObjectReference.of(obj, scale=0.002).scale == 0.002  # what the caller says wins


@pytest.mark.parametrize("up", ["+y", "auto"])
def test_a_turned_mesh_reloads_turned_the_same_way(tmp_path, up):
    import warnings

    import trimesh

    from cyjplan.exceptions import MeshWarning
    from cyjplan.objects import from_mesh

    mesh = trimesh.creation.box(extents=(40.0, 120.0, 60.0))  # mm, y-up: 120 mm tall
    mesh.apply_translation((3.0, 60.0, -1.0))
    mesh.export(tmp_path / "box_y_up.stl")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshWarning)  # up="auto" warns the turn it makes
        obj = from_mesh(tmp_path / "box_y_up.stl", 0.3, scale=0.001, up=up)
    reference = ObjectReference.of(obj)
    assert (reference.up, reference.decomposition, reference.scale) == (up, None, 0.001)
    again = ObjectReference.from_dict(json.loads(json.dumps(reference.to_dict())))
    assert again == reference
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshWarning)
        reloaded = again.load()
    assert reloaded.up == up
    np.testing.assert_allclose(reloaded.mesh.vertices, obj.mesh.vertices, atol=1e-12)
    if up == "+y":  # +y -> +z: the 120 mm side stands up
        np.testing.assert_allclose(reloaded.extents, (0.04, 0.06, 0.12), atol=1e-7)


def test_an_old_grasp_file_without_up_loads_as_plus_z(tmp_path):
    import trimesh

    trimesh.creation.box(extents=(0.04, 0.05, 0.06)).export(tmp_path / "box.stl")
    old = {"name": "box", "catalog": False, "mesh": str(tmp_path / "box.stl"), "scale": 1.0,
           "mass": 0.1, "friction": 0.5, "frame_offset": [0.0, 0.0, 0.0]}
    reference = ObjectReference.from_dict(old)
    assert (reference.up, reference.decomposition) == ("+z", None)
    np.testing.assert_allclose(reference.load().extents, (0.04, 0.05, 0.06), atol=1e-7)
    with pytest.raises(GraspFormatError, match="object.up"):
        ObjectReference.from_dict({**old, "up": 3})
