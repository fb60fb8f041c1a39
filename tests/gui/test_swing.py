"""A court-frame swing from the Shot tab: its spec dict is the demo's forehand, bad swing
fields are the spec's messages on their own fields, and in a real browser the run's court
picture and landing numbers are tennis.flight's for the same run."""

from __future__ import annotations

import os
import re

import pytest

import tennis
from tennis.io import read_toml

if not os.environ.get("CI"):
    pytest.importorskip("nicegui", reason="the gui extra (nicegui) is not installed: pip install 'tennis-fe[gui]'")

from tennis.demo import FOREHAND, FOREHAND_START  # noqa: E402
from tennis.gui.history import shot_toml  # noqa: E402
from tennis.gui.pages import DEFAULTS, message_field, shot_inputs  # noqa: E402
from tennis.gui.swing_tab import SWING, check_swing, court_svg, flight_start, landing, landing_text  # noqa: E402

try:
    from playwright.sync_api import expect
except ImportError:  # the browser fixture skips (fails in CI) and says how to get it
    expect = None

SWUNG = {**DEFAULTS, "shot_frame": SWING, "mount": "hand", "mesh": "coarse"}


def test_the_default_swing_is_the_demos_forehand_and_its_toml_reads_back(tmp_path):
    inputs = shot_inputs(SWUNG)
    assert not {"speed", "angle", "tilt", "spin"} & set(inputs)
    spec = tennis.spec_from_dict(inputs)
    demo = tennis.spec_from_dict({**FOREHAND, "mesh": "coarse"})
    assert spec.swing == demo.swing and spec.shot.mount == "hand"
    assert flight_start(SWUNG) == FOREHAND_START
    (tmp_path / "shot.toml").write_text(shot_toml(inputs))
    assert tennis.spec_from_dict(read_toml(tmp_path / "shot.toml")) == spec


@pytest.mark.parametrize("changes, field, words", [
    ({"face_angle": 95.0}, "face_angle", "swing.face_angle = 95.0: allowed (-90, 90) deg"),
    ({"racket_velocity_z": None}, "racket_velocity_z",
     "swing.racket_velocity = [17.0, 0.0, None]: expected three numbers x,y,z in m/s"),
    ({"ball_velocity_z": 70.0}, "ball_velocity_z", "swing.ball_velocity = [-19.8, 0.0, 70.0]: allowed magnitude <= 60 m/s"),
    ({"racket_angular_velocity_y": 500.0}, "racket_angular_velocity_y",
     "swing.racket_angular_velocity = [-10.0, 500.0, 20.0]: allowed magnitude <= 200 rad/s"),
    ({"ball_topspin_rpm": 90000.0}, "ball_topspin_rpm", "swing.ball_topspin_rpm = 90000.0"),
    ({"flight_start_y": None}, "flight_start_y", "flight.start = [-12.385, None, 1.5]: expected three numbers x,y,z in m"),
    ({"flight_start_z": 9.0}, "flight_start_z", "flight.start.z = 9.0: allowed [0.05, 4] m"),
    ({"mount": "head-clamped"}, "mount", "mount = 'head-clamped': a swing needs a racket that moves"),
])
def test_a_bad_swing_field_is_the_specs_message_on_its_own_field(changes, field, words):
    values = {**SWUNG, **changes}
    with pytest.raises(tennis.SpecError) as e:
        tennis.spec_from_dict(shot_inputs(values))
        check_swing(values)
    assert str(e.value).startswith(words) and message_field(str(e.value), values) == field


def test_the_landing_is_tennis_flights_and_the_picture_marks_it():
    from tennis.flight import fly
    from tennis.spec.flight import FlightSpec

    court = {"ball_velocity": [30.0, 0.5, 4.0], "ball_spin": [0.0, 200.0, 0.0]}
    got = landing({"court": court}, FOREHAND_START)
    f, leg = fly(FlightSpec(start=FOREHAND_START), court["ball_velocity"], court["ball_spin"])
    assert got["landing"] == f["landing"] and got["net"] == f["net"] and len(got["path"]) <= 120
    assert got["path"][0] == pytest.approx(list(FOREHAND_START)) and got["path"][-1] == pytest.approx(f["landing"]["position"])
    x, y, _ = f["landing"]["position"]
    text = landing_text(got)
    assert f"lands at x = {x:.2f} m, y = {y:.2f} m" in text and f"net clearance {f['net']['clearance_m']:.2f} m" in text
    assert (": in;" in text) == f["in_singles"]
    assert f'data-x="{x:.6g}"' in court_svg(got)


@pytest.mark.gui
def test_a_swing_run_from_the_page_shows_where_tennis_flight_lands_it(browser, server):
    from tennis.flight import fly
    from tennis.spec.flight import FlightSpec

    from .test_app import assert_refused, open_app, run_and_wait, set_number, set_select, tab

    page, _ = open_app(browser, server)
    tab(page, "Ball")
    set_select(page, "mesh", "coarse")
    tab(page, "Shot")
    set_select(page, "shot_frame", SWING)
    expect(page.locator("[data-field=speed]")).to_be_hidden()
    for axis, value, unit in (("x", "-19.8", "m/s"), ("y", "0", "m/s"), ("z", "-2.8", "m/s")):
        box = page.locator(f"[data-field=ball_velocity_{axis}]")
        expect(box.locator("input")).to_have_value(value)
        expect(box).to_contain_text(f"{axis} [{unit}]")
    expect(page.locator("[data-field=ball_velocity]")).to_contain_text("swing: ball velocity before impact, court frame")
    # a bad z component: the spec's message on that field, and no run starts
    set_number(page, "ball_velocity_z", 70)
    message = "swing.ball_velocity = [-19.8, 0.0, 70.0]: allowed magnitude <= 60 m/s"
    assert_refused(page, server, "Shot", "ball_velocity_z", message)
    set_number(page, "ball_velocity_z", -2.8)
    expect(page.locator("[data-field=ball_velocity_z]").get_by_text(message)).to_have_count(0)
    meta = run_and_wait(page, server)
    spec = tennis.spec_from_dict(meta["inputs"])
    assert spec.swing == tennis.spec_from_dict({**FOREHAND, "mesh": "coarse"}).swing and spec.shot.mount == "hand"
    c = tennis.run(spec).summary["court"]
    f, _ = fly(FlightSpec(start=FOREHAND_START), c["ball_velocity"], c["ball_spin"])
    x, y, _ = f["landing"]["position"]
    tab(page, "Results")
    shown = page.get_by_test_id("landing")
    expect(shown).to_contain_text("lands at x = ", timeout=10_000)
    m = re.search(r"lands at x = (-?[\d.]+) m, y = (-?[\d.]+) m", shown.inner_text())
    assert m.groups() == (f"{x:.2f}", f"{y:.2f}")
    assert f"net clearance {f['net']['clearance_m']:.2f} m" in shown.inner_text()
    assert ("in;" in shown.inner_text()) == f["in_singles"]
    mark = page.locator("[data-testid=court] circle[data-x]")
    assert float(mark.get_attribute("data-x")) == pytest.approx(x, rel=1e-5)
    page.close()


def test_a_study_of_a_swing_is_refused_with_what_to_do():
    import asyncio
    from concurrent.futures import ThreadPoolExecutor

    from tennis.gui.studies import Studies

    class Form:
        async def run_inputs(self):
            return shot_inputs(SWUNG), None

    class Label:
        text = ""

    studies = Studies.__new__(Studies)
    studies.form, studies.message = Form(), Label()
    with ThreadPoolExecutor(1) as pool:  # a loop of its own: Playwright's sync API may hold this thread's
        pool.submit(asyncio.run, studies.start()).result()
    assert studies.message.text == ("a string-bed map takes a racket-frame shot (Shot tab: shot given in racket "
                                    "frame)")


def test_the_strings_tab_finds_the_bed_of_a_swing():
    from tennis.gui.pages import stringbed_of
    from tennis.spec.strings import StringBedSpec

    assert stringbed_of(shot_inputs({**SWUNG, "gauge": 1.2, "cross_gauge": 1.2})) == StringBedSpec(gauge=1.2)
    assert stringbed_of(shot_inputs({**SWUNG, "shot_frame": "racket frame"})) == StringBedSpec()
