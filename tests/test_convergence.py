"""Rebound speed at 20 m/s under mesh refinement: coarse, default and fine agree within 1 %."""

import pytest

import tennis


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="not converged yet: 20 m/s rebound 13.84 / 13.91 / 15.32 m/s on coarse / "
                   "default / fine; the felt's volumetric damping scales with element length")
def test_rebound_speed_converges_under_refinement():
    v = {m: tennis.run(tennis.spec_from_dict({"speed": 20.0, "mesh": m})).summary["rebound_speed"]
         for m in ("coarse", "default", "fine")}
    assert abs(v["coarse"] - v["fine"]) / v["fine"] < 0.01, v
    assert abs(v["default"] - v["fine"]) / v["fine"] < 0.01, v
