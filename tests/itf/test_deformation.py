"""The ITF deformation test: its path and read-off (no simulation), and the press
physics on the coarse ball (a stiffer ball by the analytic ratio, step halving)."""

import numpy as np
import pytest

from tennis import _core
from tennis.assemble.ball import ball_inputs, outer_node_area
from tennis.errors import SpecError
from tennis.itf import FORWARD_BAND, RETURN_BAND, TEST_LOAD, crossing, deformation_test, press_path
from tennis.itf.deformation import COMPRESSION, INITIAL_LOAD, LEAD
from tennis.presets.model import PLANE_STIFFNESS
from tennis.spec.ball import BallSpec


def test_the_rules_figures():
    assert TEST_LOAD == pytest.approx(80.07, abs=0.01)  # 18 lb = 8.165 kg
    assert INITIAL_LOAD == pytest.approx(0.973, abs=0.001)  # 3.5 oz
    assert FORWARD_BAND == (0.0056, 0.0074) and RETURN_BAND == (0.0080, 0.0108)


def test_the_path_precompresses_three_axes_then_goes_forward_and_back_on_z():
    free = np.array([0.066, 0.0661, 0.0662])
    st, branch = press_path(free, 1e-3)
    axes = st[:, :3]
    for a in range(3):
        on = np.flatnonzero(axes[:, a] == 1.0)
        assert free[a] - st[on, 3].min() == pytest.approx(COMPRESSION)
    fw, rt = st[branch["forward"]], st[branch["return"]]
    assert (fw[:, 2] == 1).all() and (rt[:, 2] == 1).all()
    d_fw, d_rt = free[2] - fw[:, 3], free[2] - rt[:, 3]
    assert d_fw[0] == pytest.approx(-LEAD) and d_fw[-1] == pytest.approx(COMPRESSION)
    assert (np.diff(d_fw) > 0).all() and (np.diff(d_rt) < 0).all() and np.diff(d_fw).max() <= 1e-3 + 1e-12
    assert d_rt[0] == pytest.approx(COMPRESSION)  # the return branch starts where the forward one turns
    # the plates close by one step at most anywhere on the path (a bigger jump crushes the felt)
    assert np.diff(st[:, 3])[np.all(np.diff(axes, axis=0) == 0, axis=1)].min() >= -1e-3 - 1e-12
    plain, _ = press_path(free, 1e-3, precompress=False)
    assert (plain[:, 2] == 1).all() and len(plain) < len(st)


def test_crossing_follows_a_power_law_and_falls_back_to_a_line():
    d = np.array([0.0, 1.0, 2.0, 3.0])
    # Hertz-like F = 10 d^1.5 is read off exactly between stations
    assert crossing(d, 10.0 * d ** 1.5, 20.0) == pytest.approx(2.0 ** (2 / 3))
    assert crossing(d, np.array([0.0, 10.0, 30.0, 60.0]), 5.0) == pytest.approx(0.5)  # from F = 0: a line
    assert crossing(d[::-1], 10.0 * d[::-1] ** 1.5, 20.0) == pytest.approx(2.0 ** (2 / 3))  # falling
    assert crossing(d, np.array([0.0, 1.0, 2.0, 3.0]), 80.0) is None


@pytest.mark.parametrize("kwargs, message", [
    ({"step": 0.01}, "step = 0.01: allowed [0.0001, 0.00254] m"),
    ({"tolerance": 0.5}, "tolerance = 0.5: allowed [1e-08, 0.001] (residual force / applied force)"),
    ({"compression": 0.001}, "compression = 0.001: allowed [0.005, 0.03] m"),
    ({"variant": "flat"}, "variant = 'flat'"),
])
def test_bad_input_is_named(kwargs, message):
    with pytest.raises(SpecError, match=message.replace("[", r"\[").replace("(", r"\(").replace(")", r"\)")):
        deformation_test(mesh="coarse", **kwargs)


def _press(part, x, deformations, *, tolerance=1e-5, stiffness=PLANE_STIFFNESS):
    model = _core.Model(**part.inputs)
    outer = part.mesh.outer_nodes
    free = float(np.ptp(x[outer][:, 2]))
    stations = np.array([[0.0, 0.0, 1.0, free - d] for d in deformations])
    _, r = model.press(node_x=x, stations=stations, nodes=outer, centre=x.mean(axis=0), friction=0.0,
                       node_area=outer_node_area(part.mesh), stiffness=stiffness, tolerance=tolerance)
    assert all(r["converged"])
    return free - r["extent"], 0.5 * (r["force_lower"] + r["force_upper"])


def _stiffer(part, factor):
    for p in part.inputs["parts"]:
        p["ogden_mu"] = [factor * m for m in p["ogden_mu"]]
        p["prony_g"] = [factor * g for g in p["prony_g"]]
        p["bulk_modulus"] *= factor
    return part


def test_a_stiffer_shell_takes_the_analytic_force_ratio():
    """Without gas the core's elastic problem is homogeneous in the moduli: twice every
    modulus (Ogden, bulk; the Prony moduli, which set the hourglass control's modulus; and
    the plates' penalty stiffness per area) needs twice the force for the same deformation,
    so in the linear range the deformation under a load halves."""
    soft = ball_inputs(BallSpec(mesh="coarse", variant="punctured-core"))
    stiff = _stiffer(ball_inputs(BallSpec(mesh="coarse", variant="punctured-core")), 2.0)
    for part in (soft, stiff):
        part.inputs.pop("gas")
    d = [0.5e-3, 1.0e-3]
    d1, f1 = _press(soft, soft.mesh.node_x, d)
    d2, f2 = _press(stiff, stiff.mesh.node_x, d, stiffness=2.0 * PLANE_STIFFNESS)
    # the plates' penetration takes 2.5 % of the gap on the bare core, the same share at twice the moduli
    assert np.allclose(d1, d, rtol=0.03) and d2 == pytest.approx(d1, rel=1e-3)
    assert f2 / f1 == pytest.approx([2.0, 2.0], rel=0.01)
    # linear range: F proportional to d within 2 % over the first millimetre
    assert (f1[1] / d1[1]) / (f1[0] / d1[0]) == pytest.approx(1.0, abs=0.02)


def _forward_forces(variant, step, **kw):
    r = deformation_test(mesh="coarse", variant=variant, step=step, precompress=False, tolerance=1e-4, **kw)
    assert r["converged"] and r["max_force_imbalance"] < 1e-3 and r["max_penetration_mm"] < 0.1
    return np.array(r["path"]["force_n"][slice(*r["path"]["forward"])]), r


def test_halving_the_step_keeps_the_core_on_its_path():
    """Quasi-static without the felt: every station converged and the plates balanced, and
    the stations a 1 mm path shares with a 2 mm path (8 lead stations, then every second
    one) carry the same force within 3 % (coarse core, no pre-compression)."""
    (f2, _), (f1, _) = (_forward_forces("pressurised-core", s, compression=0.006) for s in (2e-3, 1e-3))
    assert f1[9::2] == pytest.approx(f2[8:], rel=0.03)


@pytest.mark.slow
def test_halving_the_step_keeps_the_felted_ball_on_its_path():
    """The felt keeps the largest compression it passed through, so a plate that jumps to
    its station and crushes the felt before the ball follows leaves a softer felt on a
    coarser path (9-14 % less force at 2 mm than at 1 mm steps with jumping plates and the
    former hourglass update, which locked in the crushed felt's stiffness). The
    plates move over press.ramp_steps instead: the forward deformation agrees within 1.5 %
    (measured 0.8 %) and the shared stations from 40 N up within 2 % (measured 0.8-1.5 %).
    Below that the felt's first crush still depends on the path: 3-14 % at 4-28 N."""
    (f2, r2), (f1, r1) = (_forward_forces("pressurised-ball", s, compression=0.014) for s in (2e-3, 1e-3))
    assert r1["forward_deformation_mm"] == pytest.approx(r2["forward_deformation_mm"], rel=0.015)
    loaded = f2[8:] > 40.0
    assert loaded.sum() >= 3 and f1[9::2][loaded] == pytest.approx(f2[8:][loaded], rel=0.02)
