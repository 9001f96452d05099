"""Headless Chromium driven through the DevTools protocol over a pipe (--remote-debugging-pipe:
JSON messages ended by a NUL byte, commands on the browser's fd 3, answers and events on its fd 4),
so that a test needs nothing beyond Python's standard library. Used by tests/report_browser_test.py."""
import base64
import json
import os
import select
import shutil
import signal
import subprocess
import time


def chromium():
    for name in ("chromium-headless-shell", "/usr/lib/chromium/chromium-headless-shell"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    """One headless browser with one page attached (flat mode: page messages carry the page's id). Events are kept in self.events."""

    def __init__(self, profile, width=1280, height=900, log=None):
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def fds():
            # Through fresh numbers first: a pipe end may already be 3 or 4, and dup2 onto itself
            # would leave it close-on-exec.
            a, b = os.dup(to_child_r), os.dup(from_child_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        # No network: every host name resolves to nothing (the report must work from file:// alone).
        self.proc = subprocess.Popen(
            [chromium(), "--no-sandbox", "--remote-debugging-pipe", f"--user-data-dir={profile}",
             "--host-resolver-rules=MAP * ~NOTFOUND", "--disable-gpu", f"--window-size={width},{height}",
             "about:blank"], stdin=subprocess.DEVNULL, stdout=log or subprocess.DEVNULL, stderr=log or subprocess.DEVNULL,
            preexec_fn=fds, close_fds=False, start_new_session=True)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._id = 0
        self.events = []
        self.page_id = None
        page = next(t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page")
        self.page_id = self.call("Target.attachToTarget", targetId=page["targetId"], flatten=True, browser=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(domain + ".enable")
        self.call("Network.emulateNetworkConditions", offline=True, latency=0, downloadThroughput=-1, uploadThroughput=-1)
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)

    def _read(self, timeout):
        deadline = time.monotonic() + timeout
        while b"\0" not in self._buf:
            if time.monotonic() > deadline:
                raise TimeoutError("no answer from the browser in %g s" % timeout)
            r, _, _ = select.select([self._from_child], [], [], 0.5)
            if r:
                chunk = os.read(self._from_child, 1 << 20)
                if not chunk:
                    raise RuntimeError("the browser closed its pipe (it exited: %s)" % self.proc.poll())
                self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, timeout=60, browser=False, **params):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if self.page_id and not browser:
            msg["sessionId"] = self.page_id  # the DevTools protocol's key for an attached page
        os.write(self._to_child, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read(timeout)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def pump(self, seconds):
        """Collects events for `seconds`."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                self.events.append(self._read(max(end - time.monotonic(), 0.01)))
            except TimeoutError:
                return

    def eval(self, expr, timeout=60):
        r = self.call("Runtime.evaluate", timeout=timeout, expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError("page script failed: %s" % r["exceptionDetails"].get("exception", {}).get("description", r))
        return r["result"].get("value")

    def navigate(self, url, timeout=60):
        start = len(self.events)
        r = self.call("Page.navigate", url=url)
        if r.get("errorText"):
            raise RuntimeError("%s: %s" % (url, r["errorText"]))
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if any(e.get("method") == "Page.loadEventFired" for e in self.events[start:]):
                return
            self.pump(0.2)
        raise TimeoutError("%s: no load event in %g s" % (url, timeout))

    def mouse(self, kind, x, y, button="none", clicks=0):
        self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button=button, clickCount=clicks)

    def screenshot(self, path, clip=None):
        args = {"format": "png", "captureBeyondViewport": clip is not None}
        if clip:
            args["clip"] = dict(clip, scale=1)
        data = self.call("Page.captureScreenshot", **args)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def console_errors(self):
        """Uncaught exceptions, console.error calls and failed loads (Log entries of level error)."""
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append("exception: %s (%s:%s)" % (d.get("exception", {}).get("description", d.get("text")), d.get("url", "?"),
                                                      d.get("lineNumber", "?")))
            elif m == "Runtime.consoleAPICalled" and p.get("type") == "error":
                out.append("console.error: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"]))
            elif m == "Log.entryAdded" and p["entry"]["level"] == "error":
                out.append("log: %s %s" % (p["entry"]["text"], p["entry"].get("url", "")))
        return out

    def requests(self):
        return [e["params"]["request"]["url"] for e in self.events if e.get("method") == "Network.requestWillBeSent"]

    def close(self):
        try:
            self.call("Browser.close", timeout=5, browser=True)
        except Exception:
            pass
        for sig, wait in ((signal.SIGTERM, 5), (signal.SIGKILL, 5)):
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(wait)
                break
            except subprocess.TimeoutExpired:
                continue
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
