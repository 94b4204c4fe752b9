"""Every ``benchmarks/bench_*.py`` runs with ``--quick`` (so that none rots unnoticed)."""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = sorted((ROOT / "benchmarks").glob("bench_*.py"))


def test_the_five_scripts_are_found():
    assert len(SCRIPTS) >= 5


@pytest.mark.slow
@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_a_benchmark_runs_quick(script, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p),
        MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"), XDG_CACHE_HOME=str(tmp_path))
    run = subprocess.run([sys.executable, str(script), "--quick"], capture_output=True,
                         text=True, env=env, timeout=600, cwd=tmp_path)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-4000:]
    assert "Traceback" not in run.stderr, run.stderr[-4000:]
    assert run.stdout.strip(), "it printed no figures"
    assert not (tmp_path / "cyjplan").exists(), "--quick left a cache behind"


def test_bench_sim_caches_in_the_users_cache_folder(monkeypatch, tmp_path):
    spec = importlib.util.spec_from_file_location("bench_sim", ROOT / "benchmarks" / "bench_sim.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert module.default_cache() == tmp_path / "cyjplan" / "bench-sim"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert module.default_cache() == Path.home() / ".cache" / "cyjplan" / "bench-sim"
