import json
import subprocess
import sys

from PIL import Image
from typer.testing import CliRunner

from cyjplan import Schedule, UnsafeSchedule
from cyjplan.cli import app

runner = CliRunner()


def test_gesture_exports_a_valid_schedule(tmp_path):
    out, table, chart = tmp_path / "g.json", tmp_path / "g.csv", tmp_path / "g.png"
    result = runner.invoke(app, ["gesture", "01100", "--export", str(out), "--csv", str(table),
                                 "--gantt", str(chart)])
    assert result.exit_code == 0, result.output
    schedule = Schedule.load(out)
    assert schedule.meta["description"].startswith("gesture 01100")
    assert "makespan / lower bound" in result.output
    assert table.read_text().splitlines()[0] == "t,channel,kind,action,duty"
    width, height = Image.open(chart).size
    assert width > 600 and height > 400

    again = runner.invoke(app, ["export", str(out), "--csv", str(tmp_path / "again.csv")])
    assert again.exit_code == 0, again.output
    assert (tmp_path / "again.csv").read_text() == table.read_text()


def test_export_refuses_an_unsafe_schedule(tmp_path):
    from cyjplan.schedule import channel_records

    document = {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
                "channels": channel_records(), "meta": {"duration": 3.0},
                "events": [{"t": 0.0, "channel": "thumb_abd", "action": "on", "duty": 1.0}]}
    path = tmp_path / "hot.json"
    path.write_text(json.dumps(document))
    result = runner.invoke(app, ["export", str(path), "--gantt", str(tmp_path / "x.png")])
    assert isinstance(result.exception, UnsafeSchedule)
    assert not (tmp_path / "x.png").exists()
    # through the console script: one line of error, exit code 1
    code = ("import sys; from cyjplan.cli import main; "
            f"sys.argv = ['cyjplan', 'export', {str(path)!r}]; main()")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 1 and "sma_on_time" in run.stderr


def test_unreachable_gesture_is_an_error():
    result = runner.invoke(app, ["gesture", "index_ulnar"])
    assert result.exit_code != 0
    assert "index_mcp_abd" in str(result.exception)
