"""The ball-on-racket shot spec (``kind = "racket"``).

Racket frame (DESIGN.md, "Frames and signs"): origin at the GSC, y along the long
axis towards the tip, x across the bed, z the bed normal on the ball's side. The
ball comes from the +x side (the reference study's "x positive towards the
incoming ball") and travels towards -x in the x-z plane; ``tilt`` [deg] turns that
plane of incidence about the bed normal z, so the ball travels along
(-sin a cos t, -sin a sin t, -cos a) for ``angle`` a and tilt t (positive tilt
turns the travel from -x towards -y, towards the throat), and the spin axis turns
with it; ``angle`` is from the bed normal [deg]; ``spin`` [rad/s] is about the axis
normal to the plane of incidence, positive = topspin relative to the ball's travel,
so the reference data's inbound backspin B is spin = -B; ``at`` is the impact point
(x, y) [m], where the ball's centre would be when it first touches the undeflected bed.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

from tennis.errors import Range, SpecError, check_choice, core_range, is_number, shown
from tennis.presets.strings import BALL_STRING_FRICTION, MOUNT_TENSION, REFERENCE_STRING, STRING_STRING_FRICTION
from tennis.spec.ball import BallSpec, split_ball
from tennis.spec.racket import RACKET_PRESET_NAMES, RacketSpec, expand_home, is_preset, load_racket
from tennis.spec.racket import racket_from_dict as racket_spec_from_dict
from tennis.spec.shot import INBOUND_RANGES
from tennis.spec.strings import StringBedSpec, outline_check, set_hybrid, tension_newtons

MOUNTS = ("head-clamped", "stringbed", "free", "handle-clamped", "hand")
#: mounts whose frame moves or bends (rigid body + modes from the racket spec)
FRAME_MOUNTS = ("free", "handle-clamped", "hand")
#: mounts whose racket may start moving (a clamped handle holds the rigid body)
MOVING_MOUNTS = ("free", "hand")
_BED_FIELDS = ("string", "pattern", "main_x", "cross_y", "element_length", "cross_string", "cross_tension", "gauge",
               "cross_gauge")
#: the hybrid bed's and the gauges' fields, left out of to_dict (and so of spec_hash) when None: a plain bed's
#: digest is unchanged
HYBRID_FIELDS = ("cross_string", "cross_tension", "gauge", "cross_gauge")
#: field -> allowed range of a RacketShot (the bed's fields: tennis.spec.strings.RANGES)
RANGES = {
    **INBOUND_RANGES,
    "tilt": Range(-90.0, 90.0, "deg", lo_open=True, hi_open=True),
    "ball_string_friction": Range(0.0, 2.0, "(dimensionless)"),
    "vibration_time": Range(0.0, 0.2, "s"),
    "contact_step_ratio": core_range("run.contact_step_ratio"),
    "frame_youngs_modulus": Range(1e9, 3e11, "Pa"),
    "hand_stiffness": Range(0.0, 1e6, "N/m"),
    "hand_damping": Range(0.0, 1e3, "N s/m"),
    "hand_torque": Range(0.0, 50.0, "N m"),
}
#: elastic frame modes kept: an integer in this range
MODES_RANGE = (0, 30)
#: fields only a frame mount uses, and those only the hand mount uses: given for another mount, they
#: are refused by name rather than ignored, and spec_to_dict leaves them out
FRAME_FIELDS = ("racket", "frame_youngs_modulus", "modes", "vibration_time")
HAND_FIELDS = ("hand_stiffness", "hand_damping", "hand_torque")


def unused_fields(mount: str) -> tuple[str, ...]:
    """The RacketShot fields that ``mount`` does not use."""
    return (() if mount in FRAME_MOUNTS else FRAME_FIELDS) + (() if mount == "hand" else HAND_FIELDS)


def _refuse_unused(mount: str, given) -> None:
    unused = [k for k in unused_fields(mount) if k in given]
    if unused:
        frame = [k for k in unused if k in FRAME_FIELDS]
        unused, users = (frame, f"the {', '.join(FRAME_MOUNTS)} mounts") if frame else (unused, "the hand mount")
        raise SpecError(f"{', '.join(unused)}: not used by mount = {mount!r} (only by {users}); leave out or change "
                        f"the mount")


@dataclass(frozen=True)
class RacketShot:
    """A ball hitting a string-bed held on a fixed mount or a clamped rigid frame.

    mount: "head-clamped" (rigid frame) | "stringbed" (fixed ends) | "free" (freely
    suspended racket: rigid body + elastic modes) | "handle-clamped" (handle held, clamped
    modes) | "hand" (grip springs and dampers on the handle); racket: preset name or TOML
    path of the frame (frame mounts); frame_youngs_modulus: overrides the racket's apparent
    modulus [Pa], 1e9..3e11 (None = the racket's); modes: elastic modes kept, 0..30;
    hand_stiffness [N/m] 0..1e6, hand_damping [N s/m] 0..1e3, hand_torque: resistive
    wrist torque [N m] 0..50 (hand mount); speed: inbound [m/s], [2, 80]; angle: from
    the bed normal [deg], [0, 85); tilt: turn of the plane of incidence about the bed normal
    [deg], (-90, 90), 0 = the x-z plane; spin: [rad/s], |spin| <= 1500, + = topspin; at:
    impact point (x, y) [m] inside the bed; tension: per string [N], 50..450 (None =
    the mount's default: 289 N head-clamped, 150 N stringbed); cross_string, cross_tension:
    the crosses' preset and tension of a hybrid bed (None = as the mains; ``string`` and
    ``tension`` also take "MAINS,CROSSES"); gauge, cross_gauge: the families' string diameters
    [mm] (None = the presets'; see StringBedSpec); string, pattern,
    main_x, cross_y, element_length: see StringBedSpec; string_friction: string-string
    coefficient [-]; ball_string_friction: ball-string coefficient [-], 0..2; vibration_time:
    how long the strung frame runs on alone after the ball has left [s], 0..0.2, for the
    handle vibration's frequency and decay (frame mounts; 0 = no ring-down: only the
    in-contact vibration figures are reported); contact_step_ratio: the longest step while the
    ball is near the strings, as a fraction of the ball-string penalty's own step [-],
    (0, 1] (1 = that step; smaller resolves the contacts' stick and slip more finely, at the cost
    of more steps: docs/stringbed.md); ball: BallSpec.
    """

    mount: str = "head-clamped"
    racket: str = "itf-carbon"
    frame_youngs_modulus: float | None = None
    modes: int = 8
    hand_stiffness: float = 3.0e4
    hand_damping: float = 30.0
    hand_torque: float = 0.0
    speed: float = 30.0
    angle: float = 0.0
    tilt: float = 0.0
    spin: float = 0.0
    at: tuple[float, float] = (0.0, 0.0)
    tension: float | None = None
    string: str = REFERENCE_STRING
    pattern: str = "16x19"
    main_x: tuple[float, ...] | None = None
    cross_y: tuple[float, ...] | None = None
    element_length: float = StringBedSpec.element_length
    string_friction: float = STRING_STRING_FRICTION
    ball_string_friction: float = BALL_STRING_FRICTION
    vibration_time: float = 0.02
    contact_step_ratio: float = 1.0
    ball: BallSpec = field(default_factory=BallSpec)
    kind: str = "racket"
    cross_string: str | None = None
    cross_tension: float | None = None
    gauge: float | None = None
    cross_gauge: float | None = None

    def __post_init__(self):
        check_choice("kind", self.kind, ("racket",))
        set_hybrid(self)
        check_choice("mount", self.mount, MOUNTS)
        _refuse_unused(self.mount, [f.name for f in dataclasses.fields(self)
                                    if f.name in unused_fields(self.mount) and getattr(self, f.name) != f.default])
        if not isinstance(self.ball, BallSpec):
            raise SpecError(f"ball = {shown(self.ball)}: expected a BallSpec or a table of ball fields")
        if isinstance(self.racket, dict):
            object.__setattr__(self, "racket", racket_spec_from_dict(self.racket))
        elif not isinstance(self.racket, (str, RacketSpec)):
            raise SpecError(f"racket = {shown(self.racket)}: allowed a preset ({', '.join(RACKET_PRESET_NAMES)}), "
                            f"a racket TOML file or a racket table")
        if self.tension is not None:
            object.__setattr__(self, "tension", tension_newtons(self.tension))
        for name in ("speed", "angle", "tilt", "spin", "ball_string_friction", "vibration_time", "contact_step_ratio",
                     "hand_stiffness", "hand_damping", "hand_torque"):
            object.__setattr__(self, name, RANGES[name].check(name, getattr(self, name)))
        if self.frame_youngs_modulus is not None:
            object.__setattr__(self, "frame_youngs_modulus",
                               RANGES["frame_youngs_modulus"].check("frame_youngs_modulus", self.frame_youngs_modulus))
        lo, hi = MODES_RANGE
        if not isinstance(self.modes, int) or isinstance(self.modes, bool) or not lo <= self.modes <= hi:
            raise SpecError(f"modes = {shown(self.modes)}: allowed integer {lo}..{hi} (elastic frame modes)")
        if self.mount in FRAME_MOUNTS:
            self.racket_spec  # validates the racket name or file
        at = parse_point(self.at)
        object.__setattr__(self, "at", at)
        bed = self.stringbed  # validates the bed fields
        object.__setattr__(self, "cross_string", bed.cross_string)  # crosses equal to the mains: the plain bed
        object.__setattr__(self, "cross_tension", bed.cross_tension)
        object.__setattr__(self, "gauge", bed.gauge)
        object.__setattr__(self, "cross_gauge", bed.cross_gauge)
        outline_check(bed, *at)

    @property
    def racket_spec(self) -> RacketSpec:
        """The RacketSpec of the frame, with frame_youngs_modulus applied."""
        r = self.racket if isinstance(self.racket, RacketSpec) else load_racket(self.racket)
        return r if self.frame_youngs_modulus is None else r.replace(youngs_modulus=self.frame_youngs_modulus)

    @property
    def stringbed(self) -> StringBedSpec:
        tension = MOUNT_TENSION.get(self.mount, MOUNT_TENSION["head-clamped"]) if self.tension is None else self.tension
        return StringBedSpec(tension=tension, string_friction=self.string_friction,
                             **{k: getattr(self, k) for k in _BED_FIELDS})

    @property
    def racket_name(self) -> str:
        """The racket as the summary names it: the preset or file, or an inline racket's name."""
        return self.racket.name if isinstance(self.racket, RacketSpec) else self.racket

    def to_dict(self) -> dict:
        """The full dict of the fields this mount uses (the others are left out: spec_from_dict refuses them)."""
        d = dataclasses.asdict(self)
        for key in unused_fields(self.mount):
            d.pop(key)
        for key in HYBRID_FIELDS:
            if d[key] is None:
                d.pop(key)
        return d


def parse_point(value) -> tuple[float, float]:
    """(x, y) [m] from a pair of numbers or from "x,y"."""
    raw = value.split(",") if isinstance(value, str) else value
    point = None
    if isinstance(raw, (list, tuple)) and len(raw) == 2:
        try:
            point = tuple(float(v) if is_number(v) or isinstance(v, str) else math.nan for v in raw)
        except (ValueError, OverflowError):
            point = None
    if point is None or not all(math.isfinite(v) for v in point):
        raise SpecError(f"at = {shown(value)}: expected the impact point x,y in m (two finite numbers), "
                        f"e.g. 0.029,-0.017")
    return point


def resolve_racket(value, base: str | Path | None):
    """A racket TOML path relative to ``base`` (a shot file's folder) made absolute; preset names and
    tables as given."""
    if base is None or not isinstance(value, str) or is_preset(value):
        return value
    # text only: the file is read (and a missing one named) when the spec is built
    return os.path.abspath(os.path.join(base, expand_home(value)))


def racket_from_dict(d: dict, *, base: str | Path | None = None) -> RacketShot:
    """A RacketShot from a flat or nested dict; a field the mount does not use is refused by name, and
    a racket TOML path is read from ``base`` (None = the current directory)."""
    d, ball = split_ball(d, RacketShot)
    mount = d.get("mount", RacketShot.mount)
    if mount in MOUNTS:  # a bad mount is named by RacketShot
        _refuse_unused(mount, d)
    if "racket" in d:
        d["racket"] = resolve_racket(d["racket"], base)
    for key in ("main_x", "cross_y"):
        if isinstance(d.get(key), list):
            d[key] = tuple(d[key])
    return RacketShot(ball=ball, **d)
