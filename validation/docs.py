"""The validation figures of the user pages, rendered from the committed results.

A page marks each figure it takes from the validation run as a region::

    <!-- validation: NAME -->
    (rendered by RENDERERS[NAME] from validation/results/*.json)
    <!-- /validation -->

Three regions come from the package itself: ``summary_keys`` and
``stringbed_report_keys`` render the key tables of ``tennis.results.keys``, and
``ball_surface_fields`` the ball-surface shot's ranges and defaults (``tennis.spec``).

validation/results/ holds a snapshot of the JSON files that ``python -m validation.run``
writes (results.json, stringbed_results.json, racket_results.json,
design_study_results.json, player_shots_results.json). Refreshing the snapshot and
re-rendering the pages are one step, and tests/docs/test_validation_regions.py fails
when a page and the snapshot disagree, so the pages cannot go stale; where the snapshot
holds a golden shot (validation/goldens.py), tests/validation/test_goldens.py fails when
it and the code disagree.

Usage::

    python -m validation.docs                       # re-render every region of README.md and docs/
    python -m validation.docs --check               # list the regions that differ; exit 1 if any
    python -m validation.docs --snapshot validation/out   # copy a run's JSON files in first
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import statistics
import sys
from pathlib import Path

from validation import docs_ball  # noqa: F401  (registers the ball regions)
from validation.render import RENDERERS, percent_span, renders, series, span, table  # noqa: F401

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "validation" / "results"
FILES = {"ball": "results.json", "stringbed": "stringbed_results.json", "racket": "racket_results.json",
         "design_study": "design_study_results.json", "player_shots": "player_shots_results.json"}
REGION = re.compile(r"(<!-- validation: (\S+) -->\n)(.*?)(<!-- /validation -->)", re.S)
def load(folder: Path = RESULTS) -> dict:
    """{part: the part's results dict} of every file of FILES in ``folder``."""
    return {part: json.loads((folder / name).read_text()) for part, name in FILES.items() if (folder / name).is_file()}


def pages(repo: Path = REPO) -> list[Path]:
    docs = sorted(p for p in (repo / "docs").rglob("*.md") if "notes" not in p.relative_to(repo / "docs").parts)
    return [repo / "README.md", *docs]


def render_text(text: str, results: dict, where: str = "") -> str:
    """``text`` with the body of every region replaced by its rendering."""

    def body(match: re.Match) -> str:
        name = match.group(2)
        if name not in RENDERERS:
            raise KeyError(f"{where}: unknown validation region {name!r}; known: {', '.join(sorted(RENDERERS))}")
        return f"{match.group(1)}\n{RENDERERS[name](results).strip()}\n\n{match.group(4)}"

    return REGION.sub(body, text)


# --- strings and the head-clamped racket (validation/stringbed.py) ---------------------------------

def _cell(r: dict) -> str:
    if "error" in r:
        return "stopped"
    return f"{r['rebound_speed']:.2f} / {r['rebound_angle_deg']:.1f} / {r['rebound_spin']:.0f}"


def _backspin_table(items: list[dict], first: str, label) -> str:
    backspins = items[0]["backspin"]
    head = [first, *(f"B = {b:g}" if i == 0 else f"{b:g}" for i, b in enumerate(backspins))]
    return table(head, [[label(s), *(_cell(r) for r in s["rows"])] for s in items])


@renders("stringbed_head_clamped")
def stringbed_head_clamped(res: dict) -> str:
    return _backspin_table(res["stringbed"]["stringbed_head_clamped"], "series (measured inbound), x [m]",
                           lambda s: f"{s['name']} ({s['speed']:g} m/s, {s['angle']:g} deg), {s['at'][0]:.3f}")


@renders("head_clamped_locations")
def head_clamped_locations(res: dict) -> str:
    return _backspin_table(res["stringbed"]["head_clamped_locations"], "location (inbound), (x, y) [m]",
                           lambda s: f"{s['name']} ({s['speed']:g} m/s, {s['angle']:g} deg), "
                                     f"({s['at'][0]:.3f}, {s['at'][1]:.3f})")


@renders("head_clamped_grid")
def head_clamped_grid(res: dict) -> str:
    g = res["stringbed"]["head_clamped_grid"]
    xs = sorted(set(g["x"]))
    ys = sorted(set(g["y"]), reverse=True)
    cell = {(x, y): r for x, y, r in zip(g["x"], g["y"], g["rows"])}
    return table(["y [m] \\ x [m]", *(f"{x:.3f}" for x in xs)],
                 [[f"{y:.3f}", *(_cell(cell[x, y]) for x in xs)] for y in ys])


def _runs(res: dict) -> list[dict]:
    s = res["stringbed"]
    rows = [r for key in ("stringbed_head_clamped", "head_clamped_locations") for x in s[key] for r in x["rows"]]
    return rows + s["head_clamped_grid"]["rows"]


@renders("stringbed_runs")
def stringbed_runs(res: dict) -> str:
    rows = [r for r in _runs(res) if "error" not in r]
    stopped = len(_runs(res)) - len(rows)
    work = [r["contact_work_ratio"] for r in rows]
    return (f"{len(rows)} of {len(rows) + stopped} runs complete on the {res['stringbed']['mesh']} ball, "
            f"energy error {percent_span([r['energy_error'] for r in rows])}, "
            f"{min(r['steps'] for r in rows)}-{max(r['steps'] for r in rows)} steps "
            f"(median {statistics.median(r['steps'] for r in rows):.0f}); the contact's net work is a median "
            f"{100 * statistics.median(work):.2f} % of the initial energy, at most {100 * max(work):.1f} %. "
            + _rules_sentence(rows) + " " + _felt_sentence(rows))


def _felt_sentence(rows: list[dict]) -> str:
    """In which of the runs the felt's self-contact pushed a node back (summary
    ``felt_self_contacts``), and how often in all."""
    acted = [r["felt_self_contacts"] for r in rows if r["felt_self_contacts"] > 0]
    if not acted:
        return "The felt's self-contact acted in no run."
    return (f"The felt's self-contact pushed a node back in {len(acted)} of {len(rows)} runs, "
            f"{sum(acted)} node-steps in all.")


#: contact_rules entries -> how the page names them
RULE_NAMES = {"felt_folded": "felt folded over a string", "behind_string": "a node behind its string",
              "past_axis": "a node past the string's axis", "refused_open": "an opening refused",
              "past_depth": "past the depth limit"}


def _rules_sentence(rows: list[dict]) -> str:
    """Which of the runs a rule of the ball-string contact decided a contact in
    (summary ``contact_rules``), and how often, summed over the runs."""
    acted = [r for r in rows if r["contact_rule_events"] > 0]
    if not acted:
        return "No rule of the contact decided a contact in any run."
    totals = {k: sum(r["contact_rules"][k] for r in rows) for k in RULE_NAMES}
    parts = ", ".join(f"{RULE_NAMES[k]} {v}" for k, v in totals.items() if v)
    none = [RULE_NAMES[k] for k, v in totals.items() if not v]
    return (f"A rule of the contact decided a contact in {len(acted)} of {len(rows)} runs, at most "
            f"{max(r['contact_rule_events'] for r in acted)} node or point evaluations (a node or string "
            f"point, a step) in one; over all runs: {parts}" + (f"; none: {', '.join(none)}." if none else "."))


def _count(flags) -> str:
    flags = list(flags)
    return f"{sum(1 for f in flags if f)} of {len(flags)}"


@renders("stringbed_trends")
def stringbed_trends(res: dict) -> str:
    s = res["stringbed"]
    backspin_series = s["stringbed_head_clamped"] + s["head_clamped_locations"]
    return "\n".join([
        f"- rebound speed falls as inbound backspin rises: {_count(x['trends']['speed_falls_with_backspin'] for x in backspin_series)} series;",
        f"- rebound topspin falls as inbound backspin rises: {_count(x['trends']['spin_falls_with_backspin'] for x in backspin_series)} series;",
        f"- rebound speed falls with inbound angle (the 20 m/s series at 18.3, 37.7 and 57.6 deg): at "
        f"{_count(s['stringbed_speed_falls_with_angle'])} backspins.",
    ])


@renders("tip_reading")
def tip_reading(res: dict) -> str:
    t = res["stringbed"]["tip_reading"]
    pairs = [("tip (y 0.007) vs centre", "tip_007_vs_centre"), ("tip (y 0.070) vs centre", "tip_070_vs_centre"),
             ("tip (y 0.007) vs throat", "tip_007_vs_throat"), ("tip (y 0.070) vs throat", "tip_070_vs_throat"),
             ("tip (y 0.007) vs tip (y 0.070)", "tip_007_vs_tip_070")]
    return table(["pair", "RMS difference of v_out / v_in", "RMS difference of spin [rad/s]"],
                 [[label, f"{100 * t[key]['speed_ratio']:.2f} %", f"{t[key]['spin']:.0f}"] for label, key in pairs])


@renders("string_lubrication")
def string_lubrication(res: dict) -> str:
    lub = res["stringbed"]["string_lubrication"]
    spin = [r["rebound_spin"] for r in lub["rows"]]
    lo, hi = lub["measured_gain"]
    gains = ", ".join(f"{k}: {g:+.0%} ({'inside' if lo <= g <= hi else 'outside'})" for k, g in lub["gain"].items()
                      if k in ("0.2 -> 0.1", "0.1 -> 0.05", "0.1 -> 0.01"))
    return "\n".join([
        table(["string-string friction", *(f"{f:g}" for f in lub["string_friction"])],
              [[f"topspin out [rad/s], {res['stringbed']['mesh']} ball", *(f"{v:.0f}" for v in spin)]]),
        "", f"Spin gained by lowering the friction, against the measured {lo:.0%} to {hi:.0%}: {gains}.",
    ])


# --- the free racket (validation/racket.py, design_study.py, player_shots.py) ----------------------

@renders("free_perpendicular")
def free_perpendicular(res: dict) -> str:
    fp = res["racket"]["free_perpendicular"]
    names = list(next(iter(fp["rows"].values())))
    c = fp["checks"]
    order = c["ordering_throat_centre_offcentre_tip"]
    return "\n".join([
        table(["E", *(n.replace("_", "-") for n in names)],
              [[f"{e} GPa", *(series([r["rebound_speed"] for r in t[n]], 2) for n in names)]
               for e, t in fp["rows"].items()]),
        "",
        f"Rebound speed [m/s] at {' / '.join(f'{v:g}' for v in fp['inbound_speed'])} m/s. Throat > centre > "
        f"off-centre > tip at {_count(f for flags in order.values() for f in flags)} speed and modulus pairs; "
        f"70 against 10 GPa raises the throat rebound by {span(c['stiffness_gain_throat'], 2)} m/s and changes the "
        f"centre's by at most {max(abs(g) for g in c['stiffness_gain_centre']):.2f} m/s.",
    ])


@renders("free_oblique")
def free_oblique(res: dict) -> str:
    rows = res["racket"]["free_oblique"]["rows"]
    return table(["E [GPa]", "v_in [m/s]", "angle [deg]", "backspin [rad/s]", "v_out [m/s]", "angle out [deg]",
                  "topspin out [rad/s]"],
                 [[f"{r['frame_youngs_modulus'] / 1e9:g}", f"{r['speed']:g}", f"{r['angle']:g}", f"{r['backspin']:g}",
                   f"{r['rebound_speed']:.2f}", f"{r['rebound_angle_deg']:.1f}", f"{r['rebound_spin']:.0f}"]
                  for r in rows])


@renders("design_study")
def design_study(res: dict) -> str:
    from validation.design_study import LOCATIONS

    d = res["design_study"]
    c = d["checks"]
    gain = c["stiffness_gain_m_s"]
    return "\n".join([
        table(["variant", *(n.replace("_", " ") for n in LOCATIONS)],
              [[v, *(f"{by[n]['rebound_speed']:.2f}" for n in LOCATIONS)] for v, by in d["rows"].items()]),
        "",
        f"Rebound speed [m/s], {d['mesh']} ball. Heavy > light at {_count(c['mass_raises_speed'].values())} "
        f"locations; stiff − flexible [m/s]: " + ", ".join(f"{n.replace('_', ' ')} {gain[n]:+.2f}" for n in LOCATIONS)
        + f"; head-heavy > head-light at the GSC: {'yes' if c['head_heavy_beats_head_light_at_centre'] else 'no'}.",
    ])


@renders("player_shots")
def player_shots(res: dict) -> str:
    p = res["player_shots"]
    s = p["spread"]
    line = lambda key, digits, unit: (f"{s[key]['mean']:.{digits}f} ± {s[key]['sd']:.{digits}f} {unit} "  # noqa: E731
                                      f"({s[key]['min']:.{digits}f}-{s[key]['max']:.{digits}f})")
    side = [r["rebound_sidespin"] for r in p["rows"]]
    ratio = [r["normal_cor"] / r["estimate"]["apparent_cor"] for r in p["rows"]]
    return (f"Over the {len(p['rows'])} shots on the {p['mesh']} ball: rebound speed "
            f"{line('rebound_speed', 2, 'm/s')}, angle {line('rebound_angle_deg', 1, 'deg')}, topspin "
            f"{line('rebound_spin', 0, 'rad/s')}, sidespin {span(side, 0)} rad/s. The normal COR is "
            f"{span(ratio, 2)} × the rigid estimate's.")


# --- the summary keys (tennis.results.keys; read from the package, not the snapshot) --------------

def _keys_table(keys: dict, shots: bool) -> str:
    head = ["key", "unit", *(["reported by"] if shots else []), "meaning"]
    return table(head, [[f"`{name}`", key.unit or "–", *([", ".join(key.shots)] if shots else []),
                         key.meaning + (" (timing)" if key.timing else "")]
                        for name, key in keys.items()])


@renders("summary_keys")
def summary_keys(res: dict) -> str:
    from tennis.results.keys import SUMMARY_KEYS

    return _keys_table(SUMMARY_KEYS, shots=True)


@renders("stringbed_report_keys")
def stringbed_report_keys(res: dict) -> str:
    from tennis.results.keys import STRINGBED_REPORT_KEYS

    return _keys_table(STRINGBED_REPORT_KEYS, shots=False)


# --- the ball-surface shot's fields (tennis.spec; read from the package, not the snapshot) ---------

@renders("ball_surface_fields")
def ball_surface_fields(res: dict) -> str:
    from tennis.presets.ball import BALL_PRESETS
    from tennis.presets.meshes import MESH_PRESETS
    from tennis.spec.ball import RANGES as BALL_RANGES, BallSpec
    from tennis.spec.shot import RANGES, BallSurfaceShot

    shot, ball = BallSurfaceShot(), BallSpec()
    code = lambda v: f"`{v}`"  # noqa: E731
    return table(["key", "meaning", "default"], [
        ["`speed`", f"inbound speed, {RANGES['speed'].allowed}", f"{shot.speed:g}"],
        ["`angle`", f"inbound angle from the surface normal, {RANGES['angle'].allowed}", f"{shot.angle:g}"],
        ["`spin`", f"inbound spin, {RANGES['spin'].allowed}, + = topspin", f"{shot.spin:g}"],
        ["`variant`", "one of the four variants above", code(ball.variant)],
        ["`temperature`", f"ball temperature, {BALL_RANGES['temperature'].allowed}", f"{ball.temperature:g}"],
        ["`surface`, `friction`", f"a named surface, or its Coulomb friction, {RANGES['friction'].allowed}",
         code(shot.surface)],
        ["`mesh`", ", ".join(code(m) for m in MESH_PRESETS), code(ball.mesh)],
        ["`ball.preset`", "the ball's parameter set: " + ", ".join(code(p) for p in BALL_PRESETS), code(ball.preset)],
        ["`ball.*`", "ball parameters, e.g. `ball.prony_scale` [-], `ball.felt_modulus` [Pa]", "the preset's"],
    ])


def render_pages(results: dict, repo: Path = REPO, write: bool = True) -> list[str]:
    """Re-render every page; returns the pages whose regions changed (written if ``write``)."""
    changed = []
    for page in pages(repo):
        text = page.read_text()
        new = render_text(text, results, str(page.relative_to(repo)))
        if new != text:
            changed.append(str(page.relative_to(repo)))
            if write:
                page.write_text(new)
    return changed


def snapshot(folder: Path, into: Path = RESULTS) -> list[str]:
    """Copy the JSON files of a validation run folder into the snapshot folder."""
    into.mkdir(parents=True, exist_ok=True)
    copied = []
    for name in FILES.values():
        if (folder / name).is_file():
            shutil.copyfile(folder / name, into / name)
            copied.append(name)
    return copied


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--check", action="store_true", help="only list the pages whose regions differ; exit 1 if any")
    p.add_argument("--snapshot", metavar="RUN_FOLDER", help="copy the JSON files of a validation run here first")
    a = p.parse_args(argv)
    if a.snapshot:
        print(f"snapshot: {', '.join(snapshot(Path(a.snapshot)))} -> {RESULTS.relative_to(REPO)}")
    changed = render_pages(load(), write=not a.check)
    for page in changed:
        print(f"{'differs' if a.check else 'rendered'}: {page}")
    return 1 if a.check and changed else 0


if __name__ == "__main__":
    sys.exit(main())
