"""Rebound speed at 20 m/s on the hard court under mesh refinement (coarse, default and fine:
6, 8 and 16 cells per cube edge), with no tuned coefficient in the element.

Measured with the assumed-strain hexahedron, the ball calibrated on 10-25 m/s and the plate's
stiffness per unit area the same on every mesh: 12.562 / 12.727 / 13.045 m/s (not yet in the
asymptotic range). The meshes converge monotonically, but the default ball is 2.4 % below the
fine one where issue 17 asks for 0.5 % (the lever left: more elements through the wall or a
finer default mesh)."""

import functools

import pytest

import tennis


@functools.cache
def rebound(mesh: str) -> float:
    return tennis.run(tennis.spec_from_dict({"kind": "ball-surface", "speed": 20.0, "mesh": mesh})).summary["rebound_speed"]


@pytest.mark.slow
def test_rebound_speed_converges_monotonically_under_refinement():
    v = {m: rebound(m) for m in ("coarse", "default", "fine")}
    print("20 m/s rebound by mesh [m/s]:", v)
    assert v == pytest.approx({"coarse": 12.562, "default": 12.727, "fine": 13.045}, abs=5e-4)
    assert v["coarse"] < v["default"] < v["fine"]


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="default ball 2.4 % below the fine one (issue 17 asks for 0.5 %)")
def test_the_default_ball_is_within_half_a_percent_of_the_fine_one():
    assert abs(rebound("default") - rebound("fine")) / rebound("fine") < 0.005
