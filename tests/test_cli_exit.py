"""The real ``cyjplan`` executable's exit codes: 0 done, 1 failed, 2 misused, 130 interrupted.

Each case runs the script in a subprocess (``python -m cyjplan.cli`` and the console script
next to ``sys.executable``) and checks that no traceback is printed.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = shutil.which("cyjplan", path=str(Path(sys.executable).parent))
LAUNCHERS = {"module": [sys.executable, "-m", "cyjplan.cli"]}
pytestmark = pytest.mark.slow  # every test runs the CLI in a fresh interpreter
if SCRIPT is not None:
    LAUNCHERS["script"] = [SCRIPT]


def environment(**extra):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p), COLUMNS="120")
    env.update(extra)
    return env


def cyjplan(*args, launcher="module", timeout=300):
    return subprocess.run([*LAUNCHERS[launcher], *args], capture_output=True, text=True,
                          env=environment(), timeout=timeout)


def python(code, timeout=300):
    """Run ``code`` then the script's ``main()`` (a way to make a command fail on purpose)."""
    return subprocess.run([sys.executable, "-c", code + "\nfrom cyjplan.cli import main\nmain()"],
                          capture_output=True, text=True, env=environment(), timeout=timeout)


def no_traceback(run):
    assert "Traceback" not in run.stdout + run.stderr, run.stdout + run.stderr


@pytest.mark.parametrize("launcher", sorted(LAUNCHERS))
@pytest.mark.parametrize("args, missing", [
    (["--bogus"], "No such option: --bogus"),
    (["plan"], "Missing argument 'OBJECT'"),
    (["plan", "sphere_40mm", "schlesinger/cylindrical", "--seed", "x"], "--seed"),
    (["nope"], "No such command 'nope'"),
])
def test_a_usage_error_exits_2_with_one_line(launcher, args, missing):
    run = cyjplan(*args, launcher=launcher)
    assert run.returncode == 2, run.stderr
    no_traceback(run)
    assert missing in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1, run.stderr


@pytest.mark.parametrize("launcher", sorted(LAUNCHERS))
def test_version(launcher):
    from cyjplan.bench.records import cyjplan_version

    run = cyjplan("--version", launcher=launcher)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == f"cyjplan {cyjplan_version()}"


def test_an_unknown_name_exits_1_with_one_line():
    run = cyjplan("plan", "sphere_40mm", "schlesinger/nope")
    assert run.returncode == 1
    no_traceback(run)
    assert run.stderr.startswith("error: unknown posture 'schlesinger/nope'")
    assert len(run.stderr.strip().splitlines()) == 1


def test_an_unsafe_schedule_exits_1(tmp_path):
    from cyjplan.schedule.pins import channel_records

    document = {"format": "cyjplan.schedule", "version": 1, "hand": "cyj_hand0",
                "channels": channel_records(), "meta": {},
                "events": [{"t": 0.0, "channel": "index_flex_middle", "action": "fwd"},
                           {"t": 25.0, "channel": "index_flex_middle", "action": "stop"}]}
    path = tmp_path / "far.json"
    path.write_text(json.dumps(document))
    run = cyjplan("send", str(path), "--dry-run")
    assert run.returncode == 1
    no_traceback(run)
    assert "motor_stroke" in run.stderr


def test_a_negative_hold_exits_1_before_anything_is_sent(tmp_path):
    path = tmp_path / "missing.json"  # never read: the hold is checked first
    run = cyjplan("send", str(path), "--hold", "-1")
    assert run.returncode == 1
    no_traceback(run)
    assert "hold must be finite and >= 0 [s]" in run.stderr


def test_no_grasp_found_exits_1():
    code = """
from cyjplan.exceptions import GraspNotFound
import cyjplan.grasp.planner as planner
def plan_grasp(hand, target, posture, seed=0):
    raise GraspNotFound(posture, target.name, "collision", ["no start converged"])
planner.plan_grasp = plan_grasp
import sys
sys.argv = ["cyjplan", "plan", "sphere_40mm", "schlesinger/spherical"]"""
    run = python(code)
    assert run.returncode == 1, run.stdout + run.stderr
    no_traceback(run)
    assert "error: no schlesinger/spherical grasp of sphere_40mm" in run.stderr


def test_a_failed_validation_exits_1():
    """``validate`` prints FAILED and exits 1 (typer.Exit(1) used to end as exit code 0)."""
    code = """
from types import SimpleNamespace
import cyjplan.grasp.planner, cyjplan.motion, cyjplan.schedule, cyjplan.sim
grasp = SimpleNamespace(max_object_mass=0.5)
report = SimpleNamespace(success=False, summary=lambda: "FAILED: dropped at lift")
cyjplan.grasp.planner.plan_grasp = lambda *a, **k: grasp
cyjplan.motion.plan_motion = lambda *a, **k: None
cyjplan.schedule.compile_schedule = lambda *a, **k: None
cyjplan.sim.validate = lambda *a, **k: report
import sys
sys.argv = ["cyjplan", "validate", "sphere_40mm", "schlesinger/spherical"]"""
    run = python(code)
    assert run.returncode == 1, run.stdout + run.stderr
    no_traceback(run)
    assert "FAILED" in run.stdout


def _default_interrupt() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_on_bench_exits_130_after_the_partial_summary(tmp_path):
    out = tmp_path / "bench"
    # Ctrl-C as at a terminal: a shell's background job (CI started that way) starts with
    # SIGINT ignored, and Python then leaves it ignored in every child
    bench = subprocess.Popen(
        [*LAUNCHERS["module"], "bench", "--kinds", "gesture", "--jobs", "1", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environment(),
        preexec_fn=_default_interrupt)
    waited = time.monotonic()
    while not (out / "results.json").exists():
        assert bench.poll() is None, bench.communicate()
        assert time.monotonic() - waited < 240, "no record after 240 s"
        time.sleep(0.1)
    bench.send_signal(signal.SIGINT)
    stdout, stderr = bench.communicate(timeout=120)
    assert bench.returncode == 130, stdout + stderr
    assert "Traceback" not in stdout + stderr
    assert "interrupted" in stdout
    recorded = len(json.loads((out / "results.json").read_text())["records"])
    assert 1 <= recorded < 32
    summary = (out / "summary.md").read_text()
    assert "gesture" in summary
    assert not (out / ".running").exists()


def test_a_failed_grasp_is_drawn_as_failed(tmp_path):
    from PIL import Image

    picture = tmp_path / "fail.png"
    result = cyjplan("plan", "marble_15mm", "schlesinger/cylindrical", "--render", str(picture))
    assert result.returncode == 1, result.stdout + result.stderr
    assert "Traceback" not in result.stdout + result.stderr
    assert "the best attempt, which fails" in result.stdout
    pixels = np.asarray(Image.open(picture).convert("RGB"))[25:120].astype(int)
    red = (pixels[..., 0] > 150) & (pixels[..., 1] < 60) & (pixels[..., 2] < 60)
    assert red.sum() > 200, "the picture does not say FAILED in red"
