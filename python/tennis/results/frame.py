"""Frame figures of a moving-racket shot, in the racket frame (DESIGN.md).

- racket COM velocity [m/s] and angular velocity [rad/s] at the end of the run
  (after contact);
- frame deflection: the elastic out-of-plane displacement Σ φ_j q_j at the impact
  point, and its largest value over the string ends, over the run [mm];
- handle vibration at the hand (HAND_FROM_BUTT): the elastic acceleration, during
  the run from the recorded modal coordinates (second differences) and after it by
  each mode's free damped decay from its final q, q̇ (the frame is free or clamped
  once the ball has left; a hand's grip is left out of that tail), over
  ``VIBRATION_TAIL`` s: peak [m/s²], dominant frequency [Hz] (the mode with the
  largest acceleration amplitude at the hand) and its decay time 1/(ζω) [ms];
- modal participation: each mode's share of the frame's elastic (modal kinetic +
  strain) energy at the end of the run [-].
"""

from __future__ import annotations

import numpy as np

#: length of the free-decay tail after the run [s]
VIBRATION_TAIL = 0.05
TAIL_SAMPLES = 5000


def _tail(q, qd, omega, zeta, t):
    """Free damped response q(t), shape (t, modes), from q, q̇ at t = 0."""
    wd = omega * np.sqrt(1 - zeta**2)
    a = q
    b = (qd + zeta * omega * q) / wd
    env = np.exp(-np.outer(t, zeta * omega))
    return env * (a * np.cos(np.outer(t, wd)) + b * np.sin(np.outer(t, wd)))


def frame_summary(h: dict, frame, at) -> dict:
    """Frame figures from the run's history dict ``h``, FrameBuild ``frame`` and the impact point ``at`` (x, y) [m]."""
    t, q = h["time"], h["frame_q"]
    freq, zeta = frame.mode_frequency, frame.mode_damping
    omega = 2 * np.pi * freq
    out = {
        "racket_com_velocity": [float(v) for v in h["frame_final_com_v"]],
        "racket_angular_velocity": [float(w) for w in h["frame_final_omega"]],
        "racket_mass_kg": float(frame.core["mass"]),
        "frame_modes": len(freq),
        "frame_mode_frequency_hz": [float(f) for f in freq],
        "string_end_hole_gap_mm": float(np.nanmax(frame.hole_gap) * 1e3) if len(frame.hole_gap) else None,
    }
    if len(freq) == 0:
        out.update({"frame_deflection_mm": 0.0, "frame_deflection_max_mm": 0.0, "handle_vibration": None,
                    "modal_participation": []})
        return out
    at_shape = frame.shape_at([at[0], at[1], 0.0])[:, 0, 2]
    ends = frame.core["node_shape"][:, :, 2]
    out["frame_deflection_mm"] = float(np.abs(q @ at_shape).max() * 1e3)
    out["frame_deflection_max_mm"] = float(np.abs(q @ ends).max() * 1e3)
    # handle: elastic acceleration along the bed normal at the hand
    hand = frame.hand_shape[:, 2]
    run_acc = np.zeros(0)
    if len(t) > 2:
        dt = np.diff(t)
        qdd = np.diff(np.diff(q, axis=0) / dt[:, None], axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
        run_acc = qdd @ hand
    ts = np.linspace(0.0, VIBRATION_TAIL, TAIL_SAMPLES)
    qf, qdf = np.asarray(h["frame_final_q"]), np.asarray(h["frame_final_qd"])
    tail = _tail(qf, qdf, omega, zeta, ts)
    tail_acc = -(tail * omega**2) @ hand  # free decay: q'' ~ -omega^2 q (zeta small)
    amplitude = np.abs(hand) * omega**2 * np.hypot(qf, qdf / omega)
    dom = int(np.argmax(amplitude))
    peak = max(float(np.abs(run_acc).max()) if run_acc.size else 0.0, float(np.abs(tail_acc).max()))
    energy = 0.5 * qdf**2 + 0.5 * (omega * qf) ** 2
    share = energy / energy.sum() if energy.sum() > 0 else energy
    out["handle_vibration"] = {
        "hand_from_butt_m": float(frame.hand_x[1] - frame.racket.butt_y),
        "peak_acceleration_m_s2": peak,
        "dominant_frequency_hz": float(freq[dom]),
        "decay_time_ms": float(1e3 / (zeta[dom] * omega[dom])) if zeta[dom] > 0 else None,
        "tail_s": VIBRATION_TAIL,
    }
    out["modal_participation"] = [{"frequency_hz": float(f), "kind": k, "energy_share": float(s)}
                                  for f, k, s in zip(freq, frame.modes.mode_kind, share)]
    return out
