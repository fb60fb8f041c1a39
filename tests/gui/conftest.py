"""The app's browser tests: a server started on a free loopback port, driven by Playwright on
the system's chromium (headless). Without chromium they skip and say how to get it; in CI
(env CI set) they fail instead."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("TENNIS_CHROMIUM", "/usr/bin/chromium")
HOW = "install it with `apt-get install -y chromium` (Debian/Ubuntu) or set TENNIS_CHROMIUM to a chromium binary"
ROOT = Path(__file__).resolve().parents[2]


def _need(what: str, ok: bool) -> None:
    if ok:
        return
    if os.environ.get("CI"):
        pytest.fail(f"the GUI tests need {what} in CI: {HOW}")
    pytest.skip(f"GUI tests skipped: {what} not found; {HOW}")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """`tennis gui` on a free loopback port, the run history in ``out``; ``env``: variables added to
    the server's environment."""

    def __init__(self, out: Path, env: dict | None = None):
        self.out, self.port, self.proc, self.env = out, free_port(), None, dict(env or {})
        self.url = f"http://127.0.0.1:{self.port}"

    def start(self) -> "Server":
        env = {**os.environ, **self.env}  # the server imports the tennis these tests import (the installed wheel in CI)
        env.pop("PYTEST_CURRENT_TEST", None)  # NiceGUI takes its own test mode from it: this is a real server
        self.proc = subprocess.Popen([sys.executable, "-m", "tennis.cli", "gui", "--port", str(self.port),
                                      "--out", str(self.out)], env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        self.banner = self.proc.stdout.readline()
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                urllib.request.urlopen(self.url + "/", timeout=2).read()
                return self
            except OSError:
                if self.proc.poll() is not None:
                    raise RuntimeError(f"tennis gui exited: {self.banner}{self.proc.stdout.read()}")
                time.sleep(0.2)
        raise RuntimeError("tennis gui did not answer within 60 s")

    def stop(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


@pytest.fixture(scope="session")
def browser():
    _need("chromium", Path(CHROMIUM).is_file() or bool(shutil.which(CHROMIUM)))
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _need("playwright (pip install playwright; the test extra)", False)
    try:
        import nicegui  # noqa: F401
    except ImportError:
        _need("nicegui (the gui extra)", False)
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True,
                              args=["--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                                    "--no-sandbox"])
        yield b
        b.close()


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("gui") / "tennis-runs").start()
    yield s
    s.stop()


def pytest_terminal_summary(terminalreporter):
    """Say how to get the browser where the GUI tests skipped for the want of it."""
    if not (Path(CHROMIUM).is_file() or shutil.which(CHROMIUM)) and not os.environ.get("CI"):
        terminalreporter.write_line(f"GUI tests skipped: no chromium at {CHROMIUM}; {HOW}")
