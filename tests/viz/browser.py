"""Headless Chromium driven through the Chrome DevTools protocol, for the viewer's page tests.

Chromium (Debian's ``chromium``, ``apt-get install -y chromium``) renders WebGL without a
GPU through SwiftShader. The protocol runs over a WebSocket (the ``websockets`` package,
which viser depends on); nothing else is needed.
"""

from __future__ import annotations

import base64
import io
import itertools
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np
from websockets.sync.client import connect

CHROMIUM = "/usr/bin/chromium"
INSTALL_HINT = "apt-get install -y chromium"
#: Without a network and a GPU: no background services, WebGL through SwiftShader.
FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
    "--mute-audio", "--remote-debugging-port=0",
)


def chromium_path() -> str | None:
    """The Chromium executable, or None if it is not installed."""
    if Path(CHROMIUM).is_file():
        return CHROMIUM
    return shutil.which("chromium")


def decode_png(data: bytes) -> np.ndarray:
    """A PNG as an (height, width, 3) uint8 array."""
    from matplotlib import image

    pixels = image.imread(io.BytesIO(data), format="png")
    return (np.asarray(pixels)[..., :3] * 255).round().astype(np.uint8)


class Browser:
    """One headless Chromium with one page; use as a context manager.

    Args:
        width, height: viewport [px].
    """

    def __init__(self, width: int = 1280, height: int = 800) -> None:
        executable = chromium_path()
        if executable is None:
            raise RuntimeError(f"Chromium is not installed: {INSTALL_HINT}")
        self._profile = tempfile.mkdtemp(prefix="wbc-chromium-")
        # stderr to a file: Chromium logs a lot, a full pipe would block it
        self.log_path = Path(self._profile) / "chromium.log"
        with open(self.log_path, "w") as log:
            self._process = subprocess.Popen(
                [executable, *FLAGS, f"--user-data-dir={self._profile}/profile",
                 f"--window-size={width},{height}", "about:blank"],
                stdout=subprocess.DEVNULL, stderr=log,
            )
        self._ids = itertools.count(1)
        self._socket = None
        try:
            port = self._devtools_port()
            self._socket = connect(self._page_socket_url(port), max_size=2**26, open_timeout=20)
            self.call("Page.enable")
            self.call("Runtime.enable")
            self.call("Emulation.setDeviceMetricsOverride",
                      width=width, height=height, deviceScaleFactor=1, mobile=False)
        except BaseException:
            self.close()
            raise

    def _devtools_port(self, timeout: float = 30.0) -> int:
        """Port Chromium announces on stderr (``DevTools listening on ws://...:PORT/...``)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for line in self.log_path.read_text(errors="replace").splitlines():
                if "DevTools listening on ws://" in line:
                    return int(line.split("ws://", 1)[1].split("/", 1)[0].rsplit(":", 1)[1])
            if self._process.poll() is not None:
                raise RuntimeError(f"Chromium exited with status {self._process.returncode}: "
                                   f"{self.log_path.read_text(errors='replace')[-2000:]}")
            time.sleep(0.1)
        raise RuntimeError("Chromium did not open its DevTools port")

    @staticmethod
    def _page_socket_url(port: int) -> str:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as reply:
            targets = json.load(reply)
        return next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")

    def call(self, method: str, timeout: float = 60.0, **params) -> dict:
        """Send one DevTools command and return its result (events in between are dropped)."""
        ident = next(self._ids)
        self._socket.send(json.dumps({"id": ident, "method": method, "params": params}))
        deadline = time.monotonic() + timeout
        while True:
            message = json.loads(self._socket.recv(timeout=max(0.1, deadline - time.monotonic())))
            if message.get("id") == ident:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})

    def open(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str):
        """Value of a JavaScript expression in the page (JSON-serialisable)."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"JavaScript error: {result['exceptionDetails']}")
        return result["result"].get("value")

    def screenshot(self) -> tuple[bytes, np.ndarray]:
        """(PNG bytes, pixels (height, width, 3)) of the viewport."""
        data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        return data, decode_png(data)

    def click(self, x: float, y: float) -> None:
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)

    def press_key(self, key: str, code: int) -> None:
        """A key press (``key`` as in KeyboardEvent.key, ``code`` its Windows virtual-key code)."""
        for kind in ("keyDown", "keyUp"):
            self.call("Input.dispatchKeyEvent", type=kind, key=key, code=key,
                      windowsVirtualKeyCode=code, nativeVirtualKeyCode=code)

    def close(self) -> None:
        if self._socket is not None:
            self._socket.close()
        if self._process.poll() is None:
            self._process.terminate()
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
