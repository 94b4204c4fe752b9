"""One ``cyjplan bench`` per ``--out`` folder: the second is refused, no record is lost."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cyjplan.bench.lock import LOCK, folder_lock
from cyjplan.bench.records import Record, Results
from cyjplan.exceptions import InvalidInput

ROOT = Path(__file__).resolve().parents[1]
ENV = dict(os.environ, PYTHONPATH=os.pathsep.join(
    p for p in (str(ROOT), os.environ.get("PYTHONPATH")) if p), COLUMNS="120")
HOLD = ("import sys, time; from cyjplan.bench.lock import folder_lock\n"
        "with folder_lock(sys.argv[1]):\n    print('locked', flush=True); time.sleep(60)")


def bench(out, *extra):
    return subprocess.Popen(
        [sys.executable, "-m", "cyjplan.cli", "bench", "--quick", "--kinds", "gesture",
         "--executor", "serial", "--out", str(out), *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)


@pytest.mark.slow
def test_two_runs_on_one_folder_the_second_is_refused_and_no_record_is_lost(tmp_path):
    out = tmp_path / "bench"
    first = bench(out)
    waited = time.monotonic()
    while not (out / LOCK).exists() or not (out / LOCK).read_text().strip():
        assert first.poll() is None, first.communicate()
        assert time.monotonic() - waited < 120
        time.sleep(0.05)
    second = bench(out)
    stdout, stderr = second.communicate(timeout=120)
    assert second.returncode == 1, stdout + stderr
    assert f"in use by another cyjplan bench run (pid {first.pid})" in stderr
    assert "Traceback" not in stdout + stderr
    stdout, stderr = first.communicate(timeout=300)
    assert first.returncode == 0, stdout + stderr
    document = json.loads((out / "results.json").read_text())
    assert sorted(r["id"] for r in document["records"]) == [
        "gesture/01000", "gesture/01100", "gesture/11111"]
    assert [p.name for p in out.iterdir() if p.name.endswith(".tmp")] == []
    # the lock went with its process: a third run finds everything recorded
    third = bench(out)
    stdout, stderr = third.communicate(timeout=120)
    assert third.returncode == 0, stdout + stderr
    assert "0 task(s) to run; 3 already recorded, kept" in stdout


def test_the_lock_is_reentrant_in_one_process_and_exclusive_across_processes(tmp_path):
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(tmp_path)], env=ENV,
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "locked"
        with pytest.raises(InvalidInput, match=f"pid {holder.pid}"):
            with folder_lock(tmp_path):
                pass
    finally:
        holder.kill()
        holder.wait()
    with folder_lock(tmp_path), folder_lock(tmp_path):  # a killed holder leaves no lock
        assert (tmp_path / LOCK).read_text() == str(os.getpid())


def test_every_save_writes_its_own_temporary_file(tmp_path, monkeypatch):
    names = []
    real = os.replace

    def replace(source, target):
        names.append(Path(source).name)
        real(source, target)

    monkeypatch.setattr(os, "replace", replace)
    results = Results(tmp_path / "results.json")
    for n in range(3):
        results.add(Record(id=f"gesture/{n}", kind="gesture", name=str(n), object=None,
                           seed=None, success=True, stage="done"))
    assert len(set(names)) == 3 and all(n.startswith("results.json.") for n in names)
    assert len(Results(tmp_path / "results.json")) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]
