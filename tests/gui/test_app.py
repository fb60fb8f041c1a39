"""The design tool in a real browser: a coarse ball-on-racket shot run from the page gives the
numbers of tennis.run, bad input is marked on its field and starts no run, the 3-D view
draws, two runs compare side by side, the exported TOML runs with `tennis run`, the page
asks nothing of any other host, and the history survives a restart."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
import time
import urllib.error
import urllib.request
from urllib.parse import urlparse

import pytest

try:
    from playwright.sync_api import expect
except ImportError:  # the browser fixture skips (fails in CI) and says how to get it
    expect = None

import tennis
import tennis.results.table
from tennis.results.table import cell

from .conftest import ROOT

pytestmark = pytest.mark.gui

#: the shot of these tests, as the page sets it (the coarse ball: a run of a few seconds)
SHOT = {"speed": 15, "angle": 30, "spin": -100, "at_x": 0.02, "at_y": 0.01}
SPEC = {"kind": "racket", "mount": "head-clamped", "speed": 15.0, "angle": 30.0, "tilt": 0.0, "spin": -100.0,
        "at": [0.02, 0.01], "string": "nylon-1.32", "tension": 289.0, "pattern": "16x19", "mesh": "coarse"}
RUN_TIMEOUT_S = 120


def open_app(browser, server):
    page = browser.new_page(viewport={"width": 1280, "height": 1000})
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    page.goto(server.url + "/")
    page.wait_for_selector("[data-field=speed] input")
    return page, requests


def tab(page, name):
    page.get_by_role("tab", name=name).click()


def set_number(page, field, value):
    box = page.locator(f"[data-field={field}] input")
    box.fill(str(value))
    box.press("Tab")


def set_select(page, field, value):
    page.locator(f"[data-field={field}] .q-field").click()
    page.get_by_role("option", name=value, exact=True).click()


def coarse_shot(page, **fields):
    tab(page, "Ball")
    set_select(page, "mesh", "coarse")
    tab(page, "Shot")
    for k, v in {**SHOT, **fields}.items():
        set_number(page, k, v)


def assert_refused(page, server, tab_name, field, message):
    """Run with a bad value on ``tab_name``'s ``field``: the Run tab names the tab with ``message``, the field
    shows it, and no run starts."""
    before = sorted(p.name for p in (server.out / "runs").iterdir())
    tab(page, "Run")
    page.get_by_test_id("run").click()
    expect(page.get_by_test_id("form-error")).to_have_text(f"{tab_name} tab: {message}")
    tab(page, tab_name)
    page.locator(f"[data-field={field}]").get_by_text(message).wait_for(timeout=5000)
    time.sleep(0.5)
    assert sorted(p.name for p in (server.out / "runs").iterdir()) == before


def run_and_wait(page, server):
    before = {p.parent.name for p in (server.out / "runs").glob("*/meta.json")}
    tab(page, "Run")
    page.get_by_test_id("run").click()
    deadline = time.monotonic() + RUN_TIMEOUT_S
    while time.monotonic() < deadline:
        new = [p for p in (server.out / "runs").glob("*/meta.json") if p.parent.name not in before]
        if new:
            meta = json.loads(new[0].read_text())
            if meta["status"] in ("done", "failed"):
                break
        time.sleep(0.2)
    else:
        raise AssertionError(f"no run finished within {RUN_TIMEOUT_S} s")
    assert len(new) == 1 and meta["status"] == "done", meta
    expect(page.get_by_test_id("status")).to_contain_text(f"run {meta['id'][:6]} done", timeout=10_000)
    return meta


def shown_value(page, quantity, column=1):
    tab(page, "Results")
    row = page.locator("[data-testid=summary] tbody tr", has_text=quantity).first
    return row.locator("td").nth(column).inner_text().strip()


@pytest.fixture(scope="module")
def first_run(browser, server):
    page, requests = open_app(browser, server)
    coarse_shot(page)
    meta = run_and_wait(page, server)
    yield page, requests, meta
    page.close()


def test_the_banner_names_the_address_and_the_shot_runs_as_tennis_run(first_run, server):
    assert server.banner.startswith(f"tennis gui: http://127.0.0.1:{server.port}/")
    page, _, meta = first_run
    assert meta["status"] == "done" and meta["inputs"]["mesh"] == "coarse"
    expected = tennis.run(tennis.spec_from_dict(SPEC)).summary
    assert shown_value(page, "Rebound speed [m/s]") == cell(expected["rebound_speed"])
    assert shown_value(page, "Contact time [ms]") == cell(expected["contact_time_ms"])
    # the quantities in words, each with its unit; no key names
    from tennis.gui.scene import SUMMARY_ROWS
    from tennis.results.keys import label

    names = page.locator("[data-testid=summary] tbody tr td:first-child").all_inner_texts()
    assert names == [label(k) for k in SUMMARY_ROWS if tennis.results.table.value_at(expected, k) is not None]
    assert "Rebound angle [deg]" in names and "Peak force [N]" in names and "Normal COR" in names
    assert shown_value(page, "Rebound angle [deg]") == cell(expected["rebound_angle_deg"])
    head = page.locator("[data-testid=summary] thead").inner_text()
    assert "quantity" in head and "unit" not in head and "rebound_speed" not in page.locator(
        "[data-testid=summary]").inner_text()


def test_a_bad_value_is_marked_on_its_field_and_starts_no_run(browser, server):
    page, _ = open_app(browser, server)
    for tab_name, field, value, message, good in (
            ("Shot", "speed", -5, "speed = -5.0: allowed [2, 80] m/s", 30),
            ("Strings", "tension", 1000, "tension = 1000.0: allowed [50, 450] N", 289)):
        tab(page, tab_name)
        set_number(page, field, value)
        assert_refused(page, server, tab_name, field, message)
        set_number(page, field, good)
    page.close()


def test_the_3d_view_draws(first_run):
    from PIL import Image

    page = first_run[0]
    tab(page, "Results")
    view = page.get_by_test_id("view")
    view.scroll_into_view_if_needed()
    time.sleep(1.0)
    image = Image.open(io.BytesIO(view.screenshot())).convert("RGB")
    colours = image.getcolors(maxcolors=1 << 16)
    assert colours is None or len(colours) > 20  # not one blank colour: points and lines drawn


def test_the_time_slider_changes_the_view_and_the_time(first_run, server):
    from PIL import Image, ImageChops

    page, _, meta = first_run
    assert (server.out / "runs" / meta["id"] / "states.npz").is_file()
    tab(page, "Results")
    view, label = page.get_by_test_id("view"), page.get_by_test_id("time")
    view.scroll_into_view_if_needed()
    expect(label).to_contain_text("ms (frame ", timeout=10_000)
    time.sleep(1.0)
    before_text, before = label.inner_text(), Image.open(io.BytesIO(view.screenshot())).convert("RGB")
    assert not before_text.startswith("t = 0.000 ms")  # it opens at the peak force
    page.get_by_test_id("time-slider").focus()
    page.keyboard.press("Home")  # the first recorded frame: the ball before it meets the strings
    expect(label).to_contain_text("t = 0.000 ms (frame 1 of ", timeout=10_000)
    time.sleep(1.0)
    after = Image.open(io.BytesIO(view.screenshot())).convert("RGB")
    assert ImageChops.difference(before, after).getbbox() is not None
    page.get_by_test_id("play").click()
    expect(label).not_to_contain_text("(frame 1 of ", timeout=10_000)


def test_the_paraview_series_gif_and_deck_are_served_by_run_id(first_run, server):
    import zipfile

    from PIL import Image

    page, _, meta = first_run
    tab(page, "Export")
    got = {}
    for kind, name in (("zip", "paraview.zip"), ("gif", "impact.gif"), ("k", "deck.k")):
        href = page.get_by_test_id(f"download-{kind}").get_attribute("href")
        assert href == f"/download/{meta['id']}/{name}"
        with urllib.request.urlopen(server.url + href, timeout=300) as r:
            got[name] = (r.headers["content-type"], r.read())
    names = zipfile.ZipFile(io.BytesIO(got["paraview.zip"][1])).namelist()
    assert "impact.pvd" in names and any(n.startswith("impact/ball_") and n.endswith(".vtu") for n in names)
    assert got["paraview.zip"][0] == "application/zip"
    assert got["deck.k"][1].startswith(b"*KEYWORD")
    gif = Image.open(io.BytesIO(got["impact.gif"][1]))
    assert gif.format == "GIF" and gif.n_frames > 1
    for bad in ("../../etc/passwd", "0123456789ab"):
        with pytest.raises(urllib.error.HTTPError):
            urllib.request.urlopen(f"{server.url}/download/{bad}/deck.k")


def test_two_runs_compare_side_by_side(first_run, server):
    page, _, meta = first_run
    coarse_shot(page, speed=20)
    second = run_and_wait(page, server)
    tab(page, "Results")
    page.get_by_test_id("pick-b").click()
    page.get_by_role("option").filter(has_text=meta["id"][:6]).first.click()
    head = page.locator("[data-testid=summary] thead")
    expect(head).to_contain_text(meta["id"][:6], timeout=5000)
    assert second["id"][:6] in head.inner_text()
    a, b = float(shown_value(page, "Rebound speed [m/s]", 1)), float(shown_value(page, "Rebound speed [m/s]", 2))
    assert b < a  # the second column is the first run's, at 15 m/s against 20 m/s
    angle = page.locator("[data-testid=summary] tbody tr", has_text="Rebound angle [deg]").locator("td")
    assert angle.count() == 3  # the label and both runs' values, in the one table of labels


def test_the_exported_toml_runs_with_tennis_run_and_gives_the_same_numbers(first_run, server, tmp_path):
    page, _, _ = first_run
    tab(page, "Export")
    href = page.get_by_test_id("download-toml").get_attribute("href")
    run_id = href.split("/")[2]
    meta = json.loads((server.out / "runs" / run_id / "meta.json").read_text())
    assert href == f"/download/{run_id}/shot.toml" and meta["status"] == "done"
    path = tmp_path / "shot.toml"
    path.write_bytes(urllib.request.urlopen(server.url + href).read())
    out = subprocess.run([sys.executable, "-m", "tennis.cli", "run", str(path), "--json"], capture_output=True,
                         text=True, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    ran = json.loads(out.stdout)
    stored = json.loads(urllib.request.urlopen(f"{server.url}/download/{meta['id']}/result.json").read())
    for key in ("rebound_speed", "rebound_angle_deg", "rebound_spin", "contact_time_ms", "peak_force_n"):
        assert ran[key] == stored[key], key
    csv_rows = urllib.request.urlopen(f"{server.url}/download/{meta['id']}/history.csv").read().decode().splitlines()
    assert csv_rows[0] == "time_s,normal_force_n,bed_deflection_m" and len(csv_rows) > 20
    peak = max(float(r.split(",")[1]) for r in csv_rows[1:])
    assert peak == stored["peak_force_n"]
    for bad in ("../../etc/passwd", "0123456789ab", meta["id"] + "x"):
        with pytest.raises(urllib.error.HTTPError):
            urllib.request.urlopen(f"{server.url}/download/{bad}/shot.toml")
    with pytest.raises(urllib.error.HTTPError):
        urllib.request.urlopen(f"{server.url}/download/{meta['id']}/meta.json")


def test_the_page_asks_nothing_of_another_host(first_run):
    _, requests, _ = first_run
    assert requests and all(urlparse(u).hostname == "127.0.0.1" for u in requests if not u.startswith("data:"))


def test_a_click_on_the_bed_sets_the_impact_point_and_run_shows_the_estimate_at_once(browser, server):
    from tennis.gui.scene import bed_point
    from tennis.spec.strings import StringBedSpec

    page, _ = open_app(browser, server)
    tab(page, "Shot")
    img = page.get_by_test_id("bed")
    box = img.bounding_box()
    img.click(position={"x": box["width"] / 2 + 36, "y": box["height"] / 2 - 24})
    bed = StringBedSpec()
    x, y = bed_point(bed.length / 2, bed.width / 2, box["width"] / 2 + 36, box["height"] / 2 - 24)
    assert x == pytest.approx(0.030, abs=0.001) and y == pytest.approx(0.020, abs=0.001)
    expect(page.locator("[data-field=at_y] input")).not_to_have_value("0")
    shown = [float(page.locator(f"[data-field={f}] input").input_value()) for f in ("at_x", "at_y")]
    assert shown == pytest.approx([x, y], abs=0.0015)  # a pixel is 0.83 mm
    tab(page, "Run")
    page.get_by_test_id("run").click()
    expect(page.get_by_test_id("estimate")).to_contain_text("normal rebound 25.2 m/s", timeout=2000)  # 0.84 x 30
    page.get_by_test_id("cancel").click()
    expect(page.get_by_test_id("status")).to_contain_text("cancelled", timeout=10_000)
    page.close()


def test_the_strings_tab_gives_the_beds_stiffness_and_ping(browser, server):
    from tennis.scenes.stringbed_properties import stringbed_report
    from tennis.spec.strings import StringBedSpec

    page, _ = open_app(browser, server)
    tab(page, "Strings")
    set_select(page, "cross_string", "polyester-1.25")
    page.get_by_test_id("bed-report").click()
    expect(page.get_by_test_id("bed-figures")).to_contain_text("ping", timeout=60_000)
    r = stringbed_report(StringBedSpec(cross_string="polyester-1.25"))
    text = page.get_by_test_id("bed-figures").inner_text()
    assert f"stiffness {r['stiffness_n_per_mm']:.1f} N/mm, ping {r['ping_frequency_hz']:.0f} Hz" in text
    page.close()


def test_the_history_survives_a_restart(first_run, server, browser):
    ids = [m.name for m in (server.out / "runs").iterdir()]
    assert len(ids) >= 2
    server.stop()
    server.start()  # the same folder and port
    page, _ = open_app(browser, server)
    tab(page, "Results")
    page.get_by_test_id("pick-a").click()
    for run_id in ids:
        expect(page.get_by_role("option").filter(has_text=run_id[:6])).to_have_count(1)
    page.close()


def test_a_run_is_cancelled_from_the_page(browser, server):
    page, _ = open_app(browser, server)
    before = {p.name for p in (server.out / "runs").iterdir()}
    tab(page, "Shot")
    set_number(page, "speed", 40)  # the default ball: a run of tens of seconds
    tab(page, "Run")
    page.get_by_test_id("run").click()
    expect(page.get_by_test_id("status")).to_contain_text("running", timeout=20_000)
    page.get_by_test_id("cancel").click()
    expect(page.get_by_test_id("status")).to_contain_text("cancelled", timeout=10_000)
    (new,) = {p.name for p in (server.out / "runs").iterdir()} - before
    assert json.loads((server.out / "runs" / new / "meta.json").read_text())["status"] == "cancelled"
    page.close()


def test_a_four_run_study_runs_and_its_map_and_csv_appear(browser, server):
    page, _ = open_app(browser, server)
    coarse_shot(page)
    tab(page, "Studies")
    page.get_by_test_id("study-points").fill("0,0; 0.03,0; 0,0.05; -0.03,-0.04")
    page.get_by_test_id("study-run").click()
    # while it runs: the finished runs and each working run's progress, a fraction that grows
    working = re.compile(r"running: [0-3] of 4 runs done, [1-4] running \((\d+) %")
    status = page.get_by_test_id("study-status")
    expect(status).to_have_text(working, timeout=120_000)
    seen = set()
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and "finished" not in (text := status.inner_text()):
        if m := working.search(text):
            seen.add(int(m.group(1)))
        time.sleep(0.2)
    assert len(seen) > 1 and max(seen) > 0, seen  # it moved while the runs worked
    expect(status).to_contain_text("finished: 4 of 4 runs done", timeout=180_000)
    discs = page.locator("[data-testid=study-map] circle[data-value]")
    expect(discs).to_have_count(4)
    values = sorted(float(discs.nth(i).get_attribute("data-value")) for i in range(4))
    assert 5.0 < values[0] < values[-1] < 15.0  # rebound speeds [m/s] of the 15 m/s shot, off-centre lower
    href = page.get_by_test_id("study-csv").get_attribute("href")
    rows = urllib.request.urlopen(server.url + href).read().decode().splitlines()
    assert len(rows) == 5 and "rebound_speed" in rows[0]
    page.close()
