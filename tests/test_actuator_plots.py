"""Figures of the actuator and routing models, and import hygiene of the new packages."""

from __future__ import annotations

import subprocess
import sys

import pytest


def test_import_does_not_pull_in_matplotlib_or_mujoco():
    code = (
        "import sys, cyjplan.tendons, cyjplan.actuators;"
        "bad = [m for m in ('matplotlib', 'mujoco') if m in sys.modules];"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_plot_actuators_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    from cyjplan.actuators.plots import plot_actuators

    path = plot_actuators(tmp_path / "actuators.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_tendon_routing_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    from cyjplan.tendons.plots import plot_tendon_routing

    path = plot_tendon_routing(tmp_path / "fig9.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
