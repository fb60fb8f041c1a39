"""Whole impacts of the ball on a rigid surface (coarse mesh)."""

import math

import numpy as np
import pytest

import tennis


def run(**kw):
    kw.setdefault("mesh", "coarse")
    return tennis.run(tennis.spec_from_dict({"kind": "ball-surface", **kw}))


def test_perpendicular_impact_summary_is_complete_and_balanced():
    r = run(speed=20.0)
    s = r.summary
    for key in ("rebound_speed", "normal_cor", "rebound_angle_deg", "rebound_spin", "contact_time_ms", "peak_force_n",
                "max_deformation_mm", "max_com_displacement_mm", "energy_error", "hourglass_ratio", "steps",
                "wall_time_s", "inflated_diameter_mm"):
        assert s[key] is not None and np.isfinite(s[key]), key
    # measured on the coarse ball, to the digits docs/ball.md's table prints (0.6281, 3.558 ms)
    assert s["normal_cor"] == pytest.approx(0.6281, abs=5e-5)
    assert abs(s["rebound_angle_deg"]) < 0.5 and abs(s["rebound_spin"]) < 1.0
    assert s["contact_time_ms"] == pytest.approx(3.558, abs=5e-4)
    assert s["energy_error"] < 0.01
    assert s["hourglass_ratio"] < 0.2
    e = r.history["energy"]
    assert e["total"][-1] == pytest.approx(e["total"][0], rel=0.01)
    assert e["kinetic"][0] == pytest.approx(0.5 * 0.0594 * 20.0 ** 2, rel=0.01)


def test_oblique_impact_with_friction_gains_topspin_and_loses_tangential_speed():
    r = run(speed=20.0, angle=40.0, spin=0.0)
    s = r.summary
    assert s["rebound_spin"] > 50.0  # rad/s, topspin from friction at the contact
    assert 0.0 < s["tangential_cor"] < 1.0
    assert s["rebound_angle_deg"] > 0.0
    # friction acts backwards on the ball while it slides
    ft = r.history["tangential_force"][:, 0]
    assert ft.min() < -10.0


def test_backspin_reverses_the_friction_force_and_lowers_the_rebound_angle():
    plain = run(speed=20.0, angle=40.0, spin=0.0).summary
    spun = run(speed=20.0, angle=40.0, spin=-300.0)
    assert spun.summary["rebound_angle_deg"] < plain["rebound_angle_deg"]
    assert spun.summary["rebound_spin"] < plain["rebound_spin"]


def test_frictionless_surface_keeps_the_tangential_speed():
    s = run(speed=15.0, angle=30.0, friction=0.0).summary
    assert s["tangential_cor"] == pytest.approx(1.0, abs=0.01)
    assert abs(s["rebound_spin"]) < 2.0


def test_thread_count_does_not_change_the_answer():
    shot = {"kind": "ball-surface", "speed": 18.0, "angle": 20.0, "spin": 100.0, "mesh": "coarse"}
    a = tennis.run(tennis.spec_from_dict(shot), threads=1)
    b = tennis.run(tennis.spec_from_dict(shot), threads=2)
    np.testing.assert_array_equal(a.history["com_v"], b.history["com_v"])
    assert a.summary["rebound_speed"] == b.summary["rebound_speed"]


def test_a_diverging_run_raises_simulation_error_with_a_diagnosis():
    from tennis.assemble.ball import ball_inputs, inflate
    from tennis.assemble.builder import ModelBuilder
    from tennis.scenes.surface import launch_state

    part = ball_inputs(tennis.BallSpec(mesh="coarse"))
    model = ModelBuilder().add_ball(part, plane_friction=0.0).finalize().model
    x, v = launch_state(inflate(part).node_x, model.node_mass, speed=10.0, angle_deg=0.0, spin=0.0)
    v[5, 0] = math.nan
    with pytest.raises(tennis.SimulationError) as e:
        model.run(x, v)
    msg = e.value.args[0]
    assert "diverged" in msg and "node 5" in msg and "part" in msg and "t = " in msg


@pytest.mark.parametrize("variant, cor",
                         [("punctured-ball", 0.604), ("pressurised-core", 0.816), ("punctured-core", 0.672)])
def test_every_variant_runs(variant, cor):
    """COR at 15 m/s on the coarse ball as measured, to the 3 decimals the validation
    report prints (tests/validation/test_scenarios.py holds the same figures)."""
    s = run(speed=15.0, variant=variant).summary
    assert s["normal_cor"] == pytest.approx(cor, abs=5e-4) and s["energy_error"] < 0.02


def test_plot_writes_a_png(tmp_path):
    r = run(speed=15.0)
    path = tmp_path / "impact.png"
    r.plot(path)
    assert path.stat().st_size > 10_000


def test_felt_viscous_spring_keeps_the_dashpot_rebound_at_a_longer_step():
    """The spring in series with the felt's viscosity (ball.felt_viscous_modulus) relaxes
    in microseconds, so a 30 m/s impact loses what the bare dashpot loses, but the
    crushed felt no longer holds the step down to the dashpot's limit."""
    dashpot = run(speed=30.0, ball={"felt_viscous_modulus": 0.0}).summary
    branch = run(speed=30.0).summary
    assert tennis.spec_from_dict({"kind": "ball-surface", "speed": 30.0}).ball.parameters()["felt_viscous_modulus"] > 0.0
    assert branch["rebound_speed"] == pytest.approx(dashpot["rebound_speed"], rel=0.005)
    assert branch["contact_time_ms"] == pytest.approx(dashpot["contact_time_ms"], rel=0.01)
    assert branch["steps"] < 0.85 * dashpot["steps"], (branch["steps"], dashpot["steps"])
    assert branch["energy_error"] < 0.01
