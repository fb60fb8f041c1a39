"""tennis-fe: explicit finite-element simulation of tennis impacts.

    import tennis
    spec = tennis.spec_from_dict({"speed": 30.0, "mesh": "coarse"})
    result = tennis.run(spec)
    print(result.summary["rebound_speed"])
"""

import os

# numpy's OpenBLAS threads spin for a while after each call; the core's own threads use
# every core, and the matrices numpy sees here (frame modes, small fits) gain nothing from
# more than one, so by default OpenBLAS keeps to one thread and leaves the cores to the
# solver (it has to be set before numpy loads; a value the user has set is kept).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from tennis.court import Swing, SwingShot  # noqa: E402
from tennis.errors import SimulationError, SpecError  # noqa: E402
from tennis.results import Result  # noqa: E402
from tennis.run import run  # noqa: E402
from tennis.spec import BallSpec, BallSurfaceShot, RacketShot, StringBedSpec, spec_from_dict, spec_hash, spec_to_dict  # noqa: E402

__all__ = ["BallSpec", "BallSurfaceShot", "RacketShot", "Result", "SimulationError", "SpecError", "StringBedSpec", "Swing",
           "SwingShot", "run", "spec_from_dict", "spec_hash", "spec_to_dict"]
__version__ = "0.1.0"
