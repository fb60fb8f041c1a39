"""String-bed and head-clamped validation series of the reference thesis.

Scenarios (``[scenario.*]`` of ../shared/reference/thesis.toml, inbound conditions
copied below so an installed checkout works without it):

- ``stringbed_head_clamped``: the string-bed alone, string ends fixed (mount
  ``stringbed``, the reference model's 150 N per string); 6 series of measured
  speed and angle x inbound backspin 0, 200, 400, 600 rad/s.
- ``head_clamped_locations``: clamped rigid frame strung at 289 N; centre,
  off-centre, throat and tip x the same backspins. The printed tip y reads
  0.007 m and may have lost a digit (0.070 m): both are run.
- ``head_clamped_grid``: 20 m/s, 40 deg, 200 rad/s backspin on a 3 x 3 grid.

Beside them, one published measurement the reference does not hold:
``string_lubrication`` (``LUBRICATION`` below), the spin gained when the string
crossings are lubricated, against the model's rebound spin over string-string
friction 0.3 to 0.01 at the experiment's shot.

Impact points are in the racket frame (DESIGN.md "Frames and signs"): the ball
comes from +x and travels towards -x, so the reference's "offset from the long
axis towards the incoming ball" is +x, and y is along the long axis (+ towards the
tip). The stringbed series give no y; they are run on the short axis (y = 0).
Backspin B inbound is spin = -B (positive spin = topspin).
"""

from __future__ import annotations

import numpy as np

import tennis
from tennis.io import atomic_write

STRINGBED_HEAD_CLAMPED = {
    "nominal_angle": [60, 60, 40, 40, 20, 20],
    "nominal_speed": [30, 20, 30, 20, 25, 20],
    "angle": [57.4, 57.6, 37.7, 37.7, 17.9, 18.3],
    "speed": [29.7, 20.4, 29.9, 20.4, 24.9, 20.4],
    "offset_from_long_axis": [0.070, 0.069, 0.055, 0.052, 0.045, 0.042],
    "backspin": [0, 200, 400, 600],
}
HEAD_CLAMPED_LOCATIONS = {
    "names": ["centre", "off_centre", "throat", "tip (y 0.007)", "tip (y 0.070)"],
    "speed": [21.0, 21.4, 21.3, 21.5, 21.5],
    "angle": [38.0, 37.4, 37.4, 37.3, 37.3],
    "x": [0.029, 0.058, 0.033, 0.035, 0.035],
    "y": [-0.017, -0.025, -0.070, 0.007, 0.070],
    "backspin": [0, 200, 400, 600],
}
HEAD_CLAMPED_GRID = {
    "speed": 20.0, "angle": 40.0, "backspin": 200.0,
    "x": [0.030, 0.045, 0.060, 0.030, 0.045, 0.060, 0.030, 0.045, 0.060],
    "y": [0.0, 0.0, 0.0, -0.035, -0.035, -0.035, -0.070, -0.070, -0.070],
}
#: C. Lindsey, "String Lubrication and Movement in Spin", Tennis Warehouse University,
#: 22 March 2011: five 16x19 / 16x10 rackets at 60 lb, ball machine at 22 m/s
#: (49 mph), 28 deg from the bed normal, 3150 rpm of backspin (330 rad/s); the
#: crossings lubricated gave 14-58 % more rebound spin than as strung, by string
#: and use (Kawazoe and Okimoto 2005, cited there: 30 % on used, notched strings).
#: The strings' coefficients, dry or lubricated, were not measured.
LUBRICATION = {
    "speed": 22.0, "angle": 28.0, "backspin": 3150 * 2 * np.pi / 60, "tension": 267.0, "at": [0.029, -0.017],
    "string_friction": [0.3, 0.2, 0.1, 0.05, 0.01], "measured_gain": [0.14, 0.58],
}
KEYS = ("rebound_speed", "rebound_angle_deg", "rebound_spin", "rebound_sidespin", "normal_cor", "tangential_cor",
        "contact_time_ms", "ball_travel_mm", "bed_deflection_mm", "string_tension_rise_n", "string_tension_max_n", "peak_force_n",
        "energy_error", "contact_work_ratio", "contact_rule_events", "contact_rules", "felt_self_contacts", "steps",
        "wall_time_s")


def _run(mesh: str, **kw) -> dict:
    """Summary figures of one shot; a run the watchdog stops is reported (every figure
    NaN, the diagnosis under "error") so the other runs still make the report."""
    try:
        s = tennis.run(tennis.spec_from_dict({"kind": "racket", "ball": {"mesh": mesh}, **kw})).summary
    except tennis.SimulationError as e:
        return {**{k: float("nan") for k in KEYS}, "error": str(e.args[0] if e.args else e)}
    return {k: s[k] for k in KEYS}


def _show(rows: list[dict], key: str, digits: int) -> str:
    return "[" + ", ".join(f"{r[key]:.{digits}f}" for r in rows) + "]"


def _falls(values) -> bool | None:
    """True when every step falls; None when a run in the series failed."""
    if any(v != v for v in values):
        return None
    return bool(np.all(np.diff(values) < 0))


def _spin_series(rows: list[dict]) -> dict:
    """Trends along one backspin series (rows ordered by rising inbound backspin)."""
    return {"speed_falls_with_backspin": _falls([r["rebound_speed"] for r in rows]),
            "spin_falls_with_backspin": _falls([r["rebound_spin"] for r in rows])}


def run_stringbed(mesh: str = "default", progress=print, backspins=None) -> dict:
    """Every series of the three scenarios; returns a JSON-ready dict."""
    out: dict = {"mesh": mesh}
    sc = STRINGBED_HEAD_CLAMPED
    backspins = list(backspins or sc["backspin"])
    series = []
    for i in range(len(sc["angle"])):
        rows = [_run(mesh, mount="stringbed", speed=sc["speed"][i], angle=sc["angle"][i], spin=-b,
                     at=[sc["offset_from_long_axis"][i], 0.0]) for b in backspins]
        name = f"{sc['nominal_speed'][i]} m/s {sc['nominal_angle'][i]} deg"
        series.append({"name": name, "speed": sc["speed"][i], "angle": sc["angle"][i],
                       "at": [sc["offset_from_long_axis"][i], 0.0], "backspin": backspins, "rows": rows,
                       "trends": _spin_series(rows)})
        progress(f"stringbed {name}: rebound {_show(rows, 'rebound_speed', 2)} m/s, "
                 f"spin {_show(rows, 'rebound_spin', 0)} rad/s")
    out["stringbed_head_clamped"] = series
    # speed falls with inbound angle: the three 20 m/s series at 57.6, 37.7, 18.3 deg
    at20 = sorted((s for s in series if s["name"].startswith("20 ")), key=lambda s: s["angle"])
    out["stringbed_speed_falls_with_angle"] = [
        _falls([s["rows"][k]["rebound_speed"] for s in at20]) for k in range(len(backspins))]

    sc = HEAD_CLAMPED_LOCATIONS
    locations = []
    for i, name in enumerate(sc["names"]):
        rows = [_run(mesh, mount="head-clamped", speed=sc["speed"][i], angle=sc["angle"][i], spin=-b,
                     at=[sc["x"][i], sc["y"][i]]) for b in backspins]
        locations.append({"name": name, "speed": sc["speed"][i], "angle": sc["angle"][i],
                          "at": [sc["x"][i], sc["y"][i]], "backspin": backspins, "rows": rows,
                          "trends": _spin_series(rows)})
        progress(f"head_clamped {name}: rebound {_show(rows, 'rebound_speed', 2)} m/s, "
                 f"spin {_show(rows, 'rebound_spin', 0)} rad/s")
    out["head_clamped_locations"] = locations

    sc = HEAD_CLAMPED_GRID
    grid = [_run(mesh, mount="head-clamped", speed=sc["speed"], angle=sc["angle"], spin=-sc["backspin"], at=[x, y])
            for x, y in zip(sc["x"], sc["y"])]
    out["head_clamped_grid"] = {"x": sc["x"], "y": sc["y"], "speed": sc["speed"], "angle": sc["angle"],
                                "backspin": sc["backspin"], "rows": grid}
    progress(f"head_clamped_grid: rebound {_show(grid, 'rebound_speed', 2)} m/s")
    out["tip_reading"] = tip_reading(out)
    out["string_lubrication"] = run_lubrication(mesh, progress)
    return out


def run_lubrication(mesh: str = "default", progress=print) -> dict:
    """The lubrication experiment's shot on the head-clamped racket at each string
    friction of LUBRICATION; the spin gain of every lower friction over every higher."""
    sc = LUBRICATION
    rows = [_run(mesh, mount="head-clamped", speed=sc["speed"], angle=sc["angle"], spin=-sc["backspin"],
                 at=sc["at"], tension=sc["tension"], string_friction=f) for f in sc["string_friction"]]
    spin = dict(zip(sc["string_friction"], (r["rebound_spin"] for r in rows)))
    gains = {f"{dry:g} -> {wet:g}": spin[wet] / spin[dry] - 1 for dry in spin for wet in spin if wet < dry}
    progress(f"string_lubrication: spin {_show(rows, 'rebound_spin', 0)} rad/s at string friction {sc['string_friction']}")
    return {**sc, "rows": rows, "gain": gains}


def _distance(a: dict, b: dict) -> dict:
    """RMS differences over a backspin series of the rebound/inbound speed ratio [-]
    (the locations' inbound speeds differ by up to 0.5 m/s) and of the rebound spin [rad/s]."""
    ratio = [p["rebound_speed"] / a["speed"] - q["rebound_speed"] / b["speed"] for p, q in zip(a["rows"], b["rows"])]
    spin = [p["rebound_spin"] - q["rebound_spin"] for p, q in zip(a["rows"], b["rows"])]
    return {"speed_ratio": float(np.sqrt(np.mean(np.square(ratio)))), "spin": float(np.sqrt(np.mean(np.square(spin))))}


def tip_reading(res: dict) -> dict:
    """How the two readings of the tip's y compare with the centre, the throat and each
    other (the grid gives how much the rebound depends on the distance from the short axis)."""
    loc = {s["name"]: s for s in res["head_clamped_locations"]}
    near, far = loc["tip (y 0.007)"], loc["tip (y 0.070)"]
    centre, throat = loc["centre"], loc["throat"]
    grid = res["head_clamped_grid"]
    by_y = {}
    for y, r in zip(grid["y"], grid["rows"]):
        by_y.setdefault(y, []).append(r["rebound_speed"])
    return {"tip_007_vs_centre": _distance(near, centre), "tip_070_vs_centre": _distance(far, centre),
            "tip_070_vs_throat": _distance(far, throat), "tip_007_vs_throat": _distance(near, throat),
            "tip_007_vs_tip_070": _distance(near, far),
            "grid_mean_rebound_by_y": {f"{y:g}": float(np.mean(v)) for y, v in sorted(by_y.items())}}


def plots(res: dict, out) -> list[str]:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    names = []
    for key, title in (("stringbed_head_clamped", "String-bed, ends fixed (150 N)"),
                       ("head_clamped_locations", "Head-clamped rigid frame (289 N)")):
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        for s in res[key]:
            b = s["backspin"]
            ax[0].plot(b, [r["rebound_speed"] for r in s["rows"]], "o-", label=s["name"])
            ax[1].plot(b, [r["rebound_spin"] for r in s["rows"]], "o-", label=s["name"])
            ax[2].plot(b, [r["rebound_angle_deg"] for r in s["rows"]], "o-", label=s["name"])
        for a, y in zip(ax, ("rebound speed [m/s]", "rebound topspin [rad/s]", "rebound angle from normal [deg]")):
            a.set(xlabel="inbound backspin [rad/s]", ylabel=y)
        ax[0].legend(fontsize=8)
        fig.suptitle(f"{title} ({res['mesh']} ball mesh)")
        fig.tight_layout()
        atomic_write(out / f"{key}.png", lambda handle: fig.savefig(handle, format="png", dpi=100))
        names.append(f"{key}.png")
        plt.close(fig)
    g = res["head_clamped_grid"]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    for a, k, lab in ((ax[0], "rebound_speed", "rebound speed [m/s]"), (ax[1], "rebound_spin", "rebound topspin [rad/s]")):
        sc = a.scatter(np.array(g["x"]) * 1e3, np.array(g["y"]) * 1e3, c=[r[k] for r in g["rows"]], s=400, cmap="viridis")
        fig.colorbar(sc, ax=a, label=lab)
        a.set(xlabel="x [mm] (+ towards the incoming ball)", ylabel="y [mm] (+ towards the tip)")
    fig.suptitle(f"Head-clamped grid, 20 m/s 40 deg 200 rad/s backspin ({res['mesh']} ball mesh)")
    fig.tight_layout()
    atomic_write(out / "head_clamped_grid.png", lambda handle: fig.savefig(handle, format="png", dpi=100))
    names.append("head_clamped_grid.png")
    plt.close(fig)
    return names


def _table(series: dict) -> list[str]:
    lines = ["| backspin in [rad/s] | v out [m/s] | angle out [deg] | topspin out [rad/s] | normal COR | "
             "horizontal COR | contact [ms] | travel [mm] | bed deflection [mm] | tension rise [N] | energy error |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for b, r in zip(series["backspin"], series["rows"]):
        lines.append(f"| {b:g} | {r['rebound_speed']:.2f} | {r['rebound_angle_deg']:.1f} | {r['rebound_spin']:.0f} | "
                     f"{r['normal_cor']:.3f} | {r['tangential_cor']:.3f} | {r['contact_time_ms']:.2f} | "
                     f"{r['ball_travel_mm']:.1f} | {r['bed_deflection_mm']:.1f} | {r['string_tension_rise_n']:.0f} | "
                     f"{r['energy_error']:.2%} |")
    return lines


def report(res: dict) -> str:
    lines = [f"# String-bed validation report ({res['mesh']} ball mesh)", "",
             "Racket frame: the ball comes from +x; offsets 'towards the incoming ball' are +x; "
             "backspin B inbound is spin -B.", ""]
    lines += ["## stringbed_head_clamped: string-bed alone, ends fixed, 150 N", ""]
    for s in res["stringbed_head_clamped"]:
        lines += [f"### {s['name']} (measured {s['speed']} m/s, {s['angle']} deg, at x = {s['at'][0]:.3f} m)", ""]
        lines += _table(s) + ["", f"Trends: {s['trends']}", ""]
    lines += [f"Rebound speed falls with inbound angle (20 m/s series, per backspin): "
              f"{res['stringbed_speed_falls_with_angle']}", ""]
    lines += ["## head_clamped_locations: rigid frame, 289 N", ""]
    for s in res["head_clamped_locations"]:
        lines += [f"### {s['name']} ({s['speed']} m/s, {s['angle']} deg, at ({s['at'][0]:.3f}, {s['at'][1]:.3f}) m)", ""]
        lines += _table(s) + ["", f"Trends: {s['trends']}", ""]
    t = res["tip_reading"]
    lines += ["### Tip reading", "", "RMS differences over the backspin series (rebound/inbound speed ratio; rebound spin):", "",
              "| pair | speed ratio | spin [rad/s] |", "|---|---|---|"]
    for k in ("tip_007_vs_centre", "tip_070_vs_centre", "tip_007_vs_throat", "tip_070_vs_throat", "tip_007_vs_tip_070"):
        lines.append(f"| {k.replace('_', ' ')} | {t[k]['speed_ratio']:.4f} | {t[k]['spin']:.0f} |")
    lines += ["", f"Grid mean rebound speed by y [m]: { {k: round(v, 2) for k, v in t['grid_mean_rebound_by_y'].items()} } m/s.", ""]
    g = res["head_clamped_grid"]
    lines += ["## head_clamped_grid: 20 m/s, 40 deg, 200 rad/s backspin", "",
              "| x [m] | y [m] | v out [m/s] | angle out [deg] | topspin out [rad/s] | normal COR | contact [ms] | energy error |",
              "|---|---|---|---|---|---|---|---|"]
    for x, y, r in zip(g["x"], g["y"], g["rows"]):
        lines.append(f"| {x:.3f} | {y:.3f} | {r['rebound_speed']:.2f} | {r['rebound_angle_deg']:.1f} | "
                     f"{r['rebound_spin']:.0f} | {r['normal_cor']:.3f} | {r['contact_time_ms']:.2f} | {r['energy_error']:.2%} |")
    lines.append("")
    lub = res.get("string_lubrication")
    if lub:
        lo, hi = lub["measured_gain"]
        lines += ["## string_lubrication: crossings lubricated (measured, not in the reference)", "",
                  f"{lub['speed']:g} m/s, {lub['angle']:g} deg, {lub['backspin']:.0f} rad/s backspin, head-clamped at "
                  f"{lub['tension']:g} N. Measured: {lo:.0%} to {hi:.0%} more spin with the crossings lubricated "
                  "(the coefficients were not measured).", "",
                  "| string-string friction | v out [m/s] | angle out [deg] | topspin out [rad/s] |", "|---|---|---|---|"]
        for f, r in zip(lub["string_friction"], lub["rows"]):
            lines.append(f"| {f:g} | {r['rebound_speed']:.2f} | {r['rebound_angle_deg']:.1f} | {r['rebound_spin']:.0f} |")
        lines += ["", "Spin gain, dry -> lubricated: " + ", ".join(
            f"{k}: {g:+.0%}{'' if lo <= g <= hi else ' (outside)'}" for k, g in lub["gain"].items()), ""]
    failed = [(s["name"], b, r["error"]) for key in ("stringbed_head_clamped", "head_clamped_locations")
              for s in res[key] for b, r in zip(s["backspin"], s["rows"]) if "error" in r]
    failed += [(f"grid ({x:.3f}, {y:.3f})", g["backspin"], r["error"]) for x, y, r in zip(g["x"], g["y"], g["rows"])
               if "error" in r]
    if failed:
        lines += ["## Runs stopped by the watchdog (NaN above)", ""]
        lines += [f"- {name}, backspin {b:g} rad/s: {err}" for name, b, err in failed]
        lines.append("")
    return "\n".join(lines)
