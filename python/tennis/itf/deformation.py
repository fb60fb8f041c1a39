"""The ITF ball deformation test (ITF Rules of Tennis, Appendix I; bands from the
reference thesis ``[itf.ball_type2]``), quasi-static between two rigid plates.

The rules' procedure: the ball is pre-compressed by 2.54 cm along three diameters at
right angles; in the machine an initial load of 3.5 oz (0.99 N) sets the zero, then the
18 lb (8.165 kg, 80.07 N) load gives the *forward deformation*; the ball is then
compressed to 2.54 cm and unloaded back to 18 lb, which gives the *return deformation*
(both from the initial-load zero). A type-2 ball must show 5.6-7.4 mm forward and
8.0-10.8 mm return.

Here the plates are displacement-controlled (a load-controlled plate is unstable where
the wall buckles): the plate gap steps by ``step`` along one path, pre-compression on x,
y and z (once each: this model has no Mullins softening, so the rules' three rounds
leave the same state as one), then forward and back on z, and the model is relaxed to
equilibrium at every station (``tennis._core.Model.press``: dynamic relaxation with
kinetic damping, one state along the whole path, so the felt's hysteresis carries over;
the plates move to each station over ``press.ramp_steps`` relaxation steps, so they do
not crush the felt past the station before the ball follows).
The deformation is the ball's own (its free extent less its extent between the plates,
so the plates' penalty penetration is not counted), and the forward and return
deformations are read off the force-deformation path (``crossing``).

Quasi-static: every station is converged to the relaxation's residual (out-of-balance
force / applied force) and the two plates carry the same force; halving ``step`` moves
the forward deformation by under 1.5 % (tests/itf). The rubber's viscoelastic history is not advanced: the
rubber is fully relaxed, so the model's forward-return difference comes only from the
felt's hysteresis, the plates' friction and the wall's buckling, not from the rubber's
rate-dependent loss (docs/itf.md).
"""

from __future__ import annotations

import time

import numpy as np

from tennis import _core
from tennis.assemble.ball import ball_inputs, inflate, outer_node_area
from tennis.errors import Range, SimulationError, check_threads
from tennis.itf.drop import GRAVITY
from tennis.presets.model import PLANE_STIFFNESS
from tennis.spec.ball import BallSpec

#: reference thesis [itf.ball_type2] [m]
FORWARD_BAND = (0.0056, 0.0074)
RETURN_BAND = (0.0080, 0.0108)
DIAMETER_BAND = (0.0654, 0.0686)
#: ITF Rules of Tennis, Appendix I: the test load (18 lb) and the initial load (3.5 oz) [N]
TEST_LOAD = 8.165 * GRAVITY
INITIAL_LOAD = 0.0992 * GRAVITY
#: pre-compression and the return test's compression [m]
COMPRESSION = 0.0254
#: the plates' friction: the calibration plate's (reference [contact] ball_rigid_friction)
PLATE_FRICTION = 0.62
#: plate gap step [m] and the relaxation residual of every station
RANGES = {"step": Range(0.1e-3, 2.54e-3, "m"), "tolerance": Range(1e-8, 1e-3, "(residual force / applied force)"),
          "compression": Range(5e-3, 30e-3, "m")}
STEP = 1.0e-3
TOLERANCE = 1e-5
#: the forward path starts this far [m] before the free extent (a pre-compressed ball may have grown)
LEAD = 1.0e-3


def _ramp(stop: float, step: float) -> list[float]:
    """Deformations step, 2 step, ... up to stop [m] (stop included)."""
    n = max(1, int(np.ceil(stop / step - 1e-9)))
    return [stop * k / n for k in range(1, n + 1)]


def press_path(diameters: np.ndarray, step: float, *, precompress: bool = True,
               compression: float = COMPRESSION) -> tuple[np.ndarray, dict]:
    """The stations (k, 4): axis, gap [m], for a ball of free extents ``diameters`` [m] (3,)
    along x, y, z, and the slices of the forward and the return branch on z (forward to
    ``compression`` [m], then back)."""
    rows: list[list[float]] = []
    if precompress:
        for a in range(3):
            axis = list(np.eye(3)[a])
            up = _ramp(COMPRESSION, step)
            rows += [[*axis, diameters[a] - d] for d in up + up[-2::-1]]
            rows.append([*axis, diameters[a] + LEAD])
    z = [0.0, 0.0, 1.0]
    fine = [-LEAD + LEAD * k / 4 for k in range(8)]  # -1 .. +0.75 mm in quarters: the initial load
    forward = fine + [fine[-1] + d for d in _ramp(compression - fine[-1], step)]
    back = [compression - d for d in _ramp(compression, step)][:-1]
    start = len(rows)
    rows += [[*z, diameters[2] - d] for d in forward + back]
    turn = start + len(forward)
    return np.array(rows), {"forward": slice(start, turn), "return": slice(turn - 1, len(rows))}


def crossing(d: np.ndarray, f: np.ndarray, load: float) -> float | None:
    """The deformation [m] where the force ``f`` [N] along the path ``d`` [m] first reaches
    ``load`` [N] (rising for a loading branch, falling for an unloading one, as f[0] says);
    None if it never does. Between two stations of positive force and deformation the
    curve is taken as a power law F = a d^n (straight in log-log: a contact's stiffening,
    which a chord would cut short), else as a straight line."""
    rising = f[0] < load
    for i in range(1, len(f)):
        if (f[i] >= load) if rising else (f[i] <= load):
            (d0, d1), (f0, f1) = d[i - 1:i + 1], f[i - 1:i + 1]
            if min(d0, d1, f0, f1) > 0 and f0 != f1:
                w = np.log(load / f0) / np.log(f1 / f0)
                return float(d0 * (d1 / d0) ** w)
            return float(d0 + (load - f0) / (f1 - f0) * (d1 - d0))
    return None


def deformation_test(*, mesh: str = "default", variant: str = "pressurised-ball", temperature: float = 20.0,
                     ball: dict | None = None, step: float = STEP, tolerance: float = TOLERANCE,
                     precompress: bool = True, compression: float = COMPRESSION, friction: float = PLATE_FRICTION,
                     threads: int = 0) -> dict:
    """The ITF deformation test of a ball (module docstring). ball: further BallSpec fields
    (a calibration's trial values). Returns the forward and return deformations [mm] (None
    when 18 lb is not reached within 2.54 cm), the bands, the pass flags, the inflated
    diameter [mm], the quasi-static figures and the force-deformation path. ``compression``
    [m]: the return test's (the rules' 2.54 cm; less for a quick look at the forward branch)."""
    step = RANGES["step"].check("step", step)
    tolerance = RANGES["tolerance"].check("tolerance", tolerance)
    compression = RANGES["compression"].check("compression", compression)
    threads = check_threads(threads)
    started = time.perf_counter()
    spec = BallSpec(**{"mesh": mesh, "variant": variant, "temperature": temperature, **(ball or {})})
    part = ball_inputs(spec)
    inflated = inflate(part, threads=threads)
    x = inflated.node_x
    outer = part.mesh.outer_nodes
    free = np.ptp(x[outer], axis=0)
    stations, branch = press_path(free, step, precompress=precompress, compression=compression)
    model = _core.Model(**part.inputs)
    try:
        _, r = model.press(node_x=x, stations=stations, nodes=outer, centre=x.mean(axis=0), friction=friction,
                           node_area=outer_node_area(part.mesh), stiffness=PLANE_STIFFNESS, tolerance=tolerance, threads=threads)
    except _core.SimulationError as e:
        raise SimulationError(f"ITF deformation test of the {variant} ({mesh} mesh): {e.args[0]}") from None
    force = 0.5 * (r["force_lower"] + r["force_upper"])
    d = free[2] - r["extent"]
    fw, rt = branch["forward"], branch["return"]
    zero = crossing(d[fw], force[fw], INITIAL_LOAD)
    forward = crossing(d[fw], force[fw], TEST_LOAD)
    back = crossing(d[rt], force[rt], TEST_LOAD) if force[rt][0] > TEST_LOAD else None
    fwd = None if forward is None or zero is None else forward - zero
    ret = None if back is None or zero is None else back - zero
    loaded = force > 1.0
    balance = np.abs(r["force_lower"] - r["force_upper"])[loaded] / force[loaded]
    mm = lambda v: None if v is None else v * 1e3  # noqa: E731
    inside = lambda v, band: v is not None and band[0] <= v <= band[1]  # noqa: E731
    return {
        "variant": variant, "temperature": spec.temperature, "mesh": mesh,
        "forward_deformation_mm": mm(fwd), "return_deformation_mm": mm(ret),
        "forward_band_mm": [v * 1e3 for v in FORWARD_BAND], "return_band_mm": [v * 1e3 for v in RETURN_BAND],
        "forward_pass": inside(fwd, FORWARD_BAND), "return_pass": inside(ret, RETURN_BAND),
        "inflated_diameter_mm": inflated.inflated_diameter * 1e3,
        "diameter_band_mm": [v * 1e3 for v in DIAMETER_BAND],
        "diameter_pass": inside(inflated.inflated_diameter, DIAMETER_BAND),
        "initial_load_deformation_mm": mm(zero),
        "force_at_compression_n": float(force[fw][-1]),
        "stations": len(stations), "relax_steps": int(np.sum(r["steps"])),
        "converged": bool(np.all(r["converged"])), "max_residual": float(np.max(r["residual"])),
        "max_force_imbalance": float(balance.max()) if balance.size else 0.0,
        "max_penetration_mm": float(np.max(r["extent"] - r["gap"]) / 2 * 1e3),
        "step_mm": step * 1e3, "compression_mm": compression * 1e3, "precompressed": precompress, "plate_friction": friction,
        "wall_time_s": time.perf_counter() - started,
        "path": {"deformation_mm": (d * 1e3).tolist(), "force_n": force.tolist(),
                 "forward": [fw.start, fw.stop], "return": [rt.start, rt.stop]},
    }
