"""A shot given as a swing in the court frame (tennis.spec.swing), and where its ball lands.

The Shot tab gives the shot in the racket frame (speed, angle, spin) or as a court-frame swing:
the racket's velocity and angular velocity, its face and long-axis angles, the ball's velocity
and spin (the Swing fields, pre-filled with the demo's topspin forehand) and where on the court
the ball is struck (tennis.spec.flight.FlightSpec.start). After a swing's FE run the worker
follows the ball off the strings with tennis.flight.fly to its landing (``landing``); the
Results tab draws the court from above and from the side with the ball's path
(``court_svg``) and gives the landing numbers (``landing_text``).
"""

from __future__ import annotations

import numpy as np

from tennis.demo import FOREHAND_START, FOREHAND_SWING
from tennis.errors import SpecError
from tennis.flight import fly
from tennis.presets.court import DOUBLES_HALF_WIDTH, HALF_LENGTH, NET_HEIGHT_CENTRE, SERVICE_LINE, SINGLES_HALF_WIDTH
from tennis.spec.flight import FlightSpec
from tennis.spec.racket_shot import MOVING_MOUNTS

#: how the Shot tab gives the shot
SHOT_FRAMES = ("racket frame", "court-frame swing")
SWING = SHOT_FRAMES[1]
#: (form key, label, kind) of the swing's fields (the Swing table's names); a "vector" is three number
#: fields, f"{key}_x", f"{key}_y", f"{key}_z" (``components``), its label's unit in each
SWING_FIELDS = (
    ("racket_velocity", "swing: racket centre-of-mass velocity, court frame [m/s]", "vector"),
    ("racket_angular_velocity", "swing: racket angular velocity, court frame [rad/s]", "vector"),
    ("face_angle", "swing: face tilt from vertical, + = closed [deg]", "number"),
    ("long_axis_angle", "swing: racket tip above the horizontal [deg]", "number"),
    ("ball_velocity", "swing: ball velocity before impact, court frame [m/s]", "vector"),
    ("ball_topspin_rpm", "swing: ball topspin before impact [rpm]", "number"),
    ("ball_sidespin_rpm", "swing: ball sidespin before impact, + = counter-clockwise from above [rpm]", "number"),
    ("flight_start", "flight: where the ball is struck, court frame, net centre at 0 [m]", "vector"),
)
VECTORS = tuple(k for k, _, kind in SWING_FIELDS if kind == "vector")
AXES = ("x", "y", "z")


def components(key: str) -> tuple[str, str, str]:
    """The form fields of the vector ``key``'s x, y and z."""
    return tuple(f"{key}_{a}" for a in AXES)


def vector(v: dict, key: str) -> list:
    """The vector ``key`` of the fields ``v`` as typed (a list of three; None where a field is empty)."""
    return [v.get(c) for c in components(key)]


#: the fields' defaults: the demo's forehand, struck 0.5 m behind the baseline, 1.5 m up
DEFAULTS = {"shot_frame": SHOT_FRAMES[0], "ball_sidespin_rpm": 0.0,
            **{k: x for k, x in FOREHAND_SWING.items() if k not in VECTORS},
            **{c: float(x) for k, xyz in {**FOREHAND_SWING, "flight_start": FOREHAND_START}.items() if k in VECTORS
               for c, x in zip(components(k), xyz)}}
#: a message's field -> the form's field that shows it (a vector: vector_field picks its component)
FIELD_OF = {**{f"swing.{k}": k for k, *_ in SWING_FIELDS}, "flight.start": "flight_start",
            **{f"flight.start.{a}": f"flight_start_{a}" for a in AXES},
            "swing.ball_topspin": "ball_topspin_rpm", "swing.ball_sidespin": "ball_sidespin_rpm"}


def vector_field(key: str, v: dict) -> str:
    """The component of the vector ``key`` of the fields ``v`` that shows a message on the whole vector: the
    first that is not a number, else the largest in size (the one that takes it past its limit)."""
    fields = components(key)
    bad = [c for c in fields if not isinstance(v.get(c), (int, float)) or isinstance(v.get(c), bool)]
    return bad[0] if bad else max(fields, key=lambda c: abs(v[c]))


def is_swing(v: dict) -> bool:
    return v.get("shot_frame") == SWING


def swing_table(v: dict) -> dict:
    """The ``swing`` table of a shot (tennis.spec.swing.swing_from_dict) of the fields ``v``."""
    return {k: vector(v, k) if k in VECTORS else v[k] for k, *_ in SWING_FIELDS if k != "flight_start"}


def flight_start(v: dict) -> tuple[float, float, float]:
    """The checked flight start [m] of the fields ``v`` (FlightSpec's message for a bad one)."""
    return FlightSpec(start=vector(v, "flight_start")).start


def check_swing(v: dict) -> None:
    """SpecError for a swing on a mount that does not move, or a bad flight start."""
    if v["mount"] not in MOVING_MOUNTS:
        raise SpecError(f"mount = {v['mount']!r}: a swing needs a racket that moves: one of {', '.join(MOVING_MOUNTS)}")
    flight_start(v)


#: the most points of a stored flight path
PATH_POINTS = 120


def landing(summary: dict, start) -> dict:
    """tennis.flight.fly of the ball off the strings (the run's court block) from ``start`` [m]: its summary
    (outcome, net, landing, in_singles, ...) and ``path``, at most PATH_POINTS points [m]."""
    c = summary["court"]
    flight, leg = fly(FlightSpec(start=tuple(start)), c["ball_velocity"], c["ball_spin"])
    x = leg.y[:, :3]
    keep = np.unique(np.linspace(0, len(x) - 1, min(len(x), PATH_POINTS)).round().astype(int))
    return {**flight, "start": [float(s) for s in start], "path": x[keep].tolist()}


def landing_text(f: dict) -> str:
    """The landing numbers of ``landing``'s summary, one line."""
    net = f.get("net")
    over = ("short of the net" if net is None else f"net clearance {net['clearance_m']:.2f} m"
            if net["clearance_m"] >= 0 else f"into the net, {-net['clearance_m']:.2f} m below its top")
    if f.get("landing") is None:
        return f"{over}; it does not land ({f['outcome']})"
    x, y, _ = f["landing"]["position"]
    where = "in" if f["in_singles"] else ("in (doubles only)" if f["in_doubles"] else "out")
    return (f"lands at x = {x:.2f} m, y = {y:.2f} m from the net's centre: {where}; {over}; apex "
            f"{f['apex_height_m']:.2f} m, {f['time_s']:.2f} s in the air, {f['landing']['speed']:.1f} m/s at landing")


#: drawing scale [px/m] and margin [m] of the court picture
_PX, _MARGIN = 22.0, 1.5


def court_svg(f: dict) -> str:
    """The court from above (its lines, the net, the ball's path, the landing mark: white in, red out) and,
    below it, from the side (the ground, the net, the path; to scale), as SVG."""
    half_x, half_y = HALF_LENGTH + _MARGIN, DOUBLES_HALF_WIDTH + _MARGIN
    w, h_top = 2 * half_x * _PX, 2 * half_y * _PX
    h_side = 5.0 * _PX

    def top(x, y):
        return (x + half_x) * _PX, (half_y - y) * _PX

    def side(x, z):
        return (x + half_x) * _PX, h_top + 10 + h_side - z * _PX

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h_top + h_side + 20:.0f}" '
           f'viewBox="0 0 {w:.0f} {h_top + h_side + 20:.0f}">',
           f'<rect width="{w:.0f}" height="{h_top:.0f}" fill="#4a7c59"/>']
    lines = [((-HALF_LENGTH, s * hw), (HALF_LENGTH, s * hw)) for hw in (SINGLES_HALF_WIDTH, DOUBLES_HALF_WIDTH)
             for s in (-1, 1)]
    lines += [((s * HALF_LENGTH, -DOUBLES_HALF_WIDTH), (s * HALF_LENGTH, DOUBLES_HALF_WIDTH)) for s in (-1, 1)]
    lines += [((s * SERVICE_LINE, -SINGLES_HALF_WIDTH), (s * SERVICE_LINE, SINGLES_HALF_WIDTH)) for s in (-1, 1)]
    lines += [((-SERVICE_LINE, 0.0), (SERVICE_LINE, 0.0))]
    for a, b in lines:
        (x1, y1), (x2, y2) = top(*a), top(*b)
        out.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="white" stroke-width="2"/>')
    (x1, y1), (x2, y2) = top(0.0, -half_y + 0.5), top(0.0, half_y - 0.5)
    out.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="#222" stroke-width="3"/>')
    (gx1, gy), (gx2, _) = side(-half_x, 0.0), side(half_x, 0.0)
    out.append(f'<line x1="{gx1:.1f}" y1="{gy:.1f}" x2="{gx2:.1f}" y2="{gy:.1f}" stroke="#4a7c59" stroke-width="3"/>')
    nx, ny = side(0.0, NET_HEIGHT_CENTRE)
    out.append(f'<line x1="{nx:.1f}" y1="{gy:.1f}" x2="{nx:.1f}" y2="{ny:.1f}" stroke="#222" stroke-width="3"/>')
    path = f.get("path") or []
    if path:
        for view, pick in ((top, lambda p: (p[0], p[1])), (side, lambda p: (p[0], p[2]))):
            pts = " ".join("{:.1f},{:.1f}".format(*view(*pick(p))) for p in path)
            out.append(f'<polyline points="{pts}" fill="none" stroke="#f5d000" stroke-width="2.5"/>')
    if f.get("landing") is not None:
        x, y, _ = f["landing"]["position"]
        px, py = top(x, y)
        colour = "#ffffff" if f["in_singles"] else "#e53935"
        out.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="6" fill="{colour}" stroke="#000" data-x="{x:.6g}" '
                   f'data-y="{y:.6g}"/>')
    out.append("</svg>")
    return "".join(out)
