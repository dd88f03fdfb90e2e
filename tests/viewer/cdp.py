"""A minimal Chrome DevTools Protocol client over --remote-debugging-pipe (stdlib only): one
headless Chromium for all the pages a test opens, instead of a browser start per page."""
import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time


class Browser:
    def __init__(self, chromium, width=1200, height=800, timeout=60):
        self.timeout = timeout
        self.width, self.height = width, height
        self.profile = tempfile.mkdtemp(prefix="posegeo-chromium-")
        cmd_r, self._cmd_w = os.pipe()
        self._res_r, res_w = os.pipe()

        def fds():  # Chromium reads commands on fd 3 and writes replies on fd 4
            a, b = os.dup(cmd_r), os.dup(res_w)  # out of the way of 3 and 4 first
            os.dup2(a, 3, inheritable=True)
            os.dup2(b, 4, inheritable=True)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--remote-debugging-pipe",
             "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run",
             "--disable-extensions", "--disable-background-networking", "--disable-component-update",
             "--hide-scrollbars", f"--user-data-dir={self.profile}", f"--window-size={width},{height}",
             "about:blank"],
            preexec_fn=fds, close_fds=False, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(cmd_r)
        os.close(res_w)
        self._buf = b""
        self._id = 0
        self._events = []

    def close(self):
        try:
            self.send("Browser.close")
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        os.close(self._cmd_w)
        os.close(self._res_r)
        shutil.rmtree(self.profile, ignore_errors=True)

    def _read(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.time()
            if left <= 0 or not select.select([self._res_r], [], [], left)[0]:
                raise TimeoutError("no reply from Chromium")
            chunk = os.read(self._res_r, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.time() + self.timeout
        while True:
            m = self._read(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self._events.append(m)

    def wait_event(self, method, session, deadline):
        while True:
            for i, e in enumerate(self._events):
                if e.get("method") == method and e.get("sessionId") == session:
                    return self._events.pop(i)
            self._events.append(self._read(deadline))

    def open(self, url, screenshot=None, expression=None):
        """Loads url in a fresh tab; returns (value of `expression`, console problems)."""
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        s = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        try:
            for domain in ("Page", "Runtime", "Log"):
                self.send(domain + ".enable", session=s)
            self.send("Emulation.setDeviceMetricsOverride",
                      {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False}, s)
            self._events = [e for e in self._events if e.get("sessionId") != s]
            self.send("Page.navigate", {"url": url}, s)
            self.wait_event("Page.loadEventFired", s, time.time() + self.timeout)
            value = None
            if expression:
                r = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True}, s)
                value = r.get("result", {}).get("value")
            if screenshot:
                # Two animation frames, so what the script drew is composited.
                self.send("Runtime.evaluate", {"expression": "new Promise(r => requestAnimationFrame(() => "
                                               "requestAnimationFrame(r)))", "awaitPromise": True}, s)
                png = self.send("Page.captureScreenshot", {"format": "png"}, s)["data"]
                with open(screenshot, "wb") as f:
                    f.write(base64.b64decode(png))
            problems = []
            for e in [e for e in self._events if e.get("sessionId") == s]:
                p = e.get("params", {})
                if e["method"] == "Runtime.exceptionThrown":
                    problems.append(json.dumps(p.get("exceptionDetails", {}))[:300])
                elif e["method"] == "Runtime.consoleAPICalled" and p.get("type") in ("error", "warning", "assert"):
                    problems.append(" ".join(str(a.get("value", a.get("description"))) for a in p.get("args", [])))
                elif e["method"] == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                    problems.append(p["entry"].get("text", ""))
            return value, problems
        finally:
            self._events = [e for e in self._events if e.get("sessionId") != s]
            self.send("Target.closeTarget", {"targetId": target})
