"""User-facing specs: what to simulate, validated field by field.

``spec_from_dict`` accepts the flat dict of the CLI flags (speed [m/s], angle
[deg], spin [rad/s], variant, temperature [degC], surface, friction [-], mesh)
plus ball overrides as ``{"ball": {...}}`` or dotted ``"ball.prony_scale"`` keys.
"""

from tennis.spec.ball import BallSpec, VARIANTS
from tennis.spec.shot import BallSurfaceShot, spec_from_dict, spec_hash, spec_to_dict

__all__ = ["BallSpec", "BallSurfaceShot", "VARIANTS", "spec_from_dict", "spec_hash", "spec_to_dict"]
