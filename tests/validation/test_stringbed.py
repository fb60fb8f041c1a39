"""The string-bed validation driver (validation/stringbed.py): every series of the
three reference scenarios is listed, the report and plots are written, and one
series point runs on the coarse ball (the full run is `python -m validation.run
--only stringbed`)."""

import pytest

from validation import stringbed
from validation.run import main


def _fake_row(v: float, w: float) -> dict:
    row = {k: 0.0 for k in stringbed.KEYS}
    row.update(rebound_speed=v, rebound_spin=w, steps=1)
    return row


def _fake_results() -> dict:
    sc, loc, grid = stringbed.STRINGBED_HEAD_CLAMPED, stringbed.HEAD_CLAMPED_LOCATIONS, stringbed.HEAD_CLAMPED_GRID
    b = sc["backspin"]
    series = [{"name": f"s{i}", "speed": sc["speed"][i], "angle": sc["angle"][i], "at": [sc["offset_from_long_axis"][i], 0.0],
               "backspin": b, "rows": [_fake_row(20 - k, 300 - 50 * k) for k in range(len(b))], "trends": {}}
              for i in range(len(sc["speed"]))]
    locations = [{"name": n, "speed": loc["speed"][i], "angle": loc["angle"][i], "at": [loc["x"][i], loc["y"][i]],
                  "backspin": b, "rows": [_fake_row(15 - k + 0.1 * i, 200 - 40 * k) for k in range(len(b))], "trends": {}}
                 for i, n in enumerate(loc["names"])]
    res = {"mesh": "coarse", "stringbed_head_clamped": series, "stringbed_speed_falls_with_angle": [True] * len(b),
           "head_clamped_locations": locations,
           "head_clamped_grid": {**grid, "rows": [_fake_row(13.5, 170) for _ in grid["x"]]}}
    res["tip_reading"] = stringbed.tip_reading(res)
    lub = stringbed.LUBRICATION
    res["string_lubrication"] = {**lub, "rows": [_fake_row(16.8, 40 + 30 * k) for k in range(len(lub["string_friction"]))],
                                 "gain": {"0.1 -> 0.05": 0.25, "0.1 -> 0.01": 0.8}}
    return res


def test_every_reference_series_is_listed():
    sc = stringbed.STRINGBED_HEAD_CLAMPED
    assert len(sc["speed"]) == len(sc["angle"]) == len(sc["offset_from_long_axis"]) == 6
    assert sc["backspin"] == [0, 200, 400, 600]
    loc = stringbed.HEAD_CLAMPED_LOCATIONS
    assert set(loc["y"]) >= {0.007, 0.070}  # both readings of the tip
    assert len(stringbed.HEAD_CLAMPED_GRID["x"]) == 9


def test_report_and_plots_are_written(tmp_path):
    res = _fake_results()
    stopped = {**{k: float("nan") for k in stringbed.KEYS}, "error": "simulation diverged (energy growth)"}
    res["stringbed_head_clamped"][3]["rows"][0] = stopped
    text = stringbed.report(res)
    assert "Tip reading" in text and "head_clamped_grid" in text and text.count("| 600 |") == 11
    assert "Runs stopped by the watchdog" in text and "s3, backspin 0" in text
    assert "string_lubrication" in text and "0.1 -> 0.05: +25%" in text and "0.1 -> 0.01: +80% (outside)" in text
    assert res["tip_reading"]["tip_007_vs_tip_070"]["speed_ratio"] > 0.0
    names = stringbed.plots(res, tmp_path)
    assert all((tmp_path / n).stat().st_size > 5000 for n in names)


def test_only_rejects_an_unknown_part(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--only", "frame"])
    assert e.value.code == 2
    assert "--only" in capsys.readouterr().err


@pytest.mark.core
def test_one_series_point_runs_on_the_coarse_ball():
    r = stringbed._run("coarse", mount="stringbed", speed=20.4, angle=18.3, spin=-200.0, at=[0.042, 0.0])
    assert set(r) == set(stringbed.KEYS)
    # measured, to the digits the report prints (v_out / angle / spin: 2 / 1 / 0 decimals);
    # the bound that holds whatever the model: a fixed bed gives back less than 20.4 m/s
    assert r["rebound_speed"] == pytest.approx(17.314, abs=0.005) and r["rebound_speed"] < 20.4
    assert r["rebound_angle_deg"] == pytest.approx(2.07, abs=0.05)
    assert r["rebound_spin"] == pytest.approx(23.4, abs=0.5)
    assert r["energy_error"] < 0.001  # measured 0.008 %
