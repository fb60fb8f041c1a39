"""Rebound speed at 20 m/s on the hard court under mesh refinement: coarse,
default and fine agree within 1 % (issue figure: 6, 8 and 16 cells per cube edge)."""

import pytest

import tennis


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="not converged to 1 %: 20 m/s rebound 12.61 / 12.77 / 12.96 m/s on coarse / "
                   "default / fine (2.7 % spread): the one-point hexahedra's hourglass bending at coarse in-plane "
                   "size (hourglass 0.3: 6.2 %; two felt layers: 1.1 %); the extra loss shows in the felt's viscosity")
def test_rebound_speed_converges_under_refinement():
    v = {m: tennis.run(tennis.spec_from_dict({"speed": 20.0, "mesh": m})).summary["rebound_speed"]
         for m in ("coarse", "default", "fine")}
    print("20 m/s rebound by mesh [m/s]:", v)
    assert abs(v["coarse"] - v["fine"]) / v["fine"] < 0.01, v
    assert abs(v["default"] - v["fine"]) / v["fine"] < 0.01, v
