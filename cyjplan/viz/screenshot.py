"""A picture of a web page from headless Chromium (Debian's ``chromium``), WebGL on the CPU.

Chromium draws three.js's WebGL with SwiftShader (``--use-angle=swiftshader
--enable-unsafe-swiftshader``) on machines without a GPU; ``--virtual-time-budget`` lets the
page load and draw before the picture is taken. Run as root it needs ``--no-sandbox``.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from ..exceptions import RenderError

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
"""Executable names tried, in order."""


def browser() -> str | None:
    """The path of a Chromium-like browser, or None."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    return None


def screenshot(address: str, path: str | Path, size: tuple[int, int] = (1280, 800),
               budget: float = 10.0, timeout: float = 180.0) -> Path:
    """Render ``address`` in headless Chromium and write the picture as PNG.

    Args:
        address: The page (e.g. the viewer's ``http://127.0.0.1:8080/``).
        path: The PNG to write.
        size: Window width and height [px].
        budget: Virtual time the page gets to load and draw [s].
        timeout: Wall time after which the browser is stopped [s].

    Raises:
        RenderError: No browser is installed, or it wrote no picture.
    """
    executable = browser()
    if executable is None:
        raise RenderError("a screenshot needs Chromium: apt-get install -y chromium")
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="cyjplan-chromium-") as profile, \
            tempfile.TemporaryFile("w+") as log:
        command = [
            executable, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--hide-scrollbars", f"--user-data-dir={profile}",
            "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            f"--screenshot={path}", f"--window-size={size[0]},{size[1]}",
            f"--virtual-time-budget={int(budget * 1000)}", address,
        ]
        try:
            # output to a file: the browser's helper processes may outlive it holding a pipe
            result = subprocess.run(command, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                    timeout=timeout, check=False)
        except subprocess.TimeoutExpired as e:
            raise RenderError(f"{executable} took longer than {timeout:.0f} s") from e
        log.seek(0)
        output = log.read()
    if not path.is_file():
        raise RenderError(f"{executable} wrote no picture (exit {result.returncode}): "
                          f"{output[-1500:]}")
    return path
