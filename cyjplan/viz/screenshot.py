"""A picture of a web page from headless Chromium (Debian's ``chromium``), WebGL on the CPU.

Chromium draws three.js's WebGL with SwiftShader (``--use-angle=swiftshader
--enable-unsafe-swiftshader``) on machines without a GPU; run as root it needs
``--no-sandbox``. Chromium's own ``--screenshot`` with ``--virtual-time-budget`` sometimes never
returns on a page that keeps a websocket open (viser's), so the picture is taken through the
DevTools protocol instead: open the page, wait until its canvas has drawn for a while, then
``Page.captureScreenshot``.
"""

from __future__ import annotations

import base64
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any

from ..exceptions import MissingExtra, RenderError

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
"""Executable names tried, in order."""

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--use-gl=angle", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--remote-debugging-port=0",
         "--remote-allow-origins=*")
"""Chromium's command-line flags (besides the profile folder, the window size and the page)."""

_CANVAS_READY = "document.querySelectorAll('canvas').length > 0"
# viser's "software WebGL" notice covers part of the picture: close it
_CLOSE_NOTICES = ("document.querySelectorAll('.mantine-Notification-closeButton')"
                  ".forEach(b => b.click()); true")


def browser() -> str | None:
    """The path of a Chromium-like browser, or None."""
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    return None


def _until(condition: Any, deadline: float, what: str) -> Any:
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.2)
    raise RenderError(f"headless Chromium: timed out waiting for {what}")


class _DevTools:
    """A minimal DevTools-protocol client over one page's websocket."""

    def __init__(self, profile: Path, deadline: float):
        try:
            from websockets.exceptions import InvalidHandshake
            from websockets.sync.client import connect
        except ImportError as e:  # installed with viser
            raise MissingExtra("viz", "screenshots of the viewer") from e
        active = profile / "DevToolsActivePort"
        _until(lambda: active.is_file() and active.read_text().strip(), deadline,
               "its DevTools port")
        port = int(active.read_text().split()[0])

        def page() -> str | None:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=5) as r:
                pages = [t for t in json.load(r) if t.get("type") == "page"]
            return pages[0]["webSocketDebuggerUrl"] if pages else None

        def opened() -> Any:
            try:
                return connect(_until(page, deadline, "the page"), max_size=None,
                               open_timeout=30)
            except (OSError, InvalidHandshake):  # a page still starting refuses the upgrade
                return None

        self.socket = _until(opened, deadline, "the page's DevTools connection")
        self.count = 0

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        self.count += 1
        self.socket.send(json.dumps({"id": self.count, "method": method, "params": params}))
        while True:
            message = json.loads(self.socket.recv(timeout=120))
            if message.get("id") == self.count:
                if "error" in message:
                    raise RenderError(f"headless Chromium: {method}: {message['error']}")
                return message.get("result", {})

    def evaluate(self, expression: str) -> Any:
        return self.call("Runtime.evaluate", expression=expression,
                         returnByValue=True).get("result", {}).get("value")


def screenshot(address: str, path: str | Path, size: tuple[int, int] = (1280, 800),
               settle: float = 8.0, timeout: float = 180.0) -> Path:
    """Render ``address`` in headless Chromium and write the picture as PNG.

    Args:
        address: The page (e.g. the viewer's ``http://127.0.0.1:8080/``).
        path: The PNG to write.
        size: Window width and height [px].
        settle: Time given to the page after its canvas appears, to load and draw [s].
        timeout: Wall time after which the browser is stopped [s].

    Raises:
        RenderError: No browser is installed, or it gave no picture in time.
    """
    executable = browser()
    if executable is None:
        raise RenderError("a screenshot needs Chromium: apt-get install -y chromium")
    path = Path(path).resolve()
    deadline = time.monotonic() + timeout
    # Chromium's helper processes may still write to the profile as it is removed
    with tempfile.TemporaryDirectory(prefix="cyjplan-chromium-",
                                     ignore_cleanup_errors=True) as folder:
        profile = Path(folder)
        command = [executable, *FLAGS, f"--user-data-dir={profile}",
                   f"--window-size={size[0]},{size[1]}", address]
        process = subprocess.Popen(command, stdin=subprocess.DEVNULL,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            tools = _DevTools(profile, deadline)
            tools.call("Emulation.setDeviceMetricsOverride", width=size[0], height=size[1],
                       deviceScaleFactor=1, mobile=False)
            _until(lambda: tools.evaluate(_CANVAS_READY), deadline, "the page's canvas")
            time.sleep(settle)
            tools.evaluate(_CLOSE_NOTICES)
            time.sleep(0.5)
            image = tools.call("Page.captureScreenshot", format="png")["data"]
            tools.socket.close()
        finally:
            process.terminate()
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(base64.b64decode(image))
    return path
