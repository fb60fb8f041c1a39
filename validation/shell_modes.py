"""The ball core's free vibration against the exact elasticity solution of a thick spherical shell.

Exact: the spheroidal modes of a free, traction-free hollow sphere in linear elasticity
(Lamb 1882, Proc. London Math. Soc. 13:189; the potential form of Eringen & Şuhubi 1975,
Elastodynamics II, §8.13). For degree n the displacement is
u = ∇(φ Pₙ) + ∇×∇×(r ψ Pₙ r̂), with φ = zₙ(h r), ψ = zₙ(k r), zₙ = jₙ or yₙ, h = ω/c_L,
k = ω/c_T; the frequencies are the roots of the 4 × 4 determinant of σ_rr and σ_rθ at the
inner and outer radius (2 × 2 of σ_rr for n = 0).

Model: the punctured core's mesh (no felt; its vented gas has no gauge pressure and, for
n ≥ 1, no first-order volume change; not inflated), its Ogden rubber's small-strain shear
modulus and its bulk modulus, the elastic response only (no Prony branches), started from
rest in its reference shape with a radial velocity 0.2 m/s × Pₙ(cos θ) about the z axis and
free of any contact. The frequency is a least-squares fit of one sinusoid to the outer
nodes' Pₙ amplitude over ``END_TIME``, started from the zero crossings' estimate.

The cube-sphere mesh has cubic, not spherical, symmetry: it splits each degree's 2n + 1
modes into a few frequencies, and Pₙ about a cube axis (z) starts the lowest of them
(docs/notes/2026-12-25-plate-mesh-gap-is-dynamic.md). The faceted mesh also has less volume
than the shell, so with the core's mass its density is higher: the table gives the ratio.

Usage: ``python -m validation.shell_modes [--meshes default,m12,m16,m24] [--degrees 2,3,4,5,6,8]``
(meshes ``mN`` are N cells per cube edge, two core layers).
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre
from scipy.optimize import brentq, curve_fit
from scipy.special import spherical_jn, spherical_yn

#: simulated time of one free-vibration run [s]: 9 periods of the slowest degree (n = 2)
END_TIME = 0.03
#: radial start velocity [m/s] per unit Pₙ: small against the wave speeds, so the run is linear
START_SPEED = 0.2
#: recorded interval of the states [s]
RECORD_INTERVAL = 10e-6


def _bessel(fun, n: int, x: float) -> tuple[float, float, float]:
    """zₙ(x), zₙ'(x), zₙ''(x) from the spherical Bessel equation."""
    z, dz = fun(n, x), fun(n, x, derivative=True)
    return z, dz, -(2.0 / x) * dz - (1.0 - n * (n + 1) / x**2) * z


def _tractions(n: int, r: float, h: float, k: float, shear: float, lame: float) -> list[tuple[float, float]]:
    """(σ_rr, σ_rθ) at radius ``r`` [m] of the four potentials (φ with jₙ, yₙ; ψ with jₙ, yₙ),
    the Pₙ and dPₙ/dθ factors dropped."""
    out = []
    for fun in (spherical_jn, spherical_yn):
        z, dz, d2z = _bessel(fun, n, h * r)
        phi, d1, d2 = z, h * dz, h * h * d2z
        out.append((-lame * h * h * phi + 2 * shear * d2, 2 * shear * (d1 / r - phi / r**2)))
    for fun in (spherical_jn, spherical_yn):
        z, dz, d2z = _bessel(fun, n, k * r)
        psi, d1, d2 = z, k * dz, k * k * d2z
        out.append((2 * shear * n * (n + 1) * (d1 / r - psi / r**2), shear * (d2 + (n * (n + 1) - 2) * psi / r**2)))
    return out


def _determinant(f: float, n: int, inner: float, outer: float, shear: float, bulk: float, density: float) -> float:
    lame = bulk - 2.0 * shear / 3.0
    w = 2.0 * math.pi * f
    h, k = w / math.sqrt((lame + 2 * shear) / density), w / math.sqrt(shear / density)
    a, b = _tractions(n, inner, h, k, shear, lame), _tractions(n, outer, h, k, shear, lame)
    if n == 0:
        m = np.array([[a[0][0], a[1][0]], [b[0][0], b[1][0]]])
    else:
        m = np.array([[c[0] for c in a], [c[1] for c in a], [c[0] for c in b], [c[1] for c in b]])
    return float(np.linalg.det(m / np.linalg.norm(m, axis=0)))


def exact_frequencies(n: int, inner: float, outer: float, shear: float, bulk: float, density: float,
                      f_max: float, df: float | None = None) -> list[float]:
    """Frequencies [Hz] below ``f_max`` of the spheroidal modes of degree ``n`` of a free hollow
    sphere of radii ``inner`` < ``outer`` [m], shear and bulk moduli [Pa] and density [kg/m³]
    (n = 1's rigid translation at 0 Hz excluded). ``df`` [Hz]: the scan's step (f_max/3000)."""
    df = df or f_max / 3000.0
    fs = np.arange(df, f_max, df)
    d = np.array([_determinant(f, n, inner, outer, shear, bulk, density) for f in fs])
    change = np.nonzero(np.sign(d[:-1]) != np.sign(d[1:]))[0]
    return [brentq(_determinant, fs[i], fs[i + 1], args=(n, inner, outer, shear, bulk, density), xtol=1e-10)
            for i in change]


#: the exact solver's scan [Hz]: above every degree's flexural frequency this module measures
EXACT_SCAN_HZ = 2000.0


@dataclass(frozen=True)
class Core:
    """The bare core on one mesh: its part inputs and compiled model (no gas pressure, not
    inflated), its rubber's small-strain shear and bulk moduli [Pa], its radii [m] and the
    density [kg/m³] of its mass on the exact shell's volume."""

    part: object
    model: object
    shear: float
    bulk: float
    inner: float
    outer: float
    density: float

    def exact(self, n: int) -> float:
        """The exact shell's flexural (lowest) frequency [Hz] of degree ``n``."""
        return exact_frequencies(n, self.inner, self.outer, self.shear, self.bulk, self.density, EXACT_SCAN_HZ)[0]

    @property
    def density_ratio(self) -> float:
        """The mesh's density over the exact shell's [-]: its faceted volume is smaller."""
        return self.part.inputs["parts"][0]["density"] / self.density


def core_model(mesh: str) -> Core:
    """The bare core on ``mesh`` (:class:`Core`)."""
    from tennis.assemble.ball import ball_inputs
    from tennis.assemble.builder import ModelBuilder
    from tennis.presets.ball import PRINCE_TOUR
    from tennis.spec import spec_from_dict

    spec = spec_from_dict({"kind": "ball-surface", "mesh": mesh, "variant": "punctured-core"})
    part = ball_inputs(spec.ball)
    model = ModelBuilder().add_ball(part, plane_friction=0.0, plane_layer=None).finalize().model
    core = part.inputs["parts"][0]
    shear = 0.5 * sum(m * a for m, a in zip(core["ogden_mu"], core["ogden_alpha"]))
    inner, outer = PRINCE_TOUR["core_inner_diameter"] / 2, PRINCE_TOUR["core_outer_diameter"] / 2
    density = PRINCE_TOUR["core_mass"] / (4.0 / 3.0 * math.pi * (outer**3 - inner**3))
    return Core(part, model, shear, core["bulk_modulus"], inner, outer, density)


def fe_frequency(n: int, core: Core, *, axis=(0.0, 0.0, 1.0), end_time: float = END_TIME, threads: int = 0) -> float:
    """The flexural frequency [Hz] of degree ``n`` of the ``core``'s model, started with Pₙ
    about the unit vector ``axis`` (module docstring)."""
    part, model = core.part, core.model
    x = part.mesh.node_x + np.array([0.0, 0.0, 0.1 - part.mesh.node_x[:, 2].min()])  # far above the plane
    d = x - x.mean(axis=0)
    r = np.linalg.norm(d, axis=1)
    pn = legendre.legval(d @ np.asarray(axis, dtype=float) / r, np.eye(n + 1)[n])
    v = (START_SPEED * pn / r)[:, None] * d
    h = model.run(x, v, end_time=end_time, separation_time=0.0, record_interval=RECORD_INTERVAL,
                  viscoelastic=False, threads=threads)
    t = np.asarray(h["states"]["time"])
    xs = np.asarray(h["states"]["node_x"])[:, :len(x)]
    outer = np.asarray(part.mesh.outer_nodes)
    p = pn[outer]
    a = np.array([np.dot(np.linalg.norm(xf[outer] - xf.mean(axis=0), axis=1) - r[outer], p) for xf in xs]) / p.dot(p)
    a -= a.mean()
    crossings = np.nonzero(np.diff(np.sign(a)) != 0)[0]
    f0 = (len(crossings) - 1) / 2.0 / (t[crossings[-1]] - t[crossings[0]])

    def wave(t, f, c, s):
        return c * np.cos(2 * np.pi * f * t) + s * np.sin(2 * np.pi * f * t)

    fit, _ = curve_fit(wave, t, a, p0=[f0, 0.0, a.std()], maxfev=20000)
    if not abs(abs(fit[0]) / f0 - 1) < 0.1:
        raise RuntimeError(f"degree {n}: the fit's {abs(fit[0]):.1f} Hz is not the zero crossings' {f0:.1f} Hz")
    return abs(fit[0])


def run(meshes, degrees, progress=print) -> dict:
    from tennis.presets.meshes import MESH_PRESETS

    added = [m for m in meshes if m not in MESH_PRESETS and m.startswith("m") and m[1:].isdigit()]
    for m in added:
        MESH_PRESETS[m] = (int(m[1:]), 2, 1)
    out = {"exact": {}, "fe": {}, "density_ratio": {}}
    try:
        for mesh in meshes:
            core = core_model(mesh)
            out["density_ratio"][mesh] = core.density_ratio
            row = {}
            for n in degrees:
                if n not in out["exact"]:
                    out["exact"][n] = core.exact(n)
                row[n] = fe_frequency(n, core)
                progress(f"{mesh} n={n}: {row[n]:.1f} Hz, exact {out['exact'][n]:.1f} Hz ({row[n] / out['exact'][n] - 1:+.2%})")
            out["fe"][mesh] = row
    finally:
        for m in added:
            del MESH_PRESETS[m]
    return out


def table(result: dict) -> str:
    degrees = list(result["exact"])
    lines = ["| mesh | density / exact shell's | " + " | ".join(f"n = {n} [Hz]" for n in degrees) + " |",
             "|---|---:|" + "---:|" * len(degrees),
             "| exact | 1 | " + " | ".join(f"{result['exact'][n]:.1f}" for n in degrees) + " |"]
    for mesh, row in result["fe"].items():
        lines.append(f"| {mesh} | {result['density_ratio'][mesh]:.4f} | "
                     + " | ".join(f"{row[n]:.1f} ({row[n] / result['exact'][n] - 1:+.1%})" for n in degrees) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="default,m12,m16,m24", help="comma-separated meshes (presets or mN)")
    ap.add_argument("--degrees", default="2,3,4,5,6,8", help="comma-separated Legendre degrees, each >= 2")
    a = ap.parse_args(argv)
    degrees = [int(n) for n in a.degrees.split(",")]
    if min(degrees) < 2:
        ap.error(f"--degrees {a.degrees}: each degree must be at least 2 (n = 0 and 1 move the vented gas or the whole ball)")
    result = run(a.meshes.split(","), degrees)
    print(table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
