"""The ball-on-racket scene: the inflated ball (cached) and the settled string-bed
(cached) in one model, the ball launched at the impact point, the whole impact
in Rust; results in the racket frame."""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from tennis.analytic.rigid_racket import estimate
from tennis.assemble.ball import BallInputs, InflatedBall, ball_inputs, inflate
from tennis.assemble.builder import Assembly, ModelBuilder
from tennis.assemble.frame import ImpactFrame, frame_model
from tennis.assemble.stringbed import StringBed, build_stringbed
from tennis.errors import SpecError
from tennis.frames import along_bed, racket_axes, topspin_axis, travel_direction
from tennis.presets.meshes import MESH_PRESETS
from tennis.presets.model import RACKET_LAUNCH_GAP
from tennis.progress import ProgressFn, done, run_hook
from tennis.results.frame_vibration import frame_summary
from tennis.results.plot_racket import plot_racket_impact
from tennis.results.rebound import bed_figures, rebound_summary
from tennis.results.result import RACKET_HISTORY_KEYS, Result, run_figures
from tennis.results.sanity import check_rebound
from tennis.results.states import run_recording, states_from_run
from tennis.spec import spec_to_dict
from tennis.spec.record import check_record_interval
from tennis.spec.racket_shot import FRAME_MOUNTS, MOVING_MOUNTS, RacketShot
from tennis.spec.swing import RacketMotion

#: ball-on-bed COR with the racket held [-], for the rigid-body ``estimate`` beside a moving-frame answer:
#: this model's head-clamped normal COR (docs/notes/2026-12-19-python-notes.md)
ESTIMATE_BALL_COR = 0.84
#: the scene's plot of a Result
PLOT = plot_racket_impact


def impact_frame(spec: RacketShot, bed: StringBed) -> ImpactFrame | None:
    """The moving frame of a frame mount (None for head-clamped and stringbed): it drives the string ends."""
    if spec.mount not in FRAME_MOUNTS:
        return None
    strings = spec.stringbed
    tension = ((strings.family_tension("main") + strings.family_tension("cross")) / 2 if strings.hybrid
               else strings.tension)
    racket = spec.racket_spec.replace(string_tension=tension)
    return frame_model(racket, spec.mount, bed.mesh, bed.node_x[bed.mesh.fixed_nodes], modes=spec.modes,
                       hand_stiffness=spec.hand_stiffness, hand_damping=spec.hand_damping, hand_torque=spec.hand_torque)


def impact_assembly(spec: RacketShot, ball: BallInputs, bed: StringBed) -> Assembly:
    """The compiled ball + strings (+ frame) of ``spec``."""
    builder = ModelBuilder().add_ball(ball).add_stringbed(bed, string_friction=spec.string_friction,
                                                          ball_string_friction=spec.ball_string_friction)
    frame = impact_frame(spec, bed)
    if frame is not None:
        builder.add_frame(frame)
    return builder.finalize()


def launch(ball_x: np.ndarray, ball_mass: np.ndarray, bed: StringBed, spec: RacketShot,
           motion: RacketMotion | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Ball positions and velocities [m], [m/s] so that its centre is over ``at`` when
    its lowest point reaches the top of the strings (along the travel relative to the
    racket; ``motion``: the ball's absolute velocity and spin instead of the shot's)."""
    centre = (ball_x * ball_mass[:, None]).sum(axis=0) / ball_mass.sum()
    x = ball_x - centre
    bottom = -x[:, 2].min()
    top = bed.node_x[:, 2].max() + max(spec.stringbed.family_material(f)["diameter"] for f in ("main", "cross")) / 2
    direction = travel_direction(spec.angle, spec.tilt)
    flight = RACKET_LAUNCH_GAP / -direction[2]
    start = np.array([spec.at[0], spec.at[1], top + RACKET_LAUNCH_GAP + bottom]) - direction * flight
    if motion is not None:
        return x + start, np.asarray(motion.ball_v, float) + np.cross(motion.ball_omega, x)
    omega = spec.spin * topspin_axis(spec.tilt)
    return x + start, spec.speed * direction + np.cross(omega, x)


#: Model.run options of the tail: the ball has left, so no separation stop; the tail restarts the
#: string-string contacts without their friction history, so its energy may grow a little
TAIL_RUN = {"separation_time": 0.0, "energy_growth_limit": 0.25}


def run_tail(spec: RacketShot, impact: Assembly, h: dict, *, tail_time: float, threads: int = 0,
             progress: ProgressFn | None = None) -> dict:
    """Run the strung frame on alone from the end of the impact run ``h`` (the ball has left) for
    ``tail_time`` [s]: the handle's free vibration (``progress``: stage "ring-down"). Returns the run's dict."""
    bed = impact.bed
    ends = bed.mesh.fixed_nodes
    tail = (ModelBuilder().add_stringbed(bed, string_friction=spec.string_friction, node_x=bed.node_x)
            .add_frame(impact.frame).finalize())
    x = np.array(h["final_x"][impact.bed_nodes.start:])
    x[ends] = bed.node_x[ends]  # the frame nodes' start positions: their body offsets
    v = np.array(h["final_v"][impact.bed_nodes.start:])
    out = tail.model.run(x, v, end_time=tail_time, threads=threads, frame_state=h["frame_state"], **TAIL_RUN,
                         progress=run_hook(progress, "ring-down"))
    done(progress, "ring-down")
    return out


#: net work the contact forces did on the bodies, as a fraction of the initial energy, above
#: which a run warns: well above what the default and fine balls do (docs/notes/2026-12-19-python-notes.md)
CONTACT_WORK_WARNING = 0.05
#: net work [J] of the ball-string contact that a shot does at any speed: about 0.8 mJ head-clamped
#: on the coarse ball at 0.5, 2 and 5 m/s (0.07 % of the initial energy at 30 m/s): below this, a
#: large fraction means a shot of little energy, not a contact that misbehaves
CONTACT_WORK_FLOOR = 2e-3


def _joules(e: float) -> str:
    return f"{e * 1e3:.3g} mJ" if abs(e) < 1.0 else f"{e:.3g} J"


def contact_work_warning(ratio: float, initial: float, mesh: str) -> str | None:
    """The caution of a run whose ball-string contact did net work ``ratio`` of the ``initial`` energy [J]
    on the bodies, on a ball of ``mesh``, naming the cause; None at or below CONTACT_WORK_WARNING."""
    if not ratio > CONTACT_WORK_WARNING:
        return None
    work = ratio * initial
    if work <= CONTACT_WORK_FLOOR:
        cause = (f"the shot's initial energy, {_joules(initial)}, is small against the ~1 mJ of net work "
                 "the contact does in any shot, so its rebound figures carry that error")
    elif MESH_PRESETS[mesh] > MESH_PRESETS["default"]:
        cause = ("its face contacts are not exactly conservative on ball meshes finer than the default; "
                 "docs/stringbed.md, \"The ball's mesh on the strings\"")
    else:
        cause = (f"more than the {mesh} ball's contact does in the validated shots; compare the shot at "
                 "contact_step_ratio = 0.5 (docs/stringbed.md, \"The ball's mesh on the strings\")")
    return (f"the ball-string contact did net work of {_joules(work)}, {ratio:.1%} of the initial energy, on "
            f"the bodies (over {CONTACT_WORK_WARNING:.0%}): {cause}: treat the rebound with care")


def run_racket(spec: RacketShot, *, threads: int = 0, end_time: float = 0.02, use_cache: bool = True,
               tail_time: float | None = None, motion: RacketMotion | None = None,
               progress: ProgressFn | None = None, record_interval: float | None = None) -> Result:
    """Simulate ``spec``; raises tennis.SimulationError with a diagnosis if the run diverges or the ball did
    not rebound (tennis.results.sanity). Frame mounts
    then run the strung frame on alone for ``tail_time`` [s] (None: the spec's vibration_time; 0: no
    tail) for the handle vibration.
    ``motion``: a swing's starting motion (free and hand mounts): the racket, its strings and the ball
    start with it, and the racket-frame figures are taken relative to the impact point's starting velocity.
    ``progress``: stages "inflate" and "settle" (when not cached), "impact", "ring-down" (tennis.progress).
    ``record_interval`` [s]: keep the impact's deformed state that often in ``Result.states`` (None: none)."""
    if motion is not None and spec.mount not in MOVING_MOUNTS:
        raise SpecError(f"mount = {spec.mount!r}: a moving racket needs one of {', '.join(MOVING_MOUNTS)}")
    started = time.perf_counter()
    ball_part = ball_inputs(spec.ball)
    ball = inflate(ball_part, threads=threads, use_cache=use_cache, progress=progress)
    bed = build_stringbed(spec.stringbed, threads=threads, use_cache=use_cache, progress=progress)
    impact = impact_assembly(spec, ball_part, bed)
    model, frame, n_ball = impact.model, impact.frame, len(impact.ball_nodes)
    bx, bv = launch(ball.node_x, model.node_mass[:n_ball], bed, spec, motion)
    x = np.vstack([bx, bed.node_x])
    point_v, frame_motion = None, {}
    if motion is None:
        v = np.vstack([bv, np.zeros_like(bed.node_x)])
    else:
        com = np.asarray(frame.core["com"], float)
        # the strings ride on the swinging frame
        v = np.vstack([bv, np.asarray(motion.frame_v, float) + np.cross(motion.frame_omega, bed.node_x - com)])
        point_v = motion.point_velocity([spec.at[0], spec.at[1], 0.0], com)
        frame_motion = {"frame_v": tuple(map(float, motion.frame_v)), "frame_omega": tuple(map(float, motion.frame_omega))}
    h = run_recording(model, x, v, record_interval=check_record_interval(record_interval), end_time=end_time,
                      threads=threads, contact_step_ratio=spec.contact_step_ratio, **frame_motion,
                      progress=run_hook(progress, "impact"))
    done(progress, "impact")
    check_rebound(h, racket_axes(spec.tilt), what="the strings", point_v=point_v, moving=spec.mount in MOVING_MOUNTS)
    tail = None
    if frame is not None:
        tail_time = spec.vibration_time if tail_time is None else tail_time
        tail = (run_tail(spec, impact, h, threads=threads, tail_time=tail_time, progress=progress)
                if tail_time > 0 and len(frame.mode_frequency) else None)
    summary = summarise(spec, h, impact, ball, point_v=point_v, tail=tail, started=started)
    history = {k: h[k] for k in RACKET_HISTORY_KEYS}
    # the in-plane force along the ball's travel: negative while it brakes the ball
    history["tangential_force_along_travel"] = h["tangential_force"] @ along_bed(spec.tilt)
    states = states_from_run(h, ball_cells=impact.ball_mesh.hex_nodes, n_ball=n_ball,
                             cable_nodes=bed.strings_input(node_offset=n_ball)["cable_nodes"], frame=frame)
    return Result(summary=summary, history=history, spec=spec_to_dict(spec), snapshot_x=h["snapshot_x"],
                  mesh=impact.ball_mesh, plotter=PLOT, states=states,
                  extra={"stringbed": bed, "n_ball": n_ball, "final_x": h["final_x"], "frame": frame, "tail": tail})


def summarise(spec: RacketShot, h: dict, impact: Assembly, ball: InflatedBall, *, point_v, tail: dict | None,
              started: float) -> dict:
    """The summary of the impact run ``h`` (and of the frame's ``tail`` run): rebound in the racket
    frame relative to the impact point's starting velocity ``point_v`` [m/s] (None: at rest), frame
    figures of a frame mount, the run's figures."""
    model, frame, bed = impact.model, impact.frame, impact.bed
    summary = {**rebound_summary(h, racket_axes(spec.tilt), point_v=point_v), **bed_figures(h, point_v=point_v)}
    if frame is not None:
        summary.update(frame_summary(h, frame, spec.at, tail))
        if tail is not None:
            summary["tail_steps"] = int(tail["steps"])
            summary["tail_wall_time_s"] = float(tail["wall_time"])
            summary["tail_energy_error"] = float(tail["energy_error"])
        v_normal = spec.speed * math.cos(math.radians(spec.angle))
        summary["estimate"] = estimate(frame.racket, spec.at, inbound_speed=v_normal, ball_cor=ESTIMATE_BALL_COR,
                                       ball_mass=float(model.node_mass[impact.ball_nodes].sum()),
                                       rigid=frame.modes.rigid)
        summary["estimate"]["note"] = "normal rebound speed [m/s] of a rigid free racket; ball_cor assumed"
    e = h["energy"]
    initial = abs(float(e["kinetic"][0] + e["frame_kinetic"][0])) or 1.0
    # the energy the contacts created: what they store and dissipated less the work done on them
    contact_work = float(e["contact"][-1] + e["friction"][-1] - e["contact_work"][-1]) / initial
    caution = contact_work_warning(contact_work, initial, spec.ball.mesh)
    if caution is not None:
        warnings.warn(caution, RuntimeWarning, stacklevel=3)
    summary.update(run_figures(h, started=started))
    summary.update({
        "contact_work_ratio": contact_work,
        "stable_step_s": float(np.median(h["dt"])),
        "string_step_s": float(model.string_step),
        "inflated_diameter_mm": ball.inflated_diameter * 1e3,
        "settled_tension_error": bed.tension_error,
        "broad_phase_builds": int(h["broad_phase_builds"]),
        "contact_rule_events": int(sum(h["ball_string_rules"].values())),
        "contact_rules": {k: int(v) for k, v in h["ball_string_rules"].items()},
        "felt_self_contacts": int(h["ball_felt_contacts"]),
        "inbound": {"speed": spec.speed, "angle_deg": spec.angle, "tilt_deg": spec.tilt, "spin": spec.spin,
                    "at": list(spec.at), "mount": spec.mount, "tension_n": spec.stringbed.tension,
                    **({"cross_tension_n": spec.stringbed.family_tension("cross"), "string": spec.string,
                        "cross_string": spec.cross_string or spec.string} if spec.stringbed.hybrid else {}),
                    **({"point_velocity": [float(c) for c in point_v]} if point_v is not None else {}),
                    **({"racket": spec.racket_name, "frame_youngs_modulus": spec.racket_spec.youngs_modulus}
                       if frame is not None else {})},
    })
    return summary
