"""The ball fitted to the ITF forward band as well as the rebound table (preset prince-tour-itf, default
mesh): its deformation test and its calibration points, at their measured values."""

import pytest

from tennis.itf import FORWARD_BAND, RETURN_BAND
from tennis.itf.deformation import deformation_test
from tennis.presets.ball import CALIBRATION_ITF
from tennis.scenes import run
from tennis.spec import spec_from_dict

BALL = {"preset": "prince-tour-itf"}


@pytest.mark.slow
def test_the_itf_ball_deforms_inside_the_forward_band():
    """The quick path (no pre-compression, 2 mm steps, residual 1e-4): 6.73 mm forward, inside 5.6-7.4 mm
    (the default ball: 11.52 mm). Its return deformation, 7.68 mm, stays below its band: the model's slow
    cycle loses only the felt's hysteresis (docs/itf.md)."""
    r = deformation_test(mesh="default", ball=BALL, step=2e-3, precompress=False, tolerance=1e-4)
    assert r["forward_deformation_mm"] == pytest.approx(6.733, rel=5e-3)
    assert FORWARD_BAND[0] < r["forward_deformation_mm"] * 1e-3 < FORWARD_BAND[1]
    assert r["return_deformation_mm"] == pytest.approx(7.680, rel=5e-3)
    assert r["return_deformation_mm"] * 1e-3 < RETURN_BAND[0]
    assert r["inflated_diameter_mm"] == pytest.approx(65.801, abs=5e-3) and r["diameter_pass"]


@pytest.mark.slow
@pytest.mark.parametrize("speed, rebound", [(10.0, 7.31433), (30.0, 16.37003)])
def test_the_itf_ball_rebounds_as_its_calibration_left_it(speed, rebound):
    """A fitted speed (10 m/s; table 7.33) and a held-out one (30 m/s; table 15.99), at the fit's plate."""
    assert speed in CALIBRATION_ITF["fitted_speeds"] + CALIBRATION_ITF["held_out_speeds"]
    s = run(spec_from_dict({"kind": "ball-surface", "speed": speed, "friction": CALIBRATION_ITF["plate_friction"],
                            "ball": BALL})).summary
    assert s["rebound_speed"] == pytest.approx(rebound, rel=1e-5)


def test_the_drop_test_runs_the_ball_it_is_given(monkeypatch):
    """drop_test passes its ball fields (here the preset) to the shot it runs."""
    import tennis.itf.drop as drop

    seen = []

    class Result:
        summary = {"normal_cor": 0.75, "contact_time_ms": 4.0}

    monkeypatch.setattr(drop, "run", lambda spec, **kw: seen.append(spec) or Result())
    r = drop.drop_test(ball=BALL, temperature=20.0)
    assert seen[0].ball.preset == "prince-tour-itf" and seen[0].ball.temperature == 20.0
    assert r["rebound_height_m"] == pytest.approx((0.75 * r["impact_speed"]) ** 2 / (2 * drop.GRAVITY))
    # ball fields override the test's own, as deformation_test's do
    drop.drop_test(ball={**BALL, "mesh": "coarse", "temperature": 10.0}, temperature=20.0)
    assert (seen[1].ball.mesh, seen[1].ball.temperature, seen[1].ball.preset) == ("coarse", 10.0, "prince-tour-itf")
