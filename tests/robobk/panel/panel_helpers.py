"""Helpers for the panel's tests: ``robobk serve`` as a subprocess, Debian's Chromium.

The server runs the ideal plant at a few times real time with the shipped panel file
(models/panel.yaml: its 1 s heartbeat timeout included); the net, the feeding actions
and the supervisor's log are the real ones, only the arm is perfect.  Every request
goes to 127.0.0.1, whatever address the server binds.  Chromium is a system package
(scripts/system-packages.txt); Playwright drives it, no browser is downloaded.  Without
it these tests fail, they do not skip.
"""

from __future__ import annotations

import json
import os
import re
import secrets
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parents[3]
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"]
AXE = ROOT / ".venv" / "share" / "axe-core" / "axe.min.js"


class Served:
    """A running ``robobk serve``: its base URL (always loopback), token, log and output."""

    def __init__(self, proc, url, token, log, lines):
        self.proc, self.url, self.token, self.log, self.lines = proc, url, token, log, lines
        self.secret = secrets.token_hex(12)

    def client_id(self, client="test"):
        """The secret id a client named ``client`` sends (at least 16 characters)."""
        return f"{client}-{self.secret}"

    def label(self, client="test"):
        """What the log shows of that client (robobk.panel.app.client_label)."""
        from robobk.panel.app import client_label

        return client_label(self.client_id(client))

    def headers(self, client="test"):
        h = {"Content-Type": "application/json", "X-Robobk-Client": self.client_id(client)}
        if self.token:
            h["Authorization"] = f"Bearer {self.token}"
        return h

    def get(self, path, **kw):
        import httpx
        kw.setdefault("headers", self.headers())
        return httpx.get(self.url + path, timeout=10, **kw)

    def post(self, path, body=None, **kw):
        import httpx
        kw.setdefault("headers", self.headers())
        return httpx.post(self.url + path, json=body or {}, timeout=10, **kw)

    def state(self):
        return self.get("/api/state").json()

    def wait(self, pred, timeout=90.0, what="a state"):
        """Wait until ``pred(state)``; the server's own pace decides, the bound only ends a hang."""
        end = time.monotonic() + timeout
        st = None
        while time.monotonic() < end:
            st = self.state()
            if pred(st):
                return st
            time.sleep(0.05)
        raise AssertionError(f"waited {timeout} s for {what}; last state {st}")

    def records(self):
        return [json.loads(x) for x in self.log.read_text().splitlines() if x.strip()]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)
        return self.proc.returncode


def shipped_heartbeat_s() -> float:
    """The heartbeat timeout the panel ships with (models/panel.yaml)."""
    from robobk.panel.config import load_panel_config

    return load_panel_config().heartbeat.timeout_s


def serve(tmp_path, *extra, time_scale=8.0, bites=2, nofile=None, config=None):
    """``robobk serve`` on the ideal plant; ``nofile``: its open-file limit (RLIMIT_NOFILE)."""
    out = tmp_path / "serve"
    n = 1
    while out.exists():                 # a second server in the same test: its own log
        n += 1
        out = tmp_path / f"serve{n}"
    cmd = [sys.executable, "-m", "robobk.cli", "serve", "--sim", "--plant", "ideal",
           "--http-port", "0", "--time-scale", str(time_scale), "--bites", str(bites),
           "--out", str(out), *extra]
    # the pairing token is kept in the XDG config directory: the test's own, never the user's
    env = dict(os.environ, PYTHONUNBUFFERED="1",
               XDG_CONFIG_HOME=str(config or tmp_path / "config"),
               XDG_DATA_HOME=str(tmp_path / "data"))      # and the profiles: never the user's
    def limit():
        import resource
        resource.setrlimit(resource.RLIMIT_NOFILE, (nofile, nofile))

    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, env=env, preexec_fn=limit if nofile else None)
    lines: list[str] = []
    ready = threading.Event()

    def reader():
        for line in proc.stdout:
            lines.append(line)
            if "Ctrl-C" in line:
                ready.set()
        ready.set()

    threading.Thread(target=reader, daemon=True).start()
    ready.wait(120)
    text = "".join(lines)
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", text)
    assert m, f"robobk serve did not print its address:\n{text}"
    tok = re.search(r"pairing token (\S+)", text)
    return Served(proc, f"http://127.0.0.1:{m.group(1)}", tok.group(1) if tok else None,
                  out / "log.jsonl", lines)


def user_events(records):
    """(signal, kind) of every event the web raised, in log order."""
    return [(r["event"]["signal"], r["kind"]) for r in records
            if r.get("kind") in ("fire", "reject") and r["event"]["source"] == "user:web"]
