"""tennis-fe: explicit finite-element simulation of tennis impacts.

    import tennis
    spec = tennis.spec_from_dict({"speed": 30.0, "mesh": "coarse"})
    result = tennis.run(spec)
    print(result.summary["rebound_speed"])
"""

from tennis.court import Swing, SwingShot
from tennis.errors import SimulationError, SpecError
from tennis.results import Result
from tennis.run import run
from tennis.spec import BallSpec, BallSurfaceShot, RacketShot, StringBedSpec, spec_from_dict, spec_hash, spec_to_dict

__all__ = ["BallSpec", "BallSurfaceShot", "RacketShot", "Result", "SimulationError", "SpecError", "StringBedSpec", "Swing",
           "SwingShot", "run", "spec_from_dict", "spec_hash", "spec_to_dict"]
__version__ = "0.1.0"
