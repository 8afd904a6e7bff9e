#!/usr/bin/env python3
# headless.py: drives headless Chromium over the DevTools pipe (no network, no extra packages):
# loads a page, collects script errors, evaluates expressions, captures PNG screenshots.
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time


class PageError(Exception):
    pass


class Browser:
    """One headless Chromium with one page; use as a context manager."""

    def __init__(self, width=1280, height=720, chromium=None):
        exe = chromium or shutil.which("chromium") or shutil.which("chromium-browser")
        if exe is None:
            raise PageError("chromium not found (Debian package chromium, tools/setup/debian-packages.txt)")
        self.width, self.height = width, height
        self.errors = []      # script errors: uncaught exceptions and console.error
        self.console = []     # every console message, as text
        self._next_id = 0
        self._events = []
        self._profile = tempfile.mkdtemp(prefix="fw-viewer-chromium-")
        to_child_r, self._to_child_w = os.pipe()
        self._from_child_r, from_child_w = os.pipe()
        # move the child's ends above 4 so that the dup2 onto 3 and 4 below cannot clobber them
        high_r, high_w = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10), fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
        os.close(to_child_r)
        os.close(from_child_w)
        to_child_r, from_child_w = high_r, high_w

        def child_fds():  # Chromium reads commands on fd 3 and writes replies on fd 4
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        args = [exe, "--headless", "--no-sandbox", "--remote-debugging-pipe", "--user-data-dir=" + self._profile,
                # software WebGL (SwiftShader): no GPU or display server needed
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
                # the page loads its replay file with fetch from a file:// URL
                "--allow-file-access-from-files",
                "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
                "--disable-sync", "--mute-audio", "--disable-dev-shm-usage", "--disable-renderer-backgrounding", "--disable-background-timer-throttling",
                "--disable-backgrounding-occluded-windows", "--hide-scrollbars", "--window-size=%d,%d" % (width, height),
                "about:blank"]
        self._proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL, preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        targets = self._call("Target.getTargets")["targetInfos"]
        page = [t for t in targets if t["type"] == "page"]
        target = page[0]["targetId"] if page else self._call("Target.createTarget", url="about:blank")["targetId"]
        self._session = self._call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        self.call("Page.bringToFront")
        self.call("Emulation.setFocusEmulationEnabled", enabled=True)
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._proc.poll() is None:
            try:
                self._call("Browser.close", timeout_s=5)
            except PageError:
                pass
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
        os.close(self._to_child_w)
        os.close(self._from_child_r)
        shutil.rmtree(self._profile, ignore_errors=True)

    # --- protocol -------------------------------------------------------------------------------
    def _send(self, method, params, session):
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self._to_child_w, json.dumps(msg).encode() + b"\0")
        return self._next_id

    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            if time.monotonic() > deadline:
                raise PageError("chromium did not answer in time")
            if self._proc.poll() is not None:
                raise PageError("chromium exited with status %s" % self._proc.returncode)
            ready, _, _ = select.select([self._from_child_r], [], [], 0.2)
            if ready:
                chunk = os.read(self._from_child_r, 1 << 20)
                if not chunk:
                    raise PageError("chromium closed the DevTools pipe")
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def _handle_event(self, msg):
        method, p = msg.get("method"), msg.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = p["exceptionDetails"]
            text = d.get("exception", {}).get("description") or d.get("text", "exception")
            self.errors.append("uncaught: %s (%s:%s)" % (text, d.get("url", "?"), d.get("lineNumber", "?")))
        elif method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            self.console.append("%s: %s" % (p["type"], text))
            if p["type"] in ("error", "assert"):
                self.errors.append("console.%s: %s" % (p["type"], text))
        elif method == "Log.entryAdded":
            e = p["entry"]
            # Not script errors: a file that is not there (the page reports that itself) and the
            # software renderer's WebGL performance notes.
            if (e["level"] == "error" and e.get("source") != "network"
                    and "GPU stall due to ReadPixels" not in e.get("text", "")):
                self.errors.append("log: %s %s" % (e.get("text", ""), e.get("url", "")))

    def _call(self, method, session=None, timeout_s=60, **params):
        mid = self._send(method, params, session)
        deadline = time.monotonic() + timeout_s
        while True:
            msg = self._read_message(deadline)
            if msg.get("id") == mid:
                if "error" in msg:
                    raise PageError("%s: %s" % (method, msg["error"].get("message")))
                return msg.get("result", {})
            self._handle_event(msg)

    def call(self, method, timeout_s=60, **params):
        return self._call(method, session=self._session, timeout_s=timeout_s, **params)

    # --- page -----------------------------------------------------------------------------------
    def navigate(self, url):
        self.call("Page.navigate", url=url)

    def evaluate(self, expression, timeout_s=60):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True, timeout_s=timeout_s)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            raise PageError("evaluating %s: %s" % (expression, d.get("exception", {}).get("description", d.get("text"))))
        return r["result"].get("value")

    def wait_for(self, expression, timeout_s=60):
        """Polls expression until it is truthy; returns its value. A script error ends the wait."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.errors:
                raise PageError("script error while waiting for %s: %s" % (expression, "; ".join(self.errors)))
            v = self.evaluate(expression)
            if v:
                return v
            time.sleep(0.05)
        raise PageError("timed out after %.0f s waiting for %s" % (timeout_s, expression))

    def screenshot(self, path, width=None, height=None):
        clip = {"x": 0, "y": 0, "width": width or self.width, "height": height or self.height, "scale": 1}
        data = self.call("Page.captureScreenshot", format="png", clip=clip, captureBeyondViewport=True)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
