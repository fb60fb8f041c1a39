"""Rebound figures from the recorded histories (surface frame: z normal, x along
the ball's travel, spin about +y positive = topspin)."""

from __future__ import annotations

import math

import numpy as np


def contact_window(time: np.ndarray, force: np.ndarray) -> tuple[float, float]:
    """First and last time [s] with a positive normal force (0, 0 if none)."""
    on = np.nonzero(force > 0.0)[0]
    if on.size == 0:
        return 0.0, 0.0
    return float(time[on[0]]), float(time[on[-1]])


def rebound_summary(h: dict, *, speed: float, angle_deg: float, spin: float) -> dict:
    """Summary numbers of a ball–surface impact from the history dict ``h``."""
    v_in = np.array([speed * math.sin(math.radians(angle_deg)), 0.0, -speed * math.cos(math.radians(angle_deg))])
    v_out = h["com_v"][-1]
    w_out = h["omega"][-1]
    t0, t1 = contact_window(h["time"], h["normal_force"])
    extent = h["extent_normal"]
    com_z = h["com_x"][:, 2]
    tangential_cor = float(v_out[0] / v_in[0]) if abs(v_in[0]) > 1e-9 else None
    return {
        "rebound_speed": float(np.linalg.norm(v_out)),
        "cor": float(v_out[2] / -v_in[2]),
        "tangential_cor": tangential_cor,
        "rebound_angle_deg": float(math.degrees(math.atan2(v_out[0], v_out[2]))),
        "rebound_spin": float(w_out[1]),
        "rebound_sidespin": float(w_out[2]),
        "contact_time_ms": (t1 - t0) * 1e3,
        "peak_force_n": float(h["normal_force"].max()),
        "max_deformation_mm": float((extent[0] - extent.min()) * 1e3),
        "max_com_displacement_mm": float((com_z[0] - com_z.min()) * 1e3),
    }
