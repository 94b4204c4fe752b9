"""The command line: tables, rendering, errors."""

import numpy as np
from PIL import Image
from typer.testing import CliRunner

from cyjplan.cli import app

runner = CliRunner()


def test_info_prints_every_joint(hand):
    result = runner.invoke(app, ["info"])
    assert result.exit_code == 0, result.output
    for name in hand.joint_names:
        assert name in result.output
    assert "0.6667 x index_pip" in result.output


def _hand_pixels(path):
    image = np.asarray(Image.open(path).convert("RGB")).astype(int)
    background = image[0, -1]
    return np.mean(np.abs(image - background).sum(axis=2) > 60)


def test_render_writes_a_picture_of_the_hand(tmp_path):
    out = tmp_path / "fist.png"
    result = runner.invoke(app, ["render", "--pose", "open", "--pose", "fist", "-o", str(out)])
    assert result.exit_code == 0, result.output
    image = Image.open(out)
    assert image.size == (960, 960)
    assert 0.03 < _hand_pixels(out) < 0.6


def test_render_unknown_pose_names_the_valid_ones(tmp_path):
    result = runner.invoke(app, ["render", "--pose", "nope", "-o", str(tmp_path / "x.png")])
    assert result.exit_code != 0
    assert "fist" in str(result.exception) or "fist" in result.output


def test_python_m_runs_the_script():
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "cyjplan.cli", "--help"], capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stderr
    for command in ("info", "plan", "send", "bench", "plot", "firmware"):
        assert command in run.stdout
