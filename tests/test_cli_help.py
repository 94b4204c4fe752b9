"""What the command line shows: units in brackets, the posture ids at 80 columns."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from rich.console import Console

from cyjplan.cli.common import titled_table
from cyjplan.taxonomy import postures

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.slow  # the help texts are read from the CLI run in a subprocess


def cyjplan(*args, columns=80):
    env = dict(os.environ, COLUMNS=str(columns), PYTHONPATH=os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p))
    run = subprocess.run([sys.executable, "-m", "cyjplan.cli", *args], capture_output=True,
                         text=True, env=env, timeout=120)
    assert run.returncode == 0, run.stderr
    return run.stdout


@pytest.mark.parametrize("command, unit", [
    ("plan", "Mass [kg] of a mesh file's object"),
    ("gesture", "held at the end [s]"),
    ("send", "Link speed [bit/s]"),
])
def test_units_in_help_texts_are_shown(command, unit):
    assert unit in " ".join(cyjplan(command, "--help", columns=200).split())


def test_units_in_table_headers_are_shown():
    console = Console(width=120, record=True)
    console.print(titled_table("contacts", ("link", "x [mm]", "distance [mm]")))
    text = console.export_text()
    assert "x [mm]" in text and "distance [mm]" in text


@pytest.mark.parametrize("columns", [80, 160])
def test_postures_shows_every_id_whole(columns):
    out = cyjplan("postures", columns=columns)
    assert max(len(line) for line in out.splitlines()) <= columns
    for template in postures():
        assert template.id in out, template.id
        assert template.object in out
    assert "…" not in out
