"""Ball calibration: fit the uncertain rubber relaxation scale and felt
parameters by least squares to the reference model's rigid-plate rebound speeds
(reference thesis ``[calibration.ball_rigid_rebound]``), and to nothing else.

The Prony moduli's printed exponents were damaged in the source (only their
ratios are certain) and the felt's compression curve was never published, so
these are the parameters the data must decide: ``prony_scale`` (factor on the
Prony moduli), ``felt_modulus`` [Pa] and ``felt_viscosity_quadratic`` [Pa s²]
(the felt's quadratic material viscosity). The plate is the reference's smooth acrylic, friction
``[contact] ball_rigid_friction`` = 0.62: friction changes even a perpendicular
impact, since the contact patch spreads over the plate. The fit uses
scipy.optimize.least_squares (the ``fit`` extra) in scaled, bounded variables.
"""

from __future__ import annotations

import math

import numpy as np

import tennis

#: reference thesis [calibration.ball_rigid_rebound]: inbound [m/s] -> rebound [m/s]
REBOUND_TARGET = {
    "inbound_speed": [5.0, 10.0, 15.0, 20.0, 25.0, 30.0],
    "rebound_speed": [3.87, 7.33, 10.35, 12.86, 14.69, 15.99],
}

#: name -> (lower, upper, log-scaled). The felt's hysteresis, densification and
#: unloading shape stay at their preset values: with six data points the fit can
#: decide three parameters, and these three move the rubber loss (Prony), the
#: felt stiffness and the felt's rate-dependent loss most independently. A
#: hysteretic felt alone cannot fit: its loss grows too little with speed (best
#: RMSE 1.6 m/s, 30 m/s rebound 19.1 m/s against 15.99), and a linear viscosity
#: takes too much at 5 m/s before it takes enough at 30 m/s.
PARAMETERS = {
    "prony_scale": (0.1, 10.0, True),
    "felt_modulus": (0.05e6, 5e6, True),
    "felt_viscosity_quadratic": (1e-3, 5.0, True),
}

#: plate friction of the calibration target (reference [contact] ball_rigid_friction)
PLATE_FRICTION = 0.62


def rebound_speeds(ball: dict, speeds, *, mesh: str, threads: int = 0) -> np.ndarray:
    """Rebound speed [m/s] of perpendicular impacts on a rigid plate, one per inbound speed [m/s]."""
    out = []
    for s in speeds:
        spec = tennis.spec_from_dict({"speed": float(s), "mesh": mesh, "friction": PLATE_FRICTION, "ball": dict(ball)})
        try:
            out.append(tennis.run(spec, threads=threads).summary["rebound_speed"])
        except tennis.SimulationError:
            # a parameter set that crushes the felt flat is as far from the data as a dead ball
            out.append(0.0)
    return np.array(out)


def _to_unit(name, v):
    lo, hi, log = PARAMETERS[name]
    return (math.log(v / lo) / math.log(hi / lo)) if log else (v - lo) / (hi - lo)


def _from_unit(name, u):
    lo, hi, log = PARAMETERS[name]
    return lo * (hi / lo) ** u if log else lo + u * (hi - lo)


def calibrate_ball(*, mesh: str = "default", start: dict | None = None, threads: int = 0, max_evaluations: int = 60,
                   progress=None) -> dict:
    """Fit PARAMETERS; returns the fitted values, the per-speed residuals [m/s] and the RMSE [m/s]."""
    try:
        from scipy.optimize import least_squares
    except ImportError as e:
        raise ImportError("calibration needs scipy: pip install 'tennis-fe[fit]'") from e
    from tennis.presets.ball import PRINCE_TOUR

    names = list(PARAMETERS)
    start = {n: (start or {}).get(n, PRINCE_TOUR[n]) for n in names}
    speeds = REBOUND_TARGET["inbound_speed"]
    target = np.array(REBOUND_TARGET["rebound_speed"])
    history = []

    def residual(u):
        ball = {n: _from_unit(n, float(x)) for n, x in zip(names, u)}
        r = rebound_speeds(ball, speeds, mesh=mesh, threads=threads) - target
        history.append((ball, r))
        if progress:
            progress(f"eval {len(history)}: {ball} rmse {math.sqrt(np.mean(r ** 2)):.3f} m/s")
        # least squares on the COR (rebound / inbound): every speed counts by its
        # relative error, so the slow impacts are fitted as closely as the fast ones
        return r / np.array(speeds)

    u0 = np.array([np.clip(_to_unit(n, start[n]), 0.0, 1.0) for n in names])
    fit = least_squares(residual, u0, bounds=(0.0, 1.0), diff_step=0.02, x_scale=1.0, max_nfev=max_evaluations,
                        xtol=1e-3, ftol=1e-4)
    best_ball, best_r = min(history, key=lambda h: float(np.sum((h[1] / np.array(speeds)) ** 2)))
    return {
        "parameters": best_ball,
        "speeds": speeds,
        "target": target.tolist(),
        "predicted": (target + best_r).tolist(),
        "residuals": best_r.tolist(),
        "rmse": float(math.sqrt(np.mean(best_r ** 2))),
        "evaluations": len(history),
        "mesh": mesh,
        "status": fit.message,
    }
