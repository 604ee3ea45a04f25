"""The demo's ``index.html`` rendered by a real browser (headless Chromium).

The browser is driven over the DevTools protocol through a pipe (``--remote-debugging-pipe``:
NUL-terminated JSON messages on file descriptors 3 and 4), with the standard library only.
The test loads the report from disk with networking disabled, checks that every image has
loaded (``naturalWidth > 0``) and that the page logged no console error, no exception and
no failed resource, and saves a full-page screenshot under ``tmp_path``. Without a browser
(``chromium``, ``chromium-browser`` or ``google-chrome`` on PATH, or ``CONTACTMECH_CHROMIUM``)
it is skipped: ``.ci/run`` installs Debian's ``chromium`` when it can.
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
TIMEOUT = 60.0


def find_browser() -> str | None:
    """Path of a Chromium-family browser, or None."""
    given = os.environ.get("CONTACTMECH_CHROMIUM")
    if given:
        return shutil.which(given) or (given if Path(given).is_file() else None)
    for name in BROWSERS:
        found = shutil.which(name)
        if found:
            return found
    return None


class PipeBrowser:
    """A headless browser and a minimal DevTools-protocol client over its pipe."""

    def __init__(self, executable: str, profile: Path) -> None:
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()
        args = [
            executable,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--no-first-run",
            "--no-default-browser-check",
            "--allow-file-access-from-files",
            f"--user-data-dir={profile}",
            "--remote-debugging-pipe",
            "about:blank",
        ]

        def wire_fds() -> None:  # the protocol's fixed descriptors: 3 in, 4 out
            read_end, write_end = os.dup(to_browser_r), os.dup(from_browser_w)  # either may be 3
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)

        self.process = subprocess.Popen(
            args,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            # 3 and 4 are kept too: subprocess closes every other descriptor after preexec_fn
            pass_fds=(3, 4, to_browser_r, from_browser_w),
            preexec_fn=wire_fds,
        )
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict[str, Any]] = []

    def _read_message(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("the browser did not answer in time")
            ready, _, _ = select.select([self._from_browser], [], [], left)
            if ready:
                chunk = os.read(self._from_browser, 1 << 20)
                if not chunk:
                    raise ConnectionError("the browser closed its DevTools pipe")
                self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, **params: Any) -> dict[str, Any]:
        """Send one command and return its result (events met on the way are kept)."""
        self._next_id += 1
        message: dict[str, Any] = {"id": self._next_id, "method": method, "params": params}
        if session is not None:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str) -> dict[str, Any]:
        """Wait for the first event ``method`` (also among those already received)."""
        for event in self.events:
            if event.get("method") == method:
                return event
        deadline = time.monotonic() + TIMEOUT
        while True:
            event = self._read_message(deadline)
            self.events.append(event)
            if event.get("method") == method:
                return event

    def close(self) -> None:
        try:
            self.call("Browser.close")
        except (OSError, TimeoutError, ConnectionError, RuntimeError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._to_browser)
        os.close(self._from_browser)


_IMAGES = (
    "Array.from(document.images).map(i => ({src: i.getAttribute('src'), "
    "complete: i.complete, width: i.naturalWidth}))"
)


def page_problems(events: list[dict[str, Any]]) -> list[str]:
    """Console errors, uncaught exceptions and failed loads among DevTools ``events``."""
    problems = []
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            problems.append(f"console.{params['type']}: {params.get('args')}")
        elif method == "Runtime.exceptionThrown":
            problems.append(f"exception: {params.get('exceptionDetails')}")
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            entry = params["entry"]
            problems.append(f"log error: {entry.get('text')} {entry.get('url', '')}")
    return problems


def test_page_problems_sees_console_errors():
    """The filter that decides the test below does report an error and an exception."""
    events = [
        {"method": "Runtime.consoleAPICalled", "params": {"type": "log", "args": []}},
        {"method": "Runtime.consoleAPICalled", "params": {"type": "error", "args": ["x"]}},
        {"method": "Runtime.exceptionThrown", "params": {"exceptionDetails": {"text": "y"}}},
        {"method": "Log.entryAdded", "params": {"entry": {"level": "error", "text": "404"}}},
        {"method": "Log.entryAdded", "params": {"entry": {"level": "info", "text": "ok"}}},
    ]
    assert len(page_problems(events)) == 3


def render(browser: PipeBrowser, page: Path, width: int = 1280) -> tuple[Any, bytes]:
    """Load ``page``; return the images' load states and a full-page PNG screenshot."""
    target = browser.call("Target.createTarget", url="about:blank")["targetId"]
    session = browser.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
    for domain in ("Page", "Runtime", "Log"):
        browser.call(f"{domain}.enable", session)
    browser.call("Network.enable", session)
    browser.call(
        "Network.emulateNetworkConditions",
        session,
        offline=True,
        latency=0,
        downloadThroughput=-1,
        uploadThroughput=-1,
    )
    browser.call(
        "Emulation.setDeviceMetricsOverride",
        session,
        width=width,
        height=900,
        deviceScaleFactor=1,
        mobile=False,
    )
    browser.call("Page.navigate", session, url=page.resolve().as_uri())
    browser.wait_for("Page.loadEventFired")
    images = browser.call("Runtime.evaluate", session, expression=_IMAGES, returnByValue=True)
    size = browser.call("Page.getLayoutMetrics", session)["cssContentSize"]
    shot = browser.call(
        "Page.captureScreenshot",
        session,
        format="png",
        captureBeyondViewport=True,
        clip={"x": 0, "y": 0, "width": width, "height": size["height"], "scale": 1},
    )
    return images["result"]["value"], base64.b64decode(shot["data"])


def test_report_renders_in_a_browser(demo_run, tmp_path):
    executable = find_browser()
    if executable is None:
        pytest.skip(
            "no Chromium-family browser on PATH (install Debian's 'chromium', or set "
            "CONTACTMECH_CHROMIUM): the report's browser test needs one"
        )
    assert demo_run.status == 0, demo_run.stderr
    page = demo_run.folder / "index.html"
    browser = PipeBrowser(executable, tmp_path / "profile")
    try:
        images, png = render(browser, page)
        problems = page_problems(browser.events)
    finally:
        browser.close()
    shot = tmp_path / "report.png"
    shot.write_bytes(png)
    assert png.startswith(b"\x89PNG") and shot.stat().st_size > 10_000
    figures = {p.name for p in demo_run.folder.iterdir() if p.suffix in (".png", ".gif")}
    assert {i["src"] for i in images} == figures  # every figure is on the page
    broken = [i["src"] for i in images if not (i["complete"] and i["width"] > 0)]
    assert broken == []
    assert problems == []
