"""A run that diverges in its worker process shows the core's own diagnosis in the page, and the
server goes on serving: a normal run from the same page then completes.

The server is started with the worker's test-only hook (tennis.gui.worker.DIVERGE_ENV): a shot
at DIVERGING_SPEED has one ball node kicked at 10 km/s, which the explicit step cannot follow, so
the core's watchdog stops the run with its diagnosis; every other shot runs as usual."""

from __future__ import annotations

import json
import re
import time

import pytest

try:
    from playwright.sync_api import expect
except ImportError:  # the browser fixture skips (fails in CI) and says how to get it
    expect = None

import tennis
from tennis.gui.worker import DIVERGE_ENV, diverging, failure_text
from tennis.results.table import cell

from .conftest import Server
from .test_app import RUN_TIMEOUT_S, SPEC, coarse_shot, open_app, run_and_wait, shown_value, tab

pytestmark = pytest.mark.gui

#: the inbound speed [m/s] whose runs the hook makes diverge
DIVERGING_SPEED = 17.0


@pytest.fixture(scope="module")
def diverging_server(tmp_path_factory):
    s = Server(tmp_path_factory.mktemp("gui") / "tennis-runs", env={DIVERGE_ENV: str(DIVERGING_SPEED)}).start()
    yield s
    s.stop()


def core_diagnosis(monkeypatch, inputs) -> str:
    """The message tennis.run raises for the diverging shot ``inputs`` (the hook in this process)."""
    monkeypatch.setenv(DIVERGE_ENV, str(DIVERGING_SPEED))
    with diverging(inputs), pytest.raises(tennis.SimulationError) as e:
        tennis.run(tennis.spec_from_dict(inputs))
    return failure_text(e.value)


def wait_failed(server, before) -> dict:
    deadline = time.monotonic() + RUN_TIMEOUT_S
    while time.monotonic() < deadline:
        new = [p for p in (server.out / "runs").glob("*/meta.json") if p.parent.name not in before]
        if new and (meta := json.loads(new[0].read_text()))["status"] in ("done", "failed"):
            return meta
        time.sleep(0.2)
    raise AssertionError(f"no run finished within {RUN_TIMEOUT_S} s")


def test_the_hook_diverges_only_its_speed_and_only_with_the_variable(monkeypatch):
    from tennis.scenes import racket

    message = core_diagnosis(monkeypatch, {**SPEC, "speed": DIVERGING_SPEED})
    # the core's diagnosis, as `tennis run` prints it: not the error's argument tuple
    assert re.match(r"simulation diverged \([a-z ]+\) at t = [\d.]+ ms, step \d+, part '\w+', element \d+", message)
    assert racket.launch.__name__ == "launch"  # put back
    with diverging({**SPEC, "speed": 15.0}):  # another speed: untouched
        assert racket.launch.__name__ == "launch"
    monkeypatch.delenv(DIVERGE_ENV)
    with diverging({**SPEC, "speed": DIVERGING_SPEED}):  # no variable: untouched
        assert racket.launch.__name__ == "launch"


def test_a_diverging_run_shows_the_cores_diagnosis_and_the_server_keeps_serving(browser, diverging_server,
                                                                                  monkeypatch):
    server = diverging_server
    page, _ = open_app(browser, server)
    coarse_shot(page, speed=DIVERGING_SPEED)
    before = {p.name for p in (server.out / "runs").glob("*")}
    tab(page, "Run")
    page.get_by_test_id("run").click()
    meta = wait_failed(server, before)
    message = core_diagnosis(monkeypatch, meta["inputs"])  # the same shot in this process
    assert meta["status"] == "failed" and meta["error"] == message, meta
    expect(page.get_by_test_id("status")).to_have_text(f"run {meta['id'][:6]} failed: {message}", timeout=10_000)
    tab(page, "Results")
    expect(page.get_by_test_id("diagnosis")).to_have_text(f"{meta['id'][:6]}: {message}", timeout=10_000)
    # the same page, a normal shot: it runs to the end and shows its rebound speed
    coarse_shot(page, speed=SPEC["speed"])
    done = run_and_wait(page, server)
    assert done["id"] != meta["id"]
    expected = tennis.run(tennis.spec_from_dict(SPEC)).summary
    assert shown_value(page, "Rebound speed [m/s]") == cell(expected["rebound_speed"])
    expect(page.get_by_test_id("diagnosis")).to_have_text("")
    page.close()
