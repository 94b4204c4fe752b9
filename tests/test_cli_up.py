"""``--up`` of the commands that read a mesh file, run as the real executable."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from cyjplan.cli.common import UpAxis
from cyjplan.objects.mesh_import import UP_CHOICES

ROOT = Path(__file__).resolve().parents[1]


def cyjplan(*args, timeout=300):
    env = dict(os.environ, COLUMNS="120", PYTHONPATH=os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p))
    return subprocess.run([sys.executable, "-m", "cyjplan.cli", *args], capture_output=True,
                          text=True, env=env, timeout=timeout)


@pytest.fixture(scope="module")
def can_y_up(tmp_path_factory):
    """A 70 mm x 120 mm can in mm whose axis (its up) is the file's y axis."""
    mesh = trimesh.creation.cylinder(radius=35.0, height=120.0, sections=48)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2.0, (1.0, 0.0, 0.0)))
    path = tmp_path_factory.mktemp("mesh") / "can_y.stl"
    mesh.export(path)
    return path


def test_the_cli_choices_are_the_librarys():
    assert tuple(axis.value for axis in UpAxis) == UP_CHOICES


@pytest.mark.parametrize("command", ["plan", "validate", "view"])
def test_help_lists_every_up_choice(command):
    run = cyjplan(command, "--help")
    assert run.returncode == 0, run.stderr
    assert "<+z|-z|+y|-y|+x|-x|auto>" in run.stdout


def test_plan_a_y_up_mesh_stands_it_up_and_records_up_in_the_grasp_file(can_y_up, tmp_path):
    out = tmp_path / "grasp.json"
    run = cyjplan("plan", str(can_y_up), "schlesinger/cylindrical", "--scale", "0.001",
                  "--mass", "0.15", "--up=+y", "--json", str(out))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "force closure True" in run.stdout
    assert "Traceback" not in run.stderr
    assert "would not stand" not in run.stderr  # upright, a can stands
    reference = json.loads(out.read_text())["object"]
    assert (reference["up"], reference["scale"], reference["decomposition"]) == ("+y", 0.001,
                                                                                None)


@pytest.mark.parametrize("command", ["plan", "validate"])
def test_a_bad_up_is_a_usage_error_naming_the_choices(can_y_up, command):
    run = cyjplan(command, str(can_y_up), "schlesinger/cylindrical", "--up", "sideways")
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert "'sideways' is not one of" in run.stderr and "'auto'" in run.stderr
