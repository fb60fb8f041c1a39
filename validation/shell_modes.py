"""The ball core's free vibration against the exact elasticity solution of a thick spherical shell.

Exact: the spheroidal modes of a free, traction-free hollow sphere in linear elasticity
(Lamb 1882, Proc. London Math. Soc. 13:189; the potential form of Eringen & Şuhubi 1975,
Elastodynamics II, §8.13). For degree n the displacement is
u = ∇(φ Pₙ) + ∇×∇×(r ψ Pₙ r̂), with φ = zₙ(h r), ψ = zₙ(k r), zₙ = jₙ or yₙ, h = ω/c_L,
k = ω/c_T; the frequencies are the roots of the 4 × 4 determinant of σ_rr and σ_rθ at the
inner and outer radius (2 × 2 of σ_rr for n = 0).

Model: the core's mesh (no felt, no gas pressure, not inflated), its Ogden rubber's
small-strain shear modulus and its bulk modulus, the elastic response only (no Prony
branches), started from rest in its reference shape with a radial velocity
0.2 m/s × Pₙ(cos θ) and free of any contact. The frequency is a least-squares fit of two
sinusoids to the outer surface's Pₙ amplitude over ``END_TIME``: the flexural branch, which
the fit reports, and the extensional one above it, which the same start excites.

Usage: ``python -m validation.shell_modes [--meshes default,m12,m16,m24] [--degrees 2,3,4,5,6,8]``
(meshes ``mN`` are N cells per cube edge, two core layers).
"""

from __future__ import annotations

import argparse
import math
import sys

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


def core_model(mesh: str):
    """The bare core's part inputs and compiled model (no gas pressure, not inflated) and its
    material: (part, model, shear [Pa], bulk [Pa], inner and outer radius [m], mass [kg])."""
    from tennis.assemble.ball import ball_inputs
    from tennis.assemble.builder import ModelBuilder
    from tennis.presets.ball import PRINCE_TOUR
    from tennis.spec import spec_from_dict

    spec = spec_from_dict({"kind": "ball-surface", "mesh": mesh, "variant": "punctured-core"})
    part = ball_inputs(spec.ball)
    model = ModelBuilder().add_ball(part, plane_friction=0.0, plane_layer=None).finalize().model
    core = part.inputs["parts"][0]
    shear = 0.5 * sum(m * a for m, a in zip(core["ogden_mu"], core["ogden_alpha"]))
    p = PRINCE_TOUR
    return part, model, shear, core["bulk_modulus"], p["core_inner_diameter"] / 2, p["core_outer_diameter"] / 2, p["core_mass"]


def fe_frequency(n: int, part, model, *, end_time: float = END_TIME, threads: int = 0) -> float:
    """The flexural frequency [Hz] of degree ``n`` of the compiled core ``model`` (module docstring)."""
    x = part.mesh.node_x + np.array([0.0, 0.0, 0.1 - part.mesh.node_x[:, 2].min()])  # far above the plane
    d = x - x.mean(axis=0)
    r = np.linalg.norm(d, axis=1)
    pn = legendre.legval(d[:, 2] / r, np.eye(n + 1)[n])
    v = (START_SPEED * pn / r)[:, None] * d
    h = model.run(x, v, end_time=end_time, separation_time=1.0, record_interval=RECORD_INTERVAL,
                  viscoelastic=False, threads=threads)
    t = np.asarray(h["states"]["time"])
    xs = np.asarray(h["states"]["node_x"])[:, :len(x)]
    outer = np.asarray(part.mesh.outer_nodes)
    p = pn[outer]
    a = np.array([np.dot(np.linalg.norm(xf[outer] - xf.mean(axis=0), axis=1) - r[outer], p) for xf in xs]) / p.dot(p)
    a -= a.mean()
    crossings = np.nonzero(np.diff(np.sign(a)) != 0)[0]
    f0 = (len(crossings) - 1) / 2.0 / (t[crossings[-1]] - t[crossings[0]])

    def two(t, f, c1, s1, f2, c2, s2):
        return c1 * np.cos(2 * np.pi * f * t) + s1 * np.sin(2 * np.pi * f * t) + c2 * np.cos(2 * np.pi * f2 * t) + s2 * np.sin(2 * np.pi * f2 * t)

    best = None
    for ratio in (2.5, 3.5, 4.5):
        try:
            fit, _ = curve_fit(two, t, a, p0=[f0, 0.0, a.std(), ratio * f0, 0.0, a.std() / 10], maxfev=20000)
        except RuntimeError:
            continue
        residual = float(np.sum((two(t, *fit) - a) ** 2))
        if best is None or residual < best[0]:
            best = (residual, abs(fit[0]))
    return best[1] if best else f0


def run(meshes, degrees, progress=print) -> dict:
    from tennis.presets.meshes import MESH_PRESETS

    for m in meshes:
        if m not in MESH_PRESETS and m.startswith("m") and m[1:].isdigit():
            MESH_PRESETS[m] = (int(m[1:]), 2, 1)
    out = {"exact": {}, "fe": {}}
    for mesh in meshes:
        part, model, shear, bulk, inner, outer, mass = core_model(mesh)
        density = mass / (4.0 / 3.0 * math.pi * (outer**3 - inner**3))
        row = {}
        for n in degrees:
            if n not in out["exact"]:
                out["exact"][n] = exact_frequencies(n, inner, outer, shear, bulk, density, 2000.0)[0]
            row[n] = fe_frequency(n, part, model)
            progress(f"{mesh} n={n}: {row[n]:.1f} Hz, exact {out['exact'][n]:.1f} Hz ({row[n] / out['exact'][n] - 1:+.2%})")
        out["fe"][mesh] = row
    return out


def table(result: dict) -> str:
    degrees = list(result["exact"])
    lines = ["| mesh | " + " | ".join(f"n = {n} [Hz]" for n in degrees) + " |",
             "|---|" + "---:|" * len(degrees),
             "| exact | " + " | ".join(f"{result['exact'][n]:.1f}" for n in degrees) + " |"]
    for mesh, row in result["fe"].items():
        lines.append(f"| {mesh} | " + " | ".join(f"{row[n]:.1f} ({row[n] / result['exact'][n] - 1:+.1%})" for n in degrees) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", default="default,m12,m16,m24", help="comma-separated meshes (presets or mN)")
    ap.add_argument("--degrees", default="2,3,4,5,6,8", help="comma-separated Legendre degrees, each >= 2")
    a = ap.parse_args(argv)
    result = run(a.meshes.split(","), [int(n) for n in a.degrees.split(",")])
    print(table(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
