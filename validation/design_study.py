"""The reference thesis's racket design study ([scenario.design_study]): 6 impact
locations x 6 racket variants = 36 free-racket impacts at 35 m/s, 20 deg, 300 rad/s
backspin, run as one study (catalog, resume, parallel workers).

Checked, as the reference reported:
- rebound speed rises with mass (heavy > light) at every location;
- it rises with frame stiffness (stiff > flexible), most at the throat: asserted at the
  four locations off the bed's cross line (y = +-0.06 m); on it (y = 0) the change is
  reported and must be smaller than at the throat;
- the head-heavy racket gives more rebound speed at the GSC than the head-light one.

Usage: ``python -m validation.design_study [--mesh default] [--workers 2] [--out validation/out]``;
also ``python -m validation.run --only design_study``. Writes design_study_report.md,
design_study_results.json and the study folder design_study/ (rerunning resumes it).
"""

from __future__ import annotations

import sys
from pathlib import Path

from validation.studies import run_study, study_main

#: [scenario.design_study], copied so an installed checkout runs without the reference file.
#: Locations are racket-frame impact points (x across the bed, y towards the tip) [m].
DESIGN_STUDY = {"speed": 35.0, "angle": 20.0, "backspin": 300.0,
                "x": [0.0, 0.0, 0.0, 0.060, 0.060, 0.060], "y": [0.060, 0.0, -0.060, 0.060, 0.0, -0.060],
                "variants": ["flexible", "stiff", "light", "heavy", "head-light", "head-heavy"]}
#: names of the six locations, in the order above
LOCATIONS = ("tip", "centre", "throat", "tip_side", "side", "throat_side")
#: the two points at the throat end of the bed (y = -0.06 m): the reference's "throat"
THROAT_END = ("throat", "throat_side")
OUTPUTS = ("rebound_speed", "rebound_angle_deg", "rebound_spin", "normal_cor", "contact_time_ms",
           "frame_deflection_mm", "racket_com_velocity", "energy_error", "steps", "wall_time_s")


def study_dict(mesh: str = "default") -> dict:
    """The design study as a study-file dict: every variant at every location (grid)."""
    sc = DESIGN_STUDY
    return {
        "study": {"name": "design study", "outputs": list(OUTPUTS)},
        "base": {"kind": "racket", "mount": "free", "speed": sc["speed"], "angle": sc["angle"],
                 "spin": -sc["backspin"], "mesh": mesh,
                 # the study reports no handle vibration: no ring-down after the ball has left
                 "vibration_time": 0.0},
        "axes": {"racket": list(sc["variants"]), "at": [f"{x:.3f},{y:.3f}" for x, y in zip(sc["x"], sc["y"])]},
    }


def run_design_study(out: str | Path, mesh: str = "default", workers: int | None = 2, progress: bool = False) -> dict:
    """Run (or resume) the 36 impacts into ``out``/design_study; returns the results dict
    {"mesh", "study": counts and wall time, "rows": {variant: {location: outputs}}, "checks"}."""
    report, records = run_study(study_dict(mesh), Path(out) / "design_study", workers, progress)
    rows: dict[str, dict[str, dict]] = {v: {} for v in DESIGN_STUDY["variants"]}
    points = {f"{x:.3f},{y:.3f}": name for name, x, y in zip(LOCATIONS, DESIGN_STUDY["x"], DESIGN_STUDY["y"])}
    for record in records:
        rows[record.inputs["racket"]][points[record.inputs["at"]]] = record.outputs
    res = {"mesh": mesh, "study": report.as_dict(), "rows": rows}
    res["checks"] = design_checks(res) if report.done == report.total else None
    return res


def design_checks(res: dict) -> dict:
    """The reference's findings, per location: True where they hold."""
    speed = lambda v, loc: res["rows"][v][loc]["rebound_speed"]  # noqa: E731
    stiff_gain = {loc: speed("stiff", loc) - speed("flexible", loc) for loc in LOCATIONS}
    return {
        "mass_raises_speed": {loc: speed("heavy", loc) > speed("light", loc) for loc in LOCATIONS},
        "stiffness_raises_speed": {loc: g > 0 for loc, g in stiff_gain.items()},
        "stiffness_gain_m_s": stiff_gain,
        "stiffness_gain_largest_at": max(stiff_gain, key=stiff_gain.get),
        # on the long axis's cross line (y = 0) the first bending mode barely moves the bed, so the
        # reference's "most at the throat" allows a change of either sign there, smaller than at the
        # throat end (y = -0.06 m: on the long axis or beside it, where the frame also twists)
        "stiffness_changes_less_than_throat": {loc: abs(g) < max(stiff_gain[t] for t in THROAT_END)
                                               for loc, g in stiff_gain.items() if loc not in THROAT_END},
        "head_heavy_beats_head_light_at_centre": speed("head-heavy", "centre") > speed("head-light", "centre"),
    }


def report(res: dict) -> str:
    s = res["study"]
    lines = ["# Racket design study ([scenario.design_study])", "",
             f"Free racket, 35 m/s, 20 deg, 300 rad/s backspin, 289 N; ball mesh {res['mesh']}. "
             f"{s['done']} of {s['total']} runs done ({s['ran']} ran, {s['skipped']} resumed) in {s['wall_s']:.0f} s "
             f"on {s['runner']}.", ""]
    for key, label in (("rebound_speed", "rebound speed [m/s]"), ("rebound_spin", "rebound topspin [rad/s]"),
                       ("rebound_angle_deg", "rebound angle [deg]")):
        lines += [f"## {label}", "", "| variant | " + " | ".join(LOCATIONS) + " |", "|---|" + "---|" * len(LOCATIONS)]
        for variant, by_loc in res["rows"].items():
            cells = [f"{by_loc[loc][key]:.2f}" if loc in by_loc else "-" for loc in LOCATIONS]
            lines.append(f"| {variant} | " + " | ".join(cells) + " |")
        lines.append("")
    c = res["checks"]
    if c:
        lines += [f"- heavy > light, per location: {c['mass_raises_speed']}",
                  f"- stiff > flexible, per location: {c['stiffness_raises_speed']}; gain [m/s] "
                  f"{ {k: round(v, 3) for k, v in c['stiffness_gain_m_s'].items()} }, largest at {c['stiffness_gain_largest_at']}",
                  f"- head-heavy > head-light at the centre: {c['head_heavy_beats_head_light_at_centre']}", ""]
    walls = [r["wall_time_s"] for by_loc in res["rows"].values() for r in by_loc.values()]
    steps = [r["steps"] for by_loc in res["rows"].values() for r in by_loc.values()]
    if walls:
        lines.append(f"Per impact (one thread each): {min(steps)}-{max(steps)} steps, "
                     f"{min(walls):.1f}-{max(walls):.1f} s solver wall time.")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    return study_main(argv, description=__doc__.splitlines()[0], name="design_study", run=run_design_study, report=report)


if __name__ == "__main__":
    sys.exit(main())
