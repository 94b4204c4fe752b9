"""The README's Python example runs and prints what the README shows (so it cannot rot)."""

import contextlib
import io
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_example_prints_its_documented_output(tmp_path, monkeypatch):
    text = README.read_text()
    section = text[text.index("## Python") :]
    code, output = re.findall(r"```(?:python)?\n(.*?)```", section, flags=re.S)[:2]
    monkeypatch.chdir(tmp_path)
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        exec(compile(code, "README.md", "exec"), {})
    assert printed.getvalue().strip() == output.strip()
    assert (tmp_path / "wrap.json").exists()
