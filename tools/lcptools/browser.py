# SPDX-License-Identifier: Apache-2.0
"""Load a page in headless Chromium (Debian's `chromium`) over the DevTools protocol:
what the console said, what a script on the page evaluates to, and a screenshot.

The browser is started with --remote-debugging-port=0 and a throw-away profile; its
DevTools address is read from its stderr (the readiness signal), one tab is opened on the
flat session protocol, and the page is loaded with Runtime, Log and Page events on.
Console errors are console.error calls, uncaught exceptions and the browser's own
error-level log entries (a resource that failed to load, for one).
"""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from websockets.sync.client import connect

from lcptools import jsonio


class BrowserError(RuntimeError):
    pass


@dataclass
class PageResult:
    errors: list[str] = field(default_factory=list)
    value: Any = None
    screenshot: Path | None = None


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    raise BrowserError("no chromium on PATH (Debian: apt-get install chromium; tools/apt-packages.txt lists it)")


class _Cdp:
    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.n = 0
        self.events: list[dict[str, Any]] = []

    def call(self, method: str, params: dict[str, Any] | None = None, session: str | None = None,
             timeout_s: float = 30.0) -> dict[str, Any]:
        self.n += 1
        msg: dict[str, Any] = {"id": self.n, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        self.ws.send(jsonio.dumps(msg))
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError(f"DevTools: no answer to {method} within {timeout_s:.0f} s")
            got = json.loads(self.ws.recv(timeout=left))
            if got.get("id") == self.n:
                if "error" in got:
                    raise BrowserError(f"DevTools {method}: {got['error'].get('message')}")
                return dict(got.get("result", {}))
            self.events.append(got)

    def wait_event(self, method: str, timeout_s: float = 30.0) -> dict[str, Any]:
        for e in self.events:
            if e.get("method") == method:
                return e
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise BrowserError(f"DevTools: no {method} within {timeout_s:.0f} s")
            got = json.loads(self.ws.recv(timeout=left))
            self.events.append(got)
            if got.get("method") == method:
                return got


def _errors(events: list[dict[str, Any]]) -> list[str]:
    out = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append("console.error: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"]))
        elif m == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            out.append("exception: " + str(d.get("exception", {}).get("description") or d.get("text")))
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            ent = p["entry"]
            out.append(f"log: {ent.get('text')} {ent.get('url', '')}".strip())
    return out


def load(url: str, *, script: str | None = None, screenshot: Path | None = None, width: int = 1280,
         height: int = 900, timeout_s: float = 60.0) -> PageResult:
    """Load url; evaluate `script` (an expression, JSON-serialisable result) after the
    load event; optionally save a PNG of the viewport. Returns the console errors too."""
    with tempfile.TemporaryDirectory(prefix="lcp-chromium-") as profile:
        argv = [chromium(), "--headless=new", "--remote-debugging-port=0", f"--user-data-dir={profile}",
                "--no-first-run", "--no-default-browser-check", "--disable-gpu", "--no-sandbox",
                "--disable-extensions", "--allow-file-access-from-files", f"--window-size={width},{height}",
                "about:blank"]
        proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        try:
            assert proc.stderr is not None
            ws_url = None
            deadline = time.monotonic() + timeout_s
            lines: list[str] = []
            while ws_url is None:
                line = proc.stderr.readline()
                if not line:
                    raise BrowserError(f"chromium exited ({proc.poll()}) before DevTools was up: {''.join(lines)[-500:]}")
                lines.append(line)
                mt = re.search(r"DevTools listening on (ws://\S+)", line)
                if mt:
                    ws_url = mt.group(1)
                if time.monotonic() > deadline:
                    raise BrowserError("chromium: DevTools did not come up")
            # Keep draining stderr so the browser never blocks on it.
            threading.Thread(target=lambda: [None for _ in proc.stderr or []], daemon=True).start()
            with connect(ws_url, max_size=64 * 1024 * 1024, open_timeout=30) as ws:
                cdp = _Cdp(ws)
                try:
                    target = cdp.call("Target.createTarget", {"url": "about:blank"})["targetId"]
                    sid = cdp.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
                    for dom in ("Runtime", "Log", "Page"):
                        cdp.call(f"{dom}.enable", session=sid)
                    cdp.call("Emulation.setDeviceMetricsOverride", {"width": width, "height": height,
                                                                    "deviceScaleFactor": 1, "mobile": False}, session=sid)
                    cdp.events.clear()
                    cdp.call("Page.navigate", {"url": url}, session=sid)
                    cdp.wait_event("Page.loadEventFired", timeout_s)
                    res = PageResult()
                    if script is not None:
                        r = cdp.call("Runtime.evaluate", {"expression": script, "returnByValue": True,
                                                          "awaitPromise": True}, session=sid)
                        if "exceptionDetails" in r:
                            raise BrowserError(f"script failed: {r['exceptionDetails'].get('text')}")
                        res.value = r.get("result", {}).get("value")
                    if screenshot is not None:
                        shot = cdp.call("Page.captureScreenshot", {"format": "png"}, session=sid)
                        screenshot.parent.mkdir(parents=True, exist_ok=True)
                        screenshot.write_bytes(base64.b64decode(shot["data"]))
                        res.screenshot = screenshot
                    # Events that arrived up to now (a late failed image load is in by the load event).
                    cdp.call("Runtime.evaluate", {"expression": "1"}, session=sid)
                    res.errors = _errors(cdp.events)
                    return res
                finally:
                    try:
                        cdp.call("Browser.close", timeout_s=5)
                    except Exception:
                        pass
        finally:
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
