"""A PNG of a page rendered by a headless Chromium (Debian package ``chromium``), WebGL in software.

viser draws with WebGL; a headless Chromium without a GPU gets it from SwiftShader (ANGLE's
software renderer, --use-angle=swiftshader, allowed with --enable-unsafe-swiftshader). The page
builds its scene over a websocket after it loads, so a fixed wait is fragile on a busy machine.
capture() therefore drives Chromium over its DevTools protocol (a websocket, with the
``websockets`` package viser depends on): it opens the page, waits until ``ready()`` says the page
has what it needs (the viewer: a client is connected), lets it render for ``settle_s`` seconds of
real time, and takes the screenshot then.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any, Callable, Dict, Optional, Union

#: Executable names tried, in order.
CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
#: Real time the page renders after it is ready, before the screenshot, in [s].
SETTLE_SECONDS = 3.0
#: Real time Chromium's processes get to exit after SIGTERM before SIGKILL, in [s].
EXIT_SECONDS = 10.0


def find_chromium() -> Optional[str]:
    """Path of a Chromium executable on PATH, or None."""
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found:
            return found
    return None


def wait_until(condition: Callable[[], Any], timeout: float, what: str) -> Any:
    """The first true value of condition(), polled every 20 ms; RuntimeError after timeout [s]."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.02)
    raise RuntimeError(f"timed out after {timeout:g} s waiting for {what}")


def _devtools_port(profile: Path) -> Optional[int]:
    try:
        return int((profile / "DevToolsActivePort").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


class _DevTools:
    """Commands to one page target over the DevTools websocket."""

    def __init__(self, websocket_url: str) -> None:
        from websockets.sync.client import connect

        self._socket = connect(websocket_url, max_size=None, open_timeout=30)
        self._next = 0

    def call(self, method: str, timeout: float = 60.0, **params: Any) -> Dict[str, Any]:
        self._next += 1
        self._socket.send(json.dumps({"id": self._next, "method": method, "params": params}))
        deadline = time.monotonic() + timeout
        while True:
            message = json.loads(self._socket.recv(timeout=max(0.1, deadline - time.monotonic())))
            if message.get("id") == self._next:
                if "error" in message:
                    raise RuntimeError(f"chromium: {method}: {message['error']}")
                return message.get("result", {})

    def close(self) -> None:
        self._socket.close()


def capture(
    url: str,
    out_png: Union[str, Path],
    width: int = 1280,
    height: int = 800,
    ready: Optional[Callable[[], Any]] = None,
    settle_s: float = SETTLE_SECONDS,
    timeout: float = 120.0,
) -> Path:
    """Render ``url`` in a headless Chromium and write a width x height PNG to ``out_png``: after
    the page loaded, ``ready()`` (if given) returned true and ``settle_s`` more seconds passed.
    FileNotFoundError when no Chromium is installed; RuntimeError when it cannot take the image."""
    chromium = find_chromium()
    if chromium is None:
        raise FileNotFoundError(
            f"no Chromium found (tried {', '.join(CHROMIUM_NAMES)}); on Debian: apt-get install chromium"
        )
    out_png = Path(out_png).resolve()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    deadline = time.monotonic() + timeout

    def left() -> float:
        return max(0.0, deadline - time.monotonic())

    profile = Path(tempfile.mkdtemp(prefix="natmotion-chromium-"))
    command = [
        chromium,
        "--headless",
        "--no-sandbox",
        "--no-first-run",
        "--hide-scrollbars",
        "--use-gl=angle",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--ignore-gpu-blocklist",
        f"--window-size={width},{height}",
        f"--user-data-dir={profile}",
        "--remote-debugging-port=0",
        "about:blank",
    ]
    # A session of its own: Chromium's helpers (GPU, renderer, crash handler) share its process
    # group and are stopped with it, so none still writes into the profile when it is removed.
    with open(profile / "stderr.txt", "w") as log:
        process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=log, start_new_session=True)
    devtools = None
    try:
        port = wait_until(
            lambda: process.poll() is None and _devtools_port(profile), left(), "chromium's DevTools port"
        )

        def page_target() -> Optional[str]:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as response:
                targets = json.load(response)
            pages = [t["webSocketDebuggerUrl"] for t in targets if t.get("type") == "page"]
            return pages[0] if pages else None

        devtools = _DevTools(wait_until(page_target, left(), "a chromium page target"))
        devtools.call("Page.enable")
        devtools.call(
            "Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False
        )
        devtools.call("Page.navigate", url=url)
        if ready is not None:
            wait_until(ready, left(), "the page to be ready")
        time.sleep(settle_s)
        data = devtools.call("Page.captureScreenshot", timeout=max(1.0, left()), format="png")["data"]
        out_png.write_bytes(base64.b64decode(data))
    finally:
        if devtools is not None:
            devtools.close()
        _stop_process_group(process)
        _remove_profile(profile)
    return out_png


def _stop_process_group(process: subprocess.Popen) -> None:
    """SIGTERM to Chromium's process group, SIGKILL to what is left after EXIT_SECONDS."""
    group = process.pid  # start_new_session: the leader's pid is the group id
    _signal_group(group, signal.SIGTERM)
    try:
        process.wait(timeout=EXIT_SECONDS)
    except subprocess.TimeoutExpired:
        pass
    _signal_group(group, signal.SIGKILL)  # helpers that outlived the browser process
    process.wait()


def _signal_group(group: int, signum: int) -> None:
    try:
        os.killpg(group, signum)
    except ProcessLookupError:  # the group has exited already
        pass


def _remove_profile(profile: Path) -> None:
    """Remove the temporary profile. A helper killed a moment ago may still be flushing a file,
    so the removal is retried for up to a second; a profile that cannot be removed then is left
    in the temporary directory rather than failing a screenshot that was taken."""
    for _ in range(10):
        try:
            shutil.rmtree(profile)
            return
        except FileNotFoundError:
            return
        except OSError:
            time.sleep(0.1)
    shutil.rmtree(profile, ignore_errors=True)
