"""The table of summary keys: every key a run's summary (``Result.summary``) and the
string-bed report can hold, with its unit and meaning. The CLI JSON, the docs and the
study table read it; a key missing here is a key no one can look up.

Frames: a ball-surface shot reports in the surface frame (z the normal, x along the
ball's travel); a racket shot in the racket frame (DESIGN.md, "Frames and signs");
the ``court`` block of a swing in court axes. Nested blocks are named with a dot
(``inbound.speed``); ``modal_participation[]`` is a list of such entries.
"""

from __future__ import annotations

from dataclasses import dataclass

#: which shots report a key
SURFACE, RACKET, FRAME, SWING = "surface", "racket", "frame", "swing"
ALL_SHOTS = (SURFACE, RACKET)
RACKET_SHOTS = (RACKET,)
FRAME_SHOTS = (FRAME,)


@dataclass(frozen=True)
class Key:
    """unit: SI unit (or "-" for a ratio, "" for text and counts where no unit applies);
    meaning: one line; shots: which shots report it (surface, racket = every racket shot,
    frame = free / handle-clamped / hand mounts, swing = a swung racket); timing: a
    wall-clock figure that changes from run to run."""

    unit: str
    meaning: str
    shots: tuple[str, ...] = ALL_SHOTS
    timing: bool = False


SUMMARY_KEYS: dict[str, Key] = {
    # rebound
    "rebound_speed": Key("m/s", "speed of the ball's centre of mass after the impact"),
    "normal_cor": Key("-", "outbound over inbound velocity along the normal (surface or bed; a swing: relative to "
                           "the impact point's starting velocity)"),
    "tangential_cor": Key("-", "outbound over inbound velocity along the surface or bed, in the plane of incidence "
                               "(null at normal incidence)"),
    "rebound_angle_deg": Key("deg", "rebound angle from the normal, positive on the side the ball keeps travelling"),
    "rebound_spin": Key("rad/s", "spin about the axis normal to the plane of incidence after the impact, "
                                 "positive = topspin"),
    "rebound_sidespin": Key("rad/s", "spin about the normal (surface or bed) after the impact"),
    "contact_time_ms": Key("ms", "time from the first to the last recorded sample with a positive normal force"),
    "peak_force_n": Key("N", "largest normal contact force on the ball"),
    "max_deformation_mm": Key("mm", "largest decrease of the ball's diameter along the impact normal"),
    "max_com_displacement_mm": Key("mm", "largest travel of the ball's centre of mass towards the surface after "
                                         "first touch", (SURFACE,)),
    "ball_travel_mm": Key("mm", "travel of the ball's centre of mass along the bed while in contact (relative to "
                                "the impact point for a swing)", RACKET_SHOTS),
    "bed_deflection_mm": Key("mm", "largest deflection of the string-bed along its normal", RACKET_SHOTS),
    "string_tension_rise_n": Key("N", "largest rise of a string's tension over its settled tension", RACKET_SHOTS),
    "string_tension_max_n": Key("N", "largest tension of a string during the impact (settled tension + rise)",
                                RACKET_SHOTS),
    # the run
    "energy_error": Key("-", "largest energy-balance error of the run over its initial energy"),
    "contact_work_ratio": Key("-", "energy the contacts created (net work of their forces on the bodies plus "
                                   "what they store and dissipated) over the initial energy", RACKET_SHOTS),
    "hourglass_ratio": Key("-", "hourglass energy over the ball's largest internal energy"),
    "steps": Key("", "time steps of the run"),
    "ball_steps": Key("", "time steps on which the ball's elements were evaluated"),
    "stable_step_s": Key("s", "median time step of the run", RACKET_SHOTS),
    "string_step_s": Key("s", "stable time step of the strings alone", RACKET_SHOTS),
    "broad_phase_builds": Key("", "rebuilds of the ball-string broad phase", RACKET_SHOTS),
    "contact_rule_events": Key("", "ball-string contact evaluations (a node or string point, a step) that one of the "
                                   "contact's five counted rules decided instead of its penalty alone (0: none did; "
                                   "contact_rules breaks it down)", RACKET_SHOTS),
    "contact_rules.behind_string": Key("", "pushes on a ball node dropped, more than half of the push out of the ball",
                                       RACKET_SHOTS),
    "contact_rules.past_axis": Key("", "ball nodes past a string's axis pushed back the way they came", RACKET_SHOTS),
    "contact_rules.felt_folded": Key("", "string points pushed from inside the ball's surface, the felt folded over "
                                         "the string (the side from the contact's history, or near the surface from "
                                         "its own test)", RACKET_SHOTS),
    "contact_rules.refused_open": Key("", "new string-point contacts not opened: deeper than half the string's radius, "
                                          "or inside the ball", RACKET_SHOTS),
    "contact_rules.past_depth": Key("", "string-point contacts dropped past the depth limit", RACKET_SHOTS),
    "felt_self_contacts": Key("", "ball node evaluations (a node, a step) in which the felt's self-contact pushed a node "
                                  "back out through a face it had come through (0: the felt never met itself)",
                              RACKET_SHOTS),
    "inflated_diameter_mm": Key("mm", "outer diameter of the ball after inflation"),
    "inflated_gauge_pressure_kpa": Key("kPa", "gauge pressure of the gas after inflation", (SURFACE,)),
    "settled_tension_error": Key("-", "largest |T - T_target| / T_target over the settled strings", RACKET_SHOTS),
    "wall_time_s": Key("s", "wall time of the core's time loop", timing=True),
    "total_time_s": Key("s", "wall time of the whole shot: build, inflate or load, run, summarise", timing=True),
    "threads": Key("", "threads the core ran on", timing=True),
    "pass_seconds": Key("s", "wall time of each pass of the time loop (a dict by pass name)", timing=True),
    "ns_per_element_step": Key("ns", "solid-pass wall time per ball element and ball step", (SURFACE,), timing=True),
    "model_revision": Key("", "digest of the package version, presets and compiled core (tennis.revision)",
                          (SURFACE,), timing=True),
    # the inbound shot, as run
    "inbound.speed": Key("m/s", "inbound speed (a swing: relative to the impact point)"),
    "inbound.angle_deg": Key("deg", "inbound angle from the normal"),
    "inbound.spin": Key("rad/s", "inbound spin, positive = topspin"),
    "inbound.tilt_deg": Key("deg", "turn of the plane of incidence about the bed normal", RACKET_SHOTS),
    "inbound.at": Key("m", "impact point (x, y) on the bed", RACKET_SHOTS),
    "inbound.mount": Key("", "how the racket is held", RACKET_SHOTS),
    "inbound.tension_n": Key("N", "string tension per string (a hybrid bed: the mains')", RACKET_SHOTS),
    "inbound.cross_tension_n": Key("N", "tension per cross of a hybrid bed", RACKET_SHOTS),
    "inbound.string": Key("", "the mains' string preset of a hybrid bed", RACKET_SHOTS),
    "inbound.cross_string": Key("", "the crosses' string preset of a hybrid bed", RACKET_SHOTS),
    "inbound.point_velocity": Key("m/s", "the impact point's starting velocity (x, y, z), racket axes", (SWING,)),
    "inbound.racket": Key("", "racket preset or file", FRAME_SHOTS),
    "inbound.frame_youngs_modulus": Key("Pa", "apparent Young's modulus of the frame", FRAME_SHOTS),
    # the frame (free, handle-clamped, hand mounts)
    "racket_com_velocity": Key("m/s", "racket centre-of-mass velocity (x, y, z) at the end of the run", FRAME_SHOTS),
    "racket_angular_velocity": Key("rad/s", "racket angular velocity (x, y, z) at the end of the run", FRAME_SHOTS),
    "racket_mass_kg": Key("kg", "mass of the racket's rigid body", FRAME_SHOTS),
    "frame_modes": Key("", "elastic frame modes kept", FRAME_SHOTS),
    "frame_mode_frequency_hz": Key("Hz", "frequency of each kept mode", FRAME_SHOTS),
    "string_end_hole_gap_mm": Key("mm", "largest distance from a string end to its frame hole point", FRAME_SHOTS),
    "frame_deflection_mm": Key("mm", "largest elastic out-of-plane deflection of the frame at the impact point",
                               FRAME_SHOTS),
    "frame_deflection_max_mm": Key("mm", "largest elastic out-of-plane deflection over the string ends", FRAME_SHOTS),
    "handle_vibration.hand_from_butt_m": Key("m", "where the hand's vibration is taken, from the butt", FRAME_SHOTS),
    "handle_vibration.peak_acceleration_m_s2": Key("m/s^2", "peak elastic acceleration at the hand along the bed "
                                                            "normal, impact and tail (null in a handle clamp)",
                                                   FRAME_SHOTS),
    "handle_vibration.dominant_frequency_hz": Key("Hz", "peak of the tail's spectrum at the hand (null without a "
                                                        "tail or in a handle clamp)", FRAME_SHOTS),
    "handle_vibration.decay_time_ms": Key("ms", "1/e time of the tail's envelope at the hand (null if it does not "
                                                "decay)", FRAME_SHOTS),
    "handle_vibration.tail_s": Key("s", "length of the tail run of the strung frame alone", FRAME_SHOTS),
    "handle_vibration.absent": Key("", "why the hand's figures are null (the hand inside the handle clamp), null "
                                       "when they are reported", FRAME_SHOTS),
    "modal_participation[].frequency_hz": Key("Hz", "frequency of the mode", FRAME_SHOTS),
    "modal_participation[].kind": Key("", "kind of the mode (out-of-plane bending, in-plane, torsion, ...)",
                                      FRAME_SHOTS),
    "modal_participation[].energy_share": Key("-", "the mode's share of the frame's elastic energy at the end of the "
                                                   "impact run", FRAME_SHOTS),
    "tail_steps": Key("", "time steps of the tail run", FRAME_SHOTS),
    "tail_energy_error": Key("-", "energy-balance error of the tail run", FRAME_SHOTS),
    "tail_wall_time_s": Key("s", "wall time of the tail run", FRAME_SHOTS, timing=True),
    # the rigid-body estimate beside a moving-frame answer
    "estimate.effective_mass_kg": Key("kg", "effective mass of the rigid racket at the impact point", FRAME_SHOTS),
    "estimate.apparent_cor": Key("-", "apparent COR of the rigid racket at rest", FRAME_SHOTS),
    "estimate.rebound_speed": Key("m/s", "normal rebound speed of a rigid free racket", FRAME_SHOTS),
    "estimate.ball_cor": Key("-", "ball-on-bed COR assumed by the estimate", FRAME_SHOTS),
    "estimate.hand_mass_kg": Key("kg", "point mass of the hand added to the racket", FRAME_SHOTS),
    "estimate.model": Key("", "which rigid-body model the estimate used", FRAME_SHOTS),
    "estimate.note": Key("", "what the estimate is", FRAME_SHOTS),
    # a swing, court axes (x towards the opponent, z up)
    "court.ball_speed": Key("m/s", "ball speed after the impact", (SWING,)),
    "court.launch_angle_deg": Key("deg", "ball launch angle above the horizontal", (SWING,)),
    "court.direction_deg": Key("deg", "ball direction from +x towards +y", (SWING,)),
    "court.topspin": Key("rad/s", "ball topspin after the impact (about z x its horizontal travel)", (SWING,)),
    "court.topspin_rpm": Key("rpm", "court.topspin in rpm", (SWING,)),
    "court.sidespin": Key("rad/s", "ball sidespin after the impact (about +z)", (SWING,)),
    "court.sidespin_rpm": Key("rpm", "court.sidespin in rpm", (SWING,)),
    "court.ball_velocity": Key("m/s", "ball velocity (x, y, z) after the impact", (SWING,)),
    "court.ball_spin": Key("rad/s", "ball spin vector (x, y, z) after the impact", (SWING,)),
    "court.racket_velocity_after": Key("m/s", "racket centre-of-mass velocity (x, y, z) after the impact", (SWING,)),
    "court.racket_angular_velocity_after": Key("rad/s", "racket angular velocity (x, y, z) after the impact",
                                               (SWING,)),
    "court.impact_point_velocity": Key("m/s", "the impact point's starting velocity (x, y, z)", (SWING,)),
    "court.inbound.ball_speed": Key("m/s", "ball speed before the impact", (SWING,)),
    "court.inbound.launch_angle_deg": Key("deg", "ball direction before the impact, above the horizontal", (SWING,)),
    "court.inbound.direction_deg": Key("deg", "ball direction before the impact, from +x towards +y", (SWING,)),
    "court.inbound.topspin": Key("rad/s", "ball topspin before the impact", (SWING,)),
    "court.inbound.topspin_rpm": Key("rpm", "court.inbound.topspin in rpm", (SWING,)),
    "court.inbound.sidespin": Key("rad/s", "ball sidespin before the impact", (SWING,)),
    "court.inbound.sidespin_rpm": Key("rpm", "court.inbound.sidespin in rpm", (SWING,)),
    "court.inbound.ball_velocity": Key("m/s", "ball velocity (x, y, z) before the impact", (SWING,)),
    "court.inbound.ball_spin": Key("rad/s", "ball spin vector (x, y, z) before the impact", (SWING,)),
    "court.inbound.racket_velocity": Key("m/s", "the swing's racket centre-of-mass velocity (x, y, z)", (SWING,)),
    "court.inbound.racket_angular_velocity": Key("rad/s", "the swing's racket angular velocity (x, y, z)", (SWING,)),
    "court.inbound.face_angle_deg": Key("deg", "face tilt from vertical, positive closed", (SWING,)),
    "court.inbound.long_axis_angle_deg": Key("deg", "the tip above the horizontal", (SWING,)),
}

#: the string-bed report (tennis.scenes.stringbed_properties.stringbed_report)
STRINGBED_REPORT_KEYS: dict[str, Key] = {
    "string": Key("", "string preset", ()),
    "pattern": Key("", "string pattern, mains x crosses", ()),
    "tension_n": Key("N", "target tension per string", ()),
    "cross_string": Key("", "the crosses' string preset of a hybrid bed", ()),
    "cross_tension_n": Key("N", "target tension per cross of a hybrid bed", ()),
    "strings": Key("", "strings in the bed", ()),
    "elements": Key("", "cable elements", ()),
    "crossings": Key("", "main-cross crossings", ()),
    "settled_tension_n": Key("N", "mean settled tension of each string", ()),
    "settled_tension_error": Key("-", "largest |T - T_target| / T_target over the strings", ()),
    "string_step_s": Key("s", "stable time step of the strings", ()),
    "stiffness_n_per_mm": Key("N/mm", "push at the centre over the mean deflection of the loaded nodes", ()),
    "push_force_n": Key("N", "total push of the stiffness test", ()),
    "push_radius_m": Key("m", "radius of the pushed patch", ()),
    "deflection_mm": Key("mm", "mean deflection of the pushed nodes", ()),
    "loaded_nodes": Key("", "string nodes pushed", ()),
    "converged": Key("", "whether the push relaxed to equilibrium", ()),
    "ping_frequency_hz": Key("Hz", "fundamental frequency of the bed's free vibration", ()),
    "periods": Key("", "periods counted for the ping frequency", ()),
    "record_s": Key("s", "length of the free-vibration record", ()),
    "energy_error": Key("-", "energy-balance error of the free-vibration run", ()),
}


#: the summary keys a page shows, in words (label() adds the unit): the design tool's results, comparison and
#: string-bed map
LABELS: dict[str, str] = {
    "rebound_speed": "Rebound speed",
    "rebound_angle_deg": "Rebound angle",
    "rebound_spin": "Rebound spin (+ topspin)",
    "rebound_sidespin": "Rebound sidespin",
    "normal_cor": "Normal COR",
    "contact_time_ms": "Contact time",
    "peak_force_n": "Peak force",
    "max_deformation_mm": "Ball deformation",
    "bed_deflection_mm": "String-bed deflection",
    "frame_deflection_mm": "Frame deflection at the impact point",
    "handle_vibration.peak_acceleration_m_s2": "Handle peak acceleration",
    "energy_error": "Energy error",
}


def label(name: str) -> str:
    """Summary key ``name`` in words with its unit: "Rebound angle [deg]", "Handle peak acceleration
    [m/s²]"; a ratio ("-") without one; a key not in LABELS by its name."""
    words = LABELS.get(name, name)
    u = SUMMARY_KEYS[name].unit if name in SUMMARY_KEYS else ""
    return f"{words} [{u.replace('^2', '²')}]" if u and u != "-" else words


def unit(name: str) -> str:
    """The unit of summary key ``name`` (dotted for nested keys); KeyError if it is not in the table."""
    return SUMMARY_KEYS[name].unit


def keys_for(shot: str, *, timing: bool = True) -> tuple[str, ...]:
    """The top-level and nested keys a ``shot`` (surface, racket, frame, swing) reports, in table order.
    A frame shot also reports every racket key, a swing every frame key."""
    kinds = {SURFACE: (SURFACE,), RACKET: (RACKET,), FRAME: (RACKET, FRAME), SWING: (RACKET, FRAME, SWING)}[shot]
    return tuple(k for k, key in SUMMARY_KEYS.items() if set(key.shots) & set(kinds) and (timing or not key.timing))
