"""Rebound figures of a ball-on-racket shot, in the racket frame (z the bed normal
on the ball's side, the ball travelling towards -x; spin about -y positive =
topspin, DESIGN.md "Frames and signs"). A tilted shot (``spec.tilt``) is measured in
its own plane of incidence: the travel along the bed is -x turned by the tilt about
z, topspin is about z x that direction; sidespin is about the bed normal z, which
the tilt leaves where it is."""

from __future__ import annotations

import math

import numpy as np

from tennis.results.kinematics import contact_window
from tennis.spec.racket_shot import along_bed, topspin_axis


def racket_summary(h: dict, spec, *, point_v=None) -> dict:
    """Summary numbers from the run's history dict ``h``; ``point_v`` [m/s], shape (3,): the
    impact point's starting velocity of a swung racket, which the rebound is measured against."""
    a = math.radians(spec.angle)
    v_in_t, v_in_n = spec.speed * math.sin(a), spec.speed * math.cos(a)
    v_out = h["com_v"][-1] if point_v is None else h["com_v"][-1] - np.asarray(point_v, float)
    w_out = h["omega"][-1]
    v_t, v_n = float(v_out @ along_bed(spec.tilt)), v_out[2]
    t0, t1 = contact_window(h["time"], h["normal_force"])
    on = (h["time"] >= t0) & (h["time"] <= t1)
    com = h["com_x"]
    travel = com[on][-1, :2] - com[on][0, :2] if on.any() else np.zeros(2)
    if point_v is not None and on.any():
        # along the bed as the racket's impact point sees it
        travel = travel - np.asarray(point_v, float)[:2] * (h["time"][on][-1] - h["time"][on][0])
    extent = h["extent_normal"]
    normal_cor = float(v_n / v_in_n)
    horizontal_cor = float(v_t / v_in_t) if v_in_t > 1e-9 else None
    return {
        "rebound_speed": float(np.linalg.norm(v_out)),
        "cor": normal_cor,
        "tangential_cor": horizontal_cor,
        "normal_cor": normal_cor,
        "horizontal_cor": horizontal_cor,
        "rebound_angle_deg": float(math.degrees(math.atan2(v_t, v_n))),
        "rebound_spin": float(w_out @ topspin_axis(spec.tilt)),
        "rebound_sidespin": float(w_out[2]),
        "contact_time_ms": (t1 - t0) * 1e3,
        "peak_force_n": float(h["normal_force"].max()),
        "max_deformation_mm": float((extent[0] - extent.min()) * 1e3),
        "ball_travel_mm": float(np.linalg.norm(travel) * 1e3),
        "bed_deflection_mm": float(h["bed_deflection"].max() * 1e3),
        "string_tension_peak_n": float(h["string_tension_change"].max()),
    }
