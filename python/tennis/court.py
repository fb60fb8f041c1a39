"""Court frame <-> racket frame, and swings: a moving racket meeting a ball, both given in the court frame.

Court frame (DESIGN.md, "Frames and signs"): **x** along the court towards the opponent,
**z** up, **y** = z x x (to the left of a player facing the opponent); origin anywhere:
only directions and the impact point matter.

Racket orientation, a right-handed forehand: at face_angle = long_axis_angle = 0 the face is
vertical and faces the opponent (bed normal z_r = +x), the long axis lies horizontal with the
tip towards the player's right (y_r = -y), so x_r = y_r x z_r points up. The racket is then
turned about the court's x axis until the tip rises by long_axis_angle (positive: tip up),
and then by face_angle about the court's y axis (positive closes the face: the normal tilts
down; a right-handed turn about +y). The
face is then face_angle from vertical exactly; the tip rises long_axis_angle above the
horizontal exactly when the face is vertical. ``orientation`` is the matrix whose columns
are the racket axes in court axes: v_court = R v_racket.

Spin of a ball in flight: topspin about z x h, h its horizontal direction of travel
(positive: the top of the ball turns forward; a ball that has bounced carries topspin),
sidespin about +z (positive counter-clockwise seen from above, which curves a ball
travelling +x to the left, +y). Launch angle: above the horizontal; direction (azimuth)
from +x towards +y.

A ``SwingShot`` runs the racket shot with the frame moving (free or hand mount), not by a
Galilean shortcut: the racket's rotation gives each point of the bed its own velocity. The
ball's absolute velocity and spin, the frame's centre-of-mass velocity and angular velocity
go to the core in racket axes (``run_racket``'s RacketMotion); the racket-frame summary is
measured against the impact point's starting velocity (so its COR is the apparent COR of a
swung racket), and a ``court`` block gives the ball's flight and the racket after impact.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from tennis.errors import SpecError, check_fields, check_range
from tennis.spec.racket_shot import RacketShot, topspin_axis
from tennis.spec.shot import spec_to_dict

RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
#: racket axes (x_r, y_r, z_r) in court axes at face_angle = long_axis_angle = 0 (columns)
_BASE = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
_UP = np.array([0.0, 0.0, 1.0])


def _turn(axis: int, angle_deg: float) -> np.ndarray:
    """Rotation [-] by angle_deg about court axis 0 (x) or 1 (y), right-handed."""
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    if axis == 0:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def orientation(face_angle: float, long_axis_angle: float) -> np.ndarray:
    """Racket axes in court axes, shape (3, 3), columns x_r, y_r, z_r, for face_angle and
    long_axis_angle [deg] (module docstring): v_court = R @ v_racket."""
    return _turn(1, face_angle) @ _turn(0, -long_axis_angle) @ _BASE


def to_racket(r: np.ndarray, v) -> np.ndarray:
    """Court-frame vector(s) v, shape (3,) or (n, 3), in racket axes."""
    return np.asarray(v, float) @ r


def to_court(r: np.ndarray, v) -> np.ndarray:
    """Racket-frame vector(s) v, shape (3,) or (n, 3), in court axes."""
    return np.asarray(v, float) @ r.T


def topspin_direction(velocity) -> np.ndarray:
    """Court-frame axis of topspin, z x h, for a ball travelling with ``velocity`` [m/s]."""
    h = np.array([velocity[0], velocity[1], 0.0])
    norm = np.linalg.norm(h)
    if norm < 1e-9:
        raise SpecError(f"ball velocity = {list(map(float, velocity))} m/s: topspin needs some horizontal travel")
    return np.cross(_UP, h / norm)


def spin_vector(velocity, topspin: float, sidespin: float) -> np.ndarray:
    """Court-frame spin [rad/s] of a ball travelling with ``velocity`` [m/s] with topspin and sidespin [rad/s]."""
    axis = topspin_direction(velocity) if topspin else np.zeros(3)
    return topspin * axis + sidespin * _UP


def flight(velocity, spin) -> dict:
    """Court-frame flight figures of a ball with ``velocity`` [m/s] and ``spin`` [rad/s], shape (3,) each."""
    v, w = np.asarray(velocity, float), np.asarray(spin, float)
    horizontal = math.hypot(v[0], v[1])
    top = float(w @ topspin_direction(v)) if horizontal > 1e-9 else 0.0
    return {"ball_speed": float(np.linalg.norm(v)), "launch_angle_deg": math.degrees(math.atan2(v[2], horizontal)),
            "direction_deg": math.degrees(math.atan2(v[1], v[0])), "topspin_rpm": top / RPM,
            "sidespin_rpm": float(w[2]) / RPM, "topspin": top, "sidespin": float(w[2]),
            "ball_velocity": [float(c) for c in v], "ball_spin": [float(c) for c in w]}


def _vector(name: str, value, unit: str, limit: float) -> tuple[float, float, float]:
    """Three finite numbers from a sequence or "x,y,z", each at most ``limit`` in size, or SpecError."""
    raw = value.split(",") if isinstance(value, str) else value
    try:
        out = tuple(float(c) for c in raw)
    except (TypeError, ValueError):
        out = ()
    if len(out) != 3 or not all(math.isfinite(c) for c in out):
        raise SpecError(f"{name} = {value!r}: expected three numbers x,y,z in {unit} (court frame)")
    if float(np.linalg.norm(out)) > limit:
        raise SpecError(f"{name} = {value!r}: allowed magnitude <= {limit:g} {unit}")
    return out


@dataclass(frozen=True)
class Swing:
    """A swing meeting a ball, court frame (module docstring).

    racket_velocity: the racket's centre-of-mass velocity [m/s], (vx, vy, vz), magnitude <= 60;
    racket_angular_velocity: [rad/s], (wx, wy, wz), magnitude <= 200; face_angle: face tilt from
    vertical about the court's y axis [deg], (-90, 90), positive closed (face down);
    long_axis_angle: the tip above the horizontal [deg], (-90, 90); ball_velocity: the ball's
    velocity [m/s] before impact, magnitude (0, 60]; ball_topspin, ball_sidespin: its spin [rad/s],
    |spin| <= 1500 (topspin about z x its horizontal travel, sidespin about +z).
    """

    racket_velocity: tuple[float, float, float] = (20.0, 0.0, 6.0)
    racket_angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    face_angle: float = 0.0
    long_axis_angle: float = 0.0
    ball_velocity: tuple[float, float, float] = (-20.0, 0.0, -3.0)
    ball_topspin: float = 0.0
    ball_sidespin: float = 0.0

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        put("racket_velocity", _vector("swing.racket_velocity", self.racket_velocity, "m/s", 60.0))
        put("racket_angular_velocity", _vector("swing.racket_angular_velocity", self.racket_angular_velocity, "rad/s", 200.0))
        for name in ("face_angle", "long_axis_angle"):
            put(name, check_range(f"swing.{name}", getattr(self, name), -90.0, 90.0, "deg", lo_open=True, hi_open=True))
        put("ball_velocity", _vector("swing.ball_velocity", self.ball_velocity, "m/s", 60.0))
        if not any(self.ball_velocity):
            raise SpecError("swing.ball_velocity = (0, 0, 0): the ball must move [m/s]")
        for name in ("ball_topspin", "ball_sidespin"):
            put(name, check_range(f"swing.{name}", getattr(self, name), -1500.0, 1500.0, "rad/s"))
        if self.ball_topspin:
            topspin_direction(self.ball_velocity)

    @property
    def orientation(self) -> np.ndarray:
        return orientation(self.face_angle, self.long_axis_angle)

    @property
    def ball_spin(self) -> np.ndarray:
        """The ball's spin vector [rad/s], court frame."""
        return spin_vector(self.ball_velocity, self.ball_topspin, self.ball_sidespin)

    def motion(self):
        """The starting motion in racket axes (run_racket.RacketMotion)."""
        from tennis.run_racket import RacketMotion

        r = self.orientation

        def racket(v):
            return tuple(float(c) for c in to_racket(r, v))

        return RacketMotion(ball_v=racket(self.ball_velocity), ball_omega=racket(self.ball_spin),
                            frame_v=racket(self.racket_velocity), frame_omega=racket(self.racket_angular_velocity))


#: swing fields that the dict form also takes in rpm
_RPM_FIELDS = ("ball_topspin", "ball_sidespin")
#: racket-shot fields that a swing sets from the relative motion
_DERIVED = ("speed", "angle", "tilt", "spin")


def swing_from_dict(d: dict) -> Swing:
    """A Swing from the ``[swing]`` table: the fields of Swing, spins also as ball_topspin_rpm /
    ball_sidespin_rpm [rpm]."""
    d = dict(d)
    allowed = {f.name for f in dataclasses.fields(Swing)}
    check_fields(d, allowed | {f"{k}_rpm" for k in _RPM_FIELDS}, what="swing")
    for key in _RPM_FIELDS:
        if f"{key}_rpm" in d:
            if key in d:
                raise SpecError(f"swing.{key} and swing.{key}_rpm both given: give one (rad/s or rpm)")
            d[key] = check_range(f"swing.{key}_rpm", d.pop(f"{key}_rpm"), -1500.0 / RPM, 1500.0 / RPM, "rpm") * RPM
    return Swing(**d)


@dataclass(frozen=True)
class SwingShot:
    """A racket shot from a swing: ``swing`` in the court frame, ``shot`` the racket shot (mount free
    or hand, racket, strings, impact point ``at`` on the bed, ball) whose speed, angle, tilt and
    spin are the ball's motion relative to the impact point, derived from the swing."""

    swing: Swing
    shot: RacketShot = field(default_factory=lambda: RacketShot(mount="hand"))
    kind: str = "racket"

    def __post_init__(self):
        object.__setattr__(self, "shot", relative_shot(self.shot, self.swing))

    def to_dict(self) -> dict:
        """The TOML-like dict: the racket shot's fields (less those the swing sets) and a ``swing`` table."""
        d = {k: v for k, v in spec_to_dict(self.shot).items() if k not in _DERIVED}
        d["swing"] = dataclasses.asdict(self.swing)
        return d


def relative_shot(shot: RacketShot, swing: Swing) -> RacketShot:
    """``shot`` with speed, angle, tilt and spin of the ball relative to the racket's impact point."""
    from tennis.racket.model import build_model
    from tennis.racket.properties import rigid_body
    from tennis.run_racket import MOVING_MOUNTS

    if shot.mount not in MOVING_MOUNTS:
        raise SpecError(f"mount = {shot.mount!r}: a swing needs a racket that moves: one of {', '.join(MOVING_MOUNTS)}")
    m = swing.motion()
    com = rigid_body(build_model(shot.racket_spec)).com
    v = np.asarray(m.ball_v) - m.point_velocity([shot.at[0], shot.at[1], 0.0], com)
    speed = float(np.linalg.norm(v))
    if v[2] >= 0.0:
        raise SpecError(f"swing: the ball does not meet the face: its velocity relative to the impact point is "
                        f"{np.round(v, 2).tolist()} m/s in racket axes (z the bed normal, needs z < 0)")
    angle = math.degrees(math.acos(min(1.0, -v[2] / speed)))
    # a swing's plane of incidence may point any way along the bed
    tilt = math.degrees(math.atan2(-v[1], -v[0])) if math.hypot(v[0], v[1]) > 1e-12 else 0.0
    spin = float(np.asarray(m.ball_omega) @ topspin_axis(tilt))
    try:
        out = dataclasses.replace(shot, speed=speed, angle=angle, tilt=0.0, spin=spin)
    except SpecError as e:
        raise SpecError(f"swing: relative to the impact point, {e}") from None
    object.__setattr__(out, "tilt", tilt)
    return out


def swing_shot_from_dict(d: dict) -> SwingShot:
    """A SwingShot from a racket-shot dict with a ``swing`` table (speed, angle, tilt, spin not allowed:
    the swing sets them; the mount defaults to "hand")."""
    from tennis.spec.racket_shot import racket_from_dict

    d = dict(d)
    table = d.pop("swing") or {}
    if not isinstance(table, dict):
        raise SpecError(f"swing = {table!r}: expected a table of swing fields (racket_velocity [m/s], ...)")
    swing = swing_from_dict(table)
    given = [k for k in _DERIVED if k in d]
    if given:
        raise SpecError(f"{', '.join(given)}: set by the [swing] table (the ball's motion relative to the racket); leave out")
    d.setdefault("mount", "hand")
    return SwingShot(swing=swing, shot=racket_from_dict(d))


def run_swing(spec: SwingShot, *, threads: int = 0, end_time: float = 0.02, use_cache: bool = True, **kw):
    """Run ``spec`` with the frame moving; the Result's summary adds the ``court`` block."""
    from tennis.run_racket import run_racket

    swing = spec.swing
    m = swing.motion()
    result = run_racket(spec.shot, threads=threads, end_time=end_time, use_cache=use_cache, motion=m, **kw)
    s, h, r = result.summary, result.history, swing.orientation
    court = flight(to_court(r, h["com_v"][-1]), to_court(r, h["omega"][-1]))
    court.update({
        "racket_velocity_after": [float(c) for c in to_court(r, s["racket_com_velocity"])],
        "racket_angular_velocity_after": [float(c) for c in to_court(r, s["racket_angular_velocity"])],
        "impact_point_velocity": [float(c) for c in to_court(r, s["inbound"]["point_velocity"])],
        "inbound": {**flight(swing.ball_velocity, swing.ball_spin),
                    "racket_velocity": list(swing.racket_velocity),
                    "racket_angular_velocity": list(swing.racket_angular_velocity),
                    "face_angle_deg": swing.face_angle, "long_axis_angle_deg": swing.long_axis_angle},
    })
    s["court"] = court
    result.spec = spec.to_dict()
    result.extra["orientation"] = r
    return result
