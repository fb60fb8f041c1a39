"""User-facing specs: what to simulate, validated field by field.

``spec_from_dict`` accepts the flat dict of the CLI flags (speed [m/s], angle
[deg], spin [rad/s], variant, temperature [degC], surface, friction [-], mesh)
plus ball overrides as ``{"ball": {...}}`` or dotted ``"ball.prony_scale"`` keys;
``kind = "racket"`` gives a ball-on-racket shot (RacketShot: mount, at [m], tension [N],
string, pattern, string_friction, ball_string_friction).
"""

from tennis.spec.ball import BallSpec, VARIANTS
from tennis.spec.racket_shot import MOUNTS, RacketShot
from tennis.spec.shot import BallSurfaceShot, spec_from_dict, spec_hash, spec_to_dict
from tennis.spec.strings import StringBedSpec

__all__ = ["BallSpec", "BallSurfaceShot", "MOUNTS", "RacketShot", "StringBedSpec", "VARIANTS", "spec_from_dict",
           "spec_hash", "spec_to_dict"]
