"""The core's free vibration against the exact thick-shell solution (validation/shell_modes.py)."""

import math

import pytest

from validation.shell_modes import core_model, exact_frequencies, fe_frequency


def _lame_free(nu: float) -> tuple[float, float]:
    """Shear and bulk moduli [Pa] of unit shear modulus and Poisson's ratio ``nu``."""
    return 1.0, 2.0 * (1 + nu) / (3 * (1 - 2 * nu))


def test_a_sphere_with_a_pinhole_rings_as_lamb_s_solid_sphere():
    """Lamb's solid sphere, ν = 1/4: ωb/c_T = 2.6399 and 4.8653 for n = 2, 4.4400 for n = 0
    (the breathing mode, ωb/c_L = 2.5635)."""
    shear, bulk = _lame_free(0.25)
    to_xi = lambda f: 2 * math.pi * f  # b = 1 m, c_T = 1 m/s  # noqa: E731
    n2 = [to_xi(f) for f in exact_frequencies(2, 1e-3, 1.0, shear, bulk, 1.0, 1.0, df=0.002)]
    assert n2 == pytest.approx([2.6399, 4.8653], abs=2e-4)
    n0 = [to_xi(f) for f in exact_frequencies(0, 1e-3, 1.0, shear, bulk, 1.0, 1.0, df=0.002)]
    assert n0 == pytest.approx([4.4400], abs=2e-4)


def test_a_thin_shell_breathes_at_the_membrane_frequency():
    """ω² = 2E/(ρR²(1 − ν)) for R/t = 200."""
    shear, bulk = _lame_free(0.3)
    e = 2 * shear * 1.3
    f = exact_frequencies(0, 1.0 - 0.0025, 1.0 + 0.0025, shear, bulk, 1.0, 1.0, df=0.002)
    assert f[0] == pytest.approx(math.sqrt(2 * e / 0.7) / (2 * math.pi), rel=1e-4)


@pytest.mark.slow
def test_the_default_core_rings_as_measured_against_the_exact_shell():
    """Asserted as measured on the default mesh (8 cells per cube edge), Pₙ about a cube axis:
    n = 2, 3, 4 at −0.94, −1.76 and −2.02 % (docs/notes/2026-12-25-plate-mesh-gap-is-dynamic.md),
    within 0.4 %: a wall 1 % stiffer or softer moves them 0.5 %."""
    core = core_model("default")
    for n, measured in ((2, -0.0094), (3, -0.0176), (4, -0.0202)):
        exact = core.exact(n)
        got = fe_frequency(n, core)
        print(f"n = {n}: {got:.1f} Hz against {exact:.1f} Hz")
        assert got / exact - 1 == pytest.approx(measured, abs=0.004), n


@pytest.mark.slow
def test_twelve_cells_ring_closer_to_the_exact_shell_than_eight(monkeypatch):
    """n = 4: −2.02 % on 8 cells, −1.22 % on 12 (asserted within 0.4 %), both from below."""
    from tennis.presets.meshes import MESH_PRESETS

    monkeypatch.setitem(MESH_PRESETS, "m12", (12, 2, 1))
    n = 4
    errors = {}
    for mesh in ("default", "m12"):
        core = core_model(mesh)
        errors[mesh] = fe_frequency(n, core) / core.exact(n) - 1
    print(errors)
    assert errors["default"] < errors["m12"] < 0
    assert errors["m12"] == pytest.approx(-0.0122, abs=0.004)
