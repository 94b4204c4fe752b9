"""The command line's tendon and actuator parts: the channel table and the two figures."""

import pytest
from PIL import Image
from typer.testing import CliRunner

from cyjplan.cli import app
from cyjplan.tendons.channels import channel_names

runner = CliRunner()


def test_info_prints_the_channel_table_after_the_joints():
    result = runner.invoke(app, ["info"], env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    for name in channel_names():
        assert name in result.output
    assert result.output.index("thumb_ip") < result.output.index("thumb_flex_proximal")
    assert "32 channels: 15 motor + 17 SMA" in result.output
    assert "travel [mm]" in result.output and "max tension [N]" in result.output
    assert "18.88" in result.output  # the middle flexors' travel, the tightest fit
    assert "60.17" in result.output and "58.52" in result.output


def test_plot_tendons_writes_fig_9(tmp_path):
    out = tmp_path / "figures" / "fig9.png"
    result = runner.invoke(app, ["plot", "tendons", "-o", str(out)])
    assert result.exit_code == 0, result.output
    with Image.open(out) as image:
        assert image.format == "PNG" and image.size[0] > 500


def test_plot_actuators_writes_a_png(tmp_path):
    out = tmp_path / "actuators.png"
    result = runner.invoke(app, ["plot", "actuators", "--output", str(out)])
    assert result.exit_code == 0, result.output
    with Image.open(out) as image:
        assert image.format == "PNG" and image.size[0] > 500


def test_plot_without_a_figure_lists_them():
    result = runner.invoke(app, ["plot"])
    assert "tendons" in result.output and "actuators" in result.output


@pytest.mark.slow
def test_demo_prints_the_channel_table_too(tmp_path):
    result = runner.invoke(app, ["demo", "--out", str(tmp_path)], env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    assert "32 channels" in result.output and "thumb_opp" in result.output
    assert (tmp_path / "hand.png").exists()
