"""The ITF drop test of the ball. Ball rebound (ITF Rules of Tennis, Appendix I; reference
thesis ``[itf.ball_type2]``): dropped from 2.54 m onto a rigid surface, a type-2
ball must rebound to 1.35–1.47 m. Air drag over the drop is neglected
(v = sqrt(2 g h)); the rebound height is v_out²/(2g)."""

from __future__ import annotations

import math

from tennis.scenes import run
from tennis.spec import spec_from_dict

GRAVITY = 9.80665  # m/s^2
DROP_HEIGHT = 2.54  # m
REBOUND_HEIGHT = (1.35, 1.47)  # m


def drop_test(*, mesh: str = "default", variant: str = "pressurised-ball", temperature: float = 22.0,
              ball: dict | None = None, threads: int = 0, progress=None) -> dict:
    """The drop test of the ball; ball: further BallSpec fields (a preset, a calibration's trial
    values), which override mesh, variant and temperature as in ``deformation_test``;
    progress: the run's stages (tennis.progress)."""
    v_in = math.sqrt(2 * GRAVITY * DROP_HEIGHT)
    fields = {"mesh": mesh, "variant": variant, "temperature": temperature, **(ball or {})}
    # the shot names the mesh, variant and temperature itself, the other ball fields under "ball"
    own = {k: fields.pop(k) for k in ("mesh", "variant", "temperature")}
    # the rigid slab has the hard court's friction, as the calibration plate does
    spec = spec_from_dict({"kind": "ball-surface", "speed": v_in, **own, "surface": "hard", "ball": fields})
    r = run(spec, threads=threads, progress=progress)
    v_out = r.summary["normal_cor"] * v_in
    h = v_out ** 2 / (2 * GRAVITY)
    return {"drop_height_m": DROP_HEIGHT, "impact_speed": v_in, "rebound_speed": v_out, "rebound_height_m": h,
            "allowed_m": list(REBOUND_HEIGHT), "pass": REBOUND_HEIGHT[0] <= h <= REBOUND_HEIGHT[1],
            "normal_cor": r.summary["normal_cor"], "contact_time_ms": r.summary["contact_time_ms"]}
