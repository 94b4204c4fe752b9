"""The README's Python example runs and prints what the README shows (so it cannot rot).

It runs in a fresh interpreter, as a user would run it.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.mark.slow
def test_readme_example_prints_its_documented_output(tmp_path):
    text = README.read_text()
    section = text[text.index("## Python") :]
    code, output = re.findall(r"```(?:python)?\n(.*?)```", section, flags=re.S)[:2]
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == output.strip()
    assert (tmp_path / "bottle.json").exists()
