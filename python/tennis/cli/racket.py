"""Rackets and string-beds: ``racket`` (a ball on a racket, or a swing), ``stringbed``,
``racket-props`` and ``racket-design``.

racket-props: mass, balance, swingweights, twistweight, recoil weight and the free,
handle-clamped and strung modes of a preset or a TOML racket; --out writes the JSON
and a PNG of the mode shapes. racket-design: fit a racket to target properties and
report achieved against target; --out writes the fitted racket as TOML. Both take and
print the customary units: g, cm, kg cm^2, Hz (and N/m for the tip stiffness). A
design whose targets were not all reached prints a warning line, has
``"converged": false`` in its JSON and exits with code 4.
"""

from __future__ import annotations

import sys

from tennis.cli.output import (add_record_option, cell, json_text, print_summary, record, record_interval_of, result_files,
                               shot_stem, table, wrote)
from tennis.cli.shots import ball_state, ball_state_options
from tennis.errors import SpecError
from tennis.io import atomic_write_json, atomic_write_text, output_dir
from tennis.presets.strings import MOUNT_TENSION, PATTERNS, STRING_PRESETS
from tennis.racket.design import CUSTOMARY, TARGETS, check_customary, design, to_customary
from tennis.racket.modal import CLAMP_LENGTH
from tennis.racket.plot import plot_modes
from tennis.racket.report import MAX_REPORT_MODES, racket_report
from tennis.results.keys import STRINGBED_REPORT_KEYS
from tennis.scenes import run
from tennis.scenes.stringbed_properties import stringbed_report
from tennis.spec import spec_from_dict
from tennis.spec.ball import MESH_PRESETS
from tennis.spec.racket import load_racket, racket_to_toml
from tennis.spec.racket_shot import MODES_RANGE, RacketShot
from tennis.spec.racket_shot import RANGES as R
from tennis.spec.strings import RANGES as STRING_RANGES
from tennis.spec.strings import StringBedSpec, split_pair, tension_newtons

#: the racket-frame shot flags (their defaults: RacketShot's); a swing sets these itself
_SHOT_FLAGS = ("speed", "angle", "tilt", "spin")
#: swing flags [court frame] and their swing-table fields
_SWING_FLAGS = {"racket_velocity": "racket_velocity", "racket_omega": "racket_angular_velocity",
                "face_angle": "face_angle", "long_axis_angle": "long_axis_angle", "ball_velocity": "ball_velocity",
                "ball_topspin": "ball_topspin_rpm", "ball_sidespin": "ball_sidespin_rpm"}
#: racket-design flags: flag, target, what; each in its customary unit (tennis.racket.design.CUSTOMARY)
_DESIGN_FLAGS = (
    ("mass", "mass", "racket mass"),
    ("balance", "balance", "balance point from the butt"),
    ("swingweight", "swingweight", "swingweight about the axis 10 cm from the butt"),
    ("swingweight_butt", "swingweight_butt", "swingweight about the butt"),
    ("twistweight", "twistweight", "twistweight, about the long axis"),
    ("frequency", "first_frequency", "first free-free frequency"),
    ("tip_stiffness", "tip_stiffness", "handle-clamped out-of-plane stiffness at the tip"),
)
#: exit code of a racket-design whose targets were not all reached (it still writes its best fit)
NOT_CONVERGED = 4


def register(sub) -> None:
    q = sub.add_parser("racket", help="ball on a racket: free, hand-held, handle- or head-clamped, or a string-bed on fixed ends")
    q.add_argument("--mount", default=None,
                   help="head-clamped (rigid frame, 289 N; the default), stringbed (fixed ends, 150 N), free (suspended "
                        "racket: rigid body + modes), handle-clamped, hand (grip springs and dampers; the default of a swing)")
    q.add_argument("--racket", default=None,
                   help="racket preset or TOML file (free, handle-clamped, hand mounts), default itf-carbon")
    q.add_argument("--frame-modulus", type=float, default=None,
                   help=f"apparent frame Young's modulus, {R['frame_youngs_modulus'].allowed}, e.g. 7e10 "
                        "(default: the racket's)")
    q.add_argument("--modes", type=int, default=None,
                   help=f"elastic frame modes kept, {MODES_RANGE[0]}..{MODES_RANGE[1]}, default {RacketShot.modes}")
    q.add_argument("--hand-torque", type=float, default=None,
                   help=f"resistive wrist torque (hand mount), {R['hand_torque'].allowed}, "
                        f"default {RacketShot.hand_torque:g}")
    q.add_argument("--vibration-time", type=float, default=None,
                   help=f"ring-down of the strung frame after the ball has left, {R['vibration_time'].allowed}, "
                        "for the handle vibration's frequency and decay (frame mounts; 0 = none), "
                        f"default {RacketShot.vibration_time:g}")
    q.add_argument("--contact-step-ratio", type=float, default=RacketShot.contact_step_ratio,
                   help="longest step while the ball is near the strings, as a fraction of the ball-string "
                        f"penalty's own step, {R['contact_step_ratio'].allowed}, default {RacketShot.contact_step_ratio:g}; "
                        "smaller resolves stick and slip more finely (more steps)")
    q.add_argument("--speed", type=float, default=None,
                   help=f"inbound speed, {R['speed'].allowed}, default {RacketShot.speed:g}")
    q.add_argument("--angle", type=float, default=None,
                   help=f"inbound angle from the bed normal, {R['angle'].allowed}, default {RacketShot.angle:g}")
    q.add_argument("--tilt", type=float, default=None,
                   help=f"turn of the plane of incidence about the bed normal, {R['tilt'].allowed}, default "
                        f"{RacketShot.tilt:g}; + turns the travel from -x towards the throat (-y)")
    q.add_argument("--spin", type=float, default=None,
                   help=f"inbound spin, + = topspin, backspin B is -B, {R['spin'].allowed}, "
                        f"default {RacketShot.spin:g}")
    q.add_argument("--at", default="0,0", help="impact point x,y [m] in the racket frame, e.g. 0.029,-0.017")
    g = q.add_argument_group("swing", "a racket swung in the court frame (x towards the opponent, z up; see "
                                      "tennis.frames): give --ball-velocity and any of the rest instead of --speed, "
                                      "--angle, --tilt, --spin; write a vector that starts with a minus as "
                                      "--ball-velocity=-19.8,0,-2.8")
    g.add_argument("--racket-velocity", default=None, help="racket centre-of-mass velocity vx,vy,vz [m/s], default 20,0,6")
    g.add_argument("--racket-omega", default=None, help="racket angular velocity wx,wy,wz [rad/s], default 0,0,0")
    g.add_argument("--face-angle", type=float, default=None,
                   help="face tilt from vertical about the court y axis [deg] (-90, 90), + = closed (face down)")
    g.add_argument("--long-axis-angle", type=float, default=None, help="racket tip above the horizontal [deg] (-90, 90)")
    g.add_argument("--ball-velocity", default=None, help="ball velocity before impact vx,vy,vz [m/s], e.g. -19.8,0,-2.8")
    g.add_argument("--ball-topspin", type=float, default=None, help="ball topspin before impact [rpm] (from the bounce)")
    g.add_argument("--ball-sidespin", type=float, default=None, help="ball sidespin before impact [rpm], + counter-clockwise from above")
    bed_options(q)
    ball_state_options(q)
    q.add_argument("--mesh", default="default", help=f"ball mesh: {', '.join(MESH_PRESETS)}")
    q.add_argument("--threads", type=int, default=0, help="core threads (0 = all cores)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.add_argument("--out", default=None, help="folder for the full summary JSON and the plot PNG, named by the shot "
                   "(mount, speed, angle, tilt, spin, impact point and a digest of the spec)")
    add_record_option(q)
    q.set_defaults(func=cmd_racket)

    q = sub.add_parser("stringbed", help="string-bed stiffness [N/mm] (push at the GSC) and ping frequency [Hz]")
    bed_options(q)
    q.add_argument("--threads", type=int, default=0, help="core threads (0 = all cores)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=cmd_stringbed)

    q = sub.add_parser("racket-props", help="racket mass properties and modes (free, handle-clamped, strung)")
    q.add_argument("--racket", default="itf-carbon", help="preset name or racket TOML file")
    q.add_argument("--modes", type=int, default=6, help=f"elastic modes per mount, 1..{MAX_REPORT_MODES}")
    q.add_argument("--clamp-length", type=float, default=None,
                   help=f"handle length held in the handle-clamped mount, from the butt [cm], default {100 * CLAMP_LENGTH:g}")
    q.add_argument("--json", action="store_true", help="print JSON instead of a table")
    q.add_argument("--out", default=None, help="folder for the JSON report and mode-shape PNGs")
    q.set_defaults(func=cmd_racket_props)

    q = sub.add_parser("racket-design", help="fit a racket to target properties (design by targets)")
    q.add_argument("--racket", default="itf-carbon", help="base racket: preset name or TOML file")
    for flag, target, text in _DESIGN_FLAGS:
        lo, hi = (to_customary(target, v) for v in TARGETS[target][1])
        unit = CUSTOMARY[target][0]
        q.add_argument("--" + flag.replace("_", "-"), dest=flag, type=float, default=None,
                       help=f"{text} [{unit}] {lo:g}..{hi:g}")
    q.add_argument("--knobs", default=None, help="comma-separated knobs to fit (default: part masses, butt cap, "
                   "bumper, lead_3_9 for mass targets; section_factor for frequency or stiffness)")
    q.add_argument("--strung", action="store_true", help="targets refer to the strung racket")
    q.add_argument("--name", default=None, help="name of the fitted racket")
    q.add_argument("--json", action="store_true", help="print JSON instead of a table")
    q.add_argument("--out", default=None, help="folder for the fitted racket TOML and the design JSON")
    q.set_defaults(func=cmd_racket_design)


def bed_options(q) -> None:
    q.add_argument("--tension", default=None,
                   help=f"tension per string: N (289 or 289N), kgf (29.5kg) or lbf (65lb); allowed "
                        f"{STRING_RANGES['tension'].allowed}; MAINS,CROSSES for a hybrid, e.g. 260,240")
    q.add_argument("--string", default="nylon-1.32", help=f"string preset: {', '.join(STRING_PRESETS)}; "
                   "MAINS,CROSSES for a hybrid, e.g. polyester-1.25,natural-gut-1.30")
    q.add_argument("--pattern", default="16x19", help=f"mains x crosses: {', '.join(PATTERNS)}")
    q.add_argument("--gauge", default=None,
                   help=f"string diameter in place of the preset's, {STRING_RANGES['gauge'].allowed}; MAINS,CROSSES "
                        "for each family, e.g. 1.20,1.30 (default: the presets')")


def racket_spec(a) -> dict:
    """The spec dict of `tennis racket`'s flags: a racket-frame shot, or a swing in the court frame."""
    swing = {field: getattr(a, flag) for flag, field in _SWING_FLAGS.items() if getattr(a, flag) is not None}
    d = {"kind": "racket", "at": a.at, "string": a.string, "pattern": a.pattern, "mesh": a.mesh,
         "contact_step_ratio": a.contact_step_ratio, **ball_state(a)}
    # the mount-specific flags only when given: a racket shot refuses a field its mount does not use
    d.update({k: getattr(a, k) for k in ("racket", "modes", "hand_torque", "vibration_time") if getattr(a, k) is not None})
    if swing:
        if "ball_velocity" not in swing:
            raise SpecError("--ball-velocity: a swing needs the ball's court-frame velocity vx,vy,vz in m/s")
        given = [f"--{k}" for k in _SHOT_FLAGS if getattr(a, k) is not None]
        if given:
            raise SpecError(f"{', '.join(given)}: set by the swing (the ball's motion relative to the racket); leave out")
        d.update(mount=a.mount or "hand", swing=swing)
    else:
        d.update(mount=a.mount or RacketShot.mount, **{k: getattr(a, k) for k in _SHOT_FLAGS if getattr(a, k) is not None})
    if a.frame_modulus is not None:
        d["frame_youngs_modulus"] = a.frame_modulus
    if a.tension is not None:
        d.update(bed_tensions(a.tension))
    d.update(bed_gauges(a.gauge))
    return d


def bed_tensions(text: str) -> dict:
    """The tension fields [N] of --tension: one tension, or MAINS,CROSSES."""
    mains, crosses = split_pair("tension", text)
    return {"tension": tension_newtons(mains),
            **({"cross_tension": tension_newtons(crosses, field="cross_tension")} if crosses is not None else {})}


def bed_gauges(text: str | None) -> dict:
    """The gauge fields [mm] of --gauge: one gauge (the crosses as the mains), or MAINS,CROSSES; {} for none."""
    if text is None:
        return {}
    out = {}
    for field, value in zip(("gauge", "cross_gauge"), split_pair("gauge", text)):
        if value is None:
            continue
        try:
            out[field] = float(value)
        except ValueError:
            raise SpecError(f"{field} = {value!r}: must be a number in {STRING_RANGES['gauge'].allowed}") from None
    return out


def cmd_racket(a) -> int:
    spec = spec_from_dict(racket_spec(a))
    out = output_dir(a.out) if a.out else None
    r = run(spec, threads=a.threads, progress=a.progress, record_interval=record_interval_of(a))
    if out:
        result_files(out, shot_stem(spec), r)
    print_summary(spec, r.summary, as_json=a.json)
    return 0


def cmd_stringbed(a) -> int:
    tensions = bed_tensions(a.tension) if a.tension is not None else {"tension": MOUNT_TENSION["head-clamped"]}
    r = stringbed_report(StringBedSpec(string=a.string, pattern=a.pattern, **tensions, **bed_gauges(a.gauge)),
                         threads=a.threads,
                         progress=a.progress)
    print(json_text(r) if a.json else record(r, STRINGBED_REPORT_KEYS))
    return 0


def _props_table(r: dict) -> str:
    """The racket-props report as quantity, value and unit rows (g, cm, kg cm^2, Hz) and a table of
    the modes of each mount."""
    p, sp = r["properties"], r["strung_properties"]
    free = r["modes"]["free"]
    nodes = free["nodes_from_butt_m"][free["kind"].index("bending")]
    rows = [("length", 100 * r["length_m"], "cm"), ("mass", p["mass_g"], "g"), ("strung mass", sp["mass_g"], "g"),
            ("balance", p["balance_cm"], "cm from the butt"), ("balance", p["balance_percent"], "% of the length"),
            ("swingweight (butt)", p["swingweight_butt_kgcm2"], "kg cm^2"),
            ("swingweight (10 cm)", p["swingweight_10cm_kgcm2"], "kg cm^2"),
            ("twistweight", p["twistweight_kgcm2"], "kg cm^2"),
            ("recoil weight (COM)", p["recoil_weight_kgcm2"], "kg cm^2"),
            ("first frequency, free", r["first_frequency_hz"], "Hz"),
            ("first frequency, strung", r["strung_first_frequency_hz"], "Hz"),
            ("strung frequency drop", 100 * r["strung_frequency_drop"], "%"),
            ("first-mode nodes", tuple(100 * y for y in nodes), "cm from the butt")]
    head = table([{"quantity": q, "value": v, "unit": u} for q, v, u in rows], ["quantity", "value", "unit"])
    count = max(len(ms["frequency_hz"]) for ms in r["modes"].values())
    modes = [{"mount": mount, **{f"mode {i + 1}": f"{cell(f)} ({k})" for i, (f, k) in
                                 enumerate(zip(ms["frequency_hz"], ms["kind"]))}} for mount, ms in r["modes"].items()]
    return (f"racket {r['racket']} (unstrung unless named)\n{head}\n\nmode frequencies [Hz]\n"
            + table(modes, ["mount", *(f"mode {i + 1}" for i in range(count))]))


def cmd_racket_props(a) -> int:
    if not 1 <= a.modes <= MAX_REPORT_MODES:
        raise SpecError(f"--modes = {a.modes!r}: allowed integer 1..{MAX_REPORT_MODES} modes")
    spec = load_racket(a.racket)
    clamp = a.clamp_length if a.clamp_length is not None else 100 * CLAMP_LENGTH
    if not 0.0 < clamp <= 100 * spec.handle_length + 1e-9:
        raise SpecError(f"--clamp-length = {clamp!r}: allowed (0, {100 * spec.handle_length:g}] cm (the handle)")
    out = output_dir(a.out) if a.out else None
    report, sets = racket_report(spec, modes=a.modes, clamp_length=clamp / 100, progress=a.progress)
    if out:
        paths = [atomic_write_json(out / f"{spec.name}_props.json", report)]
        try:
            for mount, ms in sets.items():
                paths.append(plot_modes(ms, out / f"{spec.name}_{mount}_modes.png", spec=spec))
        except ImportError as e:
            print(f"note: {e}", file=sys.stderr)
        wrote(paths)
    print(json_text(report) if a.json else _props_table(report))
    return 0


def design_targets(a) -> dict:
    """The SI targets of racket-design's flags (given in g, cm, kg cm^2, Hz, N/m), each checked in the
    unit it was given in."""
    targets = {}
    for flag, target, _ in _DESIGN_FLAGS:
        v = getattr(a, flag)
        if v is not None:
            targets[target] = check_customary("--" + flag.replace("_", "-"), target, v)
    if not targets:
        raise SpecError("design targets: none given; allowed --" + ", --".join(f.replace("_", "-")
                                                                               for f, *_ in _DESIGN_FLAGS))
    return targets


def design_report(r) -> dict:
    """The design's report in the command's units: targets and achieved values in g, cm, kg cm^2,
    Hz, N/m (``units``), knob masses in g (``knob_units``), the relative errors unchanged."""
    rep = r.report()
    scale = {k: 1 / CUSTOMARY[k][1] for k in r.target}
    knob_scale = {k: 1.0 if k == "section_factor" else 1e3 for k in r.knob_fitted}
    rep.update(target={k: v * scale[k] for k, v in r.target.items()},
               achieved={k: v * scale[k] for k, v in r.achieved.items()},
               units={k: CUSTOMARY[k][0] for k in r.target},
               knob_start={k: v * knob_scale[k] for k, v in r.knob_start.items()},
               knob_fitted={k: v * knob_scale[k] for k, v in r.knob_fitted.items()},
               knob_units={k: "-" if k == "section_factor" else "g" for k in r.knob_fitted},
               racket=r.spec.name)
    return rep


def cmd_racket_design(a) -> int:
    targets = design_targets(a)
    knobs = tuple(k.strip() for k in a.knobs.split(",")) if a.knobs else None
    base = load_racket(a.racket)
    out = output_dir(a.out) if a.out else None
    r = design(base, targets, knobs=knobs, strung=a.strung, name=a.name or f"{base.name}-design",
               progress=a.progress)
    rep = design_report(r)
    if out:
        wrote([atomic_write_text(out / f"{r.spec.name}.toml", racket_to_toml(r.spec)),
               atomic_write_json(out / f"{r.spec.name}_design.json", rep)])
    if not r.converged:
        worst = max(r.error, key=lambda k: abs(r.error[k]))
        print(f"tennis: warning: design not converged: {worst} is {100 * r.error[worst]:+.3g} % off its target "
              f"(largest error) after {r.iterations} iterations; try more knobs (--knobs) or fewer targets; "
              f"exit code {NOT_CONVERGED}", file=sys.stderr)
    if a.json:
        print(json_text(rep))
    else:
        print(f"design {r.spec.name} from {base.name} ({'converged' if r.converged else 'NOT converged'}, "
              f"{r.iterations} iterations)")
        print(table([{"target": k, "value": rep["target"][k], "achieved": rep["achieved"][k],
                      "error_percent": 100 * r.error[k], "unit": rep["units"][k]} for k in r.target],
                    ["target", "value", "achieved", "error_percent", "unit"]))
        print(table([{"knob": k, "start": rep["knob_start"][k], "fitted": v, "unit": rep["knob_units"][k]}
                     for k, v in rep["knob_fitted"].items()], ["knob", "start", "fitted", "unit"]))
    return 0 if r.converged else NOT_CONVERGED
